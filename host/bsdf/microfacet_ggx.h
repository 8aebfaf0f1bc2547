// The GGX (Trowbridge-Reitz) microfacet distribution, anisotropic (alphaX along x, alphaY along
// y), with Heitz 2018's visible-normal sampling and Mitsuba's separable Smith G: the CPU
// path's names for the shared implementations in shaders/shared/bsdf/microfacet_ggx.h
// (documented there), which the compute shaders run too. Every function is pure and finite for
// unit directions, including z == 0.
#pragma once

#include <glm/glm.hpp>

#include "host/bsdf/microfacet.h"
#include "shaders/shared/bsdf/microfacet_ggx.h"

namespace pg {

// These read only the alphas of the roughness (its distribution is ignored).

// Normal distribution D(wm) for a unit microfacet normal wm; 0 for wm.z <= 0.
inline float ggxDistribution(glm::vec3 wm, MicrofacetRoughness roughness) {
    return pg_shared::pgGgxDistribution(wm, roughness);
}

// Smith Lambda(w) (uses |w.z|); a large finite value (1e30) for w.z == 0.
inline float ggxLambda(glm::vec3 w, MicrofacetRoughness roughness) {
    return pg_shared::pgGgxLambda(w, roughness);
}

// Smith masking G1(w) = 1 / (1 + Lambda(w)) in [0, 1]; 0 at w.z == 0.
inline float ggxMasking(glm::vec3 w, MicrofacetRoughness roughness) {
    return pg_shared::pgGgxMasking(w, roughness);
}

// Separable G(wo, wi, wm) = G1(wo) G1(wi) in [0, 1], 0 when wo or wi sees the back of wm;
// symmetric.
inline float ggxMaskingShadowing(glm::vec3 wo, glm::vec3 wi, glm::vec3 wm,
                                 MicrofacetRoughness roughness) {
    return pg_shared::pgGgxMaskingShadowing(wo, wi, wm, roughness);
}

// A microfacet normal (wm.z >= 0) from the normals visible from w (from -w for w.z < 0).
inline glm::vec3 ggxSampleVisibleNormal(glm::vec3 w, glm::vec2 u, MicrofacetRoughness roughness) {
    return pg_shared::pgGgxSampleVisibleNormal(w, u, roughness);
}

// Density G1(w) |w . wm| D(wm) / |w.z| of ggxSampleVisibleNormal; 0 if wm faces away.
inline float ggxVisibleNormalPdf(glm::vec3 w, glm::vec3 wm, MicrofacetRoughness roughness) {
    return pg_shared::pgGgxVisibleNormalPdf(w, wm, roughness);
}

}  // namespace pg
