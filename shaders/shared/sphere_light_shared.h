// Solid-angle sampling of spherical area lights, written once for both backends (host/lights/
// light_set.cpp and shaders/include/scene_lights.glsl): seen from a point outside the sphere,
// the directions that reach it form a cone of half angle theta_max, sin^2(theta_max) = r^2 / d^2;
// directions uniform in that cone (pdf 1 / (2 pi (1 - cos theta_max))) and the nearer
// intersection with the sphere, as pbrt-v4's Sphere::Sample(ctx). Against choosing a triangle
// of the tessellated sphere by area this removes the 1 / cos and d^2 / area variance of area
// sampling (a small sphere seen from nearby: the whole visible cap instead of points on the
// far side that are then rejected).
//
// The tessellated sphere the rays hit lies inside the analytic one (scenes/builtin_shapes.h), so
// a shadow segment to the analytic point never crosses the light's own triangles, and every
// direction that hits the mesh lies in the cone (its density is the cone's). Directions in the
// sliver between the two silhouettes (1.3e-4 radii wide) count as lit for light samples only:
// a bias below 3e-4 of the light's contribution at its silhouette, nowhere else.
#ifndef PG_SHADERS_SHARED_SPHERE_LIGHT_SHARED_H
#define PG_SHADERS_SHARED_SPHERE_LIGHT_SHARED_H

#include "shaders/shared/common_subset.h"
#include "shaders/shared/ray_offset_shared.h"
#include "shaders/shared/shading_frame.h"

// A reference point within this factor of the radius from the centre uses area sampling (inside
// or on the sphere there is no cone).
#define PG_SPHERE_LIGHT_CONE_MARGIN 1.001f

PG_SHARED_BEGIN

// Does the cone apply from `reference`: |reference - center| > margin * radius.
PG_FN bool pgSphereConeApplies(vec3 reference, vec3 center, float radius) {
    const vec3 toCenter = center - reference;
    return dot(toCenter, toCenter) > pgSqr(PG_SPHERE_LIGHT_CONE_MARGIN * radius);
}

// 1 - cos(theta_max) from sin^2(theta_max), as sin^2 / (1 + cos): no cancellation for small cones.
PG_FN float pgSphereConeOneMinusCos(float sin2ThetaMax) {
    const float sin2 = min(max(sin2ThetaMax, 0.0f), 1.0f);
    return sin2 / (1.0f + sqrt(1.0f - sin2));
}

// Solid-angle density of pgSampleSphereCone's directions from `reference` (where the cone
// applies): 1 / (2 pi (1 - cos theta_max)).
PG_FN float pgSphereConePdf(vec3 reference, vec3 center, float radius) {
    const vec3 toCenter = center - reference;
    const float oneMinusCos = pgSphereConeOneMinusCos(radius * radius / dot(toCenter, toCenter));
    return 1.0f / (2.0f * kPgPi * oneMinusCos);
}

struct SphereConeSample {
    vec3 direction;        // unit, from the reference towards the point
    PointWithError point;  // on the sphere, with its rounding bound
    vec3 normal;           // outward unit normal at the point (faces the reference)
    float pdf;             // solid-angle density of direction
};

// A direction uniform in the cone from `reference` (outside the sphere) and where it meets the
// sphere first. u in [0,1)^2.
PG_FN SphereConeSample pgSampleSphereCone(vec3 reference, vec3 center, float radius, vec2 u) {
    const vec3 toCenter = center - reference;
    const float distanceSquared = dot(toCenter, toCenter);
    const float sin2ThetaMax = min(radius * radius / distanceSquared, 1.0f);
    const float sinThetaMax = sqrt(sin2ThetaMax);
    const float oneMinusCosMax = pgSphereConeOneMinusCos(sin2ThetaMax);
    // cos(theta) uniform in [cos(theta_max), 1], kept as 1 - cos(theta).
    const float oneMinusCos = u.x * oneMinusCosMax;
    const float cosTheta = 1.0f - oneMinusCos;
    const float sin2Theta = oneMinusCos * (2.0f - oneMinusCos);
    // The angle at the centre between the reference's side and the point (pbrt-v4).
    const float cosAlpha = sin2Theta / sinThetaMax +
                           cosTheta * sqrt(max(1.0f - sin2Theta / sin2ThetaMax, 0.0f));
    const float sinAlpha = sqrt(max(1.0f - cosAlpha * cosAlpha, 0.0f));
    const float phi = 2.0f * kPgPi * u.y;
    const ShadingFrame frame = pgShadingFrameFromNormal(toCenter / sqrt(distanceSquared));
    SphereConeSample s;
    s.normal = -pgShadingFrameToWorld(frame, vec3(sinAlpha * cos(phi), sinAlpha * sin(phi), cosAlpha));
    s.point.point = center + radius * s.normal;
    s.point.error = (abs(center) + vec3(radius)) * 4e-7f;
    const vec3 toPoint = s.point.point - reference;
    s.direction = toPoint / sqrt(dot(toPoint, toPoint));
    s.pdf = 1.0f / (2.0f * kPgPi * oneMinusCosMax);
    return s;
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_SPHERE_LIGHT_SHARED_H
