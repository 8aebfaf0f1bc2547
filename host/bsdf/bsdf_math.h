// Small pure helpers around the BSDFs for CPU code: the CPU path's names for the shared ones in
// shaders/shared/bsdf/bsdf_math.h (and common_subset.h), which the compute shaders use too.
#pragma once

#include <glm/glm.hpp>

#include "scenes/scene.h"
#include "shaders/shared/bsdf/bsdf_math.h"

namespace pg {

inline float sqr(float x) { return pg_shared::pgSqr(x); }

// sqrt that treats tiny negative arguments (rounding) as zero instead of returning NaN.
inline float safeSqrt(float x) { return pg_shared::pgSafeSqrt(x); }

// Arithmetic mean of the three channels (Mitsuba's `mean` for sampling weights).
inline float channelMean(Rgb c) { return pg_shared::pgChannelMean(c); }

// Mirror reflection of wo about the unit normal wm: returns 2 (wo . wm) wm - wo.
inline glm::vec3 reflectAboutNormal(glm::vec3 wo, glm::vec3 wm) {
    return pg_shared::pgReflectAboutNormal(wo, wm);
}

// True when every component of v is finite.
inline bool isFiniteVector(glm::vec3 v) { return pg_shared::pgIsFiniteVec3(v); }

}  // namespace pg
