#include "host/scene_bounds.h"

#include "scenes/instances.h"

namespace pg {
namespace {

void include(SceneBounds& bounds, const glm::vec3& p) {
    bounds.lower = bounds.empty ? p : glm::min(bounds.lower, p);
    bounds.upper = bounds.empty ? p : glm::max(bounds.upper, p);
    bounds.empty = false;
}

}  // namespace

SceneBounds computeSceneBounds(const Scene& scene) {
    SceneBounds bounds;
    for (const Mesh& mesh : scene.meshes) {
        if (!isWorldMesh(mesh) || !mesh.drawsTriangles()) continue;
        for (const glm::vec3& p : mesh.positions) include(bounds, p);
    }
    for (const Instance& instance : scene.instances) {
        for (const int32_t meshIndex : placedMeshes(scene, instance)) {
            const Mesh& mesh = scene.meshes[size_t(meshIndex)];
            if (!mesh.drawsTriangles()) continue;
            for (const glm::vec3& p : mesh.positions) include(bounds, instancePoint(instance, p));
        }
    }
    return bounds;
}

}  // namespace pg
