// Fresnel reflectance of dielectric and conductor interfaces (unpolarized light) and the derived
// quantities of the layered and thin-slab materials, in the common subset of C++ and GLSL.
// Pure functions; complex numbers are vec2 (x: real part, y: imaginary part).
#ifndef PG_SHADERS_SHARED_BSDF_FRESNEL_H
#define PG_SHADERS_SHARED_BSDF_FRESNEL_H

#include "shaders/shared/bsdf/bsdf_math.h"

PG_SHARED_BEGIN

// Reflectance of a dielectric interface.
//  cosThetaI: cosine between the incident direction and the normal; negative means the
//             direction is below the interface (inside), which swaps the media.
//  eta:       relative IOR eta_inside / eta_outside (> 0), "inside" being the side the normal
//             points away from.
// Returns R in [0, 1]; 1 under total internal reflection (and at grazing incidence).
PG_FN float pgFresnelDielectric(float cosThetaI, float eta) {
    cosThetaI = clamp(cosThetaI, -1.0f, 1.0f);
    if (cosThetaI < 0.0f) {
        eta = 1.0f / eta;
        cosThetaI = -cosThetaI;
    }
    // Snell: sin^2(theta_t) = sin^2(theta_i) / eta^2.
    const float sin2ThetaI = 1.0f - cosThetaI * cosThetaI;
    const float sin2ThetaT = sin2ThetaI / (eta * eta);
    if (sin2ThetaT >= 1.0f) return 1.0f;  // total internal reflection
    const float cosThetaT = pgSafeSqrt(1.0f - sin2ThetaT);
    const float rParallel = (eta * cosThetaI - cosThetaT) / (eta * cosThetaI + cosThetaT);
    const float rPerpendicular = (cosThetaI - eta * cosThetaT) / (cosThetaI + eta * cosThetaT);
    return 0.5f * (rParallel * rParallel + rPerpendicular * rPerpendicular);
}

// Minimal complex arithmetic on vec2.
PG_FN vec2 pgComplexAdd(vec2 a, vec2 b) { return vec2(a.x + b.x, a.y + b.y); }
PG_FN vec2 pgComplexSub(vec2 a, vec2 b) { return vec2(a.x - b.x, a.y - b.y); }
PG_FN vec2 pgComplexMul(vec2 a, vec2 b) {
    return vec2(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x);
}
PG_FN vec2 pgComplexScale(vec2 a, float s) { return vec2(a.x * s, a.y * s); }
PG_FN float pgComplexNorm(vec2 a) { return a.x * a.x + a.y * a.y; }  // |a|^2
PG_FN vec2 pgComplexDiv(vec2 a, vec2 b) {
    const float scale = 1.0f / pgComplexNorm(b);
    return vec2((a.x * b.x + a.y * b.y) * scale, (a.y * b.x - a.x * b.y) * scale);
}
// Principal square root, computed without cancellation (pbrt-v4's formulation).
PG_FN vec2 pgComplexSqrt(vec2 z) {
    const float n = sqrt(pgComplexNorm(z));
    if (n == 0.0f) return vec2(0.0f, 0.0f);
    const float t1 = sqrt(0.5f * (n + pgBsdfAbs(z.x)));
    const float t2 = 0.5f * z.y / t1;
    if (z.x >= 0.0f) return vec2(t1, t2);
    return vec2(pgBsdfAbs(t2), pgBsdfCopySign(t1, z.y));
}

