// Axis-aligned bounds of a scene's geometry, as every backend and the guiding field see them:
// all vertices of all meshes that have at least one triangle (the meshes a BVH contains), those
// of instance groups where each instance places them (scenes/instances.h).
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

// Bounds of the world-space vertices of every mesh with triangles and positions, instanced ones
// at every placement (the same bits as for the scene's flattenInstances). Pure.
SceneBounds computeSceneBounds(const Scene& scene);

}  // namespace pg
