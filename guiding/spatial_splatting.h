// Spatial sample splatting (Sec. 5): a training sample is moved to a random point of a small
// ellipsoid around its true position, so that neighbouring regions learn about rarely sampled
// contributions. The ellipsoid is axis-aligned, centred at the sample, with semi-axes
// `relativeSize` times the extent of the bounding box of the samples previously seen in the
// sample's region (its form factor follows the distribution of the samples there).
//
// Deterministic: the offset is a pure function of (seed, sampleKey), so it does not depend on
// thread count or processing order.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "guiding/position_statistics.h"

namespace guiding {

// Semi-axes of the splatting ellipsoid for a region whose samples span `sampleBounds`
// (extent per axis times relativeSize; 0 on every axis for an empty box).
glm::vec3 splattingSemiAxes(const PositionBounds& sampleBounds, float relativeSize);

// A point uniformly distributed in the unit ball, from three uniforms in [0, 1) (inverse CDF:
// uniform direction times radius cbrt(u2)).
glm::vec3 uniformPointInUnitBall(float u0, float u1, float u2);

// A point uniformly distributed in the unit ball (up to a 2^-20 grid), a pure function of
// `seed`: rejection from the cube, about 1.9 hashes and no sin, cos or cbrt (splatting draws
// one per training sample of every update).
glm::vec3 uniformPointInUnitBall(uint64_t seed);

// Position of the splatted copy of a sample at `position`: position + semiAxes * (a uniform
// point of the unit ball keyed by seed and sampleKey). With semiAxes = 0 the position is returned
// unchanged. The result lies inside the ellipsoid (up to float rounding of the final addition).
glm::vec3 splatPosition(const glm::vec3& position, const glm::vec3& semiAxes, uint64_t seed,
                        uint64_t sampleKey);

}  // namespace guiding
