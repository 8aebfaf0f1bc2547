// Robust ray spawning from floating-point error bounds, written once for both backends (host/
// ray_offset.h is the C++ face of it; pbrt-v4, "Robust Spawned Ray Origins", PBR book 4th ed.
// 6.8.6): a surface point carries a conservative per-axis bound on its absolute error; a spawned
// ray starts outside that box, on the side of the geometric normal the ray leaves towards,
// rounded one ulp further away. No fixed epsilon, so scenes far from the origin or at any scale
// neither self-intersect nor leak.
//
// Every result is `precise` in GLSL and the C++ build does not contract, and the operations are
// the same in the same order, so both sides produce the same bits from the same inputs
// (tests/vulkan/scene_consistency_test.cpp checks it).
#ifndef PG_SHADERS_SHARED_RAY_OFFSET_SHARED_H
#define PG_SHADERS_SHARED_RAY_OFFSET_SHARED_H

#include "shaders/shared/common_subset.h"
#include "shaders/shared/precise_math.h"

PG_SHARED_BEGIN

// gamma(7) = 7 u / (1 - 7 u), u = 2^-24 (pbrt-v4's bound of 7 rounded operations), as the float
// C++ computes it from that formula (host/ray_offset.h static_asserts the equality).
const float kPgErrorGamma7 = 4.172326840e-07f;  // bits 0x34E00006
// 2^-100: the smallest offset (ray_offset.h kMinimumRayOffset explains why it is not 0).
const float kPgMinimumRayOffset = 7.888609052e-31f;  // bits 0x0D800000
// Parametric end of a shadow segment between two offset points (pbrt-v4's ShadowEpsilon).
const float kPgShadowRayTMax = 0.9999f;  // = 1 - 1e-4 in float

// A point reconstructed from barycentrics, with its absolute error bound per axis.
struct PointWithError {
    vec3 point;
    vec3 error;
};

// b0 p0 + b1 p1 + b2 p2 and its bound gamma(7) * sum |b_i p_i|.
PG_FN PointWithError pgInterpolateTrianglePoint(vec3 p0, vec3 p1, vec3 p2, float b0, float b1,
                                                float b2) {
    PG_PRECISE vec3 point = b0 * p0 + b1 * p1 + b2 * p2;
    PG_PRECISE vec3 error = kPgErrorGamma7 * (abs(b0 * p0) + abs(b1 * p1) + abs(b2 * p2));
    PointWithError result;
    result.point = point;
    result.error = error;
    return result;
}

// Moves one coordinate one ulp up (direction > 0), down (< 0), or not at all (0 or NaN).
PG_FN float pgNextFloatTowards(float value, float direction) {
    if (direction > 0.0f) return pgNextFloatUp(value);
    if (direction < 0.0f) return pgNextFloatDown(value);
    return value;
}

// Origin for a ray leaving `p` in direction `w`: offset along the geometric normal `ng` (unit,
// either orientation) by the error box's extent along ng (at least kPgMinimumRayOffset), to the
// side w points to, then rounded one ulp further away on every axis where ng is not 0.
PG_FN vec3 pgOffsetRayOrigin(PointWithError p, vec3 ng, vec3 w) {
    PG_PRECISE float extent = abs(ng.x) * p.error.x + abs(ng.y) * p.error.y + abs(ng.z) * p.error.z;
    const float distanceAlongNormal = max(extent, kPgMinimumRayOffset);
    PG_PRECISE float cosine = w.x * ng.x + w.y * ng.y + w.z * ng.z;
    const vec3 side = cosine < 0.0f ? -ng : ng;
    PG_PRECISE vec3 origin = p.point + distanceAlongNormal * side;
    return vec3(pgNextFloatTowards(origin.x, side.x), pgNextFloatTowards(origin.y, side.y),
                pgNextFloatTowards(origin.z, side.z));
}

// A shadow ray origin + t * direction, t in [0, tMax].
struct ShadowSegment {
    vec3 origin;
    vec3 direction;  // unnormalised
    float tMax;
};

// Between two surface points, both offset towards each other: covers the open segment and
// excludes both surfaces.
PG_FN ShadowSegment pgSpawnShadowSegment(PointWithError from, vec3 ngFrom, PointWithError to,
                                         vec3 ngTo) {
    ShadowSegment segment;
    PG_PRECISE vec3 towards = to.point - from.point;
    segment.origin = pgOffsetRayOrigin(from, ngFrom, towards);
    PG_PRECISE vec3 back = segment.origin - to.point;
    const vec3 end = pgOffsetRayOrigin(to, ngTo, back);
    PG_PRECISE vec3 direction = end - segment.origin;
    segment.direction = direction;
    segment.tMax = kPgShadowRayTMax;
    return segment;
}

// To a point without surface (point and spot lights): the light end is exact.
PG_FN ShadowSegment pgSpawnShadowSegmentToPoint(PointWithError from, vec3 ngFrom, vec3 to) {
    ShadowSegment segment;
    PG_PRECISE vec3 towards = to - from.point;
    segment.origin = pgOffsetRayOrigin(from, ngFrom, towards);
    PG_PRECISE vec3 direction = to - segment.origin;
    segment.direction = direction;
    segment.tMax = kPgShadowRayTMax;
    return segment;
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_RAY_OFFSET_SHARED_H