// Reflectance of a conductor with complex relative IOR eta + i k, for one wavelength.
//  cosThetaI: cosine of the incident direction to the normal, clamped to [0, 1].
//  eta, k:    real and imaginary parts of the conductor's IOR relative to the exterior.
// Returns R in [0, 1]. A purely imaginary IOR (eta = 0, k > 0) reflects everything.
PG_FN float pgFresnelConductor(float cosThetaI, float eta, float k) {
    cosThetaI = clamp(cosThetaI, 0.0f, 1.0f);
    // Grazing incidence reflects everything (the limit of every interface; the formulas below
    // are 0/0 there for eta = 1, k = 0).
    if (!(cosThetaI > 0.0f)) return 1.0f;
    const vec2 etaComplex = vec2(eta, k);
    const float etaNorm = pgComplexNorm(etaComplex);
    // |eta| -> 0 is the limit of a perfect reflector; avoid dividing by zero.
    if (!(etaNorm > 1e-20f)) return 1.0f;
    const float sin2ThetaI = 1.0f - cosThetaI * cosThetaI;
    // Complex Snell's law: sin^2(theta_t) = sin^2(theta_i) / eta^2, cos = sqrt(1 - sin^2).
    const vec2 sin2ThetaT =
        pgComplexDiv(vec2(sin2ThetaI, 0.0f), pgComplexMul(etaComplex, etaComplex));
    const vec2 cosThetaT = pgComplexSqrt(pgComplexSub(vec2(1.0f, 0.0f), sin2ThetaT));
    const vec2 etaCosI = pgComplexScale(etaComplex, cosThetaI);
    const vec2 cosI = vec2(cosThetaI, 0.0f);
    const vec2 etaCosT = pgComplexMul(etaComplex, cosThetaT);
    const vec2 rParallel =
        pgComplexDiv(pgComplexSub(etaCosI, cosThetaT), pgComplexAdd(etaCosI, cosThetaT));
    const vec2 rPerpendicular =
        pgComplexDiv(pgComplexSub(cosI, etaCosT), pgComplexAdd(cosI, etaCosT));
    const float reflectance = 0.5f * (pgComplexNorm(rParallel) + pgComplexNorm(rPerpendicular));
    return clamp(reflectance, 0.0f, 1.0f);
}

// pgFresnelConductor per RGB channel.
PG_FN vec3 pgFresnelConductorRgb(float cosThetaI, vec3 eta, vec3 k) {
    return vec3(pgFresnelConductor(cosThetaI, eta.x, k.x), pgFresnelConductor(cosThetaI, eta.y, k.y),
                pgFresnelConductor(cosThetaI, eta.z, k.z));
}

// d'Eon and Irving's 2011 polynomial fit (in 1/eta) of the diffuse reflectance for eta >= 1.
PG_FN float pgFresnelDiffuseReflectanceFit(float eta) {
    const float inv = 1.0f / eta;
    const float inv2 = inv * inv;
    const float inv3 = inv2 * inv;
    const float inv4 = inv3 * inv;
    const float inv5 = inv4 * inv;
    return 0.919317f - 3.4793f * inv + 6.75335f * inv2 - 7.80989f * inv3 + 4.98554f * inv4 -
           1.36881f * inv5;
}

// Hemispherical average of the dielectric reflectance for diffuse (cosine-weighted)
// illumination: 2 * integral_0^1 pgFresnelDielectric(mu, eta) mu dmu.
//  eta: relative IOR of the far side over the near side (> 0). eta > 1: light arriving from
//       the less dense side (Mitsuba's fdr_ext for eta = intIor / extIor); eta < 1: from the
//       denser side, total internal reflection included (fdr_int for eta = extIor / intIor).
// eta >= 1 uses the fit above (rel. error ~0.1% for 1 <= eta <= 10); eta < 1 is derived from it
// exactly through the interface reciprocity relation 1 - Fdr(1/eta) = (1 - Fdr(eta)) / eta^2
// (so the two sides always balance energy). Returns 1 for eta <= 0 or NaN.
PG_FN float pgFresnelDiffuseReflectance(float eta) {
    if (!(eta > 0.0f)) return 1.0f;
    // Light from the denser side: 1 / eta >= 1 (also after rounding), so the fit applies.
    if (eta < 1.0f) return 1.0f - eta * eta * (1.0f - pgFresnelDiffuseReflectanceFit(1.0f / eta));
    return pgFresnelDiffuseReflectanceFit(eta);
}

// Total reflectance of a thin non-absorbing slab whose two faces each reflect R: the sum of all
// inter-reflections, R + T^2 R / (1 - R^2) with T = 1 - R, i.e. 2R / (1 + R) (Mitsuba's
// thindielectric). The slab transmits the rest, 1 - result.
PG_FN float pgThinSlabReflectance(float singleInterfaceReflectance) {
    const float r = clamp(singleInterfaceReflectance, 0.0f, 1.0f);
    // R + (1-R)^2 R / (1 - R^2) simplifies to 2R / (1 + R), which is finite at R = 1.
    return 2.0f * r / (1.0f + r);
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_FRESNEL_H
