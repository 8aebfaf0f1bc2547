// Small pure helpers of the shared BSDFs (shaders/shared/bsdf/), in the common subset of C++
// and GLSL (shaders/shared/common_subset.h): exact |x| and copysign, the channel mean, the
// microfacet orientation test, reflection and refraction in the local shading frame (z =
// shading normal), concentric disk and cosine-weighted hemisphere sampling.
#ifndef PG_SHADERS_SHARED_BSDF_BSDF_MATH_H
#define PG_SHADERS_SHARED_BSDF_BSDF_MATH_H

#include "shaders/shared/common_subset.h"

PG_SHARED_BEGIN

// |x| by clearing the sign bit, as C's fabs and GLSL's abs do. (glm::abs(-0.0f) is -0.0f, which
// turns a later division by it into -inf: the BSDFs use this one so that both languages and the
// former std::abs code agree bit for bit.)
PG_FN float pgBsdfAbs(float x) { return uintBitsToFloat(floatBitsToUint(x) & 0x7FFFFFFFu); }

// |x| with the sign bit of y (C's copysign; -0.0 counts as negative).
PG_FN float pgBsdfCopySign(float x, float y) {
    return uintBitsToFloat((floatBitsToUint(x) & 0x7FFFFFFFu) | (floatBitsToUint(y) & 0x80000000u));
}

// Arithmetic mean of the three channels (Mitsuba's `mean` for sampling weights).
PG_FN float pgChannelMean(vec3 c) { return (c.x + c.y + c.z) * (1.0f / 3.0f); }

// True when a and b lie strictly on the same side of the shading surface.
PG_FN bool pgSameHemisphere(vec3 a, vec3 b) { return a.z * b.z > 0.0f; }

// Whether w, seen from its side of the shading surface, faces the front of the microfacet with
// normal wm: (w . wm) w.z > 0. Mitsuba's smith_g1 is 0 otherwise ("can't see the back of the
// microfacet from the front and vice versa"); false for w.z == 0.
PG_FN bool pgSeesMicrofacetFront(vec3 w, vec3 wm) { return dot(w, wm) * w.z > 0.0f; }

// Mirror reflection of w about the shading normal (0, 0, 1).
PG_FN vec3 pgReflectAboutShadingNormal(vec3 w) { return vec3(-w.x, -w.y, w.z); }

// Mirror reflection of wo about the unit normal wm: 2 (wo . wm) wm - wo.
PG_FN vec3 pgReflectAboutNormal(vec3 wo, vec3 wm) { return 2.0f * dot(wo, wm) * wm - wo; }

// Refraction of wo (pointing away from the surface) through an interface with unit normal n
// and relative IOR eta = eta_below / eta_above, "above" being the side n points to; wo may lie
// on either side of n. On success writes the refracted direction (unit length, pointing away
// on the other side) to wi and the relative IOR actually crossed, etap = eta_wi_side /
// eta_wo_side, to etap, and returns true. Returns false (outputs unspecified) on total
// internal reflection.
PG_FN bool pgRefractDirection(vec3 wo, vec3 n, float eta, PG_OUT(float) etap, PG_OUT(vec3) wi) {
    float cosThetaI = dot(n, wo);
    if (cosThetaI < 0.0f) {
        eta = 1.0f / eta;
        cosThetaI = -cosThetaI;
        n = -n;
    }
    const float sin2ThetaI = max(0.0f, 1.0f - cosThetaI * cosThetaI);
    const float sin2ThetaT = sin2ThetaI / (eta * eta);
    if (sin2ThetaT >= 1.0f) return false;
    const float cosThetaT = pgSafeSqrt(1.0f - sin2ThetaT);
    wi = -wo / eta + (cosThetaI / eta - cosThetaT) * n;
    etap = eta;
    return true;
}

// Shirley-Chiu concentric map of u in [0,1)^2 onto the unit disk.
PG_FN vec2 pgSampleUniformDiskConcentric(vec2 u) {
    const vec2 offset = 2.0f * u - vec2(1.0f);
    if (offset.x == 0.0f && offset.y == 0.0f) return vec2(0.0f);
    float r;
    float theta;
    if (pgBsdfAbs(offset.x) > pgBsdfAbs(offset.y)) {
        r = offset.x;
        theta = (kPgPi / 4.0f) * (offset.y / offset.x);
    } else {
        r = offset.y;
        theta = (kPgPi / 2.0f) - (kPgPi / 4.0f) * (offset.x / offset.y);
    }
    return r * vec2(cos(theta), sin(theta));
}

// Cosine-weighted direction on the upper hemisphere (Malley's method); pdf = z / pi.
PG_FN vec3 pgSampleCosineHemisphere(vec2 u) {
    const vec2 d = pgSampleUniformDiskConcentric(u);
    const float z = pgSafeSqrt(1.0f - d.x * d.x - d.y * d.y);
    return vec3(d.x, d.y, z);
}

// Solid-angle pdf of pgSampleCosineHemisphere for a direction with cos(theta) = cosTheta.
PG_FN float pgCosineHemispherePdf(float cosTheta) { return max(cosTheta, 0.0f) * kPgInvPi; }

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_BSDF_MATH_H
