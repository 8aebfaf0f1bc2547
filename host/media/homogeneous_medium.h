// Transmittance and free-flight sampling in a homogeneous medium (pure functions), the C++
// face of shaders/shared/medium_shared.h (which explains the spectral MIS of the free flight).
#pragma once

#include "scenes/scene.h"
#include "shaders/shared/medium_shared.h"

namespace pg {

// exp(-sigmaT * distance) per channel; distance may be +inf (0 where sigmaT > 0, 1 where 0).
Rgb mediumTransmittance(const Rgb& sigmaT, float distance);

// scattered (an event at `distance` < tMax), distance (tMax when it did not scatter) and the
// weight the path throughput is multiplied by.
using MediumDistanceSample = pg_shared::PgMediumDistanceSample;

// Free-flight sample along a ray segment [0, tMax) (tMax may be +inf) in `medium`, from two
// uniform numbers (channel choice, distance).
MediumDistanceSample sampleMediumDistance(const Medium& medium, float tMax, float uChannel,
                                          float uDistance);

}  // namespace pg
