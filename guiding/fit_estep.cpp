#include "guiding/fit_estep.h"

#include <smmintrin.h>

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "guiding/fit_estep_detail.h"
#include "guiding/fit_estep_kernel.h"
#include "guiding/vmf_lobe.h"
#include "guiding/vmm_simd.h"
#include "guiding/vmm_simd_level.h"

namespace guiding {
namespace estep_detail {

void prepareKernelLobes(const VMFMixture& mixture, int laneWidth, KernelLobes& lobes) {
    lobes.paddedCount =
        std::min(kMaxLobes, (mixture.lobeCount + laneWidth - 1) / laneWidth * laneWidth);
    for (int k = 0; k < kMaxLobes; ++k) {
        const bool active = k < mixture.lobeCount && mixture.weight[k] > 0.0f;
        const double kappa = active ? static_cast<double>(mixture.kappa[k]) : 0.0;
        lobes.negativeHalfKappa[k] = static_cast<float>(-0.5 * kappa);
        lobes.meanX[k] = active ? mixture.meanX[k] : 0.0f;
        lobes.meanY[k] = active ? mixture.meanY[k] : 0.0f;
        lobes.meanZ[k] = active ? mixture.meanZ[k] : 1.0f;
        lobes.logWeightedNormalization[k] =
            active ? static_cast<float>(std::log(static_cast<double>(mixture.weight[k])) +
                                        vmfLogNormalization(kappa))
                   : kLogZero;
        lobes.inverseWeight[k] = active ? 1.0f / mixture.weight[k] : 0.0f;
    }
}

SampleFactors sampleFactors(float maxExponent, float shiftedSum, float weight,
                            float weightTimesPdf, double& logLikelihood) {
    SampleFactors factors;
    factors.weightOverSum = weight / shiftedSum;
    if (maxExponent > -80.0f) {
        logLikelihood += static_cast<double>(weight * (maxExponent + std::log(shiftedSum)));
        factors.exponentScale = std::exp(maxExponent);
        const float inversePdf = 1.0f / (factors.exponentScale * shiftedSum);
        factors.splitOverSum =
            std::min(weight * weightTimesPdf * inversePdf / shiftedSum, 1.0e30f);
        return factors;
    }
    const double sum = static_cast<double>(shiftedSum);
    const double logPdf = static_cast<double>(maxExponent) + std::log(sum);
    logLikelihood += static_cast<double>(weight) * logPdf;
    factors.exponentScale =
        static_cast<float>(std::exp(std::max(static_cast<double>(maxExponent), -745.0)));
    const double split = static_cast<double>(weight) * static_cast<double>(weightTimesPdf) *
                         std::exp(std::min(-logPdf, 700.0)) / sum;
    factors.splitOverSum = static_cast<float>(std::min(split, 1.0e30));
    return factors;
}

float laneOrderSum(const float* values, int laneCount) {
    float lanes[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    for (int k = 0; k < laneCount; ++k) lanes[k % 4] += values[k];
    return (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);
}

void BlockAccumulators::clear() {
    for (auto& row : values) std::fill(std::begin(row), std::end(row), 0.0f);
}

void flushBlock(const BlockAccumulators& block, int lobeCount, EStepResult& result) {
    SufficientStatistics& statistics = result.statistics;
    for (int k = 0; k < lobeCount; ++k) {
        statistics.weightSum[k] += block.values[kWeight][k];
        statistics.directionSumX[k] += block.values[kDirectionX][k];
        statistics.directionSumY[k] += block.values[kDirectionY][k];
        statistics.directionSumZ[k] += block.values[kDirectionZ][k];
        statistics.secondMoment[kXX][k] += block.values[kMomentXX][k];
        statistics.secondMoment[kYY][k] += block.values[kMomentYY][k];
        statistics.secondMoment[kZZ][k] += block.values[kMomentZZ][k];
        statistics.secondMoment[kXY][k] += block.values[kMomentXY][k];
        statistics.secondMoment[kXZ][k] += block.values[kMomentXZ][k];
        statistics.secondMoment[kYZ][k] += block.values[kMomentYZ][k];
        statistics.inverseDistanceSum[k] += block.values[kInverseDistance][k];
        statistics.distanceWeightSum[k] += block.values[kDistanceWeight][k];
        result.splitSum[k] += block.values[kSplit][k];
        result.splitSquareSum[k] += block.values[kSplitSquare][k];
    }
}

void addChunkResult(const EStepResult& chunk, EStepResult& result) {
    addStatistics(result.statistics, chunk.statistics);
    for (int k = 0; k < result.statistics.lobeCount; ++k) {
        result.splitSum[k] += chunk.splitSum[k];
        result.splitSquareSum[k] += chunk.splitSquareSum[k];
    }
    result.logLikelihood += chunk.logLikelihood;
    result.weightSum += chunk.weightSum;
}

void resetResult(const VMFMixture& mixture, EStepResult& result) {
    clearStatistics(result.statistics, mixture.lobeCount);
    std::fill(std::begin(result.splitSum), std::end(result.splitSum), 0.0);
    std::fill(std::begin(result.splitSquareSum), std::end(result.splitSquareSum), 0.0);
    std::copy(std::begin(mixture.weight), std::end(mixture.weight), std::begin(result.lobeWeight));
    result.logLikelihood = 0.0;
    result.weightSum = 0.0;
}

}  // namespace estep_detail

namespace {

using namespace estep_detail;

// 4 lobes per register (SSE4.1).
struct SseOps {
    using Vec = __m128;
    static constexpr int kWidth = 4;
    static Vec load(const float* p) { return _mm_load_ps(p); }
    static void store(float* p, Vec v) { _mm_store_ps(p, v); }
    static Vec set1(float v) { return _mm_set1_ps(v); }
    static Vec zero() { return _mm_setzero_ps(); }
    static Vec add(Vec a, Vec b) { return _mm_add_ps(a, b); }
    static Vec sub(Vec a, Vec b) { return _mm_sub_ps(a, b); }
    static Vec mul(Vec a, Vec b) { return _mm_mul_ps(a, b); }
    static Vec max(Vec a, Vec b) { return _mm_max_ps(a, b); }
    static Vec div(Vec a, Vec b) { return _mm_div_ps(a, b); }
    static Vec min(Vec a, Vec b) { return _mm_min_ps(a, b); }
    static Vec lessMask(Vec a, Vec b) { return _mm_cmplt_ps(a, b); }
    static Vec bitAnd(Vec a, Vec b) { return _mm_and_ps(a, b); }
    static bool anyNotGreater(Vec a, Vec b) { return _mm_movemask_ps(_mm_cmpngt_ps(a, b)) != 0; }
    static Vec frexp(Vec x, Vec& exponent) {
        const __m128i bits = _mm_castps_si128(x);
        exponent = _mm_cvtepi32_ps(_mm_sub_epi32(_mm_srli_epi32(bits, 23), _mm_set1_epi32(126)));
        return _mm_castsi128_ps(_mm_or_si128(_mm_and_si128(bits, _mm_set1_epi32(0x007fffff)),
                                             _mm_set1_epi32(0x3f000000)));
    }
    // e^x for 4 floats (Cephes-style range reduction x = n ln2 + r, degree-6 polynomial).
    // Inputs below ~-87.3 give exactly 0; inputs above ~88.4 are clamped.
    static Vec exp(Vec x) {
        const __m128 underflow = _mm_cmplt_ps(x, _mm_set1_ps(kExpLowerLimit));
        x = _mm_min_ps(_mm_max_ps(x, _mm_set1_ps(kExpLowerLimit)), _mm_set1_ps(kExpUpperLimit));
        const __m128 n = _mm_floor_ps(
        _mm_add_ps(_mm_mul_ps(x, _mm_set1_ps(1.44269504088896341f)), _mm_set1_ps(0.5f)));
        __m128 r = _mm_sub_ps(x, _mm_mul_ps(n, _mm_set1_ps(0.693359375f)));
        r = _mm_sub_ps(r, _mm_mul_ps(n, _mm_set1_ps(-2.12194440e-4f)));
        const __m128 r2 = _mm_mul_ps(r, r);
        __m128 p = _mm_set1_ps(1.9875691500e-4f);
        p = _mm_add_ps(_mm_mul_ps(p, r), _mm_set1_ps(1.3981999507e-3f));
        p = _mm_add_ps(_mm_mul_ps(p, r), _mm_set1_ps(8.3334519073e-3f));
        p = _mm_add_ps(_mm_mul_ps(p, r), _mm_set1_ps(4.1665795894e-2f));
        p = _mm_add_ps(_mm_mul_ps(p, r), _mm_set1_ps(1.6666665459e-1f));
        p = _mm_add_ps(_mm_mul_ps(p, r), _mm_set1_ps(5.0000001201e-1f));
        p = _mm_add_ps(_mm_add_ps(_mm_mul_ps(p, r2), r), _mm_set1_ps(1.0f));
        // 2^n: n in [-126, 128] after the clamp; split into two factors to stay in range.
        const __m128i exponent = _mm_cvtps_epi32(n);
        const __m128i half = _mm_srai_epi32(exponent, 1);
        const __m128i rest = _mm_sub_epi32(exponent, half);
        const __m128 scaleA =
        _mm_castsi128_ps(_mm_slli_epi32(_mm_add_epi32(half, _mm_set1_epi32(127)), 23));
        const __m128 scaleB =
        _mm_castsi128_ps(_mm_slli_epi32(_mm_add_epi32(rest, _mm_set1_epi32(127)), 23));
        const __m128 result = _mm_mul_ps(_mm_mul_ps(p, scaleA), scaleB);
        return _mm_andnot_ps(underflow, result);
    }
    static float horizontalMax(Vec v) {
        v = _mm_max_ps(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(2, 3, 0, 1)));
        v = _mm_max_ps(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(1, 0, 3, 2)));
        return _mm_cvtss_f32(v);
    }
    // (l0 + l1) + (l2 + l3), the order of laneOrderSum.
    static float horizontalSum(Vec v) {
        const __m128 pairs = _mm_add_ps(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(2, 3, 0, 1)));
        return _mm_cvtss_f32(_mm_add_ss(pairs, _mm_movehl_ps(pairs, pairs)));
    }
    // horizontalSum of the lane sums of many samples at once: lanes[j] holds lane j's sum of
    // each sample (samples across the register), combined in horizontalSum's order.
    static Vec sumLanesInOrder(const Vec* lanes) {
        return _mm_add_ps(_mm_add_ps(lanes[0], lanes[1]), _mm_add_ps(lanes[2], lanes[3]));
    }
    // rows[r] lane c <-> rows[c] lane r.
    static void transpose(Vec* rows) { _MM_TRANSPOSE4_PS(rows[0], rows[1], rows[2], rows[3]); }
};

}  // namespace

