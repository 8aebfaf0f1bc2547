#include "host/scene_bounds.h"

namespace pg {

SceneBounds computeSceneBounds(const Scene& scene) {
    SceneBounds bounds;
    for (const Mesh& mesh : scene.meshes) {
        if (mesh.triangles.empty() || mesh.positions.empty()) continue;
        for (const glm::vec3& p : mesh.positions) {
            bounds.lower = bounds.empty ? p : glm::min(bounds.lower, p);
            bounds.upper = bounds.empty ? p : glm::max(bounds.upper, p);
            bounds.empty = false;
        }
    }
    return bounds;
}

}  // namespace pg
