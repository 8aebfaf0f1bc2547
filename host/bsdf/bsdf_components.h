// The parts of the per-material BSDF components that code outside the BSDFs needs (the guided
// sampler's BSDF approximation, tests). The components themselves are written once, for the CPU
// and the compute shaders, in shaders/shared/bsdf/ (one header per material family); bsdf.h's
// dispatch calls them.
#pragma once

#include "host/bsdf/bsdf.h"
#include "host/bsdf/microfacet.h"

namespace pg {

// Probability with which the smooth plastic's sampling picks the specular coating for
// cos(theta_o) = cosThetaO (Mitsuba: F(wo) w_s / (F(wo) w_s + (1 - F(wo)) (1 - w_s)),
// w_s = mean(specular) / (mean(specular) + mean(diffuse))).
float plasticSpecularProbability(const BsdfParams& params, float cosThetaO);

// Roughness of the rough materials: alphaU, alphaV, each clamped to [kMinGgxAlpha, 1e4], and
// their distribution.
MicrofacetRoughness bsdfRoughness(const BsdfParams& params);

}  // namespace pg
