// The GGX (Trowbridge-Reitz) microfacet distribution in the local shading frame, anisotropic
// with roughness alphaX along x and alphaY along y, and Heitz 2018's sampling of the
// distribution of visible normals ("Sampling the GGX Distribution of Visible Normals", JCGT
// 7(4)), in the common subset of C++ and GLSL.
//
// Shadowing-masking: Smith's separable G(wo, wi, wm) = G1(wo, wm) G1(wi, wm), as Mitsuba 0.6 and
// Mitsuba 3 evaluate it (src/bsdfs/microfacet.h, include/mitsuba/render/microfacet.h: `G` is
// `smith_g1(wi, m) * smith_g1(wo, m)`), with the exact GGX G1 = 1 / (1 + Lambda) =
// 2 / (1 + sqrt(1 + alpha^2 tan^2 theta)) (Walter et al. 2007, Eq. 34; Mitsuba's smith_g1 for
// GGX) and Mitsuba's orientation rule (G1(v, wm) = 0 when (v . wm) v.z <= 0), written in a form
// without infinities at grazing angles. The same G1 is the one the visible normals are sampled
// with, so a visible-normal sample's weight f cos / pdf is F G1(wi, wm) (up to rounding). Every
// function is pure and finite for unit directions, including z == 0.
#ifndef PG_SHADERS_SHARED_BSDF_MICROFACET_GGX_H
#define PG_SHADERS_SHARED_BSDF_MICROFACET_GGX_H

#include "shaders/shared/bsdf/bsdf_math.h"
#include "shaders/shared/bsdf/microfacet_roughness.h"

PG_SHARED_BEGIN

// sqrt(z^2 + (ax x)^2 + (ay y)^2): the length of w in the "stretched" configuration.
// Lambda = (stretchedLength / |z| - 1) / 2.
PG_FN float pgGgxStretchedLength(vec3 w, MicrofacetRoughness roughness) {
    return sqrt(pgSqr(w.z) + pgSqr(roughness.alphaX * w.x) + pgSqr(roughness.alphaY * w.y));
}

// Normal distribution D(wm) for a unit microfacet normal wm; 0 for wm.z <= 0.
//   D = 1 / (pi ax ay ((x/ax)^2 + (y/ay)^2 + z^2)^2), per unit projected area.
PG_FN float pgGgxDistribution(vec3 wm, MicrofacetRoughness roughness) {
    if (wm.z <= 0.0f) return 0.0f;
    const float ax = roughness.alphaX;
    const float ay = roughness.alphaY;
    const float s = pgSqr(wm.x / ax) + pgSqr(wm.y / ay) + pgSqr(wm.z);
    return 1.0f / (kPgPi * ax * ay * s * s);
}

// Smith masking Lambda(w) for a unit direction w (either hemisphere; uses |w.z|).
// Returns a large finite value (1e30) for w.z == 0.
PG_FN float pgGgxLambda(vec3 w, MicrofacetRoughness roughness) {
    const float absZ = pgBsdfAbs(w.z);
    const float stretched = pgGgxStretchedLength(w, roughness);
    if (absZ == 0.0f) return 1e30f;
    return 0.5f * (stretched / absZ - 1.0f);
}

// G1(w) from w's stretched length (pgGgxStretchedLength): 2 |z| / (|z| + stretchedLength).
PG_FN float pgGgxMaskingFromLength(vec3 w, float stretched) {
    // 1 / (1 + Lambda) = 2 |z| / (|z| + stretchedLength): no division by |z|.
    const float absZ = pgBsdfAbs(w.z);
    const float denominator = absZ + stretched;
    if (!(denominator > 0.0f)) return 0.0f;
    return 2.0f * absZ / denominator;
}

// Smith masking G1(w) = 1 / (1 + Lambda(w)) in [0, 1]; 0 at w.z == 0.
PG_FN float pgGgxMasking(vec3 w, MicrofacetRoughness roughness) {
    return pgGgxMaskingFromLength(w, pgGgxStretchedLength(w, roughness));
}

// pgGgxMaskingShadowing from the stretched lengths of wo and wi.
PG_FN float pgGgxMaskingShadowingFromLengths(vec3 wo, vec3 wi, vec3 wm, float stretchedO,
                                             float stretchedI) {
    if (!pgSeesMicrofacetFront(wo, wm) || !pgSeesMicrofacetFront(wi, wm)) return 0.0f;
    return pgGgxMaskingFromLength(wo, stretchedO) * pgGgxMaskingFromLength(wi, stretchedI);
}

