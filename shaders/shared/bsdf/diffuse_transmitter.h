// Lambertian diffuse transmission (Mitsuba 0.6's `difftrans`): f = transmittance / pi for wi on
// the other side of the surface than wo, 0 on wo's side, with cosine-weighted sampling of the
// other hemisphere. It handles both sides itself (the dispatch does not mirror it). Common subset
// of C++ and GLSL; conventions of dispatch.h. The transmittance is BsdfParams::
// specularTransmittance (the material's transmission scale).
#ifndef PG_SHADERS_SHARED_BSDF_DIFFUSE_TRANSMITTER_H
#define PG_SHADERS_SHARED_BSDF_DIFFUSE_TRANSMITTER_H

#include "shaders/shared/bsdf/bsdf_math.h"
#include "shaders/shared/bsdf_params.h"

PG_SHARED_BEGIN

// True when wo and wi lie strictly on opposite sides of the surface.
PG_FN bool pgOppositeHemispheres(vec3 wo, vec3 wi) { return wo.z * wi.z < 0.0f; }

PG_FN vec3 pgDiffuseTransmitterEval(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    if (!pgOppositeHemispheres(wo, wi)) return vec3(0.0f);
    return p.specularTransmittance * kPgInvPi;
}

PG_FN float pgDiffuseTransmitterPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    if (!pgOppositeHemispheres(wo, wi)) return 0.0f;
    return pgCosineHemispherePdf(pgBsdfAbs(wi.z));
}

// pgDiffuseTransmitterEval, and pgDiffuseTransmitterPdf into pdf.
PG_FN vec3 pgDiffuseTransmitterEvalPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, PG_OUT(float) pdf) {
    pdf = pgDiffuseTransmitterPdf(p, wo, wi);
    return pgDiffuseTransmitterEval(p, wo, wi);
}

// u in [0,1)^2. Returns false (s unspecified) for wo on the horizon or a sample on it.
PG_FN bool pgDiffuseTransmitterSample(PG_IN(BsdfParams) p, vec3 wo, vec2 u, PG_OUT(BsdfSample) s) {
    if (wo.z == 0.0f) return false;
    vec3 wi = pgSampleCosineHemisphere(u);
    const float pdf = pgCosineHemispherePdf(wi.z);
    if (!(pdf > 0.0f)) return false;  // sample on the horizon
    if (wo.z > 0.0f) wi.z = -wi.z;    // the side opposite to wo
    s.wi = wi;
    s.f = p.specularTransmittance * kPgInvPi;
    s.pdf = pdf;
    s.flags = PG_BSDF_TRANSMISSION | PG_BSDF_DIFFUSE;
    s.etaScale = 1.0f;
    return true;
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_DIFFUSE_TRANSMITTER_H
