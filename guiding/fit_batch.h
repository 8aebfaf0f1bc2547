// A batch of training samples turned into what the EM kernels read (Sec. 4.1, 4.3): invalid
// samples rejected and counted, weights normalised (Eq. 16-17, in double, so radiance / pdf
// ratios of 1e-30..1e60 neither overflow nor vanish before normalisation), directions
// reprojected to the reference point (Eq. 33). Stored as padded structure-of-arrays floats.
// Samples with zero weight (radiance 0) are counted in N but not stored: they add nothing to
// any sum of the EM.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "guiding/region_fit.h"
#include "guiding/training_sample.h"

namespace guiding {

struct PreparedBatch {
    // One entry per stored (valid, non-zero) sample.
    std::vector<float> directionX;       // omega'_n (reprojected when parallax is on)
    std::vector<float> directionY;
    std::vector<float> directionZ;
    std::vector<float> weight;           // w_n of Eq. 16 (sum over all valid samples = N')
    std::vector<float> weightTimesPdf;   // w_n p(omega_n): Eq. 22 needs w_n^2 p_n
    std::vector<float> inverseDistance;  // 1 / d'_n (0: environment or parallax off)
    uint64_t validSampleCount = 0;       // N' of Eq. 29 (zero-valued samples included)
    double weightSum = 0.0;              // sum of the stored weights (== N' up to rounding)
    // How the E-step runs its chunks of kEStepChunkSize samples (fit_estep.h); the result
    // does not depend on it.
    ChunkParallelFor parallelFor;
    // prepareBatch's work arrays (each sample's index and L / p), kept with the columns so
    // that a batch reused for the next region allocates nothing once it is large enough.
    std::vector<uint32_t> workIndices;
    std::vector<double> workRatios;

    size_t size() const { return weight.size(); }
};

// Fills `batch` from `samples` (reusing the capacity of its arrays). Rejections (classifyTrainingSample) and zero-valued samples are
// counted into `report` (rejectedSamples, validSamples, zeroValuedSamples).
//   referencePoint: p of Eq. 33.  parallax: reproject (true) or keep omega_n with 1/d' = 0.
//   parallelFor: runs chunks of kEStepChunkSize samples (the result does not depend on it);
//   it is kept in batch.parallelFor for the E-steps.
void prepareBatch(std::span<const TrainingSample> samples, glm::vec3 referencePoint,
                  bool parallax, PreparedBatch& batch, FitReport& report,
                  const ChunkParallelFor& parallelFor = {});

}  // namespace guiding
