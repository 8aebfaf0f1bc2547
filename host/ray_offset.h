// Robust ray spawning from floating-point error bounds (pbrt-v4, "Robust Spawned Ray Origins",
// PBR book 4th ed. 6.8.6): a surface point carries a conservative per-axis bound on its
// absolute error; a spawned ray starts outside that box, on the side of the geometric normal
// the ray leaves towards, rounded one ulp further away. No fixed epsilon, so scenes far from the
// origin or at any scale neither self-intersect nor leak. The arithmetic is written once for both
// backends in shaders/shared/ray_offset_shared.h (the shaders get the same bits); this header is
// its C++ face.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/glm.hpp>

#include "shaders/shared/ray_offset_shared.h"

namespace pg {

// gamma(n) = n u / (1 - n u), u = 2^-24: the bound of n rounded float operations (pbrt-v4).
constexpr float kUnitRoundoff = 0x1p-24f;
constexpr float errorGamma(int n) { return float(n) * kUnitRoundoff / (1.0f - float(n) * kUnitRoundoff); }
// ray_offset_shared.h spells gamma(7) as the literal kPgErrorGamma7 (bits 0x34E00006).
static_assert(errorGamma(7) == 0x1.c0000cp-22f);

// Parametric end of a shadow ray spawned towards a point that is itself offset: the ray is
// d = pTo - pFrom and stops just before t = 1 (pbrt-v4's ShadowEpsilon, a relative quantity).
constexpr float kShadowRayTMax = 1.0f - 1e-4f;

// A point reconstructed from barycentrics b on a triangle p0 p1 p2, and its absolute error
// bound gamma(7) * sum |b_i p_i| (pbrt-v4's bound for its triangle intersection).
struct PointWithError {
    glm::vec3 point{0.0f};
    glm::vec3 error{0.0f};
};

inline PointWithError interpolateTrianglePoint(const glm::vec3& p0, const glm::vec3& p1,
                                               const glm::vec3& p2, float b0, float b1, float b2) {
    const pg_shared::PointWithError shared = pg_shared::pgInterpolateTrianglePoint(p0, p1, p2, b0, b1, b2);
    PointWithError result;
    result.point = shared.point;
    result.error = shared.error;
    return result;
}

// Smallest distance a ray origin is moved off its surface. It matters only where the error
// bound is 0, i.e. the point is exact (a plane through a coordinate of 0, like a floor at
// y = 0): there the origin lies exactly on the plane, Embree reports the surface itself at
// t = 0, and an offset of one denormal ulp can underflow in Embree's plane-distance products.
// 2^-100 keeps those products normal for any triangle larger than ~1e-15 in area.
constexpr float kMinimumRayOffset = 0x1p-100f;

// The shared implementation (shaders/shared/ray_offset_shared.h) works on its own point type.
inline pg_shared::PointWithError toSharedPoint(const PointWithError& p) {
    pg_shared::PointWithError shared;
    shared.point = p.point;
    shared.error = p.error;
    return shared;
}

// Moves one coordinate one ulp up (direction > 0), down (< 0), or not at all (0).
inline float nextFloatTowards(float value, float direction) {
    return pg_shared::pgNextFloatTowards(value, direction);
}

// Origin for a ray leaving `p` (error box `error`) in direction `w`: offset along the geometric
// normal `ng` (unit, either orientation) by the error box's extent along ng (at least
// kMinimumRayOffset), to the side w points to, then rounded one ulp further away on every axis
// where ng is not 0 (pbrt-v4's OffsetRayOrigin; rounding by ng's sign rather than the offset's
// also moves exact points). Pure; the same bits as the shaders' pgOffsetRayOrigin.
inline glm::vec3 offsetRayOrigin(const PointWithError& p, const glm::vec3& ng, const glm::vec3& w) {
    return pg_shared::pgOffsetRayOrigin(toSharedPoint(p), ng, w);
}

// A shadow ray between two surface points, both offset from their surfaces towards each other:
// origin + t * direction for t in [0, tMax] covers the open segment and excludes both surfaces.
struct ShadowSegment {
    glm::vec3 origin{0.0f};
    glm::vec3 direction{0.0f};  // unnormalised: pTo' - pFrom'
    float tMax = kShadowRayTMax;
};

inline ShadowSegment toShadowSegment(const pg_shared::ShadowSegment& shared) {
    ShadowSegment segment;
    segment.origin = shared.origin;
    segment.direction = shared.direction;
    segment.tMax = shared.tMax;
    return segment;
}

inline ShadowSegment spawnShadowSegment(const PointWithError& from, const glm::vec3& ngFrom,
                                        const PointWithError& to, const glm::vec3& ngTo) {
    return toShadowSegment(
        pg_shared::pgSpawnShadowSegment(toSharedPoint(from), ngFrom, toSharedPoint(to), ngTo));
}

// A shadow segment to a point without surface (point and spot lights): the light end is exact.
inline ShadowSegment spawnShadowSegmentToPoint(const PointWithError& from, const glm::vec3& ngFrom,
                                               const glm::vec3& to) {
    return toShadowSegment(pg_shared::pgSpawnShadowSegmentToPoint(toSharedPoint(from), ngFrom, to));
}

}  // namespace pg
