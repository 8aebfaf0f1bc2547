// The per-material BSDF components behind the dispatch in bsdf_dispatch.cpp. Same conventions
// as bsdf.h (local shading frame, wo and wi point away from the surface, f without cosine,
// pbrt-v4's f |cos| / pdf throughput, delta components flagged Specular with a discrete pdf).
//
// One-sided materials (diffuse, conductors, plastics) are written for the upper side only:
// the dispatch has already rejected or mirrored (twoSided) a wo with wo.z <= 0, so these
// functions require wo.z > 0. The dielectrics handle both sides themselves (the sign of wo.z
// says whether wo is outside, wo.z > 0, or inside the interior medium).
//
// Each *Sample function: uComponent in [0,1) chooses a component (where there are several),
// u in [0,1)^2 samples within it; returns false when no direction is produced.
#pragma once

#include <glm/glm.hpp>

#include "host/bsdf/bsdf.h"
#include "host/bsdf/microfacet_ggx.h"

namespace pg {

// --- Lambertian diffuse (diffuse.cpp): f = reflectance / pi, cosine-weighted sampling. ---
Rgb diffuseEval(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi);
float diffusePdf(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi);
bool diffuseSample(const BsdfParams& params, glm::vec3 wo, glm::vec2 u, BsdfSample* out);

// --- Smooth conductor (conductor.cpp): mirror reflection scaled by the complex Fresnel
// reflectance per channel and specularReflectance. Delta only (eval and pdf are 0). ---
bool conductorSample(const BsdfParams& params, glm::vec3 wo, BsdfSample* out);

// --- GGX rough conductor (rough_conductor.cpp): Cook-Torrance with height-correlated Smith
// G2, visible-normal sampling. ---
Rgb roughConductorEval(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi);
float roughConductorPdf(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi);
bool roughConductorSample(const BsdfParams& params, glm::vec3 wo, glm::vec2 u, BsdfSample* out);

// --- Smooth dielectric (dielectric.cpp): Fresnel-weighted choice between mirror reflection
// and refraction; refraction carries the 1/etap^2 radiance scaling and sets etaScale. Delta
// only. Both sides. ---
bool dielectricSample(const BsdfParams& params, glm::vec3 wo, float uComponent, BsdfSample* out);

// --- Thin dielectric (thin_dielectric.cpp): slab reflectance 2R/(1+R) (all internal
// reflections summed), straight transmission wi = -wo without radiance scaling. Delta only.
// Both sides. ---
bool thinDielectricSample(const BsdfParams& params, glm::vec3 wo, float uComponent,
                          BsdfSample* out);

// --- GGX rough dielectric (rough_dielectric.cpp): Walter et al. 2007 reflection and
// transmission, visible-normal sampling, height-correlated G2. Both sides. ---
Rgb roughDielectricEval(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi);
float roughDielectricPdf(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi);
bool roughDielectricSample(const BsdfParams& params, glm::vec3 wo, float uComponent, glm::vec2 u,
                           BsdfSample* out);

// --- Smooth plastic (plastic.cpp), Mitsuba's `plastic`: delta Fresnel coating reflection
// plus a diffuse base seen through the coating with internal-reflection correction. eval and
// pdf cover the diffuse part only. ---
Rgb plasticEval(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi);
float plasticPdf(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi);
bool plasticSample(const BsdfParams& params, glm::vec3 wo, float uComponent, glm::vec2 u,
                   BsdfSample* out);
// Probability with which plasticSample picks the specular coating for this wo (Mitsuba:
// F(wo) w_s / (F(wo) w_s + (1 - F(wo)) (1 - w_s)), w_s = mean(specular) / (mean(specular) +
// mean(diffuse))).
float plasticSpecularProbability(const BsdfParams& params, float cosThetaO);

// --- Rough plastic (rough_plastic.cpp), Mitsuba's `roughplastic`: GGX coating reflection
// plus the diffuse base, attenuated by the rough coating's directional transmittance
// (tabulated, rough_plastic_tables.h). ---
Rgb roughPlasticEval(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi);
float roughPlasticPdf(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi);
bool roughPlasticSample(const BsdfParams& params, glm::vec3 wo, float uComponent, glm::vec2 u,
                        BsdfSample* out);

// Roughness of the rough materials, each alpha clamped to >= kMinGgxAlpha.
GgxRoughness bsdfRoughness(const BsdfParams& params);

}  // namespace pg
