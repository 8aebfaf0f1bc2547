// The device BVH traversal (shaders/include/bvh_traversal.glsl over host/vulkan/device_bvh.h)
// against Embree (host/cpu/embree_scene.h, robust mode) on every shared scene: 10^5 random rays
// per scene (camera rays through random film positions, rays from random surface points in
// random directions, shadow segments between random surface points), each traced as a
// closest-hit query and as an occlusion query, with both builders. The agreement rule is in
// bvh_test_support.h; mismatches must be 0 (ties and tolerance-band cases are counted and
// printed). Also: the storage-buffer variant and other workgroup sizes give identical results.
#include <chrono>
#include <cstdio>

#include <gtest/gtest.h>

#include "host/cpu/embree_scene.h"
#include "host/vulkan/bvh_ray_sets.h"
#include "host/vulkan/device_bvh.h"
#include "host/vulkan/device_ray_tracer.h"
#include "scenes/mitsuba/mitsuba_loader.h"
#include "tests/vulkan/bvh_test_support.h"
#include "tests/vulkan/vulkan_test_support.h"

namespace pg::vk {
namespace {

class BvhConsistencyTest : public test::VulkanTest {};

constexpr size_t kRaysPerScene = 100000;

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// kRaysPerScene rays (a third of each kind), then the same rays with the query kind flipped.
std::vector<RecordedRay> consistencyRays(const Scene& scene, const SceneTriangles& triangles,
                                         uint64_t seed) {
    const size_t third = kRaysPerScene / 3;
    std::vector<RecordedRay> rays = randomCameraRays(scene, kRaysPerScene - 2 * third, seed);
    for (const RecordedRay& ray : randomSurfaceRays(triangles.triangles, third, seed + 1))
        rays.push_back(ray);
    for (const RecordedRay& ray : randomShadowSegments(triangles.triangles, third, seed + 2))
        rays.push_back(ray);
    const size_t count = rays.size();
    for (size_t i = 0; i < count; ++i) {
        RecordedRay flipped = rays[i];
        flipped.occlusion = !flipped.occlusion;
        rays.push_back(flipped);
    }
    return rays;
}

TEST_F(BvhConsistencyTest, SharedScenesAgreeWithEmbree) {
    const std::vector<std::string> files = test::sharedSceneFiles();
    ASSERT_GE(files.size(), 5u) << "expected the shared scenes under " << PG_SHARED_DIR;
    test::BvhAgreement total;
    for (const std::string& file : files) {
        SCOPED_TRACE(file);
        const Scene scene = loadMitsubaScene(file);
        const SceneTriangles triangles = gatherSceneTriangles(scene);
        auto start = std::chrono::steady_clock::now();
        const EmbreeScene embree(scene);
        const double embreeBuild = secondsSince(start);
        const std::vector<RecordedRay> rays = consistencyRays(scene, triangles, 20240611);
        for (BvhBuilderKind builder : {BvhBuilderKind::BinnedSah, BvhBuilderKind::Embree}) {
            SCOPED_TRACE(bvhBuilderKindName(builder));
            BvhBuildOptions options;
            options.builder = builder;
            const DeviceBvh bvh = buildDeviceBvh(triangles.triangles, options);
            DeviceRayTracer tracer(context(), bvh);
            start = std::chrono::steady_clock::now();
            const std::vector<DeviceRayResult> results = tracer.trace(rays);
            const double traceSeconds = secondsSince(start);
            start = std::chrono::steady_clock::now();
            const test::BvhAgreement agreement =
                test::compareWithEmbree(embree, triangles, rays, results);
            const double compareSeconds = secondsSince(start);
            std::printf("[bvh] %s, %s: %zu triangles, %u nodes, build %.1f ms (Embree scene %.1f "
                        "ms), device trace %.0f ms, Embree %.0f ms\n[bvh]   %s\n",
                        file.c_str(), bvhBuilderKindName(builder), triangles.triangles.size(),
                        bvh.nodeCount(), 1e3 * bvh.buildSeconds, 1e3 * embreeBuild,
                        1e3 * traceSeconds, 1e3 * compareSeconds, agreement.summary().c_str());
            for (const std::string& example : agreement.examples)
                std::printf("[bvh]   mismatch: %s\n", example.c_str());
            EXPECT_EQ(agreement.mismatches, 0u) << agreement.summary();
            EXPECT_LE(agreement.worstRelativeT, double(test::kBvhTolerance));
            total.add(agreement);
        }
    }
    std::printf("[bvh] all scenes: %s\n", total.summary().c_str());
    // The ray mix must exercise both answers of both queries.
    EXPECT_GT(total.hits, total.closestRays / 4);
    EXPECT_GT(total.occluded, total.occlusionRays / 10);
    EXPECT_LT(total.occluded, total.occlusionRays);
}

TEST_F(BvhConsistencyTest, StorageBuffersAndWorkgroupSizesGiveIdenticalResults) {
    const Scene scene = loadMitsubaScene(std::string(PG_SHARED_DIR) + "/scenes/torus/scene.xml");
    const SceneTriangles triangles = gatherSceneTriangles(scene);
    std::vector<RecordedRay> rays = randomSurfaceRays(triangles.triangles, 4000, 7);
    for (const RecordedRay& ray : randomShadowSegments(triangles.triangles, 4000, 8))
        rays.push_back(ray);
    const DeviceBvh bvh = buildDeviceBvh(triangles.triangles);
    const std::vector<DeviceRayResult> reference = DeviceRayTracer(context(), bvh).trace(rays);
    for (BvhBufferAccess access : {BvhBufferAccess::TexelBuffers, BvhBufferAccess::StorageBuffers}) {
        for (uint32_t workgroupSize : {32u, 64u, 256u}) {
            SCOPED_TRACE(std::string(bvhBufferAccessName(access)) + ", workgroup " +
                         std::to_string(workgroupSize));
            DeviceRayTracer tracer(context(), bvh, {workgroupSize, access});
            const std::vector<DeviceRayResult> results = tracer.trace(rays);
            ASSERT_EQ(results.size(), reference.size());
            size_t differences = 0;
            for (size_t i = 0; i < results.size(); ++i) {
                differences += results[i].hit != reference[i].hit ||
                               results[i].triangle != reference[i].triangle ||
                               results[i].t != reference[i].t || results[i].u != reference[i].u ||
                               results[i].v != reference[i].v;
            }
            EXPECT_EQ(differences, 0u);
        }
    }
}

}  // namespace
}  // namespace pg::vk
