// The microfacet distributions of the rough BSDFs (GGX and Beckmann, anisotropic: alphaX along
// x, alphaY along y), with visible-normal sampling and the height-correlated Smith G2: the CPU
// path's names for the shared implementations in shaders/shared/bsdf/microfacet.h, which
// dispatch on MicrofacetRoughness::distribution (documented there and in microfacet_ggx.h /
// microfacet_beckmann.h), and which the compute shaders run too. Every function is pure and
// finite for unit directions, including z == 0.
#pragma once

#include <glm/glm.hpp>

#include "scenes/scene.h"
#include "shaders/shared/bsdf/microfacet.h"

namespace pg {

static_assert(uint32_t(MicrofacetDistribution::Ggx) == PG_MICROFACET_GGX);
static_assert(uint32_t(MicrofacetDistribution::Beckmann) == PG_MICROFACET_BECKMANN);

// {alphaX, alphaY, distribution}, alphas > 0 (the BSDFs clamp to >= kMinGgxAlpha).
using MicrofacetRoughness = pg_shared::MicrofacetRoughness;

inline MicrofacetRoughness makeRoughness(float alphaX, float alphaY,
                                         MicrofacetDistribution distribution) {
    return MicrofacetRoughness{alphaX, alphaY, uint32_t(distribution)};
}

// Smallest roughness the rough BSDFs use; smaller inputs are clamped to it.
constexpr float kMinGgxAlpha = PG_MIN_GGX_ALPHA;

// Normal distribution D(wm) for a unit microfacet normal wm; 0 for wm.z <= 0.
inline float microfacetDistribution(glm::vec3 wm, MicrofacetRoughness roughness) {
    return pg_shared::pgMicrofacetDistribution(wm, roughness);
}

// Smith Lambda(w) (uses |w.z|); a large finite value (1e30) for w.z == 0.
inline float microfacetLambda(glm::vec3 w, MicrofacetRoughness roughness) {
    return pg_shared::pgMicrofacetLambda(w, roughness);
}

// Smith masking G1(w) = 1 / (1 + Lambda(w)) in [0, 1]; 0 at w.z == 0.
inline float microfacetMasking(glm::vec3 w, MicrofacetRoughness roughness) {
    return pg_shared::pgMicrofacetMasking(w, roughness);
}

// Height-correlated G2(wo, wi) = 1 / (1 + Lambda(wo) + Lambda(wi)) in [0, 1]; symmetric.
inline float microfacetMaskingShadowing(glm::vec3 wo, glm::vec3 wi, MicrofacetRoughness roughness) {
    return pg_shared::pgMicrofacetMaskingShadowing(wo, wi, roughness);
}

// A microfacet normal (wm.z >= 0) from the normals visible from w (from -w for w.z < 0).
inline glm::vec3 microfacetSampleVisibleNormal(glm::vec3 w, glm::vec2 u,
                                               MicrofacetRoughness roughness) {
    return pg_shared::pgMicrofacetSampleVisibleNormal(w, u, roughness);
}

// Density G1(w) |w . wm| D(wm) / |w.z| of microfacetSampleVisibleNormal; 0 if wm faces away.
inline float microfacetVisibleNormalPdf(glm::vec3 w, glm::vec3 wm, MicrofacetRoughness roughness) {
    return pg_shared::pgMicrofacetVisibleNormalPdf(w, wm, roughness);
}

}  // namespace pg
