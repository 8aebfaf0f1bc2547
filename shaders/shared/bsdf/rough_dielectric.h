// Rough dielectric (Walter, Marschner, Li, Torrance 2007, "Microfacet Models for Refraction
// through Rough Surfaces"), GGX or Beckmann (microfacet.h), with visible-normal sampling and
// Mitsuba's separable Smith G = G1(wo, wm) G1(wi, wm) in both lobes (Mitsuba 3's
// roughdielectric), in the common subset of C++ and GLSL; conventions of dispatch.h.
// eta = intIor / extIor; wo.z > 0 is outside, wo.z < 0 inside. The microfacet normal wm is
// always taken on the upper side.
//   reflection:   f = D F G / (4 |cos_o cos_i|)                                  (Walter Eq. 20)
//   transmission: f = D (1 - F) G |wi.wm wo.wm| / (|cos_o cos_i| (wi.wm + wo.wm/etap)^2)
//                     / etap^2                                (Walter Eq. 21, radiance scaling)
// where etap = IOR on wi's side / IOR on wo's side. The lobe is chosen with R = F(wo . wm) and
// T = 1 - R; the pdf includes that choice and the Jacobians dwm/dwi: 1 / (4 |wo.wm|) for
// reflection (Walter Eq. 14) and |wi.wm| / (wi.wm + wo.wm/etap)^2 for transmission (Eq. 17).
// The index-matched case (eta = 1) is a delta event the dispatch sends to the smooth dielectric.
#ifndef PG_SHADERS_SHARED_BSDF_ROUGH_DIELECTRIC_H
#define PG_SHADERS_SHARED_BSDF_ROUGH_DIELECTRIC_H

#include "shaders/shared/bsdf/bsdf_math.h"
#include "shaders/shared/bsdf/fresnel.h"
#include "shaders/shared/bsdf/microfacet.h"
#include "shaders/shared/bsdf_params.h"

PG_SHARED_BEGIN

// The generalized half vector of (wo, wi) on the upper side, and etap. Returns false (outputs
// unspecified) when it is undefined or when wo or wi lies on the back of that microfacet
// (Walter Eq. 16).
PG_FN bool pgGeneralizedHalfVector(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, PG_OUT(vec3) wm,
                                   PG_OUT(float) etap) {
    const float cosO = wo.z;
    const float cosI = wi.z;
    if (cosO == 0.0f || cosI == 0.0f) return false;
    const bool reflection = cosO * cosI > 0.0f;
    etap = reflection ? 1.0f : (cosO > 0.0f ? p.eta1 : 1.0f / p.eta1);
    vec3 h = wi * etap + wo;
    const float lengthSquared = dot(h, h);
    if (!(lengthSquared > 0.0f)) return false;
    h = h / sqrt(lengthSquared);
    if (h.z < 0.0f) h = -h;
    if (dot(h, wi) * cosI <= 0.0f || dot(h, wo) * cosO <= 0.0f) return false;
    wm = h;
    return true;
}

// Fresnel reflectance at the microfacet, seen from wo.
PG_FN float pgMicrofacetFresnel(PG_IN(BsdfParams) p, vec3 wo, vec3 wm) {
    return pgFresnelDielectric(dot(wo, wm), p.eta1);
}

PG_FN vec3 pgRoughDielectricReflectionValue(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, vec3 wm, float fresnel,
                                            MicrofacetRoughness roughness) {
    const float value = pgMicrofacetDistribution(wm, roughness) *
                        pgMicrofacetMaskingShadowing(wo, wi, wm, roughness) * fresnel /
                        pgBsdfAbs(4.0f * wo.z * wi.z);
    return p.specularReflectance * value;
}

// (wi . wm + wo . wm / etap)^2, the squared denominator of the transmission Jacobian.
PG_FN float pgTransmissionDenominator(vec3 wo, vec3 wi, vec3 wm, float etap) {
    return pgSqr(dot(wi, wm) + dot(wo, wm) / etap);
}

PG_FN vec3 pgRoughDielectricTransmissionValue(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, vec3 wm, float etap,
                                              float fresnel, MicrofacetRoughness roughness) {
    const float denominator = pgTransmissionDenominator(wo, wi, wm, etap) * wo.z * wi.z;
    if (denominator == 0.0f) return vec3(0.0f);
    const float value = pgMicrofacetDistribution(wm, roughness) * (1.0f - fresnel) *
                        pgMicrofacetMaskingShadowing(wo, wi, wm, roughness) *
                        pgBsdfAbs(dot(wi, wm) * dot(wo, wm) / denominator) / (etap * etap);
    return p.specularTransmittance * value;
}

PG_FN float pgRoughDielectricReflectionDensity(vec3 wo, vec3 wm, float fresnel,
                                               MicrofacetRoughness roughness) {
    return pgMicrofacetVisibleNormalPdf(wo, wm, roughness) / (4.0f * pgBsdfAbs(dot(wo, wm))) *
           fresnel;
}

PG_FN float pgRoughDielectricTransmissionDensity(vec3 wo, vec3 wi, vec3 wm, float etap,
                                                 float fresnel, MicrofacetRoughness roughness) {
    const float denominator = pgTransmissionDenominator(wo, wi, wm, etap);
    if (!(denominator > 0.0f)) return 0.0f;
    const float jacobian = pgBsdfAbs(dot(wi, wm)) / denominator;
    return pgMicrofacetVisibleNormalPdf(wo, wm, roughness) * jacobian * (1.0f - fresnel);
}

