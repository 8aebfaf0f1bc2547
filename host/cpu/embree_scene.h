// The scene's triangle meshes in Embree 3 BVHs, built once. World-space meshes are triangle
// geometries of the top-level scene, attached with the mesh's index as geometry id, so a hit
// names Scene::meshes[meshIndex] directly. Each instance group (scenes/instances.h) is one
// Embree scene of its meshes, kept once; each Scene::instances entry is an Embree instance of
// it in the top-level scene (geometry id: mesh count + instance index), and a hit on it names
// the group's mesh and the instance. The class is also the benchmark's handle on raw Embree
// throughput: it traces any ray set (e.g. one recorded by the integrator) with exactly the
// calls the integrator makes.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "host/recorded_ray.h"
#include "host/scene_bounds.h"
#include "scenes/scene.h"

// Embree's handles, so that users of this header need not include rtcore.h.
typedef struct RTCDeviceTy* RTCDevice;
typedef struct RTCSceneTy* RTCScene;

namespace pg {

// The closest hit of a ray. Barycentrics follow Embree: point = (1-u-v) p0 + u p1 + v p2 of
// triangle `triangleIndex` of mesh `meshIndex` (in its group's space when `instanceIndex`, the
// Scene::instances entry that placed it, is not kNone).
struct RayHit {
    bool hit = false;
    uint32_t meshIndex = 0;
    int32_t instanceIndex = kNone;
    uint32_t triangleIndex = 0;
    float u = 0.0f, v = 0.0f;
    float t = 0.0f;  // ray parameter of the hit (in units of |direction|)
};

class EmbreeScene {
public:
    // Builds the BVH of every mesh with at least one triangle (vertex data copied into Embree's
    // own buffers), one per instance group, and the top-level BVH over the world's meshes and
    // the instances. Throws std::runtime_error with Embree's error code if Embree fails.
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

    // Axis-aligned bounds of all vertices of all meshes that have triangles (computeSceneBounds).
    const SceneBounds& bounds() const { return bounds_; }
    // Bytes Embree allocated for the BVHs and its copies of the meshes (its memory monitor).
    size_t embreeBytes() const { return embreeBytes_; }

private:
    void build(const Scene& scene);  // the constructor's work; it releases on failure
    void release();

    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    std::vector<RTCScene> groupScenes_;  // one per Scene::instanceGroups entry
    // Per instance group: the Scene::meshes index of each geometry id of its Embree scene.
    std::vector<std::vector<uint32_t>> groupMeshes_;
    std::vector<int32_t> groupOfInstance_;  // Scene::instances[i].group
    uint32_t meshCount_ = 0;                // geometry ids from here on are instances
    SceneBounds bounds_;
    // Updated by Embree's memory monitor callback while building, read afterwards.
    std::atomic<int64_t> embreeBytesLive_{0};
    size_t embreeBytes_ = 0;
};

// Traces rays[begin, end) with the calls the integrator uses; returns how many hit / were
// occluded (so the work cannot be optimised away). Thread-safe; split ranges across threads.
uint64_t traceRecordedRays(const EmbreeScene& scene, const std::vector<RecordedRay>& rays,
                           size_t begin, size_t end);

}  // namespace pg
