// BSDF interface of the renderer: one closed set of materials (scenes/scene.h MaterialType),
// dispatched by tag (STYLE.md 3). All directions are in the local shading frame (z = shading
// normal) and point away from the surface: `wo` towards the viewer, `wi` towards the light.
// Transport is radiance (camera paths): refraction includes the 1/eta^2 radiance scaling.
//
// Convention (pbrt-v4's): a path's throughput is multiplied by f * |cos(wi)| / pdf.
//  - bsdfEval returns f(wo, wi) of the non-delta components only (no cosine).
//  - bsdfPdf returns the solid-angle pdf with which bsdfSample produces wi through its non-delta
//    components (including the probability of choosing that component).
//  - bsdfSample may return a delta component: then `flags` has BsdfFlags::Specular, f is the
//    delta weight divided by |cos(wi)|, and pdf is the discrete probability of that choice.
// One-sided materials (Material::twoSided == false, non-dielectric) are black when wo.z <= 0.
//
// The implementation is the shared BSDF code of shaders/shared/bsdf/ (dispatch.h), written once
// in the common subset of C++ and GLSL: these functions convert the parameters and call it, and
// the compute shaders run the same source (tests/vulkan/bsdf_consistency_test.cpp).
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "scenes/scene.h"
#include "shaders/shared/bsdf_params.h"

namespace pg {

namespace BsdfFlags {
enum : uint32_t {
    Reflection = 1u << 0,
    Transmission = 1u << 1,
    Diffuse = 1u << 2,
    Glossy = 1u << 3,
    Specular = 1u << 4,  // delta distribution: not evaluable, MIS does not apply
};
}

// Material parameters resolved at one surface point (textures evaluated at its uv).
struct BsdfParams {
    MaterialType type = MaterialType::Diffuse;
    bool twoSided = false;
    Rgb reflectance{0.5f};            // diffuse albedo (Diffuse, Plastic, RoughPlastic)
    Rgb specularReflectance{1.0f};    // specular lobe scale
    Rgb specularTransmittance{1.0f};  // dielectric transmission scale
    Rgb eta{0.0f}, k{1.0f};           // conductor complex IOR (relative to the exterior)
    float eta1 = 1.5f;                // dielectric/plastic relative IOR: intIor / extIor
    float alphaU = 0.1f, alphaV = 0.1f;
    MicrofacetDistribution distribution = MicrofacetDistribution::Ggx;  // rough materials
    float exponent = 30.0f;                           // Phong
    WardVariant wardVariant = WardVariant::Balanced;  // Ward
    bool nonlinear = false;
    // A dielectric layer over the material (Material::coating, shaders/shared/bsdf/coating.h).
    CoatingType coating = CoatingType::None;
    float coatingEta = 1.5f;           // the layer's intIor / extIor
    Rgb coatingAbsorption{0.0f};       // sigmaA * thickness
    Rgb coatingSpecular{1.0f};         // the interface's specularReflectance
    float coatingSpecularWeight = 0.5f;  // Mitsuba's specularSamplingWeight
    float coatingAlpha = 0.1f;         // Rough: clamped as the rough materials' alphas
    MicrofacetDistribution coatingDistribution = MicrofacetDistribution::Beckmann;
    // Principled and PrincipledThin: their scalar parameters at the hit (base_color is
    // `reflectance`, eta `eta1`, the GGX alphas of roughness and anisotropic `alphaU` / `alphaV`).
    pg_shared::PrincipledParams principled{0.5f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
                                           0.0f, 1.0f, 1.0f, 1.0f, 0.0f, 0.0f, 1.0f, 1.0f};
};

BsdfParams resolveBsdfParams(const Scene& scene, const Material& material, const TextureLookup& at);
// At a bare uv (no mesh: mesh attributes read black), for tests and uv-independent fields.
inline BsdfParams resolveBsdfParams(const Scene& scene, const Material& material, glm::vec2 uv) {
    TextureLookup at;
    at.uv = uv;
    return resolveBsdfParams(scene, material, at);
}

// etaScale of a refraction is etap^2 with etap = IOR on wi's side / IOR on wo's side (2.25 for
// a camera path entering glass of IOR 1.5 from air): throughput * etaScale cancels the
// 1/etap^2 radiance scaling, as pbrt-v4's Russian roulette uses it. 1 for everything else.
struct BsdfSample {
    glm::vec3 wi{0.0f};
    Rgb f{0.0f};
    float pdf = 0.0f;
    uint32_t flags = 0;   // the sampled component's BsdfFlags
    float etaScale = 1.f; // (eta_o / eta_i)^2 of a refraction, for Russian roulette (pbrt-v4)
};

// Union of the BsdfFlags of all components the material has.
uint32_t bsdfFlags(const BsdfParams& params);

Rgb bsdfEval(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi);
float bsdfPdf(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi);
// bsdfEval, and bsdfPdf into *pdf, bit for bit, in one call: the microfacet terms the two share
// are computed once (Mitsuba 3's eval_pdf). For NEE and for the MIS density of a direction that
// was not sampled from the BSDF.
Rgb bsdfEvalPdf(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi, float* pdf);
// `uComponent` picks the component, `u` samples within it. Returns false (and leaves `out`
// unspecified) when no direction can be produced (e.g. a one-sided material seen from below).
bool bsdfSample(const BsdfParams& params, glm::vec3 wo, float uComponent, glm::vec2 u,
                BsdfSample* out);

// Probability with which bsdfSample(params, wo, uComponent, ...) picks a delta (Specular)
// component: it does so exactly when uComponent < this value. 1 for the purely specular
// materials (smooth conductor and dielectrics, index-matched rough dielectric), the coating's
// Fresnel-weighted choice for `plastic`, 0 for materials without a delta component. A guided
// integrator (paper Sec. 5, "Materials, Mirrors and Glass") makes this choice first and guides
// only the non-delta remainder. 0 for a one-sided material seen from below (it is black).
float bsdfDeltaSelectionProbability(const BsdfParams& params, glm::vec3 wo);

// Directional albedo estimate for the EXR albedo layer (cheap, not exact for rough materials).
Rgb bsdfAlbedo(const BsdfParams& params);

}  // namespace pg
