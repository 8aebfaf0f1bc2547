// Instancing in the scene model (Mitsuba's `shapegroup` and `instance`, Scene::instanceGroups and
// Scene::instances): how an instance carries its group's points and normals into the world, and
// flattenInstances, which writes every instance out as world-space meshes for a consumer that
// does not instance (the Vulkan path). The CPU path instances in Embree and computes its
// shading points with the same functions, so both see the same world triangles.
#pragma once

#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "scenes/scene.h"

namespace pg {

// Group `group` placed by `toWorld` (finite and invertible: the loader and validateScene check
// it), with Instance's derived fields filled in.
Instance makeInstance(int32_t group, const glm::mat4& toWorld, std::string name,
                      SourceLocation source);

// A point of the instance's group in world space.
inline glm::vec3 instancePoint(const Instance& instance, const glm::vec3& p) {
    return glm::vec3(instance.toWorld * glm::vec4(p, 1.0f));
}

// A unit normal of the instance's group in world space: by the inverse transpose, renormalised
// (a normal the transform sends to zero becomes +z, as the loader's own transforms do).
inline glm::vec3 instanceNormal(const Instance& instance, const glm::vec3& n) {
    const glm::vec3 transformed = instance.normalToWorld * n;
    const float length = glm::length(transformed);
    return length > 0.0f ? transformed / length : glm::vec3(0, 0, 1);
}

// The common scale of a similarity transform's linear part (orthogonal columns of one length,
// to 1e-5 relative), or 0 when `linear` is no similarity.
float similarityScale(const glm::mat3& linear);

// Whether mesh `mesh` is drawn where it is, in world space (not a member of an instance group).
inline bool isWorldMesh(const Mesh& mesh) { return mesh.group == kNone; }

// The Scene::meshes indices of the group that `instance` places.
inline const std::vector<int32_t>& placedMeshes(const Scene& scene, const Instance& instance) {
    return scene.instanceGroups[size_t(instance.group)].meshes;
}

// The scene with every instance written out: one world-space copy of each group mesh per
// instance appended to Scene::meshes (named "instance/mesh", sharing material and media,
// attributes copied; a mirroring instance's copies have their winding swapped), the group
// meshes themselves emptied (no triangles: nothing draws them; their indices stay valid) and no
// instances left. The copies' vertices are exactly instancePoint's and instanceNormal's, so the
// flattened scene's shading points are the instanced scene's, bit for bit. A sphere copy keeps
// its analytic description when the instance is a similarity.
Scene flattenInstances(const Scene& scene);

// Triangles and bytes of mesh data (positions, normals, uvs, triangles, attributes) the scene
// holds as it is, and the same for its flattened form (without building it).
struct MeshDataSize {
    size_t triangles = 0;
    size_t bytes = 0;
};
MeshDataSize meshDataSize(const Scene& scene);
MeshDataSize flattenedMeshDataSize(const Scene& scene);

}  // namespace pg
