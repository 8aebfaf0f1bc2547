// Transmittance and free-flight sampling in a homogeneous medium (pure functions).
//
// Transmittance over a distance t: Tr(t) = exp(-sigma_t t) per channel (Beer-Lambert).
// Free-flight sampling (the volumetric path tracer's distance sampling) with RGB coefficients
// uses the spectral MIS of pbrt-v3's HomogeneousMedium::Sample: one channel c is chosen
// uniformly and t = -ln(1 - u) / sigma_t[c] drawn from it; the density of t is the average over
// the channels, p(t) = mean_c sigma_t[c] Tr_c(t), and the probability of passing the surface at
// tMax is P = mean_c Tr_c(tMax). The weight of a sample is then
//   scattered at t < tMax:  sigma_s Tr(t) / p(t),
//   reached tMax:           Tr(tMax) / P,
// unbiased for every channel; for grey media the weights are the albedo and 1.
// A medium that only absorbs (sigma_s = 0) is never scattered in: its weight is Tr(tMax).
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
