// Opacity masks (Mitsuba's `mask` bsdf), written once for both backends: a surface's opacity is
// the luminance of its opacity texture clamped to [0, 1] (Mitsuba 3 reads the texture as a
// float, its luminance); a ray hitting it passes with probability 1 - opacity, deciding with one
// uniform number (a stochastic alpha test, as pbrt-v4 does), and a shadow ray is attenuated by
// 1 - opacity. In expectation the surface scatters opacity * f and transmits 1 - opacity
// straight through, which is Mitsuba's mask.
#ifndef PG_SHADERS_SHARED_OPACITY_MASK_SHARED_H
#define PG_SHADERS_SHARED_OPACITY_MASK_SHARED_H

#include "shaders/shared/common_subset.h"
#include "shaders/shared/sampling_shared.h"

PG_SHARED_BEGIN

// The opacity of a surface whose opacity texture evaluates to `rgb` (not finite: opaque).
PG_FN float pgMaskOpacity(vec3 rgb) {
    const float opacity = pgLuminance(rgb);
    return opacity >= 0.0f ? min(opacity, 1.0f) : (opacity < 0.0f ? 0.0f : 1.0f);
}

// Whether a ray passes a surface of `opacity`, for the uniform number u in [0, 1).
PG_FN bool pgMaskLetsThrough(float opacity, float u) { return u >= opacity; }

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_OPACITY_MASK_SHARED_H
