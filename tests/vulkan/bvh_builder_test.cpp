// The CPU side of the device BVH (no Vulkan): the global triangle numbering, both builders
// (valid trees, leaf sizes, depth limit, degenerate input, option errors) and the flattened
// quantized layout (every decoded child box contains its triangles, every triangle is reachable,
// the link rules of shaders/shared/bvh_layout.h, empty and one-triangle scenes).
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "host/vulkan/bvh_builder.h"
#include "host/vulkan/device_bvh.h"
#include "scenes/mitsuba/mitsuba_loader.h"
#include "shaders/shared/bvh_layout.h"
#include "tests/vulkan/bvh_test_support.h"

namespace pg {
namespace {

std::vector<BvhTriangle> randomTriangles(size_t count, uint64_t seed, float scale, glm::vec3 offset) {
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<BvhTriangle> triangles(count);
    for (BvhTriangle& t : triangles) {
        const glm::vec3 center = offset + scale * glm::vec3(unit(random), unit(random), unit(random));
        auto jitter = [&] {
            return center + 0.02f * scale * glm::vec3(unit(random), unit(random), unit(random));
        };
        t = {jitter(), jitter(), jitter()};
    }
    return triangles;
}

bool inside(const BvhBounds& box, const glm::vec3& p) {
    return p.x >= box.lower.x && p.y >= box.lower.y && p.z >= box.lower.z && p.x <= box.upper.x &&
           p.y <= box.upper.y && p.z <= box.upper.z;
}

// Walks the flattened BVH from the root: every stored triangle's vertices lie in every decoded
// box above it (unclipped builders), the depth stays within the stack, and the set of global
// indices reached is returned.
std::set<uint32_t> checkFlattened(const DeviceBvh& bvh, bool clipped) {
    std::set<uint32_t> reached;
    struct Item {
        uint32_t node;
        std::vector<BvhBounds> boxes;
    };
    std::vector<Item> stack{{0, {}}};
    while (!stack.empty()) {
        Item item = std::move(stack.back());
        stack.pop_back();
        EXPECT_LT(item.boxes.size(), size_t(PG_BVH_STACK_SIZE));
        const DecodedBvhNode node = decodeBvhNode(bvh, item.node);
        for (int c = 0; c < 2; ++c) {
            if (node.code[c] == PG_BVH_CODE_EMPTY) continue;
            std::vector<BvhBounds> boxes = item.boxes;
            boxes.push_back(node.bounds[c]);
            if (node.code[c] == PG_BVH_CODE_INNER) {
                EXPECT_LT(node.first[c], bvh.nodeCount());
                EXPECT_GT(node.first[c], item.node);  // children after their parent
                stack.push_back({node.first[c], boxes});
                continue;
            }
            for (uint32_t k = 0; k < node.code[c]; ++k) {
                uint32_t global = 0;
                const BvhTriangle t = storedTriangle(bvh, node.first[c] + k, &global);
                reached.insert(global);
                if (clipped) continue;
                for (const BvhBounds& box : boxes) {
                    EXPECT_TRUE(inside(box, t.p0) && inside(box, t.p1) && inside(box, t.p2))
                        << "triangle " << global << " outside a decoded box";
                }
            }
        }
    }
    return reached;
}

TEST(BvhBuilderTest, GlobalNumberingSkipsMeshesWithoutTrianglesOrPositions) {
    Mesh empty;
    empty.name = "no triangles";
    empty.positions = {glm::vec3(0.0f)};
    Mesh noPositions;
    noPositions.name = "no positions";
    noPositions.triangles = {{0, 1, 2}};
    Scene scene = vk::test::makeMeshScene(
        {vk::test::makeBoxMesh(glm::vec3(0.0f), glm::vec3(1.0f)), empty, noPositions,
         vk::test::makeSphereMesh(glm::vec3(3.0f), 1.0f, 6, 8)});
    const SceneTriangles triangles = gatherSceneTriangles(scene);
    ASSERT_EQ(triangles.firstTriangle.size(), 4u);
    EXPECT_EQ(triangles.firstTriangle[0], 0u);
    EXPECT_EQ(triangles.firstTriangle[1], SceneTriangles::kNoTriangles);
    EXPECT_EQ(triangles.firstTriangle[2], SceneTriangles::kNoTriangles);
    EXPECT_EQ(triangles.firstTriangle[3], 12u);
    EXPECT_EQ(triangles.triangles.size(), 12u + scene.meshes[3].triangles.size());
    const glm::uvec3 index = scene.meshes[3].triangles[5];
    EXPECT_EQ(triangles.triangles[triangles.globalIndex(3, 5)].p1, scene.meshes[3].positions[index.y]);

    scene.meshes[0].triangles[3] = {0, 1, 99};
    try {
        gatherSceneTriangles(scene);
        FAIL() << "an out-of-range index must be refused";
    } catch (const std::runtime_error& error) {
        EXPECT_NE(std::string(error.what()).find("mesh 0 'box'"), std::string::npos) << error.what();
        EXPECT_NE(std::string(error.what()).find("triangle 3"), std::string::npos) << error.what();
    }
}

TEST(BvhBuilderTest, BothBuildersGiveValidTreesOnASharedScene) {
    const Scene scene = loadMitsubaScene(std::string(PG_SHARED_DIR) + "/scenes/torus/scene.xml");
    const SceneTriangles triangles = gatherSceneTriangles(scene);
    for (BvhBuilderKind builder : {BvhBuilderKind::BinnedSah, BvhBuilderKind::Embree}) {
        for (uint32_t leaf : {1u, 2u, 4u, 6u}) {
            SCOPED_TRACE(std::string(bvhBuilderKindName(builder)) + ", leaf " + std::to_string(leaf));
            BvhBuildOptions options;
            options.builder = builder;
            options.maxLeafSize = leaf;
            const BinaryBvh bvh = buildBinaryBvh(triangles.triangles, options);
            const bool clipped = builder == BvhBuilderKind::Embree;
            EXPECT_EQ(validateBinaryBvh(bvh, triangles.triangles, options, clipped), "");
            const BinaryBvhStatistics stats = bvhStatistics(bvh, options);
            EXPECT_LE(stats.maxDepth, options.maxDepth);
            EXPECT_GE(stats.references, triangles.triangles.size());
            EXPECT_GT(stats.sahCost, 0.0);
            const DeviceBvh device = flattenBvh(bvh, triangles.triangles);
            EXPECT_EQ(device.nodeCount(), stats.innerNodes);  // one node per child pair
            EXPECT_EQ(device.storedTriangleCount(), stats.references);
            EXPECT_EQ(checkFlattened(device, clipped).size(), triangles.triangles.size());
        }
    }
}

TEST(BvhBuilderTest, CoincidentTrianglesStayWithinLeafSizeAndDepth) {
    // Every centroid equal: no SAH split separates them; the builder must still split.
    const std::vector<BvhTriangle> triangles(
        5000, BvhTriangle{glm::vec3(0.0f), glm::vec3(1.0f, 0.0f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f)});
    for (BvhBuilderKind builder : {BvhBuilderKind::BinnedSah, BvhBuilderKind::Embree}) {
        SCOPED_TRACE(bvhBuilderKindName(builder));
        BvhBuildOptions options;
        options.builder = builder;
        options.maxLeafSize = 2;
        const BinaryBvh bvh = buildBinaryBvh(triangles, options);
        const bool clipped = builder == BvhBuilderKind::Embree;
        EXPECT_EQ(validateBinaryBvh(bvh, triangles, options, clipped), "");
        EXPECT_LE(bvhStatistics(bvh, options).maxDepth, 14u);
        EXPECT_EQ(checkFlattened(flattenBvh(bvh, triangles), clipped).size(), triangles.size());
    }
}

TEST(BvhBuilderTest, DepthLimitIsKeptForAdversarialInput) {
    // Triangles whose sizes grow geometrically: SAH alone would peel one off per level.
    std::vector<BvhTriangle> triangles;
    for (int i = 0; i < 400; ++i) {
        const float size = std::ldexp(1.0f, i / 6);
        triangles.push_back({glm::vec3(0.0f), glm::vec3(size, 0.0f, 0.0f), glm::vec3(0.0f, size, 0.0f)});
    }
    for (BvhBuilderKind builder : {BvhBuilderKind::BinnedSah, BvhBuilderKind::Embree}) {
        SCOPED_TRACE(bvhBuilderKindName(builder));
        BvhBuildOptions options;
        options.builder = builder;
        options.maxDepth = 20;
        const BinaryBvh bvh = buildBinaryBvh(triangles, options);
        EXPECT_EQ(validateBinaryBvh(bvh, triangles, options, builder == BvhBuilderKind::Embree), "");
        EXPECT_LE(bvhStatistics(bvh, options).maxDepth, 20u);
    }
}

TEST(BvhBuilderTest, QuantizedBoxesContainSmallTrianglesFarFromTheOrigin) {
    for (float offset : {0.0f, 1e3f, 1e6f, -3e7f}) {
        SCOPED_TRACE(offset);
        const std::vector<BvhTriangle> triangles =
            randomTriangles(3000, 5, 10.0f + 1e-6f * std::abs(offset), glm::vec3(offset));
        BvhBuildOptions options;
        options.builder = BvhBuilderKind::BinnedSah;  // whole triangles in leaves: checkable
        EXPECT_EQ(checkFlattened(buildDeviceBvh(triangles, options), false).size(), triangles.size());
        options.builder = BvhBuilderKind::Embree;
        EXPECT_EQ(checkFlattened(buildDeviceBvh(triangles, options), true).size(), triangles.size());
    }
}

TEST(BvhBuilderTest, EmptyAndSingleTriangleLayouts) {
    const DeviceBvh empty = buildDeviceBvh(std::vector<BvhTriangle>{});
    ASSERT_EQ(empty.nodeCount(), 1u);
    EXPECT_EQ(empty.storedTriangleCount(), 0u);
    DecodedBvhNode root = decodeBvhNode(empty, 0);
    EXPECT_EQ(root.code[0], PG_BVH_CODE_EMPTY);
    EXPECT_EQ(root.code[1], PG_BVH_CODE_EMPTY);

    const BvhTriangle one{glm::vec3(1, 2, 3), glm::vec3(4, 2, 3), glm::vec3(1, 5, 3)};
    const DeviceBvh single = buildDeviceBvh(std::vector<BvhTriangle>{one});
    ASSERT_EQ(single.nodeCount(), 1u);
    root = decodeBvhNode(single, 0);
    EXPECT_EQ(root.code[0], 1u);
    EXPECT_EQ(root.code[1], PG_BVH_CODE_EMPTY);
    uint32_t global = 99;
    const BvhTriangle stored = storedTriangle(single, root.first[0], &global);
    EXPECT_EQ(global, 0u);
    EXPECT_EQ(stored.p2, one.p2);
    EXPECT_TRUE(inside(root.bounds[0], one.p0) && inside(root.bounds[0], one.p1) &&
                inside(root.bounds[0], one.p2));
}

TEST(BvhBuilderTest, InvalidOptionsAreRefusedNamingTheOption) {
    const std::vector<BvhTriangle> triangles = randomTriangles(10, 1, 1.0f, glm::vec3(0.0f));
    auto expectRefused = [&](BvhBuildOptions options, const std::string& name) {
        try {
            buildBinaryBvh(triangles, options);
            ADD_FAILURE() << name << " accepted";
        } catch (const std::invalid_argument& error) {
            EXPECT_NE(std::string(error.what()).find(name), std::string::npos) << error.what();
        }
    };
    BvhBuildOptions options;
    options.maxLeafSize = 0;
    expectRefused(options, "maxLeafSize");
    options.maxLeafSize = PG_BVH_MAX_LEAF_SIZE + 1;
    expectRefused(options, "maxLeafSize");
    options = {};
    options.maxDepth = PG_BVH_STACK_SIZE;
    expectRefused(options, "maxDepth");
    options = {};
    options.binCount = 1;
    expectRefused(options, "binCount");
    options = {};
    options.intersectionCost = 0.0f;
    expectRefused(options, "intersectionCost");
}

}  // namespace
}  // namespace pg
