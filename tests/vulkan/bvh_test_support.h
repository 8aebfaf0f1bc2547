// Shared helpers of the BVH tests (tests/vulkan/bvh_*_test.cpp): comparing device traversal
// results with Embree under the agreed tolerance, the shared scenes to test on, and small
// hand-made meshes.
//
// Agreement (per ray, relative tolerance kBvhTolerance = 1e-5):
//  - closest-hit rays: both miss, or both hit the same triangle at t within 1e-5 relative, or
//    both hit different triangles at t within 1e-5 relative (a tie: either is acceptable);
//    a hit on one side only is accepted when its t lies within 1e-5 relative of tMin or tMax
//    (the tolerance band);
//  - occlusion rays: the same answer, or different answers when Embree finds nothing on the
//    interval shrunk by the tolerance at both ends but something on the interval grown by it.
// Anything else is a mismatch.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "host/cpu/embree_scene.h"
#include "host/recorded_ray.h"
#include "host/vulkan/bvh_builder.h"
#include "host/vulkan/device_ray_tracer.h"
#include "scenes/scene.h"

namespace pg::vk::test {

constexpr float kBvhTolerance = 1e-5f;

struct BvhAgreement {
    size_t rays = 0, closestRays = 0, occlusionRays = 0;
    size_t hits = 0, occluded = 0;     // by Embree
    size_t ties = 0, bandCases = 0;    // accepted differences
    size_t mismatches = 0;
    double worstRelativeT = 0.0;       // over hits of the same triangle
    double worstBarycentric = 0.0;     // |u - u'| + |v - v'| over hits of the same triangle
    std::vector<std::string> examples;  // the first mismatches, described

