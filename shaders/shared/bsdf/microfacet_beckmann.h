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
// the exact G1 and the density of the visible normals are
//   G1(w) = |z| / (|z| + L(w)),   D_w(wm) = max(0, w . wm) D(wm) / (|z| + L(w)).
// The sampler inverts the exact visible-slope CDF (erf, shaders/shared/special_functions.h) by
// safeguarded Newton steps, and the density is the same function, so the two agree to float
// precision.
//
// Shadowing-masking of the BSDFs: Smith's separable G(wo, wi, wm) = G1'(wo, wm) G1'(wi, wm), as
// Mitsuba 0.6 and Mitsuba 3 evaluate it (src/bsdfs/microfacet.h,
// include/mitsuba/render/microfacet.h: `G` is `smith_g1(wi, m) * smith_g1(wo, m)`), with
// Mitsuba's G1' for Beckmann: Walter et al. 2007's rational fit of the exact G1 (their Eq. 27),
//   G1'(w) = (3.535 a + 2.181 a^2) / (1 + 2.276 a + 2.577 a^2) for a < 1.6, else 1,
// a = |z| / s = 1 / (alpha_projected tan theta), 1 at normal incidence (s = 0), and 0 when
// (w . wm) w.z <= 0 (Mitsuba's orientation rule). Mitsuba quotes < 0.35 % relative error for
// the fit (0.31 % at most, at a = 1.34); it exceeds 1 by up to 6.2e-5 just below a = 1.6, as in
// Mitsuba. The visible normals keep the exact G1 (that is what the sampler draws), so a
// visible-normal sample's weight f cos / pdf is F G1'(wi) G1'(wo) / G1(wo), within the fit's
// error of Mitsuba's F G1'(wi). Every function is pure and finite for unit directions,
// including z == 0.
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

// s(w) = sqrt((ax x)^2 + (ay y)^2) >= 0: s / |z| is the projected roughness times tan(theta).
PG_FN float pgBeckmannSlopeLength(vec3 w, MicrofacetRoughness roughness) {
    return sqrt(pgSqr(roughness.alphaX * w.x) + pgSqr(roughness.alphaY * w.y));
}

// L(w) from w's slope length s (pgBeckmannSlopeLength).
PG_FN float pgBeckmannMaskingLengthFromSlope(vec3 w, float s) {
    if (!(s > 0.0f)) return 0.0f;  // normal incidence: no masking
    const float absZ = pgBsdfAbs(w.z);
    const float a = absZ / s;
    const float length = s * exp(-a * a) * (0.5f * PG_INV_SQRT_PI) - 0.5f * absZ * pgErfc(a);
    return max(length, 0.0f);
}

// L(w) = |w.z| Lambda(w) >= 0 (uses |w.z|): the masking length of the header comment.
PG_FN float pgBeckmannMaskingLength(vec3 w, MicrofacetRoughness roughness) {
    return pgBeckmannMaskingLengthFromSlope(w, pgBeckmannSlopeLength(w, roughness));
}

// Smith Lambda(w); a large finite value (1e30) for w.z == 0.
PG_FN float pgBeckmannLambda(vec3 w, MicrofacetRoughness roughness) {
    const float absZ = pgBsdfAbs(w.z);
    if (absZ == 0.0f) return 1e30f;
    return pgBeckmannMaskingLength(w, roughness) / absZ;
}

// Exact Smith masking G1(w) = 1 / (1 + Lambda(w)) in [0, 1] (the visible normals'); 0 at
// w.z == 0.
PG_FN float pgBeckmannMasking(vec3 w, MicrofacetRoughness roughness) {
    const float absZ = pgBsdfAbs(w.z);
    const float denominator = absZ + pgBeckmannMaskingLength(w, roughness);
    if (!(denominator > 0.0f)) return 0.0f;
    return absZ / denominator;
}

// Mitsuba's G1'(w) (the rational fit of the header comment) from w's slope length s, without
// the orientation test: 1 for a = |z| / s >= 1.6 (and s == 0), 0 at w.z == 0.
PG_FN float pgBeckmannRationalMaskingFromSlope(vec3 w, float s) {
    const float absZ = pgBsdfAbs(w.z);
    if (!(absZ < 1.6f * s)) return 1.0f;  // a >= 1.6, also normal incidence (s == 0)
    // (3.535 a + 2.181 a^2) / (1 + 2.276 a + 2.577 a^2) multiplied through by s^2 (> 0 here):
    // no division by s, finite at z == 0.
    const float numerator = absZ * (3.535f * s + 2.181f * absZ);
    const float denominator = s * s + absZ * (2.276f * s + 2.577f * absZ);
    return numerator / denominator;
}

// Mitsuba's Beckmann smith_g1(w, wm) (the header comment's G1'), in [0, 1 + 6.2e-5]: 0 when w is
// grazing or sees the back of wm.
PG_FN float pgBeckmannRationalMasking(vec3 w, vec3 wm, MicrofacetRoughness roughness) {
    if (!pgSeesMicrofacetFront(w, wm)) return 0.0f;
    return pgBeckmannRationalMaskingFromSlope(w, pgBeckmannSlopeLength(w, roughness));
}

// pgBeckmannMaskingShadowing from the slope lengths of wo and wi.
PG_FN float pgBeckmannMaskingShadowingFromSlopes(vec3 wo, vec3 wi, vec3 wm, float slopeO,
                                                 float slopeI) {
    if (!pgSeesMicrofacetFront(wo, wm) || !pgSeesMicrofacetFront(wi, wm)) return 0.0f;
    return pgBeckmannRationalMaskingFromSlope(wo, slopeO) *
           pgBeckmannRationalMaskingFromSlope(wi, slopeI);
}

// Separable masking-shadowing G(wo, wi, wm) = G1'(wo, wm) G1'(wi, wm) (Mitsuba's `G`); 0 when
// either direction is grazing or sees the back of wm. Symmetric in wo, wi.
PG_FN float pgBeckmannMaskingShadowing(vec3 wo, vec3 wi, vec3 wm, MicrofacetRoughness roughness) {
    return pgBeckmannMaskingShadowingFromSlopes(wo, wi, wm, pgBeckmannSlopeLength(wo, roughness),
                                                pgBeckmannSlopeLength(wi, roughness));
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
