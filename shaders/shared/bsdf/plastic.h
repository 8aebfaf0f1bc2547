// Smooth plastic (Mitsuba's `plastic`), in the common subset of C++ and GLSL; conventions of
// dispatch.h, upper side only. A smooth dielectric coating (eta = intIor / extIor) over a
// Lambertian base. The coating reflects the Fresnel fraction F(cos_o) as a mirror (delta,
// scaled by specularReflectance). The base is seen through the coating:
//   f_diffuse = rho' / pi * (1 - F(cos_o)) (1 - F(cos_i)) / eta^2,
//   rho' = rho / (1 - Fdr_int)        (linear)      or  rho / (1 - rho Fdr_int)  (nonlinear),
// where Fdr_int = pgFresnelDiffuseReflectance(1 / eta) is the fraction of diffusely scattered
// light that the coating reflects back inside; the 1 / eta^2 is the radiance compression into
// and out of the coating. Sampling picks the coating with Mitsuba's probability
// (pgPlasticSpecularProbability), else the base with cosine-weighted sampling. Eval and pdf
// cover the diffuse part only.
#ifndef PG_SHADERS_SHARED_BSDF_PLASTIC_H
#define PG_SHADERS_SHARED_BSDF_PLASTIC_H

#include "shaders/shared/bsdf/bsdf_math.h"
#include "shaders/shared/bsdf/fresnel.h"
#include "shaders/shared/bsdf_params.h"

PG_SHARED_BEGIN

// Mitsuba's specular sampling weight w_s = mean(specular) / (mean(specular) + mean(diffuse))
// (negative means count as 0; 0.5 when both are 0). Shared with the rough plastic.
PG_FN float pgPlasticSpecularSamplingWeight(PG_IN(BsdfParams) p) {
    const float specularMean = max(pgChannelMean(p.specularReflectance), 0.0f);
    const float diffuseMean = max(pgChannelMean(p.reflectance), 0.0f);
    const float total = specularMean + diffuseMean;
    return total > 0.0f ? specularMean / total : 0.5f;
}

// Probability with which pgPlasticSample picks the specular coating for cos(theta_o) =
// cosThetaO (Mitsuba: F w_s / (F w_s + (1 - F) (1 - w_s)), F = F(cos_o)).
PG_FN float pgPlasticSpecularProbability(PG_IN(BsdfParams) p, float cosThetaO) {
    const float weight = pgPlasticSpecularSamplingWeight(p);
    const float fresnel = pgFresnelDielectric(cosThetaO, p.eta1);
    const float specular = fresnel * weight;
    const float diffuse = (1.0f - fresnel) * (1.0f - weight);
    const float total = specular + diffuse;
    if (!(total > 0.0f)) return fresnel >= 1.0f ? 1.0f : 0.0f;
    return specular / total;
}

// rho' of the base: rho / (1 - R_int) (linear) or rho / (1 - rho R_int) (nonlinear), the
// denominator kept >= 1e-6. Shared with the rough plastic.
PG_FN vec3 pgPlasticCorrectedAlbedo(PG_IN(BsdfParams) p, float internalReflectance) {
    const vec3 rho = p.reflectance;
    const vec3 denominator =
        p.nonlinear ? vec3(1.0f) - rho * internalReflectance : vec3(1.0f - internalReflectance);
    return rho / max(denominator, vec3(1e-6f));
}

PG_FN vec3 pgPlasticEval(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return vec3(0.0f);
    const float eta = p.eta1;
    const float fresnelO = pgFresnelDielectric(wo.z, eta);
    const float fresnelI = pgFresnelDielectric(wi.z, eta);
    const float internalReflectance = pgFresnelDiffuseReflectance(1.0f / eta);
    const vec3 corrected = pgPlasticCorrectedAlbedo(p, internalReflectance);
    return corrected * (kPgInvPi * (1.0f - fresnelO) * (1.0f - fresnelI) / (eta * eta));
}

PG_FN float pgPlasticPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
    return (1.0f - pgPlasticSpecularProbability(p, wo.z)) * pgCosineHemispherePdf(wi.z);
}

// pgPlasticEval, and pgPlasticPdf into pdf (nothing microfacet to share).
PG_FN vec3 pgPlasticEvalPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, PG_OUT(float) pdf) {
    pdf = pgPlasticPdf(p, wo, wi);
    return pgPlasticEval(p, wo, wi);
}

// uComponent in [0,1) picks the coating (< pgPlasticSpecularProbability) or the base; u in
// [0,1)^2 samples the base.
PG_FN bool pgPlasticSample(PG_IN(BsdfParams) p, vec3 wo, float uComponent, vec2 u,
                           PG_OUT(BsdfSample) s) {
    if (wo.z <= 0.0f) return false;
    const float specularProbability = pgPlasticSpecularProbability(p, wo.z);
    s.etaScale = 1.0f;
    if (uComponent < specularProbability) {
        const vec3 reflected = pgReflectAboutShadingNormal(wo);
        const float fresnel = pgFresnelDielectric(wo.z, p.eta1);
        s.wi = reflected;
        s.f = p.specularReflectance * (fresnel / reflected.z);
        s.pdf = specularProbability;
        s.flags = PG_BSDF_REFLECTION | PG_BSDF_SPECULAR;
        return true;
    }
    const vec3 wi = pgSampleCosineHemisphere(u);
    const float pdf = pgPlasticPdf(p, wo, wi);
    if (!(pdf > 0.0f)) return false;
    s.wi = wi;
    s.f = pgPlasticEval(p, wo, wi);
    s.pdf = pdf;
    s.flags = PG_BSDF_REFLECTION | PG_BSDF_DIFFUSE;
    return true;
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_PLASTIC_H
