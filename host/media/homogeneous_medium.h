// Transmittance and free-flight sampling in a homogeneous medium (pure functions), the C++
// face of shaders/shared/medium_shared.h (which explains the spectral MIS of the free flight).
#pragma once

#include "scenes/scene.h"

namespace pg {

// exp(-sigmaT * distance) per channel; distance may be +inf (0 where sigmaT > 0, 1 where 0).
Rgb mediumTransmittance(const Rgb& sigmaT, float distance);

struct MediumDistanceSample {
    bool scattered = false;  // true: a scattering event at `distance` < tMax
    float distance = 0.0f;   // where it scattered (tMax when it did not)
    Rgb weight{1.0f};        // what the path throughput is multiplied by (see above)
};

// Free-flight sample along a ray segment [0, tMax) (tMax may be +inf) in `medium`, from two
// uniform numbers (channel choice, distance).
MediumDistanceSample sampleMediumDistance(const Medium& medium, float tMax, float uChannel,
                                          float uDistance);

}  // namespace pg