    void add(const BvhAgreement& other) {
        rays += other.rays;
        closestRays += other.closestRays;
        occlusionRays += other.occlusionRays;
        hits += other.hits;
        occluded += other.occluded;
        ties += other.ties;
        bandCases += other.bandCases;
        mismatches += other.mismatches;
        worstRelativeT = std::max(worstRelativeT, other.worstRelativeT);
        worstBarycentric = std::max(worstBarycentric, other.worstBarycentric);
        for (const std::string& e : other.examples)
            if (examples.size() < 8) examples.push_back(e);
    }
    std::string summary() const {
        char text[320];
        std::snprintf(text, sizeof text,
                      "%zu rays (%zu closest, %zu occlusion): Embree hits %zu, occluded %zu; "
                      "mismatches %zu, ties %zu, tolerance-band cases %zu; worst relative t "
                      "difference %.3g, worst barycentric difference %.3g",
                      rays, closestRays, occlusionRays, hits, occluded, mismatches, ties, bandCases,
                      worstRelativeT, worstBarycentric);
        return text;
    }
};

inline bool withinRelative(float a, float b, float tolerance) {
    if (a == b) return true;  // also both +inf
    if (std::isinf(a) || std::isinf(b)) return false;
    return std::abs(double(a) - double(b)) <= double(tolerance) * std::max(std::abs(double(a)), std::abs(double(b)));
}

inline std::string describeRay(const RecordedRay& ray) {
    char text[256];
    std::snprintf(text, sizeof text, "o=(%.9g, %.9g, %.9g) d=(%.9g, %.9g, %.9g) t=[%.9g, %.9g]%s",
                  ray.origin.x, ray.origin.y, ray.origin.z, ray.direction.x, ray.direction.y,
                  ray.direction.z, ray.tMin, ray.tMax, ray.occlusion ? " occlusion" : "");
    return text;
}

// Compares device results with Embree for every ray (see the top of this file).
inline BvhAgreement compareWithEmbree(const EmbreeScene& embree, const SceneTriangles& triangles,
                                      const std::vector<RecordedRay>& rays,
                                      const std::vector<DeviceRayResult>& results) {
    BvhAgreement agreement;
    const float eps = kBvhTolerance;
    auto fail = [&](const RecordedRay& ray, const std::string& what) {
        ++agreement.mismatches;
        if (agreement.examples.size() < 8) agreement.examples.push_back(describeRay(ray) + ": " + what);
    };
    for (size_t i = 0; i < rays.size(); ++i) {
        const RecordedRay& ray = rays[i];
        const DeviceRayResult& device = results[i];
        ++agreement.rays;
        if (ray.occlusion) {
            ++agreement.occlusionRays;
            const bool reference = embree.occluded(ray.origin, ray.direction, ray.tMin, ray.tMax);
            agreement.occluded += reference ? 1 : 0;
            if (reference == device.hit) continue;
            const bool inside = embree.occluded(ray.origin, ray.direction, ray.tMin * (1.0f + eps),
                                                ray.tMax * (1.0f - eps));
            const bool grown = embree.occluded(ray.origin, ray.direction, ray.tMin * (1.0f - eps),
                                               ray.tMax * (1.0f + eps));
            if (!inside && grown) {
                ++agreement.bandCases;
            } else {
                fail(ray, std::string("Embree occluded ") + (reference ? "yes" : "no") +
                              ", device " + (device.hit ? "yes" : "no"));
            }
            continue;
        }
        ++agreement.closestRays;
        const RayHit reference = embree.intersect(ray.origin, ray.direction, ray.tMin, ray.tMax);
        agreement.hits += reference.hit ? 1 : 0;
        if (!reference.hit && !device.hit) continue;
        if (reference.hit != device.hit) {
            const float t = reference.hit ? reference.t : device.t;
            if (withinRelative(t, ray.tMax, eps) || withinRelative(t, ray.tMin, eps)) {
                ++agreement.bandCases;
            } else {
                fail(ray, reference.hit ? "Embree hits at t=" + std::to_string(reference.t) +
                                              ", the device misses"
                                        : "the device hits triangle " +
                                              std::to_string(device.triangle) + " at t=" +
                                              std::to_string(device.t) + ", Embree misses");
            }
            continue;
        }
        const uint32_t referenceTriangle =
            triangles.globalIndex(reference.meshIndex, reference.triangleIndex);
        if (referenceTriangle != device.triangle) {
            if (withinRelative(reference.t, device.t, eps)) {
                ++agreement.ties;
            } else {
                fail(ray, "Embree hits triangle " + std::to_string(referenceTriangle) + " at t=" +
                              std::to_string(reference.t) + ", the device triangle " +
                              std::to_string(device.triangle) + " at t=" + std::to_string(device.t));
            }
            continue;
        }
        const double relative = std::abs(double(reference.t) - double(device.t)) /
                                std::max(std::abs(double(reference.t)), 1e-30);
        agreement.worstRelativeT = std::max(agreement.worstRelativeT, relative);
        agreement.worstBarycentric =
            std::max(agreement.worstBarycentric, double(std::abs(reference.u - device.u)) +
                                                     double(std::abs(reference.v - device.v)));
        if (relative > eps) {
            fail(ray, "same triangle, Embree t=" + std::to_string(reference.t) + ", device t=" +
                          std::to_string(device.t));
        }
    }
    return agreement;
}

// The first .xml (by name) of every folder of the shared scenes.
inline std::vector<std::string> sharedSceneFiles() {
    namespace fs = std::filesystem;
    std::vector<std::string> files;
    const fs::path root = fs::path(PG_SHARED_DIR) / "scenes";
    std::vector<fs::path> folders;
    for (const fs::directory_entry& entry : fs::directory_iterator(root))
        if (entry.is_directory()) folders.push_back(entry.path());
    std::sort(folders.begin(), folders.end());
    for (const fs::path& folder : folders) {
        std::vector<fs::path> scenes;
        for (const fs::directory_entry& entry : fs::directory_iterator(folder))
            if (entry.is_regular_file() && entry.path().extension() == ".xml")
                scenes.push_back(entry.path());
        std::sort(scenes.begin(), scenes.end());
        if (!scenes.empty()) files.push_back(scenes.front().string());
    }
    return files;
}

// A mesh of one axis-aligned box [lower, upper] (12 triangles over 8 shared vertices, outward
// facing, every face split along a diagonal): a closed surface.
inline Mesh makeBoxMesh(const glm::vec3& lower, const glm::vec3& upper) {
    Mesh mesh;
    mesh.name = "box";
    for (int i = 0; i < 8; ++i)
        mesh.positions.push_back(glm::vec3(i & 1 ? upper.x : lower.x, i & 2 ? upper.y : lower.y,
                                           i & 4 ? upper.z : lower.z));
    const glm::uvec4 faces[6] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                 {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const glm::uvec4& f : faces) {
        mesh.triangles.push_back({f.x, f.y, f.z});
        mesh.triangles.push_back({f.x, f.z, f.w});
    }
    mesh.material = 0;
    return mesh;
}

// A closed UV sphere (shared vertices, poles as single vertices).
inline Mesh makeSphereMesh(const glm::vec3& center, float radius, int rings, int segments) {
    Mesh mesh;
    mesh.name = "sphere";
    mesh.positions.push_back(center + glm::vec3(0, 0, radius));
    for (int r = 1; r < rings; ++r) {
        const float theta = 3.14159265f * float(r) / float(rings);
        for (int s = 0; s < segments; ++s) {
            const float phi = 6.2831853f * float(s) / float(segments);
            mesh.positions.push_back(center + radius * glm::vec3(std::sin(theta) * std::cos(phi),
                                                                 std::sin(theta) * std::sin(phi),
                                                                 std::cos(theta)));
        }
    }
    mesh.positions.push_back(center - glm::vec3(0, 0, radius));
    const uint32_t south = uint32_t(mesh.positions.size() - 1);
    auto ring = [&](int r, int s) { return uint32_t(1 + (r - 1) * segments + (s % segments)); };
    for (int s = 0; s < segments; ++s) mesh.triangles.push_back({0u, ring(1, s), ring(1, s + 1)});
    for (int r = 1; r + 1 < rings; ++r) {
        for (int s = 0; s < segments; ++s) {
            mesh.triangles.push_back({ring(r, s), ring(r + 1, s), ring(r + 1, s + 1)});
            mesh.triangles.push_back({ring(r, s), ring(r + 1, s + 1), ring(r, s + 1)});
        }
    }
    for (int s = 0; s < segments; ++s)
        mesh.triangles.push_back({ring(rings - 1, s), south, ring(rings - 1, s + 1)});
    mesh.material = 0;
    return mesh;
}

// A scene of the given meshes with one diffuse material (enough for EmbreeScene and the BVH).
inline Scene makeMeshScene(std::vector<Mesh> meshes) {
    Scene scene;
    scene.addMaterial(Material{});
    for (Mesh& mesh : meshes) scene.addMesh(std::move(mesh));
    return scene;
}

}  // namespace pg::vk::test
