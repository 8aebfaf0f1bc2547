// Material parameters resolved at one surface point, as the shared BSDF code (shaders/shared/
// bsdf/) takes them, and the tags that go with them: the common-subset mirror of pg::BsdfParams
// (host/bsdf/bsdf.h) and of scenes/scene.h MaterialType. The Vulkan path fills one from a device
// material and its textures at the hit's uv; the CPU path converts its BsdfParams.
#ifndef PG_SHADERS_SHARED_BSDF_PARAMS_H
#define PG_SHADERS_SHARED_BSDF_PARAMS_H

#include "shaders/shared/common_subset.h"

// MaterialType (scenes/scene.h), same integers.
#define PG_MATERIAL_DIFFUSE 0u
#define PG_MATERIAL_CONDUCTOR 1u
#define PG_MATERIAL_ROUGH_CONDUCTOR 2u
#define PG_MATERIAL_DIELECTRIC 3u
#define PG_MATERIAL_THIN_DIELECTRIC 4u
#define PG_MATERIAL_ROUGH_DIELECTRIC 5u
#define PG_MATERIAL_PLASTIC 6u
#define PG_MATERIAL_ROUGH_PLASTIC 7u
#define PG_MATERIAL_DIFFUSE_TRANSMITTER 8u
#define PG_MATERIAL_PHONG 9u
#define PG_MATERIAL_WARD 10u
#define PG_MATERIAL_BLEND 11u  // no BSDF of its own: resolved to a leaf (blend_shared.h) first
#define PG_MATERIAL_PRINCIPLED 12u  // Mitsuba 3's `principled` (bsdf/principled.h)
#define PG_MATERIAL_PRINCIPLED_THIN 13u  // Mitsuba 3's `principledthin` (bsdf/principled_thin.h)
#define PG_MATERIAL_TYPE_COUNT 14u

// MicrofacetDistribution (scenes/scene.h), same integers: the normal distribution of the rough
// materials (rough conductor, rough dielectric, rough plastic).
#define PG_MICROFACET_GGX 0u
#define PG_MICROFACET_BECKMANN 1u

// WardVariant (scenes/scene.h), same integers: Mitsuba 0.6's `variant` of the Ward BRDF.
#define PG_WARD_ORIGINAL 0u  // "ward"
#define PG_WARD_DUER 1u      // "ward-duer"
#define PG_WARD_BALANCED 2u  // "balanced" (Mitsuba's default)

// CoatingType (scenes/scene.h), same integers: a dielectric layer over the material (coating.h).
#define PG_COATING_NONE 0u
#define PG_COATING_SMOOTH 1u  // Mitsuba 0.6 `coating`
#define PG_COATING_ROUGH 2u   // Mitsuba 0.6 `roughcoating`

// BsdfFlags (host/bsdf/bsdf.h), same bits.
#define PG_BSDF_REFLECTION 1u
#define PG_BSDF_TRANSMISSION 2u
#define PG_BSDF_DIFFUSE 4u
#define PG_BSDF_GLOSSY 8u
#define PG_BSDF_SPECULAR 16u

PG_SHARED_BEGIN

// Mitsuba 3's `principled` at the hit (bsdf/principled.h): its scalar parameters (textures read
// as Mitsuba's eval_1 reads them) and sampling rates. base_color is BsdfParams::reflectance,
// eta BsdfParams::eta1, the GGX alphas of roughness and anisotropic alphaU / alphaV.
struct PrincipledParams {
    float roughness;
    float metallic;
    float specTrans;
    float specTint;
    float sheen;
    float sheenTint;
    float flatness;
    float clearcoat;
    float clearcoatGloss;
    float diffuseRate;    // diffuse_reflectance_sampling_rate
    float specularRate;   // main_specular_sampling_rate (principledthin: specular_reflectance_...)
    float clearcoatRate;  // clearcoat_sampling_rate
    // anisotropic (resolveBsdfParams keeps it; principledthin's transmission lobe derives its
    // alphas from it), and principledthin's diff_trans halved to [0, 1] as Mitsuba uses it and
    // its transmission lobes' sampling rates.
    float anisotropic;
    float diffTrans;
    float specTransRate;  // specular_transmittance_sampling_rate
    float diffTransRate;  // diffuse_transmittance_sampling_rate
};

struct BsdfParams {
    uint type;                   // PG_MATERIAL_*
    bool twoSided;
    vec3 reflectance;            // diffuse albedo (Diffuse, Plastic, RoughPlastic)
    vec3 specularReflectance;    // specular lobe scale
    vec3 specularTransmittance;  // transmission scale (dielectrics; DiffuseTransmitter's albedo)
    vec3 eta;                    // conductor complex IOR, real part (relative to the exterior)
    vec3 k;                      // conductor complex IOR, imaginary part
    float eta1;                  // dielectric/plastic relative IOR: intIor / extIor
    float alphaU;                // microfacet roughness, clamped as resolveBsdfParams does
    float alphaV;
    uint distribution;  // PG_MICROFACET_* of the rough materials
    float exponent;     // Phong exponent n
    uint variant;       // PG_WARD_* of the Ward BRDF
    bool nonlinear;     // plastic: Mitsuba's `nonlinear`
    // A dielectric layer over the material (coating.h); the fields below only for a coating.
    uint coating;                 // PG_COATING_*
    float coatingEta;             // the layer's intIor / extIor
    vec3 coatingAbsorption;       // sigmaA * thickness of the layer
    vec3 coatingSpecular;         // specularReflectance of the layer's reflection
    float coatingSpecularWeight;  // Mitsuba's specularSamplingWeight (sampling only)
    float coatingAlpha;           // roughcoating: isotropic roughness, clamped
    uint coatingDistribution;     // roughcoating: PG_MICROFACET_*
    PrincipledParams principled;  // PG_MATERIAL_PRINCIPLED and PRINCIPLED_THIN only
};

// Mitsuba's specularSamplingWeight of a layer absorbing `absorption` (sigmaA * thickness):
// 1 / (mean(exp(-2 absorption)) + 1), 1/2 for a clear layer. (Mitsuba averages sigmaA over its
// texture first; the value at the hit changes only which component is sampled how often.)
PG_FN float pgCoatingSpecularSamplingWeight(vec3 absorption) {
    const vec3 through = exp(-2.0f * absorption);
    return 1.0f / ((through.x + through.y + through.z) / 3.0f + 1.0f);
}

// One sampled direction (bsdf.h conventions: f without cosine; for a delta component f is the
// delta weight / |cos| and pdf its discrete probability).
struct BsdfSample {
    vec3 wi;
    vec3 f;
    float pdf;
    uint flags;      // PG_BSDF_* of the sampled component
    float etaScale;  // (eta_o / eta_i)^2 of a refraction, 1 otherwise (Russian roulette)
};

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_PARAMS_H
