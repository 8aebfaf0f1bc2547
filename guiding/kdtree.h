// The kd-tree of the guiding field (Sec. 5, "Spatial Subdivision Structure"): it starts as one
// leaf covering the scene bounds; a leaf that gathered enough non-zero samples is split at the
// mean sample position along the axis of largest positional variance. Each leaf refers to one
// region (mixture + statistics) kept by the field; the tree itself only stores split planes.
//
// Node layout (flat array, root at index 0): an inner node stores its split axis (0, 1, 2) and
// position and the index of its first child; the second child follows it. A point goes to the
// left child when point[axis] < splitPosition, otherwise to the right one.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "guiding/position_statistics.h"

namespace guiding {

struct KdNode {
    static constexpr uint32_t kLeaf = 3;  // value of `axis` for leaves
    uint32_t axis = kLeaf;                 // 0, 1, 2: split axis; kLeaf: leaf
    float splitPosition = 0.0f;            // inner nodes only
    uint32_t payload = 0;                  // inner: index of the left child; leaf: region index

    bool isLeaf() const { return axis == kLeaf; }
};

struct SplitPlane {
    int axis = 0;
    float position = 0.0f;
};

// Chooses the split of a leaf from its position statistics (Sec. 5): the axis of largest variance
// and the mean position along it. Returns nothing when the samples cannot be separated (fewer
// than 2 samples, all positions identical, or the mean rounds to a float that would leave one
// side empty and no float in between exists). The returned position always satisfies
// bounds.lower[axis] < position <= bounds.upper[axis] of the sample bounds, so both children
// receive at least one of the samples seen so far.
std::optional<SplitPlane> chooseSplitPlane(const PositionStatistics& statistics);

// The box of the points a leaf receives: lower <= p < upper on every axis (the tree sends a
// point left of a plane when p[axis] < position). For finite points contains(p) is exactly
// "findRegion(p) is this leaf"; a point with an infinite or NaN coordinate may be contained
// nowhere (+inf is not below the outermost upper bound), never in a box of another leaf.
struct RoutingBox {
    glm::vec3 lower{-std::numeric_limits<float>::infinity()};
    glm::vec3 upper{std::numeric_limits<float>::infinity()};
    bool contains(const glm::vec3& p) const {
        return p.x >= lower.x && p.x < upper.x && p.y >= lower.y && p.y < upper.y &&
               p.z >= lower.z && p.z < upper.z;
    }
};

class KdTree {
public:
    // A tree of one leaf (node 0) referring to region 0.
    KdTree();

    // Index of the leaf node containing `point` (any point, also outside the scene bounds).
    uint32_t findLeafNode(const glm::vec3& point) const;
    // Region index of the leaf containing `point`.
    uint32_t findRegion(const glm::vec3& point) const { return nodes_[findLeafNode(point)].payload; }
    // findRegion of many points: regions[i] = findRegion(pointAt(i)) for i < count. The walks
    // of 8 points go down together, without a branch per point and level, so that their loads
    // overlap (one walk is a chain of dependent loads and mispredicted branches).
    template <typename PointAt>
    void findRegions(size_t count, const PointAt& pointAt, uint32_t* regions) const;

    // Turns leaf `leafNode` into an inner node split at `plane`; the new left child refers to
    // region `leftRegion`, the right one to `rightRegion`. Returns the index of the left child
    // (the right one is that + 1). Throws std::invalid_argument if `leafNode` is not a leaf.
    uint32_t splitLeaf(uint32_t leafNode, const SplitPlane& plane, uint32_t leftRegion,
                       uint32_t rightRegion);

    // The routing box of every region (indexed by region: the leaves' payloads).
    std::vector<RoutingBox> regionRoutingBoxes() const;

    const std::vector<KdNode>& nodes() const { return nodes_; }
    size_t leafCount() const { return (nodes_.size() + 1) / 2; }

    // Replaces all nodes (load). Throws std::invalid_argument if they do not form a valid tree
    // (child indices in range and after their parent, every node reached exactly once, region
    // indices < regionCount and each used by exactly one leaf).
    void setNodes(std::vector<KdNode> nodes, uint32_t regionCount);

private:
    std::vector<KdNode> nodes_;
};

template <typename PointAt>
void KdTree::findRegions(size_t count, const PointAt& pointAt, uint32_t* regions) const {
    constexpr size_t kWalks = 8;
    const KdNode* nodes = nodes_.data();
    size_t first = 0;
    for (; first + kWalks <= count; first += kWalks) {
        // Coordinate 3 is read at leaves (axis kLeaf) and never decides anything.
        float coordinates[kWalks][4];
        uint32_t node[kWalks];
        for (size_t w = 0; w < kWalks; ++w) {
            const glm::vec3 point = pointAt(first + w);
            coordinates[w][0] = point.x;
            coordinates[w][1] = point.y;
            coordinates[w][2] = point.z;
            coordinates[w][3] = 0.0f;
            node[w] = 0;
        }
        bool descending = true;
        while (descending) {
            descending = false;
            for (size_t w = 0; w < kWalks; ++w) {
                const KdNode& current = nodes[node[w]];
                const bool leaf = current.isLeaf();
                const uint32_t child =
                    current.payload +
                    (coordinates[w][current.axis] < current.splitPosition ? 0u : 1u);
                node[w] = leaf ? node[w] : child;
                descending |= !leaf;
            }
        }
        for (size_t w = 0; w < kWalks; ++w) regions[first + w] = nodes[node[w]].payload;
    }
    for (; first < count; ++first) regions[first] = findRegion(pointAt(first));
}

}  // namespace guiding
