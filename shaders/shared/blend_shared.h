// Blended materials (Mitsuba's `blendbsdf`), written once for both backends: the material of a
// hit is (1 - w) f0 + w f1, w the weight texture's luminance (Mitsuba 3 reads it as a float) or,
// in Mitsuba 0.6 scenes, its channel average, clamped to [0, 1]. A hit picks f1 with
// probability w and f0 otherwise, with one uniform number per vertex (stochastic material
// selection, as pbrt-v4's MixMaterial), and then samples, evaluates and guides with the picked
// material alone. Every estimate the vertex makes is linear in its BSDF, so its expectation over
// the pick is the blend's: the image is Mitsuba's, at the cost of the pick's variance. A blend
// nested in a blend picks again with the same number, rescaled to [0, 1).
#ifndef PG_SHADERS_SHARED_BLEND_SHARED_H
#define PG_SHADERS_SHARED_BLEND_SHARED_H

#include "shaders/shared/common_subset.h"
#include "shaders/shared/precise_math.h"
#include "shaders/shared/sampling_shared.h"

// Blends nested in blends, at most (kMaxBlendDepth, scenes/scene.h).
#define PG_MAX_BLEND_DEPTH 8

PG_SHARED_BEGIN

// The weight of the second material for a weight texture value `rgb` (not finite: 0, the
// first material, as a clamp of NaN gives in Mitsuba).
PG_FN float pgBlendWeight(vec3 rgb, bool channelAverage) {
    const float weight = channelAverage ? (rgb.x + rgb.y + rgb.z) / 3.0f : pgLuminance(rgb);
    return weight > 0.0f ? min(weight, 1.0f) : 0.0f;
}

// Whether a blend of `weight` picks its second material for the uniform number u in [0, 1);
// u becomes a uniform number in [0, 1) again, for a nested blend.
PG_FN bool pgBlendPicksSecond(float weight, PG_INOUT(float) u) {
    const float first = 1.0f - weight;
    if (u < first) {
        u = min(u / first, kPgOneMinusEpsilon);
        return false;
    }
    u = weight > 0.0f ? min((u - first) / weight, kPgOneMinusEpsilon) : 0.0f;
    return true;
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BLEND_SHARED_H
