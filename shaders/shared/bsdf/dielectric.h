// Smooth interfaces, in the common subset of C++ and GLSL; conventions of dispatch.h. Delta
// only; both sides (wo.z > 0 outside, wo.z < 0 inside).
//  - Smooth dielectric (eta = intIor / extIor): the component is chosen with the Fresnel
//    probabilities R and T = 1 - R; the weights are scaled by specularReflectance and
//    specularTransmittance. Refraction of radiance carries 1/etap^2 (etap = IOR on wi's side /
//    IOR on wo's side) and reports etaScale = etap^2, so that throughput * etaScale undoes the
//    scaling for Russian roulette (pbrt-v4).
//  - Thin dielectric slab (Mitsuba's thindielectric): both faces reflect with the Fresnel term
//    of eta, all inter-reflections summed into R' = 2R / (1 + R); the rest passes straight
//    through (wi = -wo, no refraction, no radiance scaling). Chosen with R' and 1 - R'.
#ifndef PG_SHADERS_SHARED_BSDF_DIELECTRIC_H
#define PG_SHADERS_SHARED_BSDF_DIELECTRIC_H

#include "shaders/shared/bsdf/bsdf_math.h"
#include "shaders/shared/bsdf/fresnel.h"
#include "shaders/shared/bsdf_params.h"

PG_SHARED_BEGIN

// uComponent in [0,1) picks reflection (< R) or refraction. False for wo.z == 0 and when the
// refraction degenerates.
PG_FN bool pgDielectricSample(PG_IN(BsdfParams) p, vec3 wo, float uComponent, PG_OUT(BsdfSample) s) {
    if (wo.z == 0.0f) return false;  // grazing: both lobes degenerate
    const float reflectance = pgFresnelDielectric(wo.z, p.eta1);
    const float transmittance = 1.0f - reflectance;
    if (uComponent < reflectance) {
        const vec3 reflected = pgReflectAboutShadingNormal(wo);
        s.wi = reflected;
        s.f = p.specularReflectance * (reflectance / pgBsdfAbs(reflected.z));
        s.pdf = reflectance;
        s.flags = PG_BSDF_REFLECTION | PG_BSDF_SPECULAR;
        s.etaScale = 1.0f;
        return true;
    }
    vec3 wi;
    float etap;
    if (!pgRefractDirection(wo, vec3(0.0f, 0.0f, 1.0f), p.eta1, etap, wi)) return false;
    if (wi.z == 0.0f || pgSameHemisphere(wo, wi)) return false;
    s.wi = wi;
    s.f = p.specularTransmittance * (transmittance / (pgBsdfAbs(wi.z) * etap * etap));
    s.pdf = transmittance;
    s.flags = PG_BSDF_TRANSMISSION | PG_BSDF_SPECULAR;
    s.etaScale = etap * etap;
    return true;
}

// uComponent in [0,1) picks reflection (< R') or straight transmission. False for wo.z == 0.
PG_FN bool pgThinDielectricSample(PG_IN(BsdfParams) p, vec3 wo, float uComponent,
                                  PG_OUT(BsdfSample) s) {
    if (wo.z == 0.0f) return false;
    const float reflectance = pgThinSlabReflectance(pgFresnelDielectric(pgBsdfAbs(wo.z), p.eta1));
    const float transmittance = 1.0f - reflectance;
    const float absCosine = pgBsdfAbs(wo.z);
    s.etaScale = 1.0f;
    if (uComponent < reflectance) {
        s.wi = pgReflectAboutShadingNormal(wo);
        s.f = p.specularReflectance * (reflectance / absCosine);
        s.pdf = reflectance;
        s.flags = PG_BSDF_REFLECTION | PG_BSDF_SPECULAR;
        return true;
    }
    s.wi = -wo;
    s.f = p.specularTransmittance * (transmittance / absCosine);
    s.pdf = transmittance;
    s.flags = PG_BSDF_TRANSMISSION | PG_BSDF_SPECULAR;
    return true;
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_DIELECTRIC_H
