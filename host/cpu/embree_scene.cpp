#include "host/cpu/embree_scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <embree3/rtcore.h>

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

}  // namespace

EmbreeScene::EmbreeScene(const Scene& scene) {
    try {
        build(scene);
    } catch (...) {
        // A bad mesh must not leak the device and the half-built scene (the destructor of an
        // object whose constructor threw never runs).
        if (scene_ != nullptr) rtcReleaseScene(scene_);
        if (device_ != nullptr) rtcReleaseDevice(device_);
        throw;
    }
}

void EmbreeScene::build(const Scene& scene) {
    device_ = rtcNewDevice("verbose=0");
    if (device_ == nullptr) {
        throw std::runtime_error("Embree: rtcNewDevice failed (error " +
                                 std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    }
    scene_ = rtcNewScene(device_);
    // Robust mode: no traversal shortcuts that trade accuracy for speed (the ray-offset error
    // bounds assume a careful intersector).
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);

    for (size_t meshIndex = 0; meshIndex < scene.meshes.size(); ++meshIndex) {
        const Mesh& mesh = scene.meshes[meshIndex];
        if (mesh.triangles.empty() || mesh.positions.empty()) continue;
        checkMesh(mesh, meshIndex);
        RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
            geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
            mesh.positions.size()));
        auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
            geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t),
            mesh.triangles.size()));
        try {
            throwOnDeviceError(device_, "allocating mesh buffers");
        } catch (...) {
            rtcReleaseGeometry(geometry);
            throw;
        }
        std::memcpy(vertices, mesh.positions.data(), mesh.positions.size() * 3 * sizeof(float));
        std::memcpy(indices, mesh.triangles.data(), mesh.triangles.size() * 3 * sizeof(uint32_t));
        rtcCommitGeometry(geometry);
        rtcAttachGeometryByID(scene_, geometry, unsigned(meshIndex));
        rtcReleaseGeometry(geometry);
        throwOnDeviceError(device_, ("building mesh '" + mesh.name + "'").c_str());
    }
    rtcCommitScene(scene_);
    throwOnDeviceError(device_, "building the scene BVH");
    bounds_ = computeSceneBounds(scene);
}

EmbreeScene::~EmbreeScene() {
    if (scene_ != nullptr) rtcReleaseScene(scene_);
    if (device_ != nullptr) rtcReleaseDevice(device_);
}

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
    result.meshIndex = rayHit.hit.geomID;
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
