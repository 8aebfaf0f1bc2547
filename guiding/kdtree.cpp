#include "guiding/kdtree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace guiding {

std::optional<SplitPlane> chooseSplitPlane(const PositionStatistics& statistics) {
    if (statistics.count() < 2) return std::nullopt;
    const glm::dvec3 variance = statistics.variance();
    int axis = 0;
    if (variance.y > variance[axis]) axis = 1;
    if (variance.z > variance[axis]) axis = 2;
    if (!(variance[axis] > 0.0)) return std::nullopt;

    const float lower = statistics.bounds().lower[axis];
    const float upper = statistics.bounds().upper[axis];
    if (!(lower < upper)) return std::nullopt;
    // The mean lies in [lower, upper]; rounding it to float keeps it there (both are floats).
    float position = static_cast<float>(statistics.mean()[axis]);
    position = std::min(std::max(position, lower), upper);
    // Points with coordinate < position go left: a split at `lower` would leave the left empty.
    if (position <= lower) position = std::nextafter(lower, std::numeric_limits<float>::infinity());
    return SplitPlane{axis, position};
}

KdTree::KdTree() { nodes_.push_back(KdNode{KdNode::kLeaf, 0.0f, 0}); }

uint32_t KdTree::findLeafNode(const glm::vec3& point) const {
    // The coordinates as an array: glm's operator[] is a switch on the index (a branch per
    // level that the axis pattern of a random point defeats).
    const float coordinates[3] = {point.x, point.y, point.z};
    uint32_t node = 0;
    while (!nodes_[node].isLeaf()) {
        const KdNode& inner = nodes_[node];
        node = inner.payload + (coordinates[inner.axis] < inner.splitPosition ? 0u : 1u);
    }
    return node;
}

std::vector<RoutingBox> KdTree::regionRoutingBoxes() const {
    std::vector<RoutingBox> boxes(leafCount());
    // Depth-first from the root, each node with the box its ancestors' planes leave it.
    std::vector<std::pair<uint32_t, RoutingBox>> stack{{0u, RoutingBox{}}};
    while (!stack.empty()) {
        const auto [node, box] = stack.back();
        stack.pop_back();
        const KdNode& current = nodes_[node];
        if (current.isLeaf()) {
            if (current.payload < boxes.size()) boxes[current.payload] = box;
            continue;
        }
        RoutingBox left = box, right = box;
        const int axis = static_cast<int>(current.axis);
        left.upper[axis] = std::min(left.upper[axis], current.splitPosition);
        right.lower[axis] = std::max(right.lower[axis], current.splitPosition);
        stack.push_back({current.payload, left});
        stack.push_back({current.payload + 1, right});
    }
    return boxes;
}

uint32_t KdTree::splitLeaf(uint32_t leafNode, const SplitPlane& plane, uint32_t leftRegion,
                           uint32_t rightRegion) {
    if (leafNode >= nodes_.size() || !nodes_[leafNode].isLeaf())
        throw std::invalid_argument("KdTree::splitLeaf: node " + std::to_string(leafNode) +
                                    " is not a leaf");
    if (plane.axis < 0 || plane.axis > 2 || !std::isfinite(plane.position))
        throw std::invalid_argument("KdTree::splitLeaf: invalid plane (axis " +
                                    std::to_string(plane.axis) + ")");
    const auto leftChild = static_cast<uint32_t>(nodes_.size());
    nodes_.push_back(KdNode{KdNode::kLeaf, 0.0f, leftRegion});
    nodes_.push_back(KdNode{KdNode::kLeaf, 0.0f, rightRegion});
    KdNode& inner = nodes_[leafNode];
    inner.axis = static_cast<uint32_t>(plane.axis);
    inner.splitPosition = plane.position;
    inner.payload = leftChild;
    return leftChild;
}

void KdTree::setNodes(std::vector<KdNode> nodes, uint32_t regionCount) {
    auto invalid = [](const std::string& why) {
        throw std::invalid_argument("invalid kd-tree: " + why);
    };
    if (nodes.empty()) invalid("no nodes");
    if (nodes.size() % 2 == 0) invalid("even node count " + std::to_string(nodes.size()));
    std::vector<uint8_t> reached(nodes.size(), 0);
    std::vector<uint8_t> regionUsed(regionCount, 0);
    reached[0] = 1;
    // Children are stored after their parent, so one forward pass visits a node's parent first.
    for (size_t index = 0; index < nodes.size(); ++index) {
        const KdNode& node = nodes[index];
        if (!reached[index]) invalid("node " + std::to_string(index) + " is unreachable");
        if (node.isLeaf()) {
            if (node.payload >= regionCount)
                invalid("leaf " + std::to_string(index) + " refers to region " +
                        std::to_string(node.payload) + " of " + std::to_string(regionCount));
            if (regionUsed[node.payload]++)
                invalid("region " + std::to_string(node.payload) + " used by two leaves");
            continue;
        }
        if (node.axis > 2) invalid("node " + std::to_string(index) + " has axis " +
                                   std::to_string(node.axis));
        if (!std::isfinite(node.splitPosition))
            invalid("node " + std::to_string(index) + " has a non-finite split position");
        if (node.payload <= index || node.payload + 1 >= nodes.size())
            invalid("node " + std::to_string(index) + " has child index " +
                    std::to_string(node.payload));
        if (reached[node.payload] || reached[node.payload + 1])
            invalid("node " + std::to_string(index) + " shares children");
        reached[node.payload] = reached[node.payload + 1] = 1;
    }
    for (uint32_t region = 0; region < regionCount; ++region)
        if (!regionUsed[region]) invalid("region " + std::to_string(region) + " has no leaf");
    nodes_ = std::move(nodes);
}

}  // namespace guiding
