#include "scenes/instances.h"

#include <cmath>
#include <utility>

namespace pg {
namespace {

size_t meshBytes(const Mesh& mesh) {
    size_t bytes = mesh.positions.size() * sizeof(glm::vec3) +
                   mesh.normals.size() * sizeof(glm::vec3) + mesh.uvs.size() * sizeof(glm::vec2) +
                   mesh.triangles.size() * sizeof(glm::uvec3);
    for (const MeshAttribute& attribute : mesh.attributes)
        bytes += attribute.values.size() * sizeof(float);
    return bytes;
}

// Group mesh `mesh` written out in world space under `instance`.
Mesh worldCopy(const Mesh& mesh, const Instance& instance) {
    Mesh copy = mesh;
    copy.group = kNone;
    copy.name = instance.name + "/" + mesh.name;
    for (glm::vec3& p : copy.positions) p = instancePoint(instance, p);
    for (glm::vec3& n : copy.normals) n = instanceNormal(instance, n);
    if (instance.mirrors)
        for (glm::uvec3& t : copy.triangles) std::swap(t.y, t.z);
    if (copy.analyticSphere) {
        const float scale = similarityScale(glm::mat3(instance.toWorld));
        copy.analyticSphere = scale > 0.0f;
        copy.sphereCenter =
            scale > 0.0f ? instancePoint(instance, mesh.sphereCenter) : glm::vec3(0.0f);
        copy.sphereRadius = mesh.sphereRadius * scale;
    }
    return copy;
}

}  // namespace

Instance makeInstance(int32_t group, const glm::mat4& toWorld, std::string name,
                      SourceLocation source) {
    Instance instance;
    instance.group = group;
    instance.toWorld = toWorld;
    const glm::mat3 linear(toWorld);
    instance.normalToWorld = glm::transpose(glm::inverse(linear));
    instance.mirrors = glm::determinant(linear) < 0.0f;
    instance.name = std::move(name);
    instance.source = std::move(source);
    return instance;
}

float similarityScale(const glm::mat3& linear) {
    const glm::vec3 x(linear[0]), y(linear[1]), z(linear[2]);
    const float scale = glm::length(x);
    if (!(scale > 0.0f) || !std::isfinite(scale)) return 0.0f;
    const float tolerance = 1e-5f * scale;
    if (std::fabs(glm::length(y) - scale) > tolerance ||
        std::fabs(glm::length(z) - scale) > tolerance)
        return 0.0f;
    const float squareTolerance = 1e-5f * scale * scale;
    if (std::fabs(glm::dot(x, y)) > squareTolerance ||
        std::fabs(glm::dot(x, z)) > squareTolerance || std::fabs(glm::dot(y, z)) > squareTolerance)
        return 0.0f;
    return scale;
}

Scene flattenInstances(const Scene& scene) {
    Scene flat = scene;
    flat.instances.clear();
    const size_t groupMeshCount = flat.meshes.size();
    for (const Instance& instance : scene.instances)
        for (const int32_t meshIndex : placedMeshes(scene, instance))
            flat.meshes.push_back(worldCopy(scene.meshes[size_t(meshIndex)], instance));
    for (size_t m = 0; m < groupMeshCount; ++m) {
        Mesh& mesh = flat.meshes[m];
        if (isWorldMesh(mesh)) continue;
        mesh.positions.clear();
        mesh.normals.clear();
        mesh.uvs.clear();
        mesh.triangles.clear();
        mesh.attributes.clear();
        mesh.attributeOfSlot.clear();
    }
    return flat;
}

MeshDataSize meshDataSize(const Scene& scene) {
    MeshDataSize size;
    for (const Mesh& mesh : scene.meshes) {
        size.triangles += mesh.triangles.size();
        size.bytes += meshBytes(mesh);
    }
    return size;
}

MeshDataSize flattenedMeshDataSize(const Scene& scene) {
    MeshDataSize size;
    for (const Mesh& mesh : scene.meshes) {
        if (!isWorldMesh(mesh)) continue;
        size.triangles += mesh.triangles.size();
        size.bytes += meshBytes(mesh);
    }
    for (const Instance& instance : scene.instances) {
        for (const int32_t meshIndex : placedMeshes(scene, instance)) {
            const Mesh& mesh = scene.meshes[size_t(meshIndex)];
            size.triangles += mesh.triangles.size();
            size.bytes += meshBytes(mesh);
        }
    }
    return size;
}

}  // namespace pg
