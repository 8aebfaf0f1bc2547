// Internals shared by the scalar, SSE and AVX2 versions of the E-step (fit_estep.h): per-lobe
// kernel constants, the per-sample factors, the float block accumulators. Not part of the API.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "guiding/fit_estep.h"

namespace guiding::estep_detail {

constexpr float kLogZero = -1.0e30f;  // log of the weight of a padding / zero-weight lobe
constexpr float kExpLowerLimit = -87.33654f;
constexpr float kExpUpperLimit = 88.37626f;

// Accumulated quantities per lobe, in this order, in the float block buffers.
enum Accumulator : int {
    kWeight = 0,
    kDirectionX,
    kDirectionY,
    kDirectionZ,
    kMomentXX,
    kMomentYY,
    kMomentZZ,
    kMomentXY,
    kMomentXZ,
    kMomentYZ,
    kInverseDistance,
    kDistanceWeight,
    kSplit,
    kSplitSquare,
    kAccumulatorCount
};

// Per-lobe constants of the kernel: log(pi_k C(kappa_k)) (Eq. 6), -kappa_k / 2, mean, 1/pi_k.
// Lanes >= lobeCount (and lobes of weight 0) are inactive: log weight kLogZero.
struct alignas(32) KernelLobes {
    float logWeightedNormalization[kMaxLobes];
    float negativeHalfKappa[kMaxLobes];  // -kappa_k / 2: the exponent is -kappa |omega - mu|^2 / 2
    float meanX[kMaxLobes];
    float meanY[kMaxLobes];
    float meanZ[kMaxLobes];
    float inverseWeight[kMaxLobes];
    int paddedCount = 0;  // lobeCount rounded up to a multiple of the lane width
};

//   laneWidth: 4 (scalar reference, SSE) or 8 (AVX2); sets paddedCount.
void prepareKernelLobes(const VMFMixture& mixture, int laneWidth, KernelLobes& lobes);

// Per-sample factors shared by all lobes.
struct SampleFactors {
    float weightOverSum;  // w / S         -> w gamma_k = t_k * weightOverSum
    float exponentScale;  // exp(max)      -> pi_k v_k = t_k * exponentScale
    float splitOverSum;   // w^2 p / (V S) -> Eq. 22 term = t_k * splitOverSum
};

// From the maximum exponent and the sum S of the shifted exponentials t_k of one sample:
// adds w log V to logLikelihood and returns the factors (float while exp(max) is a normal
// float, double otherwise; clamped so that nothing becomes inf).
SampleFactors sampleFactors(float maxExponent, float shiftedSum, float weight,
                            float weightTimesPdf, double& logLikelihood);

// Sum in the lane order of the 4-wide kernel: partial sums per lane k mod 4, then
// (l0 + l1) + (l2 + l3).
float laneOrderSum(const float* values, int laneCount);

// Float block accumulators, flushed into the double statistics every kEStepBlockSize samples.
struct BlockAccumulators {
    alignas(32) float values[kAccumulatorCount][kMaxLobes];
    void clear();
};

void flushBlock(const BlockAccumulators& block, int lobeCount, EStepResult& result);

// Zeroes `result` for a mixture of mixture.lobeCount lobes.
void resetResult(const VMFMixture& mixture, EStepResult& result);

// Adds the sums of `chunk` to `result` (same lobe count).
void addChunkResult(const EStepResult& chunk, EStepResult& result);

// The E-step of the whole batch from a kernel over sample ranges: kernel(mixture, batch,
// begin, end, result) for each chunk of kEStepChunkSize samples (through batch.parallelFor
// when it is set), the chunk sums then added in chunk order.
template <typename RangeKernel>
void runChunked(const VMFMixture& mixture, const PreparedBatch& batch, EStepResult& result,
                const RangeKernel& kernel) {
    const size_t size = batch.size();
    const size_t chunkCount = std::max<size_t>(1, (size + kEStepChunkSize - 1) / kEStepChunkSize);
    if (chunkCount == 1) {
        kernel(mixture, batch, 0, size, result);
        return;
    }
    std::vector<EStepResult> chunks(chunkCount);
    const auto runChunk = [&](size_t c) {
        kernel(mixture, batch, c * kEStepChunkSize, std::min(size, (c + 1) * kEStepChunkSize),
               chunks[c]);
    };
    runChunkItems(batch.parallelFor, chunkCount, runChunk);
    result = chunks[0];
    for (size_t c = 1; c < chunkCount; ++c) addChunkResult(chunks[c], result);
}

}  // namespace guiding::estep_detail
