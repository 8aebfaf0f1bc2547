// Rough plastic (Mitsuba's `roughplastic`), in the common subset of C++ and GLSL; conventions of
// dispatch.h, upper side only. A rough dielectric coating (GGX or Beckmann, microfacet.h;
// eta = intIor / extIor) over a Lambertian base:
//   f = f_coating + f_base,
//   f_coating = specularReflectance D(wm) F(wo . wm) G(wo, wi, wm) / (4 cos_o cos_i),
//   f_base    = rho' / pi * t(cos_o) t(cos_i) / eta^2,  t = 1 - rho_s (coating transmittance),
//   rho' = rho / (1 - R_int) (linear) or rho / (1 - rho R_int) (nonlinear),
// with Mitsuba's separable G = G1(wo, wm) G1(wi, wm) (microfacet.h; Mitsuba 3's roughplastic), and
// rho_s and R_int from the distribution's rough-coating tables (rough_coating.h) at the
// isotropic alpha sqrt(alphaU alphaV) (the coating lobe itself keeps alphaU, alphaV). Sampling
// chooses the coating (visible-normal sampling) with Mitsuba's probability (1 - t_o) w_s / ((1 -
// t_o) w_s + t_o (1 - w_s)), w_s = mean(specular) / (mean(specular) + mean(diffuse)), else the base
// (cosine-weighted); both lobes are non-delta, so eval and pdf are the full mixtures.
#ifndef PG_SHADERS_SHARED_BSDF_ROUGH_PLASTIC_H
#define PG_SHADERS_SHARED_BSDF_ROUGH_PLASTIC_H

#include "shaders/shared/bsdf/bsdf_math.h"
#include "shaders/shared/bsdf/fresnel.h"
#include "shaders/shared/bsdf/microfacet.h"
#include "shaders/shared/bsdf/plastic.h"
#include "shaders/shared/bsdf/rough_coating.h"
#include "shaders/shared/bsdf_params.h"

PG_SHARED_BEGIN

PG_FN float pgRoughCoatingAlpha(MicrofacetRoughness roughness) {
    return sqrt(roughness.alphaX * roughness.alphaY);
}

// 1 - rho_s(cosTheta): the fraction of light from that direction the coating lets through.
PG_FN float pgRoughCoatingTransmittance(PG_IN(BsdfParams) p, float cosTheta,
                                        MicrofacetRoughness roughness) {
    return 1.0f - pgRoughCoatingReflectance(cosTheta, pgRoughCoatingAlpha(roughness), p.eta1,
                                            roughness.distribution);
}

// Probability of sampling the coating given its transmittance t_o for wo.
PG_FN float pgRoughPlasticCoatingProbability(PG_IN(BsdfParams) p, float transmittanceO) {
    const float weight = pgPlasticSpecularSamplingWeight(p);
    const float coating = (1.0f - transmittanceO) * weight;
    const float base = transmittanceO * (1.0f - weight);
    if (!(coating + base > 0.0f)) return transmittanceO > 0.0f ? 0.0f : 1.0f;
    return coating / (coating + base);
}

PG_FN vec3 pgRoughPlasticEval(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return vec3(0.0f);
    const MicrofacetRoughness roughness = pgBsdfRoughness(p);
    vec3 value = vec3(0.0f);
    const vec3 sum = wo + wi;
    const float lengthSquared = dot(sum, sum);
    if (lengthSquared > 0.0f) {
        const vec3 wm = sum / sqrt(lengthSquared);
        const float fresnel = pgFresnelDielectric(dot(wo, wm), p.eta1);
        value += p.specularReflectance *
                 (pgMicrofacetDistribution(wm, roughness) * fresnel *
                  pgMicrofacetMaskingShadowing(wo, wi, wm, roughness) / (4.0f * wo.z * wi.z));
    }
    const float internalReflectance = pgRoughCoatingInternalReflectance(
        pgRoughCoatingAlpha(roughness), p.eta1, roughness.distribution);
    const vec3 corrected = pgPlasticCorrectedAlbedo(p, internalReflectance);
    const float transmittance = pgRoughCoatingTransmittance(p, wo.z, roughness) *
                                pgRoughCoatingTransmittance(p, wi.z, roughness);
    value += corrected * (kPgInvPi * transmittance / pgSqr(p.eta1));
    return value;
}

