// The scene's BVH for the device path, built on the CPU (no Vulkan here): the triangles in the
// global numbering both the BVH and the scene data use, and a binary BVH over them from one of
// two builders:
//   Embree     Embree 3's rtcBuildBVH at RTC_BUILD_QUALITY_HIGH (binned SAH with spatial splits;
//              a triangle may then be referenced by several leaves): the default;
//   BinnedSah  our own: binned SAH (Wald 2007, "On fast Construction of SAH-based Bounding Volume
//              Hierarchies"), an exact SAH sweep over the references of small nodes.
// Measured on lavapipe (Mesa 22.3.6, 2 cores, the shared scenes, bvh_benchmark.h): Embree's BVH
// traces 1.06x as fast on average (geometric mean over scenes and ray sets; 1.3x on the torus
// scene, whose long thin triangles gain from spatial splits) but builds 4-8x slower (matpreview,
// 62k triangles: 0.5-0.9 s against 0.08-0.12 s; torus, 24k: 0.22 s against 0.03-0.06 s). A render
// traces millions of rays per frame through one BVH, so the faster traversal wins; BinnedSah is
// for when build time matters more (tests, tools). Leaves of at most 3 triangles traced fastest
// (leaf sizes 1-4 within 10% of each other, 1 and 4 the slowest).
// The device layout (quantized child pairs) is made from the result by device_bvh.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scenes/scene.h"

namespace pg {

// One triangle of the scene, vertices exactly as the mesh has them.
struct BvhTriangle {
    glm::vec3 p0{0.0f}, p1{0.0f}, p2{0.0f};
};

// The scene's triangles in the global numbering: meshes in Scene::meshes order, a mesh counts
// only when it has triangles and positions (exactly the meshes EmbreeScene holds), global index
// = firstTriangle[mesh] + local index.
struct SceneTriangles {
    std::vector<BvhTriangle> triangles;
    // Per Scene::meshes entry: its first global index, or kNoTriangles when the mesh is skipped.
    std::vector<uint32_t> firstTriangle;
    static constexpr uint32_t kNoTriangles = 0xFFFFFFFFu;

    // The global index of triangle `localTriangle` of mesh `mesh` (must be a counted mesh).
    uint32_t globalIndex(uint32_t mesh, uint32_t localTriangle) const {
        return firstTriangle[mesh] + localTriangle;
    }
};

// Gathers every counted mesh's triangles. Throws std::runtime_error naming the mesh (and its
// source) when an index is out of range or a vertex is not finite, or when the scene has 2^29 or
// more triangles (the device layout's limit).
SceneTriangles gatherSceneTriangles(const Scene& scene);

// Axis-aligned box; empty when lower > upper (the default).
struct BvhBounds {
    glm::vec3 lower{3.4e38f};
    glm::vec3 upper{-3.4e38f};
    bool empty() const { return lower.x > upper.x || lower.y > upper.y || lower.z > upper.z; }
    void extend(const glm::vec3& p) {
        lower = glm::min(lower, p);
        upper = glm::max(upper, p);
    }
    void extend(const BvhBounds& b) {
        lower = glm::min(lower, b.lower);
        upper = glm::max(upper, b.upper);
    }
    // Surface area (0 for an empty box).
    float area() const {
        if (empty()) return 0.0f;
        const glm::vec3 d = upper - lower;
        return 2.0f * (d.x * d.y + d.y * d.z + d.z * d.x);
    }
};

BvhBounds triangleBounds(const BvhTriangle& triangle);

// A node of a binary BVH. Leaves have referenceCount > 0 and own
// references[firstReference, firstReference + referenceCount); inner nodes have two children.
struct BinaryBvhNode {
    BvhBounds bounds;  // contains every triangle part below the node
    uint32_t children[2] = {0, 0};
    uint32_t firstReference = 0;
    uint32_t referenceCount = 0;
    bool isLeaf() const { return referenceCount > 0; }
};

struct BinaryBvh {
    std::vector<BinaryBvhNode> nodes;  // nodes[0] is the root; empty for a scene without triangles
    std::vector<uint32_t> references;  // global triangle indices, in leaf order
};

enum class BvhBuilderKind { BinnedSah, Embree };

// "binned-sah", "embree".
const char* bvhBuilderKindName(BvhBuilderKind kind);

struct BvhBuildOptions {
    BvhBuilderKind builder = BvhBuilderKind::Embree;
    // Largest leaf, 1..PG_BVH_MAX_LEAF_SIZE (6); the SAH decides below it.
    uint32_t maxLeafSize = 3;
    // SAH costs of one box test (a child pair costs one) and one triangle test (Wald 2007's C_T,
    // C_I), relative.
    float traversalCost = 1.0f;
    float intersectionCost = 1.0f;
    // BinnedSah: bins per axis, and the node size below which every split position between
    // references is tried (an exact SAH sweep) instead of bins.
    uint32_t binCount = 32;
    uint32_t sweepBelow = 32;
    // Embree: threads of its builder (0: Embree's default, every hardware thread).
    uint32_t threads = 0;
    // Deepest leaf allowed (root: depth 0); at most PG_BVH_STACK_SIZE - 1 so the traversal stack
    // cannot overflow. BinnedSah falls back to median splits near the limit.
    uint32_t maxDepth = 60;
};

// Builds the BVH of `triangles` (global indices = positions in the vector). Throws
// std::invalid_argument naming the option for invalid options, std::runtime_error when Embree
// fails (with its error code).
BinaryBvh buildBinaryBvh(const std::vector<BvhTriangle>& triangles, const BvhBuildOptions& options);

// The two builders (buildBinaryBvh dispatches; options are checked there).
BinaryBvh buildBinnedSahBvh(const std::vector<BvhTriangle>& triangles,
                            const BvhBuildOptions& options);
BinaryBvh buildEmbreeBvh(const std::vector<BvhTriangle>& triangles, const BvhBuildOptions& options);

// Quality figures of a built BVH.
struct BinaryBvhStatistics {
    uint32_t innerNodes = 0, leaves = 0, references = 0;
    uint32_t maxDepth = 0;       // of the deepest leaf (root: 0)
    double sahCost = 0.0;        // (sum_inner A * C_T + sum_leaves A * n * C_I) / A_root
    double averageLeafSize = 0.0;
};

BinaryBvhStatistics bvhStatistics(const BinaryBvh& bvh, const BvhBuildOptions& options);

// Checks the structure: every node reached exactly once from the root, every reference a valid
// triangle, every child box inside its parent's box, depth within options.maxDepth, leaves no
// larger than options.maxLeafSize. A leaf's box must contain its triangles' boxes, unless
// `referencesMayBeClipped` (Embree's spatial splits give a leaf only the part of a triangle on its
// side of a split plane): then it must overlap each of them. Returns "" when valid, else the
// first thing wrong (naming the node).
std::string validateBinaryBvh(const BinaryBvh& bvh, const std::vector<BvhTriangle>& triangles,
                              const BvhBuildOptions& options, bool referencesMayBeClipped);

}  // namespace pg
