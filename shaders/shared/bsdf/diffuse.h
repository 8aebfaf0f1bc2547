// Lambertian diffuse reflection, f = reflectance / pi on the upper hemisphere, with
// cosine-weighted sampling. Common subset of C++ and GLSL; conventions of dispatch.h (local
// shading frame, f without cosine). Upper side only: the dispatch has mapped wo to wo.z > 0.
#ifndef PG_SHADERS_SHARED_BSDF_DIFFUSE_H
#define PG_SHADERS_SHARED_BSDF_DIFFUSE_H

#include "shaders/shared/bsdf/bsdf_math.h"
#include "shaders/shared/bsdf_params.h"

PG_SHARED_BEGIN

PG_FN vec3 pgDiffuseEval(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return vec3(0.0f);
    return p.reflectance * kPgInvPi;
}

PG_FN float pgDiffusePdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
    return pgCosineHemispherePdf(wi.z);
}

// pgDiffuseEval, and pgDiffusePdf into pdf.
PG_FN vec3 pgDiffuseEvalPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, PG_OUT(float) pdf) {
    pdf = pgDiffusePdf(p, wo, wi);
    return pgDiffuseEval(p, wo, wi);
}

// u in [0,1)^2. Returns false (s unspecified) for wo.z <= 0 or a sample on the horizon.
PG_FN bool pgDiffuseSample(PG_IN(BsdfParams) p, vec3 wo, vec2 u, PG_OUT(BsdfSample) s) {
    if (wo.z <= 0.0f) return false;
    const vec3 wi = pgSampleCosineHemisphere(u);
    const float pdf = pgCosineHemispherePdf(wi.z);
    if (!(pdf > 0.0f)) return false;  // sample on the horizon
    s.wi = wi;
    s.f = p.reflectance * kPgInvPi;
    s.pdf = pdf;
    s.flags = PG_BSDF_REFLECTION | PG_BSDF_DIFFUSE;
    s.etaScale = 1.0f;
    return true;
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_DIFFUSE_H