PG_FN float pgRoughPlasticPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
    const MicrofacetRoughness roughness = pgBsdfRoughness(p);
    const float coating =
        pgRoughPlasticCoatingProbability(p, pgRoughCoatingTransmittance(p, wo.z, roughness));
    float coatingPdf = 0.0f;
    const vec3 sum = wo + wi;
    const float lengthSquared = dot(sum, sum);
    if (lengthSquared > 0.0f) {
        const vec3 wm = sum / sqrt(lengthSquared);
        const float cosineOm = dot(wo, wm);
        if (cosineOm > 0.0f)
            coatingPdf = pgMicrofacetVisibleNormalPdf(wo, wm, roughness) / (4.0f * cosineOm);
    }
    return coating * coatingPdf + (1.0f - coating) * pgCosineHemispherePdf(wi.z);
}

// pgRoughPlasticEval, and pgRoughPlasticPdf into pdf, with the half vector, D, the stretched
// lengths and the coating transmittance at wo computed once (the same arithmetic as the two).
PG_FN vec3 pgRoughPlasticEvalPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, PG_OUT(float) pdf) {
    pdf = 0.0f;
    if (wo.z <= 0.0f || wi.z <= 0.0f) return vec3(0.0f);
    const MicrofacetRoughness roughness = pgBsdfRoughness(p);
    const float transmittanceO = pgRoughCoatingTransmittance(p, wo.z, roughness);
    const float coating = pgRoughPlasticCoatingProbability(p, transmittanceO);
    vec3 value = vec3(0.0f);
    float coatingPdf = 0.0f;
    const vec3 sum = wo + wi;
    const float lengthSquared = dot(sum, sum);
    if (lengthSquared > 0.0f) {
        const vec3 wm = sum / sqrt(lengthSquared);
        const float cosineOm = dot(wo, wm);
        const MicrofacetTerms terms = pgMicrofacetTerms(wo, wi, wm, roughness);
        const float fresnel = pgFresnelDielectric(cosineOm, p.eta1);
        value += p.specularReflectance *
                 (terms.distribution * fresnel * terms.maskingShadowing / (4.0f * wo.z * wi.z));
        if (cosineOm > 0.0f) {
            coatingPdf =
                pgMicrofacetVisibleNormalPdfFromTerms(wo, wm, terms, roughness) / (4.0f * cosineOm);
        }
    }
    const float internalReflectance = pgRoughCoatingInternalReflectance(
        pgRoughCoatingAlpha(roughness), p.eta1, roughness.distribution);
    const vec3 corrected = pgPlasticCorrectedAlbedo(p, internalReflectance);
    const float transmittance = transmittanceO * pgRoughCoatingTransmittance(p, wi.z, roughness);
    value += corrected * (kPgInvPi * transmittance / pgSqr(p.eta1));
    pdf = coating * coatingPdf + (1.0f - coating) * pgCosineHemispherePdf(wi.z);
    return value;
}

// uComponent in [0,1) picks the coating or the base, u in [0,1)^2 samples the chosen lobe; f
// and pdf are the full mixture's at the sampled direction.
PG_FN bool pgRoughPlasticSample(PG_IN(BsdfParams) p, vec3 wo, float uComponent, vec2 u,
                                PG_OUT(BsdfSample) s) {
    if (wo.z <= 0.0f) return false;
    const MicrofacetRoughness roughness = pgBsdfRoughness(p);
    const float coating =
        pgRoughPlasticCoatingProbability(p, pgRoughCoatingTransmittance(p, wo.z, roughness));
    vec3 wi;
    if (uComponent < coating) {
        wi = pgReflectAboutNormal(wo, pgMicrofacetSampleVisibleNormal(wo, u, roughness));
    } else {
        wi = pgSampleCosineHemisphere(u);
    }
    if (wi.z <= 0.0f) return false;
    const float pdf = pgRoughPlasticPdf(p, wo, wi);
    if (!(pdf > 0.0f)) return false;
    s.wi = wi;
    s.f = pgRoughPlasticEval(p, wo, wi);
    s.pdf = pdf;
    s.flags = PG_BSDF_REFLECTION | (uComponent < coating ? PG_BSDF_GLOSSY : PG_BSDF_DIFFUSE);
    s.etaScale = 1.0f;
    return true;
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_ROUGH_PLASTIC_H
