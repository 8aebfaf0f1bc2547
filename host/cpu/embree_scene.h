// The scene's triangle meshes in one Embree 3 BVH, built once. One triangle geometry per mesh,
// attached with the mesh's index as geometry id, so a hit names Scene::meshes[meshIndex]
// directly. The class is also the benchmark's handle on raw Embree throughput: it traces any
// ray set (e.g. one recorded by the integrator) with exactly the calls the integrator makes.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "host/recorded_ray.h"
#include "host/scene_bounds.h"
#include "scenes/scene.h"

// Embree's handles, so that users of this header need not include rtcore.h.
typedef struct RTCDeviceTy* RTCDevice;
typedef struct RTCSceneTy* RTCScene;

namespace pg {

// The closest hit of a ray. Barycentrics follow Embree: point = (1-u-v) p0 + u p1 + v p2 of
// triangle `triangleIndex` of mesh `meshIndex`.
struct RayHit {
    bool hit = false;
    uint32_t meshIndex = 0;
    uint32_t triangleIndex = 0;
    float u = 0.0f, v = 0.0f;
    float t = 0.0f;  // ray parameter of the hit (in units of |direction|)
};

class EmbreeScene {
public:
    // Builds the BVH of every mesh with at least one triangle (vertex data copied into Embree's
    // own buffers). Throws std::runtime_error with Embree's error code if Embree fails.
    explicit EmbreeScene(const Scene& scene);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    // Closest hit along origin + t * direction, t in [tMin, tMax]. `direction` need not be unit.
    // Thread-safe (Embree queries on a committed scene).
    RayHit intersect(const glm::vec3& origin, const glm::vec3& direction, float tMin,
                     float tMax) const;
    // True when anything lies on origin + t * direction, t in [tMin, tMax]. Thread-safe.
    bool occluded(const glm::vec3& origin, const glm::vec3& direction, float tMin,
                  float tMax) const;

    // Axis-aligned bounds of all vertices of all meshes that have triangles.
    const SceneBounds& bounds() const { return bounds_; }

private:
    void build(const Scene& scene);  // the constructor's work; it releases on failure

    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    SceneBounds bounds_;
};

// Traces rays[begin, end) with the calls the integrator uses; returns how many hit / were
// occluded (so the work cannot be optimised away). Thread-safe; split ranges across threads.
uint64_t traceRecordedRays(const EmbreeScene& scene, const std::vector<RecordedRay>& rays,
                           size_t begin, size_t end);

}  // namespace pg
