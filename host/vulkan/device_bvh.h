// The scene's BVH in the device layout of shaders/shared/bvh_layout.h: a BinaryBvh
// (bvh_builder.h) flattened depth first into quantized child-pair nodes and triangles in BVH
// order, as texel arrays ready for upload (device_bvh_buffers.h). Pure CPU, no Vulkan.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "host/vulkan/bvh_builder.h"
#include "scenes/scene.h"

namespace pg {

struct DeviceBvh {
    std::vector<glm::uvec4> nodeTexels;      // PG_BVH_NODE_TEXELS per node, root first
    std::vector<glm::uvec4> triangleTexels;  // PG_BVH_TRIANGLE_TEXELS per stored triangle
    uint32_t sceneTriangleCount = 0;         // triangles of the scene (global indices below it)
    BvhBuildOptions options;                 // what built it
    BinaryBvhStatistics statistics;          // of the binary BVH it was flattened from
    double buildSeconds = 0.0;               // wall time of the builder
    double flattenSeconds = 0.0;             // wall time of the flattening

    uint32_t nodeCount() const { return uint32_t(nodeTexels.size() / 2); }
    // Triangles stored (>= sceneTriangleCount when spatial splits reference some twice).
    uint32_t storedTriangleCount() const { return uint32_t(triangleTexels.size() / 3); }
    size_t byteSize() const {
        return (nodeTexels.size() + triangleTexels.size()) * sizeof(glm::uvec4);
    }
};

// Flattens `bvh` over `triangles` (its references are indices into `triangles`, which are the
// global indices). Throws std::runtime_error when a leaf holds more than PG_BVH_MAX_LEAF_SIZE
// references or the node or stored-triangle count reaches 2^29.
DeviceBvh flattenBvh(const BinaryBvh& bvh, const std::vector<BvhTriangle>& triangles);

// Builds with `options` (bvh_builder.h) and flattens; fills the timings and statistics.
DeviceBvh buildDeviceBvh(const std::vector<BvhTriangle>& triangles,
                         const BvhBuildOptions& options = {});
// The same over gatherSceneTriangles(scene).
DeviceBvh buildDeviceBvh(const Scene& scene, const BvhBuildOptions& options = {});

// One node decoded the way the traversal shader reads it (for tests and tools).
struct DecodedBvhNode {
    uint32_t code[2] = {0, 0};   // PG_BVH_CODE_INNER, a leaf size, or PG_BVH_CODE_EMPTY
    uint32_t first[2] = {0, 0};  // inner: child node index; leaf: first stored triangle
    BvhBounds bounds[2];         // the dequantized child boxes (float sums as the shader forms)
};

// Decodes node `node` (< nodeCount()).
DecodedBvhNode decodeBvhNode(const DeviceBvh& bvh, uint32_t node);

// Stored triangle `slot` (< storedTriangleCount()): its vertices and global index.
BvhTriangle storedTriangle(const DeviceBvh& bvh, uint32_t slot, uint32_t* globalIndex);

}  // namespace pg
