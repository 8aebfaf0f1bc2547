// The vectorised E-step (fit_estep.h) written once over a lane-width abstraction `Ops`
// (SseOps: 4 lobes per register, Avx2Ops: 8), instantiated in fit_estep.cpp and
// fit_estep_avx2.cpp. Ops provides: Vec, kWidth, load, store, set1, zero, add, sub, mul, max,
// exp (accurate to < 2 ulp, 0 below kExpLowerLimit), div, min, frexp (x = m 2^e, m in
// [0.5, 1), e as a float), lessMask, bitAnd, anyNotGreater(a, b) (some lane has !(a > b)),
// horizontalMax, horizontalSum.
// Include only after every header it uses (the AVX2 translation unit includes it under a
// target pragma).
#pragma once

#include <algorithm>
#include <cfloat>

#include "guiding/fit_estep_detail.h"

namespace guiding::estep_detail {

// log(x) for positive normal floats (Cephes' logf: x = m 2^e with m in [sqrt(1/2), sqrt(2)),
// log(m) by a degree-9 polynomial in m - 1; < 2 ulp). Ops supplies frexp (m in [0.5, 1) and e
// as a float), lessMask and bitAnd.
template <typename Ops>
typename Ops::Vec logPositive(typename Ops::Vec x) {
    using Vec = typename Ops::Vec;
    Vec exponent;
    Vec m = Ops::frexp(x, exponent);
    const Vec small = Ops::lessMask(m, Ops::set1(0.707106781186547524f));
    exponent = Ops::sub(exponent, Ops::bitAnd(small, Ops::set1(1.0f)));
    m = Ops::add(Ops::sub(m, Ops::set1(1.0f)), Ops::bitAnd(small, m));
    const Vec z = Ops::mul(m, m);
    Vec y = Ops::set1(7.0376836292e-2f);
    y = Ops::add(Ops::mul(y, m), Ops::set1(-1.1514610310e-1f));
    y = Ops::add(Ops::mul(y, m), Ops::set1(1.1676998740e-1f));
    y = Ops::add(Ops::mul(y, m), Ops::set1(-1.2420140846e-1f));
    y = Ops::add(Ops::mul(y, m), Ops::set1(1.4249322787e-1f));
    y = Ops::add(Ops::mul(y, m), Ops::set1(-1.6668057665e-1f));
    y = Ops::add(Ops::mul(y, m), Ops::set1(2.0000714765e-1f));
    y = Ops::add(Ops::mul(y, m), Ops::set1(-2.4999993993e-1f));
    y = Ops::add(Ops::mul(y, m), Ops::set1(3.3333331174e-1f));
    y = Ops::mul(Ops::mul(y, m), z);
    y = Ops::add(y, Ops::mul(exponent, Ops::set1(-2.12194440e-4f)));
    y = Ops::sub(y, Ops::mul(z, Ops::set1(0.5f)));
    return Ops::add(Ops::add(m, y), Ops::mul(exponent, Ops::set1(0.693359375f)));
}

template <typename Ops>
void accumulate(float* row, int offset, typename Ops::Vec value) {
    Ops::store(row + offset, Ops::add(Ops::load(row + offset), value));
}

// The kernel runs block by block (kEStepBlockSize samples) in four passes, so that no pass is
// one long dependency chain per sample (exponents -> max -> exp -> sum -> log and divisions ->
// sums was ~150 cycles of latency per sample, and samples could not overlap):
//   1. per sample, the exponents of all lobes and their maximum (lobes across lanes);
//   2. per sample, the shifted exponentials t_k and their sum S;
//   3. the per-sample factors, samples across lanes (vector log, exp and divisions; a sample
//      whose maximum exponent lies below -80 takes sampleFactors' double path);
//   4. per sample, the sums (lobes across lanes), in sample order as the scalar reference.
// The float block sums and the double sums are added in the same order as before; only the
// factors' exp and log differ from std::exp / std::log (< 2 ulp).
template <typename Ops>
void expectationStepVectorized(const VMFMixture& mixture, const PreparedBatch& batch,
                               size_t begin, size_t end, EStepResult& result) {
    using Vec = typename Ops::Vec;
    constexpr int kWidth = Ops::kWidth;
    static_assert(kEStepBlockSize % kWidth == 0, "a block is a whole number of registers");
    resetResult(mixture, result);
    KernelLobes lobes;
    prepareKernelLobes(mixture, kWidth, lobes);
    const int laneCount = lobes.paddedCount;
    // Lobes past lobeCount (padding) have t = 0 whenever one lobe is active (its exponent is
    // above the padding's kLogZero), and adding 0 leaves S as it is: they are computed only
    // for a mixture without an active lobe, where every t is 1.
    bool anyActive = false;
    for (int k = 0; k < mixture.lobeCount; ++k)
        anyActive = anyActive || lobes.logWeightedNormalization[k] != kLogZero;
    const int computedLobes = anyActive ? std::min(mixture.lobeCount, laneCount) : laneCount;
    Vec lobeValues[kMaxLobes];
    BlockAccumulators block;
    block.clear();
    alignas(32) float shifted[kEStepBlockSize][kMaxLobes];
    alignas(32) float maxExponent[kEStepBlockSize];
    alignas(32) float shiftedSum[kEStepBlockSize];
    alignas(32) float weight[kEStepBlockSize];
    alignas(32) float weightTimesPdf[kEStepBlockSize];
    alignas(32) float weightOverSum[kEStepBlockSize];
    alignas(32) float exponentScale[kEStepBlockSize];
    alignas(32) float splitOverSum[kEStepBlockSize];
    alignas(32) float logTerm[kEStepBlockSize];
    for (size_t first = begin; first < end; first += kEStepBlockSize) {
        const int count = static_cast<int>(std::min<size_t>(kEStepBlockSize, end - first));
        // 1-2. kWidth samples at a time, samples across lanes and the lobes in turn (no
        // horizontal operation, no padding lobe): Eq. 13 in the log domain, e_k =
        // log(pi_k C_k) - kappa_k |omega - mu_k|^2 / 2 (the stable form of kappa_k (mu_k .
        // omega - 1); expectationStepScalar says why), their maximum, t_k = exp(e_k - max) and
        // S = sum_k t_k, added in the order of a lobes-across-lanes register sum (lane sums of
        // the lobes k = j mod kWidth, then Ops::horizontalSum's tree: the same S as before);
        // then t is transposed into shifted[i][k] for pass 4.
        for (int group = 0; group < count; group += kWidth) {
            const int inGroup = std::min(kWidth, count - group);
            alignas(32) float gx[kWidth], gy[kWidth], gz[kWidth];
            for (int j = 0; j < kWidth; ++j) {
                const bool inside = j < inGroup;  // the rest: a harmless direction, not read
                gx[j] = inside ? batch.directionX[first + group + j] : 0.0f;
                gy[j] = inside ? batch.directionY[first + group + j] : 0.0f;
                gz[j] = inside ? batch.directionZ[first + group + j] : 1.0f;
            }
            const Vec x = Ops::load(gx), y = Ops::load(gy), z = Ops::load(gz);
            Vec maximum = Ops::set1(-FLT_MAX);
            for (int k = 0; k < computedLobes; ++k) {
                const Vec dx = Ops::sub(x, Ops::set1(lobes.meanX[k]));
                const Vec dy = Ops::sub(y, Ops::set1(lobes.meanY[k]));
                const Vec dz = Ops::sub(z, Ops::set1(lobes.meanZ[k]));
                const Vec squaredDistance =
                    Ops::add(Ops::add(Ops::mul(dx, dx), Ops::mul(dy, dy)), Ops::mul(dz, dz));
                const Vec value =
                    Ops::add(Ops::set1(lobes.logWeightedNormalization[k]),
                             Ops::mul(Ops::set1(lobes.negativeHalfKappa[k]), squaredDistance));
                lobeValues[k] = value;
                maximum = Ops::max(maximum, value);
            }
            Vec laneSums[kWidth];
            for (int j = 0; j < kWidth; ++j) laneSums[j] = Ops::zero();
            for (int k = 0; k < computedLobes; ++k) {
                const Vec value = Ops::exp(Ops::sub(lobeValues[k], maximum));
                lobeValues[k] = value;
                laneSums[k % kWidth] = Ops::add(laneSums[k % kWidth], value);
            }
            for (int k = computedLobes; k < laneCount; ++k) lobeValues[k] = Ops::zero();
            Ops::store(maxExponent + group, maximum);
            Ops::store(shiftedSum + group, Ops::sumLanesInOrder(laneSums));
            for (int k = 0; k < laneCount; k += kWidth) {
                Vec rows[kWidth];
                for (int r = 0; r < kWidth; ++r) rows[r] = lobeValues[k + r];
                Ops::transpose(rows);
                for (int c = 0; c < kWidth; ++c) Ops::store(shifted[group + c] + k, rows[c]);
            }
        }
        for (int i = 0; i < count; ++i) {
            weight[i] = batch.weight[first + i];
            weightTimesPdf[i] = batch.weightTimesPdf[first + i];
        }
        // 3. The factors of sampleFactors, kWidth samples at a time (the tail of a short last
        // block is padded with a harmless sample: max 0, S 1, weight 0).
        for (int i = count; i < kEStepBlockSize; ++i) {
            maxExponent[i] = 0.0f;
            shiftedSum[i] = 1.0f;
            weight[i] = 0.0f;
            weightTimesPdf[i] = 0.0f;
        }
        for (int i = 0; i < count; i += kWidth) {
            const Vec maximum = Ops::load(maxExponent + i);
            const Vec sum = Ops::load(shiftedSum + i);
            const Vec w = Ops::load(weight + i);
            Ops::store(weightOverSum + i, Ops::div(w, sum));
            const Vec scale = Ops::exp(maximum);
            Ops::store(exponentScale + i, scale);
            Ops::store(logTerm + i, Ops::mul(w, Ops::add(maximum, logPositive<Ops>(sum))));
            const Vec inversePdf = Ops::div(Ops::set1(1.0f), Ops::mul(scale, sum));
            const Vec split =
                Ops::div(Ops::mul(Ops::mul(w, Ops::load(weightTimesPdf + i)), inversePdf), sum);
            Ops::store(splitOverSum + i, Ops::min(split, Ops::set1(1.0e30f)));
            if (Ops::anyNotGreater(maximum, Ops::set1(-80.0f))) {
                for (int j = i; j < std::min(i + kWidth, count); ++j) {
                    if (maxExponent[j] > -80.0f) continue;
                    double term = 0.0;
                    const SampleFactors factors = sampleFactors(
                        maxExponent[j], shiftedSum[j], weight[j], weightTimesPdf[j], term);
                    weightOverSum[j] = factors.weightOverSum;
                    exponentScale[j] = factors.exponentScale;
                    splitOverSum[j] = factors.splitOverSum;
                    logTerm[j] = static_cast<float>(term);
                }
            }
        }
        // 4. The sums. Each lane adds its samples in sample order, as the scalar reference
        // does; the running sums stay in registers, one lobe register at a time, in two groups
        // (the 14 sums of a register and the per-sample values do not fit in 16 registers).
        for (int i = 0; i < count; ++i) {
            result.logLikelihood += static_cast<double>(logTerm[i]);
            result.weightSum += weight[i];
        }
        const float* directionX = batch.directionX.data() + first;
        const float* directionY = batch.directionY.data() + first;
        const float* directionZ = batch.directionZ.data() + first;
        const float* inverseDistance = batch.inverseDistance.data() + first;
        for (int k = 0; k < laneCount; k += kWidth) {
            const Vec inverseWeight = Ops::load(lobes.inverseWeight + k);
            Vec sumWeight = Ops::zero(), sumX = Ops::zero(), sumY = Ops::zero();
            Vec sumZ = Ops::zero(), sumInverseDistance = Ops::zero();
            Vec sumDistanceWeight = Ops::zero(), sumSplit = Ops::zero();
            Vec sumSplitSquare = Ops::zero();
            for (int i = 0; i < count; ++i) {
                const Vec t = Ops::load(shifted[i] + k);
                const Vec soft = Ops::mul(t, Ops::set1(weightOverSum[i]));  // w_n gamma_k
                const Vec lobePdf =
                    Ops::mul(Ops::mul(t, Ops::set1(exponentScale[i])), inverseWeight);
                const Vec distanceWeight = Ops::mul(soft, lobePdf);  // Eq. 34 weight
                sumWeight = Ops::add(sumWeight, soft);
                sumX = Ops::add(sumX, Ops::mul(soft, Ops::set1(directionX[i])));
                sumY = Ops::add(sumY, Ops::mul(soft, Ops::set1(directionY[i])));
                sumZ = Ops::add(sumZ, Ops::mul(soft, Ops::set1(directionZ[i])));
                sumInverseDistance = Ops::add(
                    sumInverseDistance, Ops::mul(distanceWeight, Ops::set1(inverseDistance[i])));
                sumDistanceWeight = Ops::add(sumDistanceWeight, distanceWeight);
                const Vec splitTerm = Ops::mul(t, Ops::set1(splitOverSum[i]));
                sumSplit = Ops::add(sumSplit, splitTerm);
                const Vec clampedTerm = Ops::min(splitTerm, Ops::set1(kSplitTermLimit));
                sumSplitSquare = Ops::add(sumSplitSquare, Ops::mul(clampedTerm, clampedTerm));
            }
            const Vec firstGroup[] = {sumWeight,          sumX,          sumY,
                                      sumZ,               sumInverseDistance,
                                      sumDistanceWeight,  sumSplit,      sumSplitSquare};
            constexpr Accumulator kFirstGroup[] = {kWeight,         kDirectionX, kDirectionY,
                                                   kDirectionZ,     kInverseDistance,
                                                   kDistanceWeight, kSplit,      kSplitSquare};
            for (int a = 0; a < 8; ++a)
                accumulate<Ops>(block.values[kFirstGroup[a]], k, firstGroup[a]);
            Vec sumXX = Ops::zero(), sumYY = Ops::zero(), sumZZ = Ops::zero();
            Vec sumXY = Ops::zero(), sumXZ = Ops::zero(), sumYZ = Ops::zero();
            for (int i = 0; i < count; ++i) {
                const Vec soft = Ops::mul(Ops::load(shifted[i] + k), Ops::set1(weightOverSum[i]));
                const Vec x = Ops::set1(directionX[i]);
                const Vec y = Ops::set1(directionY[i]);
                const Vec z = Ops::set1(directionZ[i]);
                const Vec softX = Ops::mul(soft, x);
                const Vec softY = Ops::mul(soft, y);
                sumXX = Ops::add(sumXX, Ops::mul(softX, x));
                sumYY = Ops::add(sumYY, Ops::mul(softY, y));
                sumZZ = Ops::add(sumZZ, Ops::mul(Ops::mul(soft, z), z));
                sumXY = Ops::add(sumXY, Ops::mul(softX, y));
                sumXZ = Ops::add(sumXZ, Ops::mul(softX, z));
                sumYZ = Ops::add(sumYZ, Ops::mul(softY, z));
            }
            const Vec moments[] = {sumXX, sumYY, sumZZ, sumXY, sumXZ, sumYZ};
            for (int a = 0; a < 6; ++a)
                accumulate<Ops>(block.values[kMomentXX + a], k, moments[a]);
        }
        flushBlock(block, mixture.lobeCount, result);
        block.clear();
    }
}

}  // namespace guiding::estep_detail
