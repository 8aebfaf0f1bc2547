// Edge cases of the device BVH traversal, each also held against Embree: a scene without
// triangles, a single triangle, rays exactly through the edges and vertices of closed boxes (no
// ray may slip through, also far from the origin), very large coordinates and far-away origins,
// axis-aligned and unnormalised directions with infinite and finite tMax.
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "host/cpu/embree_scene.h"
#include "host/vulkan/bvh_ray_sets.h"
#include "host/vulkan/device_bvh.h"
#include "host/vulkan/device_ray_tracer.h"
#include "tests/vulkan/bvh_test_support.h"
#include "tests/vulkan/vulkan_test_support.h"

namespace pg::vk {
namespace {

class BvhEdgeCaseTest : public test::VulkanTest {};

constexpr float kInfinity = std::numeric_limits<float>::infinity();

RecordedRay makeRay(glm::vec3 origin, glm::vec3 direction, float tMin, float tMax, bool occlusion) {
    RecordedRay ray;
    ray.origin = origin;
    ray.direction = direction;
    ray.tMin = tMin;
    ray.tMax = tMax;
    ray.occlusion = occlusion;
    return ray;
}

// Every ray twice: closest hit and occlusion.
std::vector<RecordedRay> bothQueries(const std::vector<RecordedRay>& rays) {
    std::vector<RecordedRay> both;
    for (const RecordedRay& ray : rays) {
        RecordedRay copy = ray;
        copy.occlusion = false;
        both.push_back(copy);
        copy.occlusion = true;
        both.push_back(copy);
    }
    return both;
}

// Traces `rays` on the device (both builders) and expects agreement with Embree; returns the
// results of the first builder.
std::vector<DeviceRayResult> traceAndCompare(VulkanContext& context, const Scene& scene,
                                             const std::vector<RecordedRay>& rays) {
    const SceneTriangles triangles = gatherSceneTriangles(scene);
    const EmbreeScene embree(scene);
    std::vector<DeviceRayResult> first;
    for (BvhBuilderKind builder : {BvhBuilderKind::BinnedSah, BvhBuilderKind::Embree}) {
        SCOPED_TRACE(bvhBuilderKindName(builder));
        BvhBuildOptions options;
        options.builder = builder;
        DeviceRayTracer tracer(context, buildDeviceBvh(triangles.triangles, options));
        std::vector<DeviceRayResult> results = tracer.trace(rays);
        const test::BvhAgreement agreement = test::compareWithEmbree(embree, triangles, rays, results);
        EXPECT_EQ(agreement.mismatches, 0u) << agreement.summary();
        for (const std::string& example : agreement.examples) ADD_FAILURE() << example;
        if (first.empty()) first = std::move(results);
    }
    return first;
}

// Points exactly on a box's surface where triangles meet: the 8 vertices, points along the 12
// edges and along the diagonal each face is split by.
std::vector<glm::vec3> boxSeamPoints(const Mesh& box) {
    std::vector<glm::vec3> points = box.positions;
    std::set<std::pair<uint32_t, uint32_t>> edges;
    for (const glm::uvec3& t : box.triangles) {
        for (int i = 0; i < 3; ++i) {
            const uint32_t a = t[i], b = t[(i + 1) % 3];
            edges.insert({std::min(a, b), std::max(a, b)});
        }
    }
    for (const auto& [a, b] : edges) {
        for (float s : {0.5f, 0.125f, 0.3f, 0.7f, 0.999f}) {
            const glm::vec3 p = box.positions[a] + s * (box.positions[b] - box.positions[a]);
            points.push_back(p);
        }
    }
    return points;
}

TEST_F(BvhEdgeCaseTest, SceneWithoutTrianglesMissesEveryRay) {
    Mesh noTriangles;
    noTriangles.name = "empty";
    noTriangles.positions = {glm::vec3(0.0f), glm::vec3(1.0f)};
    const Scene scene = test::makeMeshScene({noTriangles});
    std::mt19937_64 random(3);
    std::normal_distribution<float> normal(0.0f, 1.0f);
    std::vector<RecordedRay> rays;
    for (int i = 0; i < 500; ++i) {
        const glm::vec3 origin(normal(random), normal(random), normal(random));
        const glm::vec3 direction(normal(random), normal(random), normal(random));
        rays.push_back(makeRay(origin, direction, 0.0f, i % 2 ? kInfinity : 10.0f, i % 3 == 0));
    }
    const std::vector<DeviceRayResult> results = traceAndCompare(context(), scene, rays);
    for (const DeviceRayResult& result : results) EXPECT_FALSE(result.hit);
}

TEST_F(BvhEdgeCaseTest, SingleTriangleHitsWithEmbreesBarycentrics) {
    Mesh mesh;
    mesh.name = "triangle";
    mesh.positions = {glm::vec3(0.5f, -0.25f, 2.0f), glm::vec3(3.0f, 0.0f, 2.5f),
                      glm::vec3(0.0f, 2.0f, 1.5f)};
    mesh.triangles = {{0, 1, 2}};
    mesh.material = 0;
    const Scene scene = test::makeMeshScene({mesh});
    std::mt19937_64 random(4);
    std::uniform_real_distribution<float> unit(-0.2f, 1.2f);
    std::vector<RecordedRay> rays;
    std::vector<glm::vec2> barycentrics;
    for (int i = 0; i < 2000; ++i) {
        const float b1 = unit(random), b2 = unit(random);  // some outside the triangle
        const glm::vec3 target = (1.0f - b1 - b2) * mesh.positions[0] + b1 * mesh.positions[1] +
                                 b2 * mesh.positions[2];
        const glm::vec3 origin(unit(random), unit(random), -3.0f + unit(random));
        rays.push_back(makeRay(origin, target - origin, 0.0f, kInfinity, false));
        barycentrics.push_back({b1, b2});
    }
    const std::vector<DeviceRayResult> results = traceAndCompare(context(), scene, bothQueries(rays));
    for (size_t i = 0; i < rays.size(); ++i) {
        const glm::vec2 b = barycentrics[i];
        const bool clearlyInside = b.x > 1e-3f && b.y > 1e-3f && b.x + b.y < 1.0f - 1e-3f;
        const bool clearlyOutside = b.x < -1e-3f || b.y < -1e-3f || b.x + b.y > 1.0f + 1e-3f;
        const DeviceRayResult& closest = results[2 * i];
        if (clearlyInside) {
            ASSERT_TRUE(closest.hit) << i;
            EXPECT_EQ(closest.triangle, 0u);
            EXPECT_NEAR(closest.t, 1.0f, 1e-5f);
            EXPECT_NEAR(closest.u, b.x, 1e-4f);
            EXPECT_NEAR(closest.v, b.y, 1e-4f);
            EXPECT_TRUE(results[2 * i + 1].hit);
        } else if (clearlyOutside) {
            EXPECT_FALSE(closest.hit) << i;
            EXPECT_FALSE(results[2 * i + 1].hit) << i;
        }
    }
}

// Rays from inside a closed box through its vertices, edges and face diagonals must all hit it;
// so must rays from outside aimed at the same points from the outer side.
void expectNoLeaks(VulkanContext& context, const glm::vec3& lower, const glm::vec3& upper) {
    const Mesh box = test::makeBoxMesh(lower, upper);
    const Scene scene = test::makeMeshScene({box});
    const glm::vec3 center = 0.5f * (lower + upper);
    const glm::vec3 size = upper - lower;
    std::mt19937_64 random(11);
    std::uniform_real_distribution<float> unit(0.05f, 0.95f);
    std::vector<RecordedRay> rays;
    for (const glm::vec3& point : boxSeamPoints(box)) {
        std::vector<glm::vec3> inner = {center};
        for (int k = 0; k < 6; ++k)
            inner.push_back(lower + size * glm::vec3(unit(random), unit(random), unit(random)));
        for (const glm::vec3& origin : inner) {
            rays.push_back(makeRay(origin, point - origin, 0.0f, kInfinity, false));
            // An unnormalised direction, ending just past the surface.
            rays.push_back(makeRay(origin, 0.25f * (point - origin), 0.0f, 4.0f * 1.001f, false));
        }
        // From outside (roughly along the line from the centre), through the seam point into
        // the box: it enters at the point.
        const glm::vec3 outside =
            point + 2.0f * (point - center) + 0.05f * size * glm::vec3(0.3f, -0.2f, 0.1f);
        rays.push_back(makeRay(outside, point - outside, 0.0f, kInfinity, false));
    }
    const std::vector<RecordedRay> both = bothQueries(rays);
    const std::vector<DeviceRayResult> results = traceAndCompare(context, scene, both);
    size_t leaks = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        if (!results[2 * i].hit || !results[2 * i + 1].hit) {
            ++leaks;
            if (leaks < 5) ADD_FAILURE() << "leak: " << test::describeRay(rays[i]);
        }
    }
    EXPECT_EQ(leaks, 0u) << "of " << rays.size() << " rays";
}

TEST_F(BvhEdgeCaseTest, NoRaySlipsThroughEdgesOrVerticesOfAClosedBox) {
    expectNoLeaks(context(), glm::vec3(-1.0f), glm::vec3(1.0f));
    expectNoLeaks(context(), glm::vec3(0.1f, -0.3f, 2.7f), glm::vec3(1.3f, 0.35f, 3.1f));
}

TEST_F(BvhEdgeCaseTest, NoLeaksAndAgreementFarFromTheOrigin) {
    expectNoLeaks(context(), glm::vec3(1e6f, -2e6f, 5e5f), glm::vec3(1e6f + 96.0f, -2e6f + 40.0f, 5e5f + 17.5f));
    // A sphere and a box at 1e6, rays from their surfaces and from far away.
    const Scene scene = test::makeMeshScene(
        {test::makeSphereMesh(glm::vec3(1e6f, 1e6f, 1e6f), 50.0f, 24, 48),
         test::makeBoxMesh(glm::vec3(1e6f - 200.0f, 1e6f - 80.0f, 1e6f - 200.0f),
                           glm::vec3(1e6f + 200.0f, 1e6f - 60.0f, 1e6f + 200.0f))});
    const SceneTriangles triangles = gatherSceneTriangles(scene);
    std::vector<RecordedRay> rays = randomSurfaceRays(triangles.triangles, 3000, 21);
    for (const RecordedRay& ray : randomShadowSegments(triangles.triangles, 3000, 22)) rays.push_back(ray);
    // Origins 500-1500 units away (far from the world origin, not from the geometry: a ray whose
    // distance to a triangle exceeds ~2^16 times the triangle's size is beyond what float
    // resolves, and there Embree's own traversal and intersector disagree with each other).
    std::mt19937_64 random(23);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    for (int i = 0; i < 2000; ++i) {
        const glm::vec3 away = glm::normalize(glm::vec3(unit(random), unit(random), unit(random)));
        const glm::vec3 origin = glm::vec3(1e6f) + (1000.0f + 500.0f * unit(random)) * away;
        const glm::vec3 target = glm::vec3(1e6f) + 60.0f * glm::vec3(unit(random), unit(random), unit(random));
        rays.push_back(makeRay(origin, target - origin, 0.0f, kInfinity, false));
    }
    const std::vector<DeviceRayResult> results = traceAndCompare(context(), scene, bothQueries(rays));
    size_t hits = 0;
    for (const DeviceRayResult& result : results) hits += result.hit;
    EXPECT_GT(hits, results.size() / 4);
}

TEST_F(BvhEdgeCaseTest, AxisAlignedAndUnnormalisedDirections) {
    const Scene scene = test::makeMeshScene(
        {test::makeSphereMesh(glm::vec3(0.0f), 1.0f, 16, 32),
         test::makeBoxMesh(glm::vec3(-3.0f, -3.0f, -1.5f), glm::vec3(3.0f, 3.0f, -1.25f))});
    std::mt19937_64 random(31);
    std::uniform_real_distribution<float> unit(-2.0f, 2.0f);
    std::vector<RecordedRay> rays;
    const glm::vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int i = 0; i < 3000; ++i) {
        const glm::vec3 origin(unit(random), unit(random), 2.0f + unit(random));
        glm::vec3 direction = axes[i % 6];
        if (i % 4 == 1) direction = glm::vec3(unit(random), 0.0f, -1.0f);  // one zero component
        if (i % 4 == 2) direction = glm::vec3(-0.0f, unit(random), -std::abs(unit(random)));
        const float scale = (i % 3 == 0) ? 1e-3f : (i % 3 == 1 ? 1.0f : 1e3f);
        float tMax = kInfinity;
        if (i % 5 == 0) tMax = 2.5f / scale;  // a finite end, in units of the scaled direction
        rays.push_back(makeRay(origin, scale * direction, 0.0f, tMax, false));
    }
    const std::vector<DeviceRayResult> results = traceAndCompare(context(), scene, bothQueries(rays));
    size_t hits = 0;
    for (const DeviceRayResult& result : results) hits += result.hit;
    EXPECT_GT(hits, results.size() / 5);
}

}  // namespace
}  // namespace pg::vk
