#include "host/cpu/embree_scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <embree3/rtcore.h>

#include "scenes/instances.h"

namespace pg {
namespace {

void throwOnDeviceError(RTCDevice device, const char* what) {
    RTCError error = rtcGetDeviceError(device);
    if (error != RTC_ERROR_NONE) {
        throw std::runtime_error(std::string("Embree error ") + std::to_string(int(error)) +
                                 " while " + what);
    }
}

// Embree must never see out-of-range indices or non-finite vertices (it would read out of
// bounds or build a broken BVH); loaders validate, this guards hand-built scenes.
void checkMesh(const Mesh& mesh, size_t meshIndex) {
    const std::string name = "mesh " + std::to_string(meshIndex) + " '" + mesh.name + "'" +
                             (mesh.source.file.empty() ? "" : " (" + mesh.source.str() + ")");
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
        const glm::vec3& p = mesh.positions[v];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
            throw std::runtime_error(name + ": vertex " + std::to_string(v) + " is not finite");
        }
    }
    const size_t vertexCount = mesh.positions.size();
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        const glm::uvec3& tri = mesh.triangles[t];
        if (tri.x >= vertexCount || tri.y >= vertexCount || tri.z >= vertexCount) {
            throw std::runtime_error(name + ": triangle " + std::to_string(t) + " indexes vertex " +
                                     std::to_string(std::max(tri.x, std::max(tri.y, tri.z))) +
                                     " of " + std::to_string(vertexCount));
        }
    }
    if ((!mesh.normals.empty() && mesh.normals.size() != vertexCount) ||
        (!mesh.uvs.empty() && mesh.uvs.size() != vertexCount)) {
        throw std::runtime_error(name + ": " + std::to_string(mesh.normals.size()) + " normals and " +
                                 std::to_string(mesh.uvs.size()) + " uvs for " +
                                 std::to_string(vertexCount) + " vertices");
    }
}

// Counts Embree's allocations (bytes > 0) and frees (bytes < 0) into an atomic; allows them all.
bool countEmbreeMemory(void* live, ssize_t bytes, bool /*post*/) {
    static_cast<std::atomic<int64_t>*>(live)->fetch_add(int64_t(bytes), std::memory_order_relaxed);
    return true;
}

RTCScene newRobustScene(RTCDevice device) {
    RTCScene scene = rtcNewScene(device);
    // Robust mode: no traversal shortcuts that trade accuracy for speed (the ray-offset error
    // bounds assume a careful intersector).
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    return scene;
}

// Attaches `mesh` (checked) to `scene` as triangle geometry `id`.
void attachMesh(RTCDevice device, RTCScene scene, const Mesh& mesh, size_t meshIndex, unsigned id) {
    checkMesh(mesh, meshIndex);
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), mesh.positions.size()));
    auto* indices = static_cast<uint32_t*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(uint32_t), mesh.triangles.size()));
    try {
        throwOnDeviceError(device, "allocating mesh buffers");
    } catch (...) {
        rtcReleaseGeometry(geometry);
        throw;
    }
    std::memcpy(vertices, mesh.positions.data(), mesh.positions.size() * 3 * sizeof(float));
    std::memcpy(indices, mesh.triangles.data(), mesh.triangles.size() * 3 * sizeof(uint32_t));
    rtcCommitGeometry(geometry);
    rtcAttachGeometryByID(scene, geometry, id);
    rtcReleaseGeometry(geometry);
    throwOnDeviceError(device, ("building mesh '" + mesh.name + "'").c_str());
}

}  // namespace

EmbreeScene::EmbreeScene(const Scene& scene) {
    try {
        build(scene);
    } catch (...) {
        // A bad mesh must not leak the device and the half-built scenes (the destructor of an
        // object whose constructor threw never runs).
        release();
        throw;
    }
}

void EmbreeScene::release() {
    for (RTCScene group : groupScenes_)
        if (group != nullptr) rtcReleaseScene(group);
    groupScenes_.clear();
    if (scene_ != nullptr) rtcReleaseScene(scene_);
    if (device_ != nullptr) rtcReleaseDevice(device_);
    scene_ = nullptr;
    device_ = nullptr;
}

