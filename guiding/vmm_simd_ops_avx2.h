// AVX2 + FMA lane operations (8 floats per register) for the templated kernels of
// vmm_simd_kernels.h. Include only from vmm_simd_avx2.cpp, after its target pragma:
// everything has internal linkage, so no AVX2 code can leak into other translation units.
#pragma once

#include <immintrin.h>

namespace guiding {
namespace {

struct Avx2Ops {
    static constexpr int kWidth = 8;
    using Float = __m256;
    using Int = __m256i;

    static Float set1(float value) { return _mm256_set1_ps(value); }
    static Float load(const float* source) { return _mm256_load_ps(source); }
    static void store(float* target, Float value) { _mm256_store_ps(target, value); }
    static Float add(Float a, Float b) { return _mm256_add_ps(a, b); }
    static Float sub(Float a, Float b) { return _mm256_sub_ps(a, b); }
    static Float mul(Float a, Float b) { return _mm256_mul_ps(a, b); }
    static Float div(Float a, Float b) { return _mm256_div_ps(a, b); }
    static Float mulAdd(Float a, Float b, Float c) { return _mm256_fmadd_ps(a, b, c); }
    static Float min(Float a, Float b) { return _mm256_min_ps(a, b); }
    static Float max(Float a, Float b) { return _mm256_max_ps(a, b); }
    static Float sqrt(Float a) { return _mm256_sqrt_ps(a); }
    static Float lessThan(Float a, Float b) { return _mm256_cmp_ps(a, b, _CMP_LT_OQ); }
    static Float greaterThan(Float a, Float b) { return _mm256_cmp_ps(a, b, _CMP_GT_OQ); }
    // True when every lane has a > b (NaN lanes count as not greater).
    static bool allGreaterThan(Float a, Float b) {
        return _mm256_movemask_ps(_mm256_cmp_ps(a, b, _CMP_GT_OQ)) == 0xff;
    }
    static Float maskAnd(Float a, Float b) { return _mm256_and_ps(a, b); }
    static Float select(Float mask, Float ifTrue, Float ifFalse) {
        return _mm256_blendv_ps(ifFalse, ifTrue, mask);
    }
    static Float roundNearest(Float a) {
        return _mm256_round_ps(a, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    }
    static Int toInt(Float a) { return _mm256_cvtps_epi32(a); }
    static Int halveTowardMinusInfinity(Int a) { return _mm256_srai_epi32(a, 1); }
    static Int intSub(Int a, Int b) { return _mm256_sub_epi32(a, b); }
    static Float powerOfTwo(Int n) {
        return _mm256_castsi256_ps(
            _mm256_slli_epi32(_mm256_add_epi32(n, _mm256_set1_epi32(127)), 23));
    }
    static float horizontalSum(Float a) {
        const __m128 halves = _mm_add_ps(_mm256_castps256_ps128(a), _mm256_extractf128_ps(a, 1));
        const __m128 pairs = _mm_add_ps(halves, _mm_movehl_ps(halves, halves));
        return _mm_cvtss_f32(_mm_add_ss(pairs, _mm_shuffle_ps(pairs, pairs, 1)));
    }
    // (a0, b0, a1, b1, a2, b2, a3, b3) and (a4, b4, ..., a7, b7); unpack works per 128-bit
    // half, the permute puts the halves in order.
    static Float interleaveLow(Float a, Float b) {
        return _mm256_permute2f128_ps(_mm256_unpacklo_ps(a, b), _mm256_unpackhi_ps(a, b), 0x20);
    }
    static Float interleaveHigh(Float a, Float b) {
        return _mm256_permute2f128_ps(_mm256_unpacklo_ps(a, b), _mm256_unpackhi_ps(a, b), 0x31);
    }

    // Double-precision accumulation of float lanes (4 doubles per register).
    using Double = __m256d;
    static Double zeroDouble() { return _mm256_setzero_pd(); }
    static Double addAsDouble(Double sum, Float a) {
        sum = _mm256_add_pd(sum, _mm256_cvtps_pd(_mm256_castps256_ps128(a)));
        return _mm256_add_pd(sum, _mm256_cvtps_pd(_mm256_extractf128_ps(a, 1)));
    }
    static double horizontalSumDouble(Double a) {
        const __m128d halves = _mm_add_pd(_mm256_castpd256_pd128(a), _mm256_extractf128_pd(a, 1));
        return _mm_cvtsd_f64(_mm_add_sd(halves, _mm_unpackhi_pd(halves, halves)));
    }
    // float(double(a) * factor) per lane.
    static Float scaleAsDouble(Float a, double factor) {
        const __m256d scale = _mm256_set1_pd(factor);
        const __m128 low =
            _mm256_cvtpd_ps(_mm256_mul_pd(_mm256_cvtps_pd(_mm256_castps256_ps128(a)), scale));
        const __m128 high =
            _mm256_cvtpd_ps(_mm256_mul_pd(_mm256_cvtps_pd(_mm256_extractf128_ps(a, 1)), scale));
        return _mm256_insertf128_ps(_mm256_castps128_ps256(low), high, 1);
    }
};

}  // namespace
}  // namespace guiding
