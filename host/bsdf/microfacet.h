// The microfacet distributions of the rough BSDFs (GGX and Beckmann, anisotropic: alphaX along
// x, alphaY along y), with visible-normal sampling and Mitsuba's separable Smith G: the CPU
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

// The exact Smith masking G1(w) = 1 / (1 + Lambda(w)) in [0, 1], that of the visible normals;
// 0 at w.z == 0.
inline float microfacetMasking(glm::vec3 w, MicrofacetRoughness roughness) {
    return pg_shared::pgMicrofacetMasking(w, roughness);
}

// Mitsuba's smith_g1(w, wm), the BSDFs' G1: GGX's exact G1, Beckmann's rational fit of it; 0
// when w is grazing or sees the back of wm.
inline float microfacetSmithG1(glm::vec3 w, glm::vec3 wm, MicrofacetRoughness roughness) {
    return pg_shared::pgMicrofacetSmithG1(w, wm, roughness);
}

// Mitsuba's separable G(wo, wi, wm) = G1(wo, wm) G1(wi, wm) (microfacetSmithG1); symmetric.
inline float microfacetMaskingShadowing(glm::vec3 wo, glm::vec3 wi, glm::vec3 wm,
                                        MicrofacetRoughness roughness) {
    return pg_shared::pgMicrofacetMaskingShadowing(wo, wi, wm, roughness);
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
