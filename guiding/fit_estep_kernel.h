// The vectorised E-step (fit_estep.h) written once over a lane-width abstraction `Ops`
// (SseOps: 4 lobes per register, Avx2Ops: 8), instantiated in fit_estep.cpp and
// fit_estep_avx2.cpp. Ops provides: Vec, kWidth, load, store, set1, zero, add, sub, mul, max,
// exp (accurate to < 2 ulp, 0 below kExpLowerLimit), horizontalMax, horizontalSum.
// Include only after every header it uses (the AVX2 translation unit includes it under a
// target pragma).
#pragma once

#include <cfloat>

#include "guiding/fit_estep_detail.h"

namespace guiding::estep_detail {

template <typename Ops>
void accumulate(float* row, int offset, typename Ops::Vec value) {
    Ops::store(row + offset, Ops::add(Ops::load(row + offset), value));
}

template <typename Ops>
void expectationStepVectorized(const VMFMixture& mixture, const PreparedBatch& batch,
                               EStepResult& result) {
    using Vec = typename Ops::Vec;
    constexpr int kWidth = Ops::kWidth;
    resetResult(mixture, result);
    KernelLobes lobes;
    prepareKernelLobes(mixture, kWidth, lobes);
    const int laneCount = lobes.paddedCount;
    BlockAccumulators block;
    block.clear();
    alignas(32) float exponent[kMaxLobes];
    alignas(32) float shifted[kMaxLobes];
    const size_t sampleCount = batch.size();
    for (size_t n = 0; n < sampleCount; ++n) {
        const float weight = batch.weight[n];
        const Vec x = Ops::set1(batch.directionX[n]);
        const Vec y = Ops::set1(batch.directionY[n]);
        const Vec z = Ops::set1(batch.directionZ[n]);
        // Eq. 13 in the log domain, e_k = log(pi_k C_k) - kappa_k |omega - mu_k|^2 / 2 (the
        // stable form of kappa_k (mu_k . omega - 1); expectationStepScalar says why).
        Vec maxExponent = Ops::set1(-FLT_MAX);
        for (int k = 0; k < laneCount; k += kWidth) {
            const Vec dx = Ops::sub(x, Ops::load(lobes.meanX + k));
            const Vec dy = Ops::sub(y, Ops::load(lobes.meanY + k));
            const Vec dz = Ops::sub(z, Ops::load(lobes.meanZ + k));
            const Vec squaredDistance =
                Ops::add(Ops::add(Ops::mul(dx, dx), Ops::mul(dy, dy)), Ops::mul(dz, dz));
            const Vec value =
                Ops::add(Ops::load(lobes.logWeightedNormalization + k),
                         Ops::mul(Ops::load(lobes.negativeHalfKappa + k), squaredDistance));
            Ops::store(exponent + k, value);
            maxExponent = Ops::max(maxExponent, value);
        }
        const float maxValue = Ops::horizontalMax(maxExponent);
        const Vec maxBroadcast = Ops::set1(maxValue);
        Vec laneSums = Ops::zero();
        for (int k = 0; k < laneCount; k += kWidth) {
            const Vec value = Ops::exp(Ops::sub(Ops::load(exponent + k), maxBroadcast));
            Ops::store(shifted + k, value);
            laneSums = Ops::add(laneSums, value);
        }
        const float shiftedSum = Ops::horizontalSum(laneSums);
        const SampleFactors factors = sampleFactors(maxValue, shiftedSum, weight,
                                                    batch.weightTimesPdf[n],
                                                    result.logLikelihood);
        result.weightSum += weight;
        const Vec weightOverSum = Ops::set1(factors.weightOverSum);
        const Vec exponentScale = Ops::set1(factors.exponentScale);
        const Vec splitOverSum = Ops::set1(factors.splitOverSum);
        const Vec inverseDistance = Ops::set1(batch.inverseDistance[n]);
        for (int k = 0; k < laneCount; k += kWidth) {
            const Vec t = Ops::load(shifted + k);
            const Vec soft = Ops::mul(t, weightOverSum);  // w_n gamma_k
            const Vec lobePdf =
                Ops::mul(Ops::mul(t, exponentScale), Ops::load(lobes.inverseWeight + k));
            const Vec distanceWeight = Ops::mul(soft, lobePdf);  // Eq. 34 weight
            const Vec softX = Ops::mul(soft, x);
            const Vec softY = Ops::mul(soft, y);
            const Vec softZ = Ops::mul(soft, z);
            accumulate<Ops>(block.values[kWeight], k, soft);
            accumulate<Ops>(block.values[kDirectionX], k, softX);
            accumulate<Ops>(block.values[kDirectionY], k, softY);
            accumulate<Ops>(block.values[kDirectionZ], k, softZ);
            accumulate<Ops>(block.values[kMomentXX], k, Ops::mul(softX, x));
            accumulate<Ops>(block.values[kMomentYY], k, Ops::mul(softY, y));
            accumulate<Ops>(block.values[kMomentZZ], k, Ops::mul(softZ, z));
            accumulate<Ops>(block.values[kMomentXY], k, Ops::mul(softX, y));
            accumulate<Ops>(block.values[kMomentXZ], k, Ops::mul(softX, z));
            accumulate<Ops>(block.values[kMomentYZ], k, Ops::mul(softY, z));
            accumulate<Ops>(block.values[kInverseDistance], k,
                            Ops::mul(distanceWeight, inverseDistance));
            accumulate<Ops>(block.values[kDistanceWeight], k, distanceWeight);
            accumulate<Ops>(block.values[kSplit], k, Ops::mul(t, splitOverSum));
        }
        if ((n + 1) % kEStepBlockSize == 0 || n + 1 == sampleCount) {
            flushBlock(block, mixture.lobeCount, result);
            block.clear();
        }
    }
}

}  // namespace guiding::estep_detail
