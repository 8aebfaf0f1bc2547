// Axis-aligned bounds of a scene's geometry, as every backend and the guiding field see them:
// all vertices of all meshes that have at least one triangle (the meshes a BVH contains).
#pragma once

#include <glm/glm.hpp>

#include "scenes/scene.h"

namespace pg {

struct SceneBounds {
    glm::vec3 lower{0.0f};
    glm::vec3 upper{0.0f};
    bool empty = true;
    glm::vec3 center() const { return 0.5f * (lower + upper); }
    // Radius of the bounding sphere around center() (0 for an empty scene).
    float radius() const { return empty ? 0.0f : 0.5f * glm::length(upper - lower); }
};

// Bounds of the vertices of every mesh with triangles and positions (vertex order, so the
// result is the same whoever computes it). Pure.
SceneBounds computeSceneBounds(const Scene& scene);

}  // namespace pg
