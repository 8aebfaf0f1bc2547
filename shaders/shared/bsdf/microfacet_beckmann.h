// The Beckmann microfacet distribution in the local shading frame, anisotropic with roughness
// alphaX along x and alphaY along y (Mitsuba's default for roughconductor, roughdielectric and
// roughplastic), in the common subset of C++ and GLSL. Walter et al. 2007, "Microfacet Models
// for Refraction through Rough Surfaces", Eq. 25-27, and for the visible normals Heitz and
// d'Eon 2014, "Importance Sampling Microfacet-Based BSDFs using the Distribution of Visible
// Normals" (their slope inversion, with pbrt-v3's starting fit).
//
//   D(wm) = exp(-((x/ax)^2 + (y/ay)^2) / z^2) / (pi ax ay z^4)
//   Lambda(w) = (erf(a) - 1) / 2 + exp(-a^2) / (2 a sqrt(pi)),  a = |z| / s,
//   s = sqrt((ax x)^2 + (ay y)^2)  (s / |z| is the projected roughness times tan(theta)).
// The masking is kept as the length L(w) = |z| Lambda(w) = s exp(-a^2) / (2 sqrt(pi))
// - |z| erfc(a) / 2 >= 0, finite at grazing angles (L -> s / (2 sqrt(pi)) as z -> 0), so that
//   G1(w) = |z| / (|z| + L(w)),   D_w(wm) = max(0, w . wm) D(wm) / (|z| + L(w)),
//   G2(wo, wi) = 1 / (1 + Lambda_o + Lambda_i) = |zo zi| / (|zo zi| + L_o |zi| + L_i |zo|),
// the height-correlated form the GGX code uses too (microfacet_ggx.h; Mitsuba multiplies the two
// G1 instead, which differs at grazing angles). The sampler inverts the exact visible-slope CDF
// (erf, shaders/shared/special_functions.h) by safeguarded Newton steps, and the density is the
// same function, so the two agree to float precision. Every function is pure and finite for
// unit directions, including z == 0.
#ifndef PG_SHADERS_SHARED_BSDF_MICROFACET_BECKMANN_H
#define PG_SHADERS_SHARED_BSDF_MICROFACET_BECKMANN_H

#include "shaders/shared/bsdf/bsdf_math.h"
#include "shaders/shared/bsdf/microfacet_roughness.h"
#include "shaders/shared/special_functions.h"

#define PG_INV_SQRT_PI 0.56418958354775628695f

PG_SHARED_BEGIN

// Normal distribution D(wm) for a unit microfacet normal wm; 0 for wm.z <= 0 and where the
// exponential underflows.
PG_FN float pgBeckmannDistribution(vec3 wm, MicrofacetRoughness roughness) {
    if (wm.z <= 0.0f) return 0.0f;
    const float ax = roughness.alphaX;
    const float ay = roughness.alphaY;
    const float cosine2 = wm.z * wm.z;
    const float exponent = -(pgSqr(wm.x / ax) + pgSqr(wm.y / ay)) / cosine2;
    if (!(exponent > -87.0f)) return 0.0f;  // exp below the smallest normal float (also z -> 0)
    return exp(exponent) / (kPgPi * ax * ay * cosine2 * cosine2);
}

// L(w) = |w.z| Lambda(w) >= 0 (uses |w.z|): the masking length of the header comment.
PG_FN float pgBeckmannMaskingLength(vec3 w, MicrofacetRoughness roughness) {
    const float s = sqrt(pgSqr(roughness.alphaX * w.x) + pgSqr(roughness.alphaY * w.y));
    if (!(s > 0.0f)) return 0.0f;  // normal incidence: no masking
    const float absZ = pgBsdfAbs(w.z);
    const float a = absZ / s;
    const float length = s * exp(-a * a) * (0.5f * PG_INV_SQRT_PI) - 0.5f * absZ * pgErfc(a);
    return max(length, 0.0f);
}

// Smith Lambda(w); a large finite value (1e30) for w.z == 0.
PG_FN float pgBeckmannLambda(vec3 w, MicrofacetRoughness roughness) {
    const float absZ = pgBsdfAbs(w.z);
    if (absZ == 0.0f) return 1e30f;
    return pgBeckmannMaskingLength(w, roughness) / absZ;
}

// Smith masking G1(w) = 1 / (1 + Lambda(w)) in [0, 1]; 0 at w.z == 0.
PG_FN float pgBeckmannMasking(vec3 w, MicrofacetRoughness roughness) {
    const float absZ = pgBsdfAbs(w.z);
    const float denominator = absZ + pgBeckmannMaskingLength(w, roughness);
    if (!(denominator > 0.0f)) return 0.0f;
    return absZ / denominator;
}

// G2 from the masking lengths of wo and wi; 0 when either direction is grazing.
PG_FN float pgBeckmannMaskingShadowingFromLengths(vec3 wo, vec3 wi, float lengthO, float lengthI) {
    const float absZo = pgBsdfAbs(wo.z);
    const float absZi = pgBsdfAbs(wi.z);
    const float product = absZo * absZi;
    const float denominator = product + lengthO * absZi + lengthI * absZo;
    if (!(denominator > 0.0f)) return 0.0f;
    return min(1.0f, product / denominator);
}

// Height-correlated G2(wo, wi) = 1 / (1 + Lambda(wo) + Lambda(wi)) in [0, 1]; symmetric.
PG_FN float pgBeckmannMaskingShadowing(vec3 wo, vec3 wi, MicrofacetRoughness roughness) {
    return pgBeckmannMaskingShadowingFromLengths(wo, wi, pgBeckmannMaskingLength(wo, roughness),
                                                 pgBeckmannMaskingLength(wi, roughness));
}

