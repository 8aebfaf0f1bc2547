// AVX2 instantiation (8 lobes per register) of the vectorised E-step (fit_estep_kernel.h).
// Every header is included before the target pragma, so only the code of this file (the Ops
// and the kernel template instantiated here) is compiled for AVX2; callers check
// cpuSupportsAvx2() first. No FMA: the products and sums round as in the scalar reference.
#include <immintrin.h>

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "guiding/fit_estep.h"
#include "guiding/fit_estep_detail.h"
#include "guiding/simd_target.h"

PG_BEGIN_AVX2_REGION

#include "guiding/fit_estep_kernel.h"

namespace guiding {
namespace {

using namespace estep_detail;

struct Avx2Ops {
    using Vec = __m256;
    static constexpr int kWidth = 8;
    static Vec load(const float* p) { return _mm256_load_ps(p); }
    static void store(float* p, Vec v) { _mm256_store_ps(p, v); }
    static Vec set1(float v) { return _mm256_set1_ps(v); }
    static Vec zero() { return _mm256_setzero_ps(); }
    static Vec add(Vec a, Vec b) { return _mm256_add_ps(a, b); }
    static Vec sub(Vec a, Vec b) { return _mm256_sub_ps(a, b); }
    static Vec mul(Vec a, Vec b) { return _mm256_mul_ps(a, b); }
    static Vec max(Vec a, Vec b) { return _mm256_max_ps(a, b); }
    static Vec div(Vec a, Vec b) { return _mm256_div_ps(a, b); }
    static Vec min(Vec a, Vec b) { return _mm256_min_ps(a, b); }
    static Vec lessMask(Vec a, Vec b) { return _mm256_cmp_ps(a, b, _CMP_LT_OQ); }
    static Vec bitAnd(Vec a, Vec b) { return _mm256_and_ps(a, b); }
    static bool anyNotGreater(Vec a, Vec b) {
        return _mm256_movemask_ps(_mm256_cmp_ps(a, b, _CMP_NGT_UQ)) != 0;
    }
    static Vec frexp(Vec x, Vec& exponent) {
        const __m256i bits = _mm256_castps_si256(x);
        exponent = _mm256_cvtepi32_ps(
            _mm256_sub_epi32(_mm256_srli_epi32(bits, 23), _mm256_set1_epi32(126)));
        return _mm256_castsi256_ps(_mm256_or_si256(
            _mm256_and_si256(bits, _mm256_set1_epi32(0x007fffff)), _mm256_set1_epi32(0x3f000000)));
    }
    // e^x for 8 floats, the same range reduction and polynomial as the SSE version.
    static Vec exp(Vec x) {
        const __m256 underflow = _mm256_cmp_ps(x, _mm256_set1_ps(kExpLowerLimit), _CMP_LT_OQ);
        x = _mm256_min_ps(_mm256_max_ps(x, _mm256_set1_ps(kExpLowerLimit)),
                          _mm256_set1_ps(kExpUpperLimit));
        const __m256 n = _mm256_floor_ps(_mm256_add_ps(
            _mm256_mul_ps(x, _mm256_set1_ps(1.44269504088896341f)), _mm256_set1_ps(0.5f)));
        __m256 r = _mm256_sub_ps(x, _mm256_mul_ps(n, _mm256_set1_ps(0.693359375f)));
        r = _mm256_sub_ps(r, _mm256_mul_ps(n, _mm256_set1_ps(-2.12194440e-4f)));
        const __m256 r2 = _mm256_mul_ps(r, r);
        __m256 p = _mm256_set1_ps(1.9875691500e-4f);
        p = _mm256_add_ps(_mm256_mul_ps(p, r), _mm256_set1_ps(1.3981999507e-3f));
        p = _mm256_add_ps(_mm256_mul_ps(p, r), _mm256_set1_ps(8.3334519073e-3f));
        p = _mm256_add_ps(_mm256_mul_ps(p, r), _mm256_set1_ps(4.1665795894e-2f));
        p = _mm256_add_ps(_mm256_mul_ps(p, r), _mm256_set1_ps(1.6666665459e-1f));
        p = _mm256_add_ps(_mm256_mul_ps(p, r), _mm256_set1_ps(5.0000001201e-1f));
        p = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(p, r2), r), _mm256_set1_ps(1.0f));
        const __m256i exponent = _mm256_cvtps_epi32(n);
        const __m256i half = _mm256_srai_epi32(exponent, 1);
        const __m256i rest = _mm256_sub_epi32(exponent, half);
        const __m256 scaleA = _mm256_castsi256_ps(
            _mm256_slli_epi32(_mm256_add_epi32(half, _mm256_set1_epi32(127)), 23));
        const __m256 scaleB = _mm256_castsi256_ps(
            _mm256_slli_epi32(_mm256_add_epi32(rest, _mm256_set1_epi32(127)), 23));
        const __m256 result = _mm256_mul_ps(_mm256_mul_ps(p, scaleA), scaleB);
        return _mm256_andnot_ps(underflow, result);
    }
    static float horizontalMax(Vec v) {
        __m128 m = _mm_max_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
        m = _mm_max_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(2, 3, 0, 1)));
        m = _mm_max_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 0, 3, 2)));
        return _mm_cvtss_f32(m);
    }
    // Lanes j and j + 4 first, then (l0 + l1) + (l2 + l3): the lane order of laneOrderSum.
    static float horizontalSum(Vec v) {
        const __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
        const __m128 pairs = _mm_add_ps(s, _mm_shuffle_ps(s, s, _MM_SHUFFLE(2, 3, 0, 1)));
        return _mm_cvtss_f32(_mm_add_ss(pairs, _mm_movehl_ps(pairs, pairs)));
    }
    // horizontalSum of the lane sums of many samples at once: lanes[j] holds lane j's sum of
    // each sample (samples across the register), combined in horizontalSum's order:
    // s_m = l_m + l_(m+4), then (s_0 + s_1) + (s_2 + s_3).
    static Vec sumLanesInOrder(const Vec* lanes) {
        const Vec s0 = _mm256_add_ps(lanes[0], lanes[4]), s1 = _mm256_add_ps(lanes[1], lanes[5]);
        const Vec s2 = _mm256_add_ps(lanes[2], lanes[6]), s3 = _mm256_add_ps(lanes[3], lanes[7]);
        return _mm256_add_ps(_mm256_add_ps(s0, s1), _mm256_add_ps(s2, s3));
    }
    // rows[r] lane c <-> rows[c] lane r (8 x 8).
    static void transpose(Vec* rows) {
        const __m256 t0 = _mm256_unpacklo_ps(rows[0], rows[1]);
        const __m256 t1 = _mm256_unpackhi_ps(rows[0], rows[1]);
        const __m256 t2 = _mm256_unpacklo_ps(rows[2], rows[3]);
        const __m256 t3 = _mm256_unpackhi_ps(rows[2], rows[3]);
        const __m256 t4 = _mm256_unpacklo_ps(rows[4], rows[5]);
        const __m256 t5 = _mm256_unpackhi_ps(rows[4], rows[5]);
        const __m256 t6 = _mm256_unpacklo_ps(rows[6], rows[7]);
        const __m256 t7 = _mm256_unpackhi_ps(rows[6], rows[7]);
        const __m256 u0 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0));
        const __m256 u1 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2));
        const __m256 u2 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0));
        const __m256 u3 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(3, 2, 3, 2));
        const __m256 u4 = _mm256_shuffle_ps(t4, t6, _MM_SHUFFLE(1, 0, 1, 0));
        const __m256 u5 = _mm256_shuffle_ps(t4, t6, _MM_SHUFFLE(3, 2, 3, 2));
        const __m256 u6 = _mm256_shuffle_ps(t5, t7, _MM_SHUFFLE(1, 0, 1, 0));
        const __m256 u7 = _mm256_shuffle_ps(t5, t7, _MM_SHUFFLE(3, 2, 3, 2));
        rows[0] = _mm256_permute2f128_ps(u0, u4, 0x20);
        rows[1] = _mm256_permute2f128_ps(u1, u5, 0x20);
        rows[2] = _mm256_permute2f128_ps(u2, u6, 0x20);
        rows[3] = _mm256_permute2f128_ps(u3, u7, 0x20);
        rows[4] = _mm256_permute2f128_ps(u0, u4, 0x31);
        rows[5] = _mm256_permute2f128_ps(u1, u5, 0x31);
        rows[6] = _mm256_permute2f128_ps(u2, u6, 0x31);
        rows[7] = _mm256_permute2f128_ps(u3, u7, 0x31);
    }
};

}  // namespace

void expectationStepAvx2(const VMFMixture& mixture, const PreparedBatch& batch,
                         EStepResult& result) {
    estep_detail::runChunked(mixture, batch, result,
                             estep_detail::expectationStepVectorized<Avx2Ops>);
}

}  // namespace guiding

PG_END_AVX2_REGION
