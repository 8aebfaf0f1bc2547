// The BVH from Embree 3's generic builder, rtcBuildBVH at RTC_BUILD_QUALITY_HIGH: binned SAH with
// spatial splits (triangles clipped to split planes by splitTriangle below, so a triangle may be
// referenced by several leaves), built on Embree's threads into nodes from its thread-local
// allocator, then copied into a BinaryBvh.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <embree3/rtcore.h>

#include "host/vulkan/bvh_builder.h"
#include "shaders/shared/bvh_layout.h"

namespace pg {
namespace {

struct EmbreeNode {
    bool leaf = false;
};

struct EmbreeInnerNode : EmbreeNode {
    BvhBounds bounds[2];
    EmbreeNode* children[2] = {nullptr, nullptr};
};

struct EmbreeLeafNode : EmbreeNode {
    BvhBounds bounds;
    uint32_t count = 0;
    uint32_t triangles[PG_BVH_MAX_LEAF_SIZE] = {};
    bool overflow = false;  // Embree gave more distinct triangles than fit (never expected)
};

BvhBounds toBounds(const RTCBounds& bounds) {
    BvhBounds result;
    result.lower = glm::vec3(bounds.lower_x, bounds.lower_y, bounds.lower_z);
    result.upper = glm::vec3(bounds.upper_x, bounds.upper_y, bounds.upper_z);
    return result;
}

void* createNode(RTCThreadLocalAllocator allocator, unsigned int childCount, void*) {
    void* memory = rtcThreadLocalAlloc(allocator, sizeof(EmbreeInnerNode), 16);
    return new (memory) EmbreeInnerNode;
}

void setNodeChildren(void* node, void** children, unsigned int childCount, void*) {
    auto* inner = static_cast<EmbreeInnerNode*>(node);
    for (unsigned int i = 0; i < childCount && i < 2; ++i)
        inner->children[i] = static_cast<EmbreeNode*>(children[i]);
}

void setNodeBounds(void* node, const RTCBounds** bounds, unsigned int childCount, void*) {
    auto* inner = static_cast<EmbreeInnerNode*>(node);
    for (unsigned int i = 0; i < childCount && i < 2; ++i) inner->bounds[i] = toBounds(*bounds[i]);
}

void* createLeaf(RTCThreadLocalAllocator allocator, const RTCBuildPrimitive* primitives,
                 size_t primitiveCount, void*) {
    void* memory = rtcThreadLocalAlloc(allocator, sizeof(EmbreeLeafNode), 16);
    auto* leaf = new (memory) EmbreeLeafNode;
    leaf->leaf = true;
    for (size_t i = 0; i < primitiveCount; ++i) {
        RTCBounds bounds{primitives[i].lower_x, primitives[i].lower_y, primitives[i].lower_z, 0.0f,
                         primitives[i].upper_x, primitives[i].upper_y, primitives[i].upper_z, 0.0f};
        leaf->bounds.extend(toBounds(bounds));
        // Two fragments of one triangle in one leaf: keep one reference.
        const uint32_t triangle = primitives[i].primID;
        if (std::find(leaf->triangles, leaf->triangles + leaf->count, triangle) !=
            leaf->triangles + leaf->count)
            continue;
        if (leaf->count == PG_BVH_MAX_LEAF_SIZE) {
            leaf->overflow = true;
            continue;
        }
        leaf->triangles[leaf->count++] = triangle;
    }
    return leaf;
}

// Bounds of the parts of the triangle on either side of the plane x[dimension] = position,
// within the fragment's current bounds. Intersection points are widened by a few ulps in the
// other two axes so that rounding never leaves a sliver of the triangle outside both parts.
void splitTriangle(const RTCBuildPrimitive* primitive, unsigned int dimension, float position,
                   RTCBounds* leftBounds, RTCBounds* rightBounds, void* userPtr) {
    const auto& triangles = *static_cast<const std::vector<BvhTriangle>*>(userPtr);
    const BvhTriangle& triangle = triangles[primitive->primID];
    const glm::vec3 vertices[3] = {triangle.p0, triangle.p1, triangle.p2};
    BvhBounds left, right;
    for (int i = 0; i < 3; ++i) {
        const glm::vec3& a = vertices[i];
        const glm::vec3& b = vertices[(i + 1) % 3];
        if (a[dimension] <= position) left.extend(a);
        if (a[dimension] >= position) right.extend(a);
        if ((a[dimension] < position && b[dimension] > position) ||
            (a[dimension] > position && b[dimension] < position)) {
            const float t = (position - a[dimension]) / (b[dimension] - a[dimension]);
            glm::vec3 crossing = a + t * (b - a);
            crossing[dimension] = position;
            const glm::vec3 error = (glm::abs(a) + glm::abs(b)) * 0x1p-20f;
            glm::vec3 lower = crossing - error, upper = crossing + error;
            lower[dimension] = upper[dimension] = position;
            for (BvhBounds* side : {&left, &right}) {
                side->extend(lower);
                side->extend(upper);
            }
        }
    }
    const glm::vec3 fragmentLower(primitive->lower_x, primitive->lower_y, primitive->lower_z);
    const glm::vec3 fragmentUpper(primitive->upper_x, primitive->upper_y, primitive->upper_z);
    for (BvhBounds* side : {&left, &right}) {
        side->lower = glm::max(side->lower, fragmentLower);
        side->upper = glm::min(side->upper, fragmentUpper);
    }
    *leftBounds = {left.lower.x, left.lower.y, left.lower.z, 0.0f,
                   left.upper.x, left.upper.y, left.upper.z, 0.0f};
    *rightBounds = {right.lower.x, right.lower.y, right.lower.z, 0.0f,
                    right.upper.x, right.upper.y, right.upper.z, 0.0f};
}

// Copies the tree below `node` (whose box is `bounds`) into `bvh`; returns its index.
uint32_t copyNode(const EmbreeNode* node, const BvhBounds& bounds, BinaryBvh& bvh) {
    const uint32_t index = uint32_t(bvh.nodes.size());
    bvh.nodes.emplace_back();
    bvh.nodes[index].bounds = bounds;
    if (node->leaf) {
        const auto* leaf = static_cast<const EmbreeLeafNode*>(node);
        if (leaf->overflow) {
            throw std::runtime_error("Embree BVH builder: a leaf of more than " +
                                     std::to_string(PG_BVH_MAX_LEAF_SIZE) + " triangles");
        }
        bvh.nodes[index].firstReference = uint32_t(bvh.references.size());
        bvh.nodes[index].referenceCount = leaf->count;
        bvh.references.insert(bvh.references.end(), leaf->triangles, leaf->triangles + leaf->count);
        return index;
    }
    const auto* inner = static_cast<const EmbreeInnerNode*>(node);
    const uint32_t left = copyNode(inner->children[0], inner->bounds[0], bvh);
    const uint32_t right = copyNode(inner->children[1], inner->bounds[1], bvh);
    bvh.nodes[index].children[0] = left;
    bvh.nodes[index].children[1] = right;
    return index;
}

}  // namespace

BinaryBvh buildEmbreeBvh(const std::vector<BvhTriangle>& triangles, const BvhBuildOptions& options) {
    if (triangles.empty()) return {};
    const std::string config =
        "verbose=0" + (options.threads ? ",threads=" + std::to_string(options.threads) : "");
    RTCDevice device = rtcNewDevice(config.c_str());
    if (device == nullptr) {
        throw std::runtime_error("Embree BVH builder: rtcNewDevice(\"" + config + "\") failed (error " +
                                 std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    }
    RTCBVH embreeBvh = rtcNewBVH(device);
    // Spatial splits need room for the fragments: twice the triangles (Embree's advice).
    std::vector<RTCBuildPrimitive> primitives(2 * triangles.size());
    for (size_t i = 0; i < triangles.size(); ++i) {
        const BvhBounds bounds = triangleBounds(triangles[i]);
        RTCBuildPrimitive& primitive = primitives[i];
        primitive.lower_x = bounds.lower.x;
        primitive.lower_y = bounds.lower.y;
        primitive.lower_z = bounds.lower.z;
        primitive.geomID = 0;
        primitive.upper_x = bounds.upper.x;
        primitive.upper_y = bounds.upper.y;
        primitive.upper_z = bounds.upper.z;
        primitive.primID = unsigned(i);
    }
    RTCBuildArguments arguments = rtcDefaultBuildArguments();
    arguments.buildQuality = RTC_BUILD_QUALITY_HIGH;
    arguments.maxBranchingFactor = 2;
    arguments.maxDepth = options.maxDepth;
    arguments.sahBlockSize = 1;
    arguments.minLeafSize = 1;
    arguments.maxLeafSize = options.maxLeafSize;
    arguments.traversalCost = options.traversalCost;
    arguments.intersectionCost = options.intersectionCost;
    arguments.bvh = embreeBvh;
    arguments.primitives = primitives.data();
    arguments.primitiveCount = triangles.size();
    arguments.primitiveArrayCapacity = primitives.size();
    arguments.createNode = createNode;
    arguments.setNodeChildren = setNodeChildren;
    arguments.setNodeBounds = setNodeBounds;
    arguments.createLeaf = createLeaf;
    arguments.splitPrimitive = splitTriangle;
    arguments.userPtr = const_cast<std::vector<BvhTriangle>*>(&triangles);
    auto* root = static_cast<EmbreeNode*>(rtcBuildBVH(&arguments));
    const RTCError error = rtcGetDeviceError(device);
    BinaryBvh bvh;
    if (root != nullptr && error == RTC_ERROR_NONE) {
        BvhBounds rootBounds;
        if (root->leaf) {
            rootBounds = static_cast<const EmbreeLeafNode*>(root)->bounds;
        } else {
            const auto* inner = static_cast<const EmbreeInnerNode*>(root);
            rootBounds = inner->bounds[0];
            rootBounds.extend(inner->bounds[1]);
        }
        bvh.nodes.reserve(2 * triangles.size() / options.maxLeafSize + 1);
        try {
            copyNode(root, rootBounds, bvh);
        } catch (...) {
            rtcReleaseBVH(embreeBvh);
            rtcReleaseDevice(device);
            throw;
        }
    }
    rtcReleaseBVH(embreeBvh);
    rtcReleaseDevice(device);
    if (root == nullptr || error != RTC_ERROR_NONE) {
        throw std::runtime_error("Embree BVH builder: rtcBuildBVH over " +
                                 std::to_string(triangles.size()) + " triangles failed (error " +
                                 std::to_string(int(error)) + ")");
    }
    return bvh;
}

}  // namespace pg
