// A point on a triangle as the integrator and the lights see it, written once for both backends
// (host/surface_interaction.cpp gathers a triangle's vertices from the Scene, shaders/include/
// scene_access.glsl from the scene buffers, and both call pgInterpolateSurface): position with
// its floating-point error bound, geometric normal (Mitsuba's face orientation, cross(p1 - p0,
// p2 - p0)), interpolated shading normal and uv. Barycentrics follow Embree: point =
// (1 - b1 - b2) p0 + b1 p1 + b2 p2.
#ifndef PG_SHADERS_SHARED_SURFACE_SHARED_H
#define PG_SHADERS_SHARED_SURFACE_SHARED_H

#include "shaders/shared/common_subset.h"
#include "shaders/shared/precise_math.h"
#include "shaders/shared/ray_offset_shared.h"

PG_SHARED_BEGIN

struct SurfaceInteraction {
    PointWithError position;
    vec3 geometricNormal;  // unit; (0, 0, 1) for a degenerate triangle
    vec3 shadingNormal;    // unit; interpolated vertex normals, else the geometric normal
    vec2 uv;               // interpolated uvs, else Mitsuba's (b1, b2)
    uint meshIndex;        // index into Scene::meshes
    uint triangleIndex;    // index into that mesh's triangles
    vec2 barycentric;      // (b1, b2)
};

// The surface at barycentrics (b1, b2) of the triangle p0 p1 p2. `hasNormals`: n0..n2 are vertex
// normals (otherwise ignored); `hasUvs`: uv0..uv2 are vertex uvs (otherwise ignored). meshIndex
// and triangleIndex are left 0 for the caller to set.
PG_FN SurfaceInteraction pgInterpolateSurface(vec3 p0, vec3 p1, vec3 p2, bool hasNormals, vec3 n0,
                                              vec3 n1, vec3 n2, bool hasUvs, vec2 uv0, vec2 uv1,
                                              vec2 uv2, float b1, float b2) {
    SurfaceInteraction si;
    si.meshIndex = 0u;
    si.triangleIndex = 0u;
    PG_PRECISE float b0 = 1.0f - b1 - b2;
    si.position = pgInterpolateTrianglePoint(p0, p1, p2, b0, b1, b2);

    PG_PRECISE vec3 faceNormal = cross(p1 - p0, p2 - p0);
    const float faceNormalLength = pgLength3(faceNormal);
    si.geometricNormal = faceNormalLength > 0.0f ? faceNormal / faceNormalLength : vec3(0.0f, 0.0f, 1.0f);

    si.shadingNormal = si.geometricNormal;
    if (hasNormals) {
        PG_PRECISE vec3 interpolated = b0 * n0 + b1 * n1 + b2 * n2;
        const float interpolatedLength = pgLength3(interpolated);
        if (interpolatedLength > 0.0f && pgIsFinite(interpolatedLength)) {
            si.shadingNormal = interpolated / interpolatedLength;
        }
    }
    PG_PRECISE vec2 uv = b0 * uv0 + b1 * uv1 + b2 * uv2;
    si.uv = hasUvs ? uv : vec2(b1, b2);
    si.barycentric = vec2(b1, b2);
    return si;
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_SURFACE_SHARED_H