void EmbreeScene::build(const Scene& scene) {
    device_ = rtcNewDevice("verbose=0");
    if (device_ == nullptr) {
        throw std::runtime_error("Embree: rtcNewDevice failed (error " +
                                 std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    }
    rtcSetDeviceMemoryMonitorFunction(device_, countEmbreeMemory, &embreeBytesLive_);
    scene_ = newRobustScene(device_);
    meshCount_ = uint32_t(scene.meshes.size());
    if (uint64_t(scene.meshes.size()) + scene.instances.size() >= RTC_INVALID_GEOMETRY_ID)
        throw std::runtime_error("Embree: " + std::to_string(scene.meshes.size()) + " meshes and " +
                                 std::to_string(scene.instances.size()) +
                                 " instances exceed its geometry ids");

    for (size_t meshIndex = 0; meshIndex < scene.meshes.size(); ++meshIndex) {
        const Mesh& mesh = scene.meshes[meshIndex];
        if (!isWorldMesh(mesh) || !mesh.drawsTriangles()) continue;
        attachMesh(device_, scene_, mesh, meshIndex, unsigned(meshIndex));
    }

    groupMeshes_.resize(scene.instanceGroups.size());
    for (size_t g = 0; g < scene.instanceGroups.size(); ++g) {
        RTCScene group = groupScenes_.emplace_back(newRobustScene(device_));
        for (const int32_t meshIndex : scene.instanceGroups[g].meshes) {
            const Mesh& mesh = scene.meshes[size_t(meshIndex)];
            if (!mesh.drawsTriangles()) continue;
            attachMesh(device_, group, mesh, size_t(meshIndex), unsigned(groupMeshes_[g].size()));
            groupMeshes_[g].push_back(uint32_t(meshIndex));
        }
        rtcCommitScene(group);
        throwOnDeviceError(
            device_, ("building instance group '" + scene.instanceGroups[g].name + "'").c_str());
    }

    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const Instance& instance = scene.instances[i];
        groupOfInstance_.push_back(instance.group);
        RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
        rtcSetGeometryInstancedScene(geometry, groupScenes_[size_t(instance.group)]);
        rtcSetGeometryTransform(geometry, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR,
                                &instance.toWorld[0][0]);
        rtcCommitGeometry(geometry);
        rtcAttachGeometryByID(scene_, geometry, unsigned(meshCount_ + i));
        rtcReleaseGeometry(geometry);
        throwOnDeviceError(device_, ("placing instance '" + instance.name + "'").c_str());
    }
    rtcCommitScene(scene_);
    throwOnDeviceError(device_, "building the scene BVH");
    bounds_ = computeSceneBounds(scene);
    embreeBytes_ = size_t(std::max<int64_t>(embreeBytesLive_.load(), 0));
}

EmbreeScene::~EmbreeScene() { release(); }

RayHit EmbreeScene::intersect(const glm::vec3& origin, const glm::vec3& direction, float tMin,
                              float tMax) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rayHit;
    rayHit.ray.org_x = origin.x;
    rayHit.ray.org_y = origin.y;
    rayHit.ray.org_z = origin.z;
    rayHit.ray.dir_x = direction.x;
    rayHit.ray.dir_y = direction.y;
    rayHit.ray.dir_z = direction.z;
    rayHit.ray.tnear = tMin;
    rayHit.ray.tfar = tMax;
    rayHit.ray.time = 0.0f;
    rayHit.ray.mask = 0xFFFFFFFFu;
    rayHit.ray.id = 0;
    rayHit.ray.flags = 0;
    rayHit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rayHit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &context, &rayHit);
    RayHit result;
    if (rayHit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return result;
    result.hit = true;
    const unsigned instance = rayHit.hit.instID[0];
    if (instance == RTC_INVALID_GEOMETRY_ID) {
        result.meshIndex = rayHit.hit.geomID;
    } else {
        result.instanceIndex = int32_t(instance - meshCount_);
        result.meshIndex =
            groupMeshes_[size_t(groupOfInstance_[size_t(result.instanceIndex)])][rayHit.hit.geomID];
    }
    result.triangleIndex = rayHit.hit.primID;
    result.u = rayHit.hit.u;
    result.v = rayHit.hit.v;
    result.t = rayHit.ray.tfar;
    return result;
}

bool EmbreeScene::occluded(const glm::vec3& origin, const glm::vec3& direction, float tMin,
                           float tMax) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray;
    ray.org_x = origin.x;
    ray.org_y = origin.y;
    ray.org_z = origin.z;
    ray.dir_x = direction.x;
    ray.dir_y = direction.y;
    ray.dir_z = direction.z;
    ray.tnear = tMin;
    ray.tfar = tMax;
    ray.time = 0.0f;
    ray.mask = 0xFFFFFFFFu;
    ray.id = 0;
    ray.flags = 0;
    rtcOccluded1(scene_, &context, &ray);
    // Embree sets tfar to -inf when it finds an occluder.
    return ray.tfar == -std::numeric_limits<float>::infinity();
}

uint64_t traceRecordedRays(const EmbreeScene& scene, const std::vector<RecordedRay>& rays,
                           size_t begin, size_t end) {
    uint64_t found = 0;
    end = std::min(end, rays.size());
    for (size_t i = begin; i < end; ++i) {
        const RecordedRay& ray = rays[i];
        if (ray.occlusion) {
            found += scene.occluded(ray.origin, ray.direction, ray.tMin, ray.tMax) ? 1 : 0;
        } else {
            found += scene.intersect(ray.origin, ray.direction, ray.tMin, ray.tMax).hit ? 1 : 0;
        }
    }
    return found;
}

}  // namespace pg
