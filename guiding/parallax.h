// Parallax-aware representation (Sec. 4.3), the parts the fit needs: reprojection of a sample
// to the region's reference point (Eq. 33), warping of one lobe mean to another point (Eq. 32,
// in double) and the random points of a region at which merges are checked (Sec. 5).
// Everything is computed relative to the reference point in double, so scene coordinates of
// 1e6 with millimetre-sized regions lose nothing beyond the float inputs themselves.
#pragma once

#include <cstdint>
#include <limits>
#include <span>

#include <glm/glm.hpp>

#include "guiding/region_fit.h"
#include "guiding/training_sample.h"

namespace guiding {

struct ReprojectedSample {
    glm::vec3 direction{0.0f, 0.0f, 1.0f};  // omega'_n, unit
    float inverseDistance = 0.0f;           // 1 / d'_n; 0 for the environment (d = +inf)
};

// Eq. 33: o_n = x_n + omega_n d_n, omega'_n = (o_n - p) / d'_n, d'_n = |o_n - p|, evaluated as
// (x_n - p) + omega_n d_n in double.
//   position x_n, unit direction omega_n, distance d_n (> 0, +inf allowed), referencePoint p.
//   returns omega'_n and 1/d'_n. Infinite distance: omega' = omega, 1/d' = 0. If o_n lies on p
//   (d'_n <= 1e-12 d_n) the direction is kept and 1/d' = 1/d_n (never NaN).
ReprojectedSample reprojectToReferencePoint(glm::vec3 position, glm::vec3 direction,
                                            float distance, glm::vec3 referencePoint);

struct WarpedLobeMean {
    glm::vec3 mean{0.0f, 0.0f, 1.0f};                       // mu_x (unit)
    float distance = std::numeric_limits<float>::infinity();  // |o_k - x|
};

// Eq. 32 for one lobe: o_k = p + mu_k d_k, mu_x = (o_k - x) / |o_k - x|, evaluated as
// ((p - x) + mu_k d_k) in double. Infinite / non-positive / non-finite d_k, or x on o_k, keep
// mu_k (distance +inf, resp. the input distance).
WarpedLobeMean warpLobeMean(glm::vec3 mean, float distance, glm::vec3 referencePoint,
                            glm::vec3 queryPoint);

// Mean position of the samples (all of them, also invalid ones with finite positions are used
// only if classifyTrainingSample accepts them), accumulated in double relative to the first
// accepted position. Returns `fallback` when no sample is accepted.
glm::vec3 meanSamplePosition(std::span<const TrainingSample> samples, glm::vec3 fallback);

// Sec. 5: `count` points drawn uniformly in `bounds` (deterministic for `seed`). An empty or
// inverted box (upper < lower on any axis) or non-finite bounds give `fallback` for every point.
//   out: receives `count` points.
void drawRegionCheckPoints(const RegionBounds& bounds, glm::vec3 fallback, uint64_t seed,
                           std::span<glm::vec3> out);

}  // namespace guiding
