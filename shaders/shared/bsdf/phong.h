// Mitsuba 0.6's `phong`: the modified Phong BRDF (Lafortune and Willems 1994, "Using the
// Modified Phong Reflectance Model for Physically Based Rendering"), in the common subset of C++
// and GLSL; conventions of dispatch.h, upper side only.
//   f = rho_d / pi + rho_s (n + 2) / (2 pi) cos^n(alpha),  alpha the angle between wi and wo
//   mirrored about the normal (cos alpha clamped at 0), n = BsdfParams::exponent.
// Sampling picks the specular lobe with probability mean(rho_s) / (mean(rho_s) + mean(rho_d))
// (Mitsuba's weight) and samples cos^n around the mirror direction (pdf (n + 1) / (2 pi)
// cos^n(alpha), the part below the surface lost), else the cosine-weighted hemisphere; eval and
// pdf are the full mixtures.
#ifndef PG_SHADERS_SHARED_BSDF_PHONG_H
#define PG_SHADERS_SHARED_BSDF_PHONG_H

#include "shaders/shared/bsdf/bsdf_math.h"
#include "shaders/shared/bsdf_params.h"
#include "shaders/shared/shading_frame.h"

PG_SHARED_BEGIN

// Probability of sampling the glossy lobe (also Ward's): mean(rho_s) / (mean(rho_s) +
// mean(rho_d)), 1 when both are black.
PG_FN float pgGlossySamplingWeight(PG_IN(BsdfParams) p) {
    const float specular = max(pgChannelMean(p.specularReflectance), 0.0f);
    const float diffuse = max(pgChannelMean(p.reflectance), 0.0f);
    if (!(specular + diffuse > 0.0f)) return 1.0f;
    return specular / (specular + diffuse);
}

// 1 - cos(alpha), alpha between wi and wo mirrored about the normal, as |r - wi|^2 / 2 (unit
// vectors): relative to itself exact near the mirror direction, where cos(alpha) from a dot
// product would round to ulps of 1 and cos^n multiply that by n. Symmetric in wo and wi.
PG_FN float pgPhongOneMinusCosine(vec3 wo, vec3 wi) {
    const vec3 difference = pgReflectAboutShadingNormal(wo) - wi;
    return 0.5f * dot(difference, difference);
}

// Writes a reflection sampled from the glossy (or the diffuse) lobe of a glossy + diffuse BRDF
// (also Ward's), with the mixture's f and pdf at wi. False when the pdf is not > 0.
PG_FN bool pgStoreGlossyDiffuseSample(vec3 wi, vec3 f, float pdf, bool glossy,
                                      PG_OUT(BsdfSample) s) {
    if (!(pdf > 0.0f)) return false;
    s.wi = wi;
    s.f = f;
    s.pdf = pdf;
    s.flags = PG_BSDF_REFLECTION | (glossy ? PG_BSDF_GLOSSY : PG_BSDF_DIFFUSE);
    s.etaScale = 1.0f;
    return true;
}

PG_FN float pgPhongExponent(PG_IN(BsdfParams) p) { return max(p.exponent, 0.0f); }

// cos^n(alpha) from 1 - cos(alpha) in [0, 1) as exp(n log1p(-(1 - cos))): large exponents do
// not multiply the rounding of a log near 1 (pow's relative error grows with n; at n = 5000
// lavapipe's pow was 5e-4 off). 0 for alpha >= 90 degrees.
PG_FN float pgPhongPower(float oneMinusCosine, float n) {
    if (!(oneMinusCosine < 1.0f)) return 0.0f;
    return exp(n * pgLog1p(-oneMinusCosine));
}

PG_FN vec3 pgPhongEval(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return vec3(0.0f);
    const float n = pgPhongExponent(p);
    const float lobe =
        (n + 2.0f) * (0.5f * kPgInvPi) * pgPhongPower(pgPhongOneMinusCosine(wo, wi), n);
    return p.reflectance * kPgInvPi + p.specularReflectance * lobe;
}

PG_FN float pgPhongPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
    const float n = pgPhongExponent(p);
    const float lobe =
        (n + 1.0f) * (0.5f * kPgInvPi) * pgPhongPower(pgPhongOneMinusCosine(wo, wi), n);
    const float weight = pgGlossySamplingWeight(p);
    return weight * lobe + (1.0f - weight) * pgCosineHemispherePdf(wi.z);
}

// pgPhongEval, and pgPhongPdf into pdf.
PG_FN vec3 pgPhongEvalPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, PG_OUT(float) pdf) {
    pdf = pgPhongPdf(p, wo, wi);
    return pgPhongEval(p, wo, wi);
}

// uComponent in [0,1) picks the lobe, u in [0,1)^2 samples it.
PG_FN bool pgPhongSample(PG_IN(BsdfParams) p, vec3 wo, float uComponent, vec2 u, PG_OUT(BsdfSample) s) {
    if (wo.z <= 0.0f) return false;
    const bool glossy = uComponent < pgGlossySamplingWeight(p);
    vec3 wi;
    if (glossy) {
        // cos(alpha) = u^(1 / (n + 1)) around the mirror direction, through its distance from 1
        // (1 - cos(alpha) = -expm1(log(u) / (n + 1)), exact where the lobe is narrow).
        const float oneMinusCosine = -pgExpm1(log(u.x) / (pgPhongExponent(p) + 1.0f));
        const float cosine = 1.0f - oneMinusCosine;
        const float sine = pgSafeSqrt(oneMinusCosine * (2.0f - oneMinusCosine));
        const float phi = 2.0f * kPgPi * u.y;
        const ShadingFrame lobe = pgShadingFrameFromNormal(pgReflectAboutShadingNormal(wo));
        wi = pgShadingFrameToWorld(lobe, vec3(sine * cos(phi), sine * sin(phi), cosine));
    } else {
        wi = pgSampleCosineHemisphere(u);
    }
    if (wi.z <= 0.0f) return false;  // the part of the lobe below the surface
    float pdf;
    const vec3 f = pgPhongEvalPdf(p, wo, wi, pdf);
    return pgStoreGlossyDiffuseSample(wi, f, pdf, glossy, s);
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_PHONG_H
