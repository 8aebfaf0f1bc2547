// A point on a mesh as the integrator and the lights see it: position with its floating-point
// error bound (for robust spawning), geometric normal (Mitsuba's face orientation, cross(p1 - p0,
// p2 - p0)), interpolated shading normal, uv, and the local shading frame of the BSDFs.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "host/ray_offset.h"
#include "scenes/scene.h"
#include "shaders/shared/shading_frame.h"

namespace pg {

// Orthonormal frame with n as z axis (Duff et al. 2017, "Building an Orthonormal Basis,
// Revisited": branch on the sign only, continuous elsewhere); the C++ face of
// shaders/shared/shading_frame.h, which the shaders use.
struct ShadingFrame {
    glm::vec3 s{1, 0, 0}, t{0, 1, 0}, n{0, 0, 1};

    static ShadingFrame fromNormal(const glm::vec3& n) {
        return fromShared(pg_shared::pgShadingFrameFromNormal(n));
    }
    static ShadingFrame fromShared(const pg_shared::ShadingFrame& shared) {
        ShadingFrame frame;
        frame.s = shared.s;
        frame.t = shared.t;
        frame.n = shared.n;
        return frame;
    }
    glm::vec3 toLocal(const glm::vec3& w) const {
        return glm::vec3(glm::dot(w, s), glm::dot(w, t), glm::dot(w, n));
    }
    glm::vec3 toWorld(const glm::vec3& w) const { return w.x * s + w.y * t + w.z * n; }
};

struct SurfaceInteraction {
    PointWithError position;
    glm::vec3 geometricNormal{0, 0, 1};  // unit; orientation from the triangle's winding
    glm::vec3 shadingNormal{0, 0, 1};    // unit; interpolated vertex normals, else geometric
    glm::vec2 uv{0.0f};                  // interpolated uvs, else Mitsuba's (b1, b2)
    uint32_t meshIndex = 0;
    uint32_t triangleIndex = 0;
    // The Scene::instances entry that placed the mesh (an instance group's), or kNone.
    int32_t instanceIndex = kNone;
    glm::vec2 barycentric{0.0f};  // (b1, b2) on that triangle, in the mesh's corner order

    // Where the textures of this point are looked up (its uv, and its triangle for mesh
    // attributes).
    TextureLookup textureLookup() const {
        TextureLookup at;
        at.uv = uv;
        at.mesh = int32_t(meshIndex);
        at.triangle = triangleIndex;
        at.barycentric = barycentric;
        return at;
    }
};

// The surface point at barycentrics (1 - b1 - b2, b1, b2) of triangle `triangleIndex` of
// `scene.meshes[meshIndex]` (indices must be valid), placed in the world by
// `scene.instances[instanceIndex]` when that is not kNone (a mesh of an instance group). The
// position is recomputed from the vertices, not from the ray, so its error bound is the
// triangle's (ray_offset.h), plus what the instance's transform rounds. The interpolation is
// shaders/shared/surface_shared.h's, which the shaders run on the same data: on the corners of
// the triangle in the world, which flattenInstances (scenes/instances.h) gives the device.
SurfaceInteraction surfaceAtBarycentrics(const Scene& scene, uint32_t meshIndex,
                                         uint32_t triangleIndex, float b1, float b2,
                                         int32_t instanceIndex = kNone);

// dp/du and dp/dv in the world of triangle `triangleIndex` of `scene.meshes[meshIndex]` under
// instance `instanceIndex` (or none) (shaders/shared/normal_map_shared.h
// pgTriangleUvDerivatives: from its vertex uvs, else p1 - p0 and p2 - p0).
void triangleUvDerivatives(const Scene& scene, uint32_t meshIndex, uint32_t triangleIndex,
                           int32_t instanceIndex, glm::vec3* dpdu, glm::vec3* dpdv);

// The opacity of `material` at `at` (Material::opacity, shaders/shared/opacity_mask_shared.h):
// 1 without a mask.
float materialOpacity(const Scene& scene, const Material& material, const TextureLookup& at);

// The material a hit on `material` shades with: itself, or for a blend (Mitsuba's `blendbsdf`)
// the leaf its weights at `at` pick for the uniform number u in [0, 1) (blend_shared.h).
const Material& blendedMaterial(const Scene& scene, const Material& material,
                                const TextureLookup& at, float u);

// The shading frame the BSDF of `material` sees at `si`: around the shading normal, the normal
// its normal map encodes (Material::normalMap, Mitsuba's `normalmap`) or its bump map's
// (Material::bumpMap, `bumpmap`); with s along dp/du where the BSDF is anisotropic or mapped.
ShadingFrame materialShadingFrame(const Scene& scene, const Material& material,
                                  const SurfaceInteraction& si);

}  // namespace pg