// Separable masking-shadowing G(wo, wi, wm) = G1(wo, wm) G1(wi, wm) in [0, 1] (Mitsuba's `G`);
// 0 when either direction is grazing or sees the back of the microfacet wm. Symmetric in wo, wi.
PG_FN float pgGgxMaskingShadowing(vec3 wo, vec3 wi, vec3 wm, MicrofacetRoughness roughness) {
    return pgGgxMaskingShadowingFromLengths(wo, wi, wm, pgGgxStretchedLength(wo, roughness),
                                            pgGgxStretchedLength(wi, roughness));
}

// Samples a microfacet normal (wm.z >= 0) from the distribution of normals visible from w,
//   D_w(wm) = G1(w) max(0, w . wm) D(wm) / |w.z|.
// A direction below the surface (w.z < 0) samples the normals visible from -w (as pbrt-v4),
// which is what refraction from inside needs. u in [0,1)^2.
PG_FN vec3 pgGgxSampleVisibleNormal(vec3 w, vec2 u, MicrofacetRoughness roughness) {
    const float ax = roughness.alphaX;
    const float ay = roughness.alphaY;
    // Stretch the view direction to the configuration with unit roughness (hemisphere).
    vec3 wh = vec3(ax * w.x, ay * w.y, w.z);
    if (wh.z < 0.0f) wh = -wh;
    const float whLength = length(wh);
    if (!(whLength > 0.0f)) return vec3(0.0f, 0.0f, 1.0f);
    wh = wh / whLength;
    // Orthonormal basis around wh (t1 horizontal).
    const float lengthSquaredXY = wh.x * wh.x + wh.y * wh.y;
    const vec3 t1 = lengthSquaredXY > 0.0f ? vec3(-wh.y, wh.x, 0.0f) / sqrt(lengthSquaredXY)
                                           : vec3(1.0f, 0.0f, 0.0f);
    const vec3 t2 = cross(wh, t1);
    // Uniform point on the disk, warped onto the visible half of the projected hemisphere.
    const float r = sqrt(u.x);
    const float phi = 2.0f * kPgPi * u.y;
    const float p1 = r * cos(phi);
    float p2 = r * sin(phi);
    const float s = 0.5f * (1.0f + wh.z);
    p2 = (1.0f - s) * pgSafeSqrt(1.0f - p1 * p1) + s * p2;
    // Reproject onto the hemisphere and unstretch.
    const vec3 nh = p1 * t1 + p2 * t2 + pgSafeSqrt(1.0f - p1 * p1 - p2 * p2) * wh;
    const vec3 wm = vec3(ax * nh.x, ay * nh.y, max(0.0f, nh.z));
    const float wmLength = length(wm);
    if (!(wmLength > 0.0f)) return vec3(0.0f, 0.0f, 1.0f);
    return wm / wmLength;
}

// Solid-angle density of pgGgxSampleVisibleNormal producing wm given w:
//   G1(w) |w . wm| D(wm) / |w.z|,
// or 0 if wm faces away from the side w is sampled for (sign(w.z) (w . wm) <= 0).
// Finite for w.z == 0 (the grazing limit of G1(w) / |w.z| is used).
// pgGgxVisibleNormalPdf from w's stretched length and D(wm).
PG_FN float pgGgxVisibleNormalPdfFromTerms(vec3 w, vec3 wm, float stretched, float distribution) {
    const float cosine = w.z < 0.0f ? -dot(w, wm) : dot(w, wm);
    if (cosine <= 0.0f) return 0.0f;
    // G1(w) / |w.z| = 2 / (|w.z| + stretchedLength(w)), finite at grazing angles.
    const float denominator = pgBsdfAbs(w.z) + stretched;
    if (!(denominator > 0.0f)) return 0.0f;
    return 2.0f * cosine * distribution / denominator;
}

PG_FN float pgGgxVisibleNormalPdf(vec3 w, vec3 wm, MicrofacetRoughness roughness) {
    return pgGgxVisibleNormalPdfFromTerms(w, wm, pgGgxStretchedLength(w, roughness),
                                          pgGgxDistribution(wm, roughness));
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_MICROFACET_GGX_H
