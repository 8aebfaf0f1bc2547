// The pure parts of the lights, written once for both backends (host/lights/light_set.cpp and
// environment_map.cpp call them; shaders/include/scene_access.glsl samples and evaluates the
// flattened LightSet with them): the emitter type tags, Mitsuba's spot falloff, the lat-long
// mapping of environment maps and the solid-angle conversions of area and environment pdfs.
#ifndef PG_SHADERS_SHARED_LIGHT_MATH_SHARED_H
#define PG_SHADERS_SHARED_LIGHT_MATH_SHARED_H

#include "shaders/shared/common_subset.h"
#include "shaders/shared/precise_math.h"
#include "shaders/shared/scene_layout.h"

PG_SHARED_BEGIN

// Is a light of this type a delta distribution (cannot be hit by a ray; no MIS)?
PG_FN bool pgIsDeltaLight(uint type) {
    return type == PG_LIGHT_POINT || type == PG_LIGHT_SPOT || type == PG_LIGHT_DIRECTIONAL ||
           type == PG_LIGHT_PROJECTOR;
}
// Does it sit at infinity (shadow rays are unbounded)?
PG_FN bool pgIsInfiniteLight(uint type) {
    return type == PG_LIGHT_CONSTANT || type == PG_LIGHT_ENVMAP || type == PG_LIGHT_DIRECTIONAL;
}

// Mitsuba's spot falloff for the cosine of the angle to the beam axis: 1 inside the beam width,
// linear in angle down to 0 at the cutoff. cosCutoff = cos(cutoffRadians), cosBeamWidth =
// cos(beamWidthRadians), beamWidthRadians <= cutoffRadians.
PG_FN float pgSpotFalloff(float cosTheta, float cosCutoff, float cosBeamWidth, float cutoffRadians,
                          float beamWidthRadians) {
    if (cosTheta <= cosCutoff) return 0.0f;
    if (cosTheta >= cosBeamWidth) return 1.0f;
    const float angle = pgAcos(clamp(cosTheta, -1.0f, 1.0f));
    return clamp((cutoffRadians - angle) / (cutoffRadians - beamWidthRadians), 0.0f, 1.0f);
}

// Mitsuba's spot texture coordinates (spot.cpp, 0.6 and 3) of an emitted direction `local` in
// the light's frame (+z the beam axis; any length, z > 0): uv = 0.5 + 0.5 (x, y) / (z tan(cutoff)),
// so [0, 1]^2 is the square around the cutoff cone on the plane z = 1.
PG_FN vec2 pgSpotTextureUv(vec3 local, float tanCutoff) {
    const float scale = 0.5f / (local.z * tanCutoff);
    return vec2(0.5f + local.x * scale, 0.5f + local.y * scale);
}

// Mitsuba 3's projector (projector.cpp), a perspective camera in reverse: the image coordinates
// of a point `local` in the projector's frame (+z the axis; the point, not a direction: z is in
// the frame's units), u = 0.5 - 0.5 cot x / z, v = 0.5 - 0.5 aspect cot y / z (cot = 1 / tan
// of half the horizontal field of view, aspect = the irradiance texture's width / height), as
// its perspective projection maps them; the projector lights the point only where z > 0 and uv
// is in [0, 1]^2 (pgProjectorSees).
PG_FN vec2 pgProjectorUv(vec3 local, float cot, float aspect) {
    const float scale = 0.5f * cot / local.z;
    return vec2(0.5f - local.x * scale, 0.5f - aspect * local.y * scale);
}
PG_FN bool pgProjectorSees(vec3 local, vec2 uv) {
    return local.z > 0.0f && uv.x >= 0.0f && uv.x <= 1.0f && uv.y >= 0.0f && uv.y <= 1.0f;
}
// The factor Mitsuba's sample_direction puts on the irradiance texture's value for a point at
// frame depth z seen along the unit direction d (towards the projector) with the projector's
// unnormalised axis `axis` (toWorld's image of +z): pi / (z^2 dot(axis, -d)), so that a
// constant texture E lights a plane at depth 1 with irradiance pi E (a white diffuse plane
// there shows radiance E).
PG_FN float pgProjectorFactor(float localZ, vec3 axis, vec3 d) {
    const float cosAxis = -dot(axis, d);
    if (!(cosAxis > 0.0f)) return 0.0f;
    return kPgPi / (localZ * localZ * cosAxis);
}

// Environment-local direction (unit, +y up) -> image coordinates in [0, 1)^2 (Mitsuba 0.6 and
// 3 envmap.cpp): u = atan2(d.x, -d.z) / (2 pi) wrapped to [0, 1), v = acos(d.y) / pi, so the
// image's left edge looks along -z, its centre column along +z and v = 0 is the top row.
PG_FN vec2 pgEnvmapDirectionToUv(vec3 d) {
    float u = pgAtan2(d.x, -d.z) * (0.5f * kPgInvPi);
    const float v = pgAcos(clamp(d.y, -1.0f, 1.0f)) * kPgInvPi;
    u = u - floor(u);
    return vec2(min(u, kPgOneMinusEpsilon), min(v, kPgOneMinusEpsilon));
}

// The inverse: image coordinates -> environment-local direction.
PG_FN vec3 pgEnvmapUvToDirection(vec2 uv) {
    const float theta = kPgPi * uv.y;
    const float phi = 2.0f * kPgPi * uv.x;  // = atan2(d.x, -d.z) (mod 2 pi)
    const float sinTheta = sin(theta);
    return vec3(sinTheta * sin(phi), cos(theta), -sinTheta * cos(phi));
}

// Solid-angle density of an envmap direction from the density of its image coordinates:
// d omega = 2 pi^2 sin(theta) du dv, with sinTheta = sqrt(1 - d.y^2) of the local direction.
PG_FN float pgEnvmapSolidAnglePdf(float uvDensity, float localY) {
    PG_PRECISE float cosThetaSquaredComplement = 1.0f - localY * localY;
    const float sinTheta = pgSafeSqrt(cosThetaSquaredComplement);
    if (sinTheta <= 0.0f) return 0.0f;
    return uvDensity / (2.0f * kPgPi * kPgPi * sinTheta);
}

// Solid-angle density, seen from a reference point, of a point on an area light of total area
// `area` sampled uniformly by area: selection * d^2 / (|cos| * area). Zero when the point
// coincides with the reference or the direction grazes the light.
PG_FN float pgAreaSolidAnglePdf(float selectionProbability, float distanceSquared, float cosLight,
                                float area) {
    if (!(distanceSquared > 0.0f) || !(cosLight > 0.0f)) return 0.0f;
    return selectionProbability * distanceSquared / (cosLight * area);
}

// Mat3 times vector written out as the columns (c0 x + c1 y) + c2 z, the order glm's operator*
// computes it in, `precise`, so that C++ and GLSL round alike.
PG_FN vec3 pgMat3Apply(vec3 c0, vec3 c1, vec3 c2, vec3 v) {
    PG_PRECISE vec3 result = c0 * v.x + c1 * v.y + c2 * v.z;
    return result;
}

// The unit direction of (c0 c1 c2) v: an envmap's local <-> world rotation of a direction,
// normalized as EnvironmentMap always did (glm::normalize's operations).
PG_FN vec3 pgRotateDirection(vec3 c0, vec3 c1, vec3 c2, vec3 v) {
    return pgNormalize3(pgMat3Apply(c0, c1, c2, v));
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_LIGHT_MATH_SHARED_H