// Slopes (x, y) of a normal visible from a direction at cos(theta) = cosTheta with azimuth 0,
// for unit roughness: x by Newton on the visible-slope CDF in b = erf(x) (bracketed, bisection
// when a step leaves the bracket; Heitz and d'Eon 2014, Sec. 4.2; at most 10 evaluations,
// typically 3-4), y = erf^-1(2 u.y - 1) (the
// y slope is independent of the view direction in this frame).
PG_FN vec2 pgBeckmannSampleUnitSlopes(float cosTheta, vec2 u) {
    if (cosTheta > 0.9999f) {
        // Normal incidence: the visible slopes are the slopes, a radially symmetric Gaussian.
        const float radius = sqrt(-log(1.0f - u.x));
        const float phi = 2.0f * kPgPi * u.y;
        return vec2(radius * cos(phi), radius * sin(phi));
    }
    const float cosine = max(cosTheta, 1e-6f);
    const float sine = pgSafeSqrt(1.0f - cosine * cosine);
    const float tanTheta = sine / cosine;
    const float cotTheta = cosine / sine;
    // CDF(b) = normalization (1 + b + tan / sqrt(pi) exp(-erfinv(b)^2)) over b in [-1, erf(cot)].
    float lower = -1.0f;
    float upper = pgErf(cotTheta);
    const float target = max(u.x, 1e-6f);
    const float theta = acos(cosine);
    const float fit = 1.0f + theta * (-0.876f + theta * (0.4265f - 0.0594f * theta));
    float b = upper - (1.0f + upper) * pow(1.0f - target, fit);
    const float normalization =
        1.0f / (1.0f + upper + PG_INV_SQRT_PI * tanTheta * exp(-cotTheta * cotTheta));
    for (int iteration = 0; iteration < 10; ++iteration) {
        if (!(b >= lower && b <= upper)) b = 0.5f * (lower + upper);
        const float slope = pgErfInv(b);
        const float value =
            normalization * (1.0f + b + PG_INV_SQRT_PI * tanTheta * exp(-slope * slope)) - target;
        if (value > 0.0f) {
            upper = b;
        } else {
            lower = b;
        }
        const float derivative = normalization * (1.0f - slope * tanTheta);
        b -= value / derivative;
        // One step past |value| < 1e-6 (Newton converges quadratically): the root to float
        // precision, so that backends whose exp/log differ in the last bits agree.
        if (abs(value) < 1e-6f) break;
    }
    return vec2(pgErfInv(b), pgErfInv(2.0f * max(u.y, 1e-6f) - 1.0f));
}

// Samples a microfacet normal (wm.z >= 0) from the distribution of normals visible from w,
//   D_w(wm) = G1(w) max(0, w . wm) D(wm) / |w.z|,
// by stretching w to unit roughness, sampling slopes there, rotating them to w's azimuth and
// unstretching. A direction below the surface (w.z < 0) samples the normals visible from -w,
// as the GGX sampler does. u in [0,1)^2.
PG_FN vec3 pgBeckmannSampleVisibleNormal(vec3 w, vec2 u, MicrofacetRoughness roughness) {
    const float ax = roughness.alphaX;
    const float ay = roughness.alphaY;
    vec3 stretched = vec3(ax * w.x, ay * w.y, w.z);
    if (stretched.z < 0.0f) stretched = -stretched;
    const float stretchedLength = length(stretched);
    if (!(stretchedLength > 0.0f)) return vec3(0.0f, 0.0f, 1.0f);
    stretched = stretched / stretchedLength;
    float cosPhi = 1.0f;
    float sinPhi = 0.0f;
    const float sinTheta2 = stretched.x * stretched.x + stretched.y * stretched.y;
    if (sinTheta2 > 0.0f) {
        const float inverseSine = 1.0f / sqrt(sinTheta2);
        cosPhi = stretched.x * inverseSine;
        sinPhi = stretched.y * inverseSine;
    }
    const vec2 slopes = pgBeckmannSampleUnitSlopes(stretched.z, u);
    const float slopeX = ax * (cosPhi * slopes.x - sinPhi * slopes.y);
    const float slopeY = ay * (sinPhi * slopes.x + cosPhi * slopes.y);
    return normalize(vec3(-slopeX, -slopeY, 1.0f));
}

// pgBeckmannVisibleNormalPdf from w's masking length and D(wm).
PG_FN float pgBeckmannVisibleNormalPdfFromTerms(vec3 w, vec3 wm, float maskingLength,
                                                float distribution) {
    const float cosine = w.z < 0.0f ? -dot(w, wm) : dot(w, wm);
    if (cosine <= 0.0f) return 0.0f;
    const float denominator = pgBsdfAbs(w.z) + maskingLength;  // |z| / G1(w)
    if (!(denominator > 0.0f)) return 0.0f;
    return cosine * distribution / denominator;
}

// Solid-angle density of pgBeckmannSampleVisibleNormal producing wm given w,
// G1(w) |w . wm| D(wm) / |w.z|, or 0 if wm faces away from the side w is sampled for. Finite
// for w.z == 0.
PG_FN float pgBeckmannVisibleNormalPdf(vec3 w, vec3 wm, MicrofacetRoughness roughness) {
    return pgBeckmannVisibleNormalPdfFromTerms(w, wm, pgBeckmannMaskingLength(w, roughness),
                                               pgBeckmannDistribution(wm, roughness));
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_MICROFACET_BECKMANN_H
