#include "host/scene_bounds.h"

#include "scenes/instances.h"

namespace pg {
namespace {

void include(SceneBounds& bounds, const glm::vec3& p) {
    bounds.lower = bounds.empty ? p : glm::min(bounds.lower, p);
    bounds.upper = bounds.empty ? p : glm::max(bounds.upper, p);
    bounds.empty = false;
}

bool drawsTriangles(const Mesh& mesh) { return !mesh.triangles.empty() && !mesh.positions.empty(); }

}  // namespace

SceneBounds computeSceneBounds(const Scene& scene) {
    SceneBounds bounds;
    for (const Mesh& mesh : scene.meshes) {
        if (!isWorldMesh(mesh) || !drawsTriangles(mesh)) continue;
        for (const glm::vec3& p : mesh.positions) include(bounds, p);
    }
    for (const Instance& instance : scene.instances) {
        for (const int32_t meshIndex : scene.instanceGroups[size_t(instance.group)].meshes) {
            const Mesh& mesh = scene.meshes[size_t(meshIndex)];
            if (!drawsTriangles(mesh)) continue;
            for (const glm::vec3& p : mesh.positions) include(bounds, instancePoint(instance, p));
        }
    }
    return bounds;
}

}  // namespace pg
