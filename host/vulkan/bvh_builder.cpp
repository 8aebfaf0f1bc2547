#include "host/vulkan/bvh_builder.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "shaders/shared/bvh_layout.h"

namespace pg {
namespace {

std::string meshName(const Mesh& mesh, size_t meshIndex) {
    return "mesh " + std::to_string(meshIndex) + " '" + mesh.name + "'" +
           (mesh.source.file.empty() ? "" : " (" + mesh.source.str() + ")");
}

bool contains(const BvhBounds& outer, const BvhBounds& inner) {
    return outer.lower.x <= inner.lower.x && outer.lower.y <= inner.lower.y &&
           outer.lower.z <= inner.lower.z && outer.upper.x >= inner.upper.x &&
           outer.upper.y >= inner.upper.y && outer.upper.z >= inner.upper.z;
}

bool overlaps(const BvhBounds& a, const BvhBounds& b) {
    return a.lower.x <= b.upper.x && a.lower.y <= b.upper.y && a.lower.z <= b.upper.z &&
           b.lower.x <= a.upper.x && b.lower.y <= a.upper.y && b.lower.z <= a.upper.z;
}

}  // namespace

SceneTriangles gatherSceneTriangles(const Scene& scene) {
    SceneTriangles result;
    result.firstTriangle.assign(scene.meshes.size(), SceneTriangles::kNoTriangles);
    size_t total = 0;
    for (const Mesh& mesh : scene.meshes) {
        if (!mesh.triangles.empty() && !mesh.positions.empty()) total += mesh.triangles.size();
    }
    if (total >= (size_t(1) << PG_BVH_INDEX_BITS)) {
        throw std::runtime_error("device BVH: the scene has " + std::to_string(total) +
                                 " triangles; the device layout holds fewer than 2^29");
    }
    result.triangles.reserve(total);
    for (size_t meshIndex = 0; meshIndex < scene.meshes.size(); ++meshIndex) {
        const Mesh& mesh = scene.meshes[meshIndex];
        if (mesh.triangles.empty() || mesh.positions.empty()) continue;
        result.firstTriangle[meshIndex] = uint32_t(result.triangles.size());
        const size_t vertexCount = mesh.positions.size();
        for (size_t t = 0; t < mesh.triangles.size(); ++t) {
            const glm::uvec3& index = mesh.triangles[t];
            if (index.x >= vertexCount || index.y >= vertexCount || index.z >= vertexCount) {
                throw std::runtime_error(
                    "device BVH: " + meshName(mesh, meshIndex) + ": triangle " + std::to_string(t) +
                    " indexes vertex " + std::to_string(std::max(index.x, std::max(index.y, index.z))) +
                    " of " + std::to_string(vertexCount));
            }
            BvhTriangle triangle{mesh.positions[index.x], mesh.positions[index.y],
                                 mesh.positions[index.z]};
            for (const glm::vec3& p : {triangle.p0, triangle.p1, triangle.p2}) {
                if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
                    throw std::runtime_error("device BVH: " + meshName(mesh, meshIndex) +
                                             ": triangle " + std::to_string(t) +
                                             " has a vertex that is not finite");
                }
            }
            result.triangles.push_back(triangle);
        }
    }
    return result;
}

BvhBounds triangleBounds(const BvhTriangle& triangle) {
    BvhBounds bounds;
    bounds.extend(triangle.p0);
    bounds.extend(triangle.p1);
    bounds.extend(triangle.p2);
    return bounds;
}

const char* bvhBuilderKindName(BvhBuilderKind kind) {
    switch (kind) {
        case BvhBuilderKind::BinnedSah: return "binned-sah";
        case BvhBuilderKind::Embree: return "embree";
    }
    return "unknown";
}

BinaryBvh buildBinaryBvh(const std::vector<BvhTriangle>& triangles, const BvhBuildOptions& options) {
    if (options.maxLeafSize < 1 || options.maxLeafSize > PG_BVH_MAX_LEAF_SIZE) {
        throw std::invalid_argument("BvhBuildOptions::maxLeafSize must be in 1.." +
                                    std::to_string(PG_BVH_MAX_LEAF_SIZE) + ", got " +
                                    std::to_string(options.maxLeafSize));
    }
    if (options.maxDepth < 1 || options.maxDepth >= uint32_t(PG_BVH_STACK_SIZE)) {
        throw std::invalid_argument("BvhBuildOptions::maxDepth must be in 1.." +
                                    std::to_string(PG_BVH_STACK_SIZE - 1) + " (the traversal "
                                    "stack), got " + std::to_string(options.maxDepth));
    }
    if (!(options.traversalCost > 0.0f) || !(options.intersectionCost > 0.0f)) {
        throw std::invalid_argument("BvhBuildOptions: traversalCost and intersectionCost must be "
                                    "positive, got " + std::to_string(options.traversalCost) +
                                    " and " + std::to_string(options.intersectionCost));
    }
    if (options.binCount < 2 || options.binCount > 256) {
        throw std::invalid_argument("BvhBuildOptions::binCount must be in 2..256, got " +
                                    std::to_string(options.binCount));
    }
    if (triangles.empty()) return {};
    switch (options.builder) {
        case BvhBuilderKind::BinnedSah: return buildBinnedSahBvh(triangles, options);
        case BvhBuilderKind::Embree: return buildEmbreeBvh(triangles, options);
    }
    throw std::invalid_argument("BvhBuildOptions::builder: unknown builder " +
                                std::to_string(int(options.builder)));
}

