// SSE4.1 lane operations (4 floats per register) for the templated kernels of
// vmm_simd_kernels.h. Include only from vmm_simd_sse.cpp: everything has internal linkage.
#pragma once

#include <smmintrin.h>

namespace guiding {
namespace {

struct SseOps {
    static constexpr int kWidth = 4;
    using Float = __m128;
    using Int = __m128i;

    static Float set1(float value) { return _mm_set1_ps(value); }
    static Float load(const float* source) { return _mm_load_ps(source); }
    static void store(float* target, Float value) { _mm_store_ps(target, value); }
    static Float add(Float a, Float b) { return _mm_add_ps(a, b); }
    static Float sub(Float a, Float b) { return _mm_sub_ps(a, b); }
    static Float mul(Float a, Float b) { return _mm_mul_ps(a, b); }
    static Float div(Float a, Float b) { return _mm_div_ps(a, b); }
    static Float mulAdd(Float a, Float b, Float c) { return _mm_add_ps(_mm_mul_ps(a, b), c); }
    static Float min(Float a, Float b) { return _mm_min_ps(a, b); }
    static Float max(Float a, Float b) { return _mm_max_ps(a, b); }
    static Float sqrt(Float a) { return _mm_sqrt_ps(a); }
    static Float lessThan(Float a, Float b) { return _mm_cmplt_ps(a, b); }
    static Float greaterThan(Float a, Float b) { return _mm_cmpgt_ps(a, b); }
    // True when every lane has a > b (NaN lanes count as not greater).
    static bool allGreaterThan(Float a, Float b) {
        return _mm_movemask_ps(_mm_cmpgt_ps(a, b)) == 0xf;
    }
    static Float maskAnd(Float a, Float b) { return _mm_and_ps(a, b); }
    // mask ? ifTrue : ifFalse (mask lanes all-ones or all-zeros)
    static Float select(Float mask, Float ifTrue, Float ifFalse) {
        return _mm_blendv_ps(ifFalse, ifTrue, mask);
    }
    static Float roundNearest(Float a) {
        return _mm_round_ps(a, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    }
    static Int toInt(Float a) { return _mm_cvtps_epi32(a); }
    static Int halveTowardMinusInfinity(Int a) { return _mm_srai_epi32(a, 1); }
    static Int intSub(Int a, Int b) { return _mm_sub_epi32(a, b); }
    // 2^n for integer lanes n in [-126, 127], built in the exponent field.
    static Float powerOfTwo(Int n) {
        return _mm_castsi128_ps(_mm_slli_epi32(_mm_add_epi32(n, _mm_set1_epi32(127)), 23));
    }
    static float horizontalSum(Float a) {
        const __m128 pairs = _mm_add_ps(a, _mm_movehl_ps(a, a));
        return _mm_cvtss_f32(_mm_add_ss(pairs, _mm_shuffle_ps(pairs, pairs, 1)));
    }
    // (a0, b0, a1, b1) and (a2, b2, a3, b3).
    static Float interleaveLow(Float a, Float b) { return _mm_unpacklo_ps(a, b); }
    static Float interleaveHigh(Float a, Float b) { return _mm_unpackhi_ps(a, b); }

    // Double-precision accumulation of float lanes (2 doubles per register).
    using Double = __m128d;
    static Double zeroDouble() { return _mm_setzero_pd(); }
    static Double addAsDouble(Double sum, Float a) {
        return _mm_add_pd(_mm_add_pd(sum, _mm_cvtps_pd(a)), _mm_cvtps_pd(_mm_movehl_ps(a, a)));
    }
    static double horizontalSumDouble(Double a) {
        return _mm_cvtsd_f64(_mm_add_sd(a, _mm_unpackhi_pd(a, a)));
    }
    // float(double(a) * factor) per lane.
    static Float scaleAsDouble(Float a, double factor) {
        const __m128d scale = _mm_set1_pd(factor);
        const __m128 low = _mm_cvtpd_ps(_mm_mul_pd(_mm_cvtps_pd(a), scale));
        const __m128 high = _mm_cvtpd_ps(_mm_mul_pd(_mm_cvtps_pd(_mm_movehl_ps(a, a)), scale));
        return _mm_movelh_ps(low, high);
    }
};

}  // namespace
}  // namespace guiding