namespace {

void expectationStepScalarRange(const VMFMixture& mixture, const PreparedBatch& batch,
                                size_t begin, size_t end, EStepResult& result) {
    resetResult(mixture, result);
    KernelLobes lobes;
    prepareKernelLobes(mixture, 4, lobes);
    const int laneCount = lobes.paddedCount;
    BlockAccumulators block;
    block.clear();
    float exponent[kMaxLobes];
    float shifted[kMaxLobes];
    for (size_t n = begin; n < end; ++n) {
        const float x = batch.directionX[n], y = batch.directionY[n], z = batch.directionZ[n];
        const float weight = batch.weight[n];
        // Eq. 13 in the log domain: e_k = log(pi_k C_k) + kappa_k (mu_k . omega - 1), with
        // mu . omega - 1 = -|omega - mu|^2 / 2 (unit vectors; the lobe evaluation's Eq. 6 form):
        // the dot product minus 1 loses everything below float's 6e-8 spacing at 1, an error of
        // kappa * 6e-8 in the exponent (0.6 at kappa 1e7), the difference keeps it relative.
        float maxExponent = -FLT_MAX;
        for (int k = 0; k < laneCount; ++k) {
            const float dx = x - lobes.meanX[k], dy = y - lobes.meanY[k], dz = z - lobes.meanZ[k];
            const float squaredDistance = (dx * dx + dy * dy) + dz * dz;
            exponent[k] =
                lobes.logWeightedNormalization[k] + lobes.negativeHalfKappa[k] * squaredDistance;
            maxExponent = std::max(maxExponent, exponent[k]);
        }
        for (int k = 0; k < laneCount; ++k) {
            const float argument = exponent[k] - maxExponent;
            shifted[k] = argument < kExpLowerLimit ? 0.0f : std::exp(argument);
        }
        const float shiftedSum = laneOrderSum(shifted, laneCount);
        const SampleFactors factors = sampleFactors(maxExponent, shiftedSum, weight,
                                                    batch.weightTimesPdf[n],
                                                    result.logLikelihood);
        result.weightSum += weight;
        const float inverseDistance = batch.inverseDistance[n];
        for (int k = 0; k < laneCount; ++k) {
            const float soft = shifted[k] * factors.weightOverSum;  // w_n gamma_k
            const float lobePdf = shifted[k] * factors.exponentScale * lobes.inverseWeight[k];
            const float distanceWeight = soft * lobePdf;              // Eq. 34 weight
            block.values[kWeight][k] += soft;
            block.values[kDirectionX][k] += soft * x;
            block.values[kDirectionY][k] += soft * y;
            block.values[kDirectionZ][k] += soft * z;
            block.values[kMomentXX][k] += soft * x * x;
            block.values[kMomentYY][k] += soft * y * y;
            block.values[kMomentZZ][k] += soft * z * z;
            block.values[kMomentXY][k] += soft * x * y;
            block.values[kMomentXZ][k] += soft * x * z;
            block.values[kMomentYZ][k] += soft * y * z;
            block.values[kInverseDistance][k] += distanceWeight * inverseDistance;
            block.values[kDistanceWeight][k] += distanceWeight;
            const float splitTerm = shifted[k] * factors.splitOverSum;
            block.values[kSplit][k] += splitTerm;
            const float clampedTerm = std::min(splitTerm, kSplitTermLimit);
            block.values[kSplitSquare][k] += clampedTerm * clampedTerm;
        }
        if ((n + 1 - begin) % kEStepBlockSize == 0 || n + 1 == end) {
            flushBlock(block, mixture.lobeCount, result);
            block.clear();
        }
    }
}

}  // namespace

void expectationStepScalar(const VMFMixture& mixture, const PreparedBatch& batch,
                           EStepResult& result) {
    runChunked(mixture, batch, result, expectationStepScalarRange);
}

void expectationStepSse(const VMFMixture& mixture, const PreparedBatch& batch,
                        EStepResult& result) {
    runChunked(mixture, batch, result, expectationStepVectorized<SseOps>);
}

void expectationStep(const VMFMixture& mixture, const PreparedBatch& batch,
                     EStepResult& result) {
    switch (activeSimdLevel()) {
        case SimdLevel::Scalar: expectationStepScalar(mixture, batch, result); return;
        case SimdLevel::Avx2: expectationStepAvx2(mixture, batch, result); return;
        case SimdLevel::Sse4: break;
    }
    expectationStepSse(mixture, batch, result);
}

}  // namespace guiding