BinaryBvhStatistics bvhStatistics(const BinaryBvh& bvh, const BvhBuildOptions& options) {
    BinaryBvhStatistics stats;
    if (bvh.nodes.empty()) return stats;
    const double rootArea = std::max(double(bvh.nodes[0].bounds.area()), 1e-30);
    struct Item {
        uint32_t node, depth;
    };
    std::vector<Item> stack{{0, 0}};
    while (!stack.empty()) {
        const Item item = stack.back();
        stack.pop_back();
        const BinaryBvhNode& node = bvh.nodes[item.node];
        const double area = double(node.bounds.area()) / rootArea;
        if (node.isLeaf()) {
            ++stats.leaves;
            stats.references += node.referenceCount;
            stats.maxDepth = std::max(stats.maxDepth, item.depth);
            stats.sahCost += area * node.referenceCount * options.intersectionCost;
        } else {
            ++stats.innerNodes;
            stats.sahCost += area * options.traversalCost;
            stack.push_back({node.children[0], item.depth + 1});
            stack.push_back({node.children[1], item.depth + 1});
        }
    }
    stats.averageLeafSize = stats.leaves ? double(stats.references) / stats.leaves : 0.0;
    return stats;
}

std::string validateBinaryBvh(const BinaryBvh& bvh, const std::vector<BvhTriangle>& triangles,
                              const BvhBuildOptions& options, bool referencesMayBeClipped) {
    if (bvh.nodes.empty()) {
        return triangles.empty() ? "" : "no nodes for " + std::to_string(triangles.size()) +
                                            " triangles";
    }
    std::vector<uint8_t> reached(bvh.nodes.size(), 0);
    std::vector<uint8_t> referenced(triangles.size(), 0);
    struct Item {
        uint32_t node, depth;
    };
    std::vector<Item> stack{{0, 0}};
    while (!stack.empty()) {
        const Item item = stack.back();
        stack.pop_back();
        const std::string name = "node " + std::to_string(item.node);
        if (item.node >= bvh.nodes.size()) return name + " does not exist";
        if (reached[item.node]++) return name + " is reached twice";
        const BinaryBvhNode& node = bvh.nodes[item.node];
        if (node.isLeaf()) {
            if (item.depth > options.maxDepth)
                return name + " is a leaf at depth " + std::to_string(item.depth);
            if (node.referenceCount > options.maxLeafSize)
                return name + " holds " + std::to_string(node.referenceCount) + " references";
            if (size_t(node.firstReference) + node.referenceCount > bvh.references.size())
                return name + " references past the end";
            for (uint32_t r = 0; r < node.referenceCount; ++r) {
                const uint32_t triangle = bvh.references[node.firstReference + r];
                if (triangle >= triangles.size())
                    return name + " references triangle " + std::to_string(triangle);
                referenced[triangle] = 1;
                const BvhBounds bounds = triangleBounds(triangles[triangle]);
                const bool inside = referencesMayBeClipped ? overlaps(node.bounds, bounds)
                                                           : contains(node.bounds, bounds);
                if (!inside)
                    return name + ": its box misses triangle " + std::to_string(triangle);
            }
        } else {
            for (uint32_t child : node.children) {
                if (child >= bvh.nodes.size())
                    return name + " has child " + std::to_string(child) + " that does not exist";
                if (!contains(node.bounds, bvh.nodes[child].bounds))
                    return name + ": its box does not contain child " + std::to_string(child);
                stack.push_back({child, item.depth + 1});
            }
        }
    }
    for (size_t n = 0; n < reached.size(); ++n) {
        if (!reached[n]) return "node " + std::to_string(n) + " is not reached from the root";
    }
    for (size_t t = 0; t < referenced.size(); ++t) {
        if (!referenced[t]) return "triangle " + std::to_string(t) + " is in no leaf";
    }
    return "";
}

}  // namespace pg
