// Conductors, in the common subset of C++ and GLSL; conventions of dispatch.h. Upper side only
// (the dispatch has mapped wo to wo.z > 0).
//  - Smooth conductor: a perfect mirror whose reflectance is the exact complex Fresnel term of
//    each RGB channel (eta + i k relative to the exterior), scaled by specularReflectance.
//    Delta only (eval and pdf are 0).
//  - Rough conductor (Cook-Torrance; GGX or Beckmann, microfacet.h):
//    f = D(wm) F(wo . wm) G(wo, wi, wm) / (4 cos_o cos_i) with the complex Fresnel term per
//    channel and Mitsuba's separable G = G1(wo, wm) G1(wi, wm) (microfacet.h; Mitsuba 3's
//    roughconductor), sampled through the visible normals of wo (Heitz 2018 for GGX, Heitz and
//    d'Eon 2014 for Beckmann): pdf = D_wo(wm) / (4 wo . wm), so that the sample weight
//    f cos_i / pdf is F G1(wi, wm) for GGX (Mitsuba's closed form) and F G(wo, wi, wm) /
//    G1_exact(wo) for Beckmann (microfacet_beckmann.h).
#ifndef PG_SHADERS_SHARED_BSDF_CONDUCTOR_H
#define PG_SHADERS_SHARED_BSDF_CONDUCTOR_H

#include "shaders/shared/bsdf/bsdf_math.h"
#include "shaders/shared/bsdf/fresnel.h"
#include "shaders/shared/bsdf/microfacet.h"
#include "shaders/shared/bsdf_params.h"

PG_SHARED_BEGIN

PG_FN bool pgConductorSample(PG_IN(BsdfParams) p, vec3 wo, PG_OUT(BsdfSample) s) {
    if (wo.z <= 0.0f) return false;
    const vec3 wi = pgReflectAboutShadingNormal(wo);
    // Delta weight F / |cos(wi)|, so that f |cos| / pdf = F with pdf = 1.
    const vec3 reflectance = p.specularReflectance * pgFresnelConductorRgb(wo.z, p.eta, p.k);
    s.wi = wi;
    s.f = reflectance / wi.z;
    s.pdf = 1.0f;
    s.flags = PG_BSDF_REFLECTION | PG_BSDF_SPECULAR;
    s.etaScale = 1.0f;
    return true;
}

// Half vector of a reflection pair; false (wm unspecified) when wo + wi = 0.
PG_FN bool pgReflectionHalfVector(vec3 wo, vec3 wi, PG_OUT(vec3) wm) {
    const vec3 sum = wo + wi;
    const float lengthSquared = dot(sum, sum);
    if (!(lengthSquared > 0.0f)) return false;
    wm = sum / sqrt(lengthSquared);
    return true;
}

PG_FN vec3 pgRoughConductorValue(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, vec3 wm,
                                 MicrofacetRoughness roughness) {
    const float cosineOm = dot(wo, wm);
    if (cosineOm <= 0.0f) return vec3(0.0f);
    const vec3 fresnel = pgFresnelConductorRgb(cosineOm, p.eta, p.k);
    const float scalar = pgMicrofacetDistribution(wm, roughness) *
                         pgMicrofacetMaskingShadowing(wo, wi, wm, roughness) / (4.0f * wo.z * wi.z);
    return p.specularReflectance * fresnel * scalar;
}

PG_FN float pgRoughConductorDensity(vec3 wo, vec3 wm, MicrofacetRoughness roughness) {
    const float cosineOm = dot(wo, wm);
    if (cosineOm <= 0.0f) return 0.0f;
    // Jacobian of the reflection map: dwm / dwi = 1 / (4 wo . wm).
    return pgMicrofacetVisibleNormalPdf(wo, wm, roughness) / (4.0f * cosineOm);
}

PG_FN vec3 pgRoughConductorEval(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return vec3(0.0f);
    vec3 wm;
    if (!pgReflectionHalfVector(wo, wi, wm)) return vec3(0.0f);
    return pgRoughConductorValue(p, wo, wi, wm, pgBsdfRoughness(p));
}

PG_FN float pgRoughConductorPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
    vec3 wm;
    if (!pgReflectionHalfVector(wo, wi, wm)) return 0.0f;
    return pgRoughConductorDensity(wo, wm, pgBsdfRoughness(p));
}

// pgRoughConductorEval, and pgRoughConductorPdf into pdf, with the half vector, D and the
// masking terms computed once (the same arithmetic as the two, so the same bits).
PG_FN vec3 pgRoughConductorEvalPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, PG_OUT(float) pdf) {
    pdf = 0.0f;
    if (wo.z <= 0.0f || wi.z <= 0.0f) return vec3(0.0f);
    vec3 wm;
    if (!pgReflectionHalfVector(wo, wi, wm)) return vec3(0.0f);
    const float cosineOm = dot(wo, wm);
    if (cosineOm <= 0.0f) return vec3(0.0f);
    const MicrofacetRoughness roughness = pgBsdfRoughness(p);
    const MicrofacetTerms terms = pgMicrofacetTerms(wo, wi, wm, roughness);
    pdf = pgMicrofacetVisibleNormalPdfFromTerms(wo, wm, terms, roughness) / (4.0f * cosineOm);
    const vec3 fresnel = pgFresnelConductorRgb(cosineOm, p.eta, p.k);
    const float scalar = terms.distribution * terms.maskingShadowing / (4.0f * wo.z * wi.z);
    return p.specularReflectance * fresnel * scalar;
}

// u in [0,1)^2 samples the visible normal. False when the reflection leaves the upper side.
PG_FN bool pgRoughConductorSample(PG_IN(BsdfParams) p, vec3 wo, vec2 u, PG_OUT(BsdfSample) s) {
    if (wo.z <= 0.0f) return false;
    const MicrofacetRoughness roughness = pgBsdfRoughness(p);
    const vec3 wm = pgMicrofacetSampleVisibleNormal(wo, u, roughness);
    const vec3 wi = pgReflectAboutNormal(wo, wm);
    if (wi.z <= 0.0f) return false;  // reflected below the surface: the sample is lost
    const float pdf = pgRoughConductorDensity(wo, wm, roughness);
    if (!(pdf > 0.0f)) return false;
    s.wi = wi;
    s.f = pgRoughConductorValue(p, wo, wi, wm, roughness);
    s.pdf = pdf;
    s.flags = PG_BSDF_REFLECTION | PG_BSDF_GLOSSY;
    s.etaScale = 1.0f;
    return true;
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_CONDUCTOR_H