PG_FN vec3 pgRoughDielectricEval(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    vec3 wm;
    float etap;
    if (!pgGeneralizedHalfVector(p, wo, wi, wm, etap)) return vec3(0.0f);
    const MicrofacetRoughness roughness = pgBsdfRoughness(p);
    const float fresnel = pgMicrofacetFresnel(p, wo, wm);
    if (pgSameHemisphere(wo, wi))
        return pgRoughDielectricReflectionValue(p, wo, wi, wm, fresnel, roughness);
    return pgRoughDielectricTransmissionValue(p, wo, wi, wm, etap, fresnel, roughness);
}

PG_FN float pgRoughDielectricPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    vec3 wm;
    float etap;
    if (!pgGeneralizedHalfVector(p, wo, wi, wm, etap)) return 0.0f;
    const MicrofacetRoughness roughness = pgBsdfRoughness(p);
    const float fresnel = pgMicrofacetFresnel(p, wo, wm);
    if (pgSameHemisphere(wo, wi)) return pgRoughDielectricReflectionDensity(wo, wm, fresnel, roughness);
    return pgRoughDielectricTransmissionDensity(wo, wi, wm, etap, fresnel, roughness);
}

// pgRoughDielectricEval, and pgRoughDielectricPdf into pdf, with the generalized half vector,
// the Fresnel term, D and the masking terms computed once (the same arithmetic as the two).
PG_FN vec3 pgRoughDielectricEvalPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, PG_OUT(float) pdf) {
    pdf = 0.0f;
    vec3 wm;
    float etap;
    if (!pgGeneralizedHalfVector(p, wo, wi, wm, etap)) return vec3(0.0f);
    const MicrofacetRoughness roughness = pgBsdfRoughness(p);
    const float fresnel = pgMicrofacetFresnel(p, wo, wm);
    const MicrofacetTerms terms = pgMicrofacetTerms(wo, wi, wm, roughness);
    const float visible = pgMicrofacetVisibleNormalPdfFromTerms(wo, wm, terms, roughness);
    const float masking = terms.maskingShadowing;
    if (pgSameHemisphere(wo, wi)) {
        pdf = visible / (4.0f * pgBsdfAbs(dot(wo, wm))) * fresnel;
        return p.specularReflectance *
               (terms.distribution * masking * fresnel / pgBsdfAbs(4.0f * wo.z * wi.z));
    }
    const float transmissionDenominator = pgTransmissionDenominator(wo, wi, wm, etap);
    if (transmissionDenominator > 0.0f) {
        const float jacobian = pgBsdfAbs(dot(wi, wm)) / transmissionDenominator;
        pdf = visible * jacobian * (1.0f - fresnel);
    }
    const float denominator = transmissionDenominator * wo.z * wi.z;
    if (denominator == 0.0f) return vec3(0.0f);
    const float value = terms.distribution * (1.0f - fresnel) * masking *
                        pgBsdfAbs(dot(wi, wm) * dot(wo, wm) / denominator) / (etap * etap);
    return p.specularTransmittance * value;
}

// u in [0,1)^2 samples the visible normal of wo's side, uComponent in [0,1) picks reflection
// (< F(wo . wm)) or refraction. False for wo.z == 0 and lost samples.
PG_FN bool pgRoughDielectricSample(PG_IN(BsdfParams) p, vec3 wo, float uComponent, vec2 u,
                                   PG_OUT(BsdfSample) s) {
    if (wo.z == 0.0f) return false;
    const MicrofacetRoughness roughness = pgBsdfRoughness(p);
    const vec3 wm = pgMicrofacetSampleVisibleNormal(wo, u, roughness);
    // The sampled normal must face wo's side (it does up to rounding).
    if (dot(wo, wm) * wo.z <= 0.0f) return false;
    const float fresnel = pgMicrofacetFresnel(p, wo, wm);
    if (uComponent < fresnel) {
        const vec3 reflected = pgReflectAboutNormal(wo, wm);
        if (!pgSameHemisphere(wo, reflected)) return false;
        const float reflectionPdf = pgRoughDielectricReflectionDensity(wo, wm, fresnel, roughness);
        if (!(reflectionPdf > 0.0f)) return false;
        s.wi = reflected;
        s.f = pgRoughDielectricReflectionValue(p, wo, reflected, wm, fresnel, roughness);
        s.pdf = reflectionPdf;
        s.flags = PG_BSDF_REFLECTION | PG_BSDF_GLOSSY;
        s.etaScale = 1.0f;
        return true;
    }
    vec3 wi;
    float etap;
    if (!pgRefractDirection(wo, wm, p.eta1, etap, wi)) return false;
    if (wi.z == 0.0f || pgSameHemisphere(wo, wi)) return false;
    const float pdf = pgRoughDielectricTransmissionDensity(wo, wi, wm, etap, fresnel, roughness);
    if (!(pdf > 0.0f)) return false;
    s.wi = wi;
    s.f = pgRoughDielectricTransmissionValue(p, wo, wi, wm, etap, fresnel, roughness);
    s.pdf = pdf;
    s.flags = PG_BSDF_TRANSMISSION | PG_BSDF_GLOSSY;
    s.etaScale = etap * etap;
    return true;
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_ROUGH_DIELECTRIC_H
