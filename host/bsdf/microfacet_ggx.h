// The GGX (Trowbridge-Reitz) microfacet distribution in the local shading frame, anisotropic
// with roughness alphaX along x and alphaY along y, and Heitz 2018's sampling of the
// distribution of visible normals ("Sampling the GGX Distribution of Visible Normals", JCGT 7(4)).
//
// Shadowing-masking: the height-correlated Smith G2 = 1 / (1 + Lambda(wo) + Lambda(wi))
// (Heitz 2014, as pbrt-v4), written in a form without infinities at grazing angles.
// Every function is pure and finite for unit directions, including z == 0.
#pragma once

#include <glm/glm.hpp>

namespace pg {

struct GgxRoughness {
    float alphaX = 0.1f;  // > 0 (the BSDFs clamp to >= kMinGgxAlpha)
    float alphaY = 0.1f;
};

// Smallest roughness the rough BSDFs use; smaller inputs are clamped to it.
constexpr float kMinGgxAlpha = 1e-4f;

// Normal distribution D(wm) for a unit microfacet normal wm; 0 for wm.z <= 0.
//   D = 1 / (pi ax ay ((x/ax)^2 + (y/ay)^2 + z^2)^2), per unit projected area.
float ggxDistribution(glm::vec3 wm, GgxRoughness roughness);

// Smith masking Lambda(w) for a unit direction w (either hemisphere; uses |w.z|).
// Returns a large finite value (1e30) for w.z == 0.
float ggxLambda(glm::vec3 w, GgxRoughness roughness);

// Smith masking G1(w) = 1 / (1 + Lambda(w)) in [0, 1]; 0 at w.z == 0.
float ggxMasking(glm::vec3 w, GgxRoughness roughness);

// Height-correlated masking-shadowing G2(wo, wi) = 1 / (1 + Lambda(wo) + Lambda(wi)) in
// [0, 1]; 0 when either direction is grazing. Symmetric in its arguments.
float ggxMaskingShadowing(glm::vec3 wo, glm::vec3 wi, GgxRoughness roughness);

// Samples a microfacet normal (wm.z >= 0) from the distribution of normals visible from w,
//   D_w(wm) = G1(w) max(0, w . wm) D(wm) / |w.z|.
// A direction below the surface (w.z < 0) samples the normals visible from -w (as pbrt-v4),
// which is what refraction from inside needs. u in [0,1)^2.
glm::vec3 ggxSampleVisibleNormal(glm::vec3 w, glm::vec2 u, GgxRoughness roughness);

// Solid-angle density of ggxSampleVisibleNormal producing wm given w:
//   G1(w) |w . wm| D(wm) / |w.z|,
// or 0 if wm faces away from the side w is sampled for (sign(w.z) (w . wm) <= 0).
// Finite for w.z == 0 (the grazing limit of G1(w) / |w.z| is used).
float ggxVisibleNormalPdf(glm::vec3 w, glm::vec3 wm, GgxRoughness roughness);

}  // namespace pg
