// A ray as an integrator traced it, kept for replaying through a traversal alone (the
// benchmarks' ray sets: raw Embree throughput, raw GLSL traversal throughput).
#pragma once

#include <glm/glm.hpp>

namespace pg {

struct RecordedRay {
    glm::vec3 origin{0.0f};
    glm::vec3 direction{0, 0, 1};
    float tMin = 0.0f;
    float tMax = 0.0f;
    bool occlusion = false;  // true: an occlusion (shadow) query, false: closest hit
};

}  // namespace pg
