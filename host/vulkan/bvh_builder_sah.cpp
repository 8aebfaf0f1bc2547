// Our own BVH builder: top-down binned SAH (Wald 2007, "On fast Construction of SAH-based
// Bounding Volume Hierarchies": centroids binned along each axis, the split with the lowest
// C_T + C_I (A_L N_L + A_R N_R) / A chosen among bin boundaries), an exact SAH sweep over the
// sorted references of small nodes, a leaf when its cost C_I N is no higher (and N fits a leaf),
// median splits near the depth limit. Single-threaded, deterministic.
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "host/vulkan/bvh_builder.h"

namespace pg {
namespace {

struct Reference {
    BvhBounds bounds;
    glm::vec3 centroid{0.0f};
    uint32_t triangle = 0;
};

struct Split {
    int axis = -1;
    float cost = 0.0f;
    // Binned: references with bin index < bin go left. Sweep: the first `count` references in
    // centroid order along `axis` go left.
    uint32_t bin = 0;
    uint32_t count = 0;
    bool binned = false;
};

// ceil(log2(x)) for x >= 1.
uint32_t ceilLog2(uint32_t x) {
    uint32_t levels = 0;
    while ((uint64_t(1) << levels) < x) ++levels;
    return levels;
}

class BinnedSahBuilder {
public:
    BinnedSahBuilder(const std::vector<BvhTriangle>& triangles, const BvhBuildOptions& options)
        : options_(options) {
        references_.resize(triangles.size());
        for (size_t i = 0; i < triangles.size(); ++i) {
            Reference& reference = references_[i];
            reference.bounds = triangleBounds(triangles[i]);
            reference.centroid = 0.5f * (reference.bounds.lower + reference.bounds.upper);
            reference.triangle = uint32_t(i);
        }
        bvh_.nodes.reserve(2 * triangles.size() / std::max(1u, options.maxLeafSize) + 1);
        bvh_.references.reserve(triangles.size());
    }

    BinaryBvh build() {
        buildNode(0, uint32_t(references_.size()), 0);
        return std::move(bvh_);
    }

private:
    uint32_t buildNode(uint32_t begin, uint32_t end, uint32_t depth) {
        const uint32_t index = uint32_t(bvh_.nodes.size());
        bvh_.nodes.emplace_back();
        BvhBounds bounds, centroids;
        for (uint32_t i = begin; i < end; ++i) {
            bounds.extend(references_[i].bounds);
            centroids.extend(references_[i].centroid);
        }
        bvh_.nodes[index].bounds = bounds;
        const uint32_t count = end - begin;

        uint32_t middle = begin;
        const uint32_t levelsNeeded =
            ceilLog2((count + options_.maxLeafSize - 1) / options_.maxLeafSize);
        if (count > options_.maxLeafSize && depth + levelsNeeded + 1 >= options_.maxDepth) {
            middle = medianSplit(begin, end, centroids);
        } else if (count > 1 && (count > options_.maxLeafSize || depth < options_.maxDepth)) {
            const Split split = count <= options_.sweepBelow ? sweepSplit(begin, end)
                                                             : binnedSplit(begin, end, centroids);
            const float leafCost = options_.intersectionCost * float(count);
            if (count <= options_.maxLeafSize && (split.axis < 0 || leafCost <= split.cost)) {
                return makeLeaf(index, begin, end);
            }
            middle = split.axis < 0 ? begin + count / 2 : partition(begin, end, split, centroids);
        } else {
            return makeLeaf(index, begin, end);
        }
        const uint32_t left = buildNode(begin, middle, depth + 1);
        const uint32_t right = buildNode(middle, end, depth + 1);
        bvh_.nodes[index].children[0] = left;
        bvh_.nodes[index].children[1] = right;
        return index;
    }

    uint32_t makeLeaf(uint32_t index, uint32_t begin, uint32_t end) {
        BinaryBvhNode& node = bvh_.nodes[index];
        node.firstReference = uint32_t(bvh_.references.size());
        node.referenceCount = end - begin;
        for (uint32_t i = begin; i < end; ++i) bvh_.references.push_back(references_[i].triangle);
        return index;
    }

    float splitCost(float leftArea, uint32_t leftCount, float rightArea, uint32_t rightCount,
                    float area) const {
        return options_.traversalCost +
               options_.intersectionCost *
                   (leftArea * float(leftCount) + rightArea * float(rightCount)) / area;
    }

    // The best bin boundary over the three axes (axis -1: none, all centroids coincide).
    Split binnedSplit(uint32_t begin, uint32_t end, const BvhBounds& centroids) {
        Split best;
        const uint32_t binCount = options_.binCount;
        float area = 0.0f;
        {
            BvhBounds all;
            for (uint32_t i = begin; i < end; ++i) all.extend(references_[i].bounds);
            area = std::max(all.area(), 1e-30f);
        }
        std::vector<BvhBounds> bins(binCount);
        std::vector<uint32_t> counts(binCount);
        std::vector<float> rightAreas(binCount);
        std::vector<uint32_t> rightCounts(binCount);
        for (int axis = 0; axis < 3; ++axis) {
            const float extent = centroids.upper[axis] - centroids.lower[axis];
            if (!(extent > 0.0f)) continue;
            std::fill(bins.begin(), bins.end(), BvhBounds{});
            std::fill(counts.begin(), counts.end(), 0u);
            const float scale = float(binCount) / extent;
            for (uint32_t i = begin; i < end; ++i) {
                const uint32_t bin = binIndex(references_[i].centroid[axis], centroids.lower[axis],
                                              scale);
                bins[bin].extend(references_[i].bounds);
                ++counts[bin];
            }
            BvhBounds right;
            uint32_t rightCount = 0;
            for (uint32_t b = binCount - 1; b > 0; --b) {
                right.extend(bins[b]);
                rightCount += counts[b];
                rightAreas[b] = right.area();
                rightCounts[b] = rightCount;
            }
            BvhBounds left;
            uint32_t leftCount = 0;
            for (uint32_t b = 1; b < binCount; ++b) {
                left.extend(bins[b - 1]);
                leftCount += counts[b - 1];
                if (leftCount == 0 || rightCounts[b] == 0) continue;
                const float cost = splitCost(left.area(), leftCount, rightAreas[b], rightCounts[b],
                                             area);
                if (best.axis < 0 || cost < best.cost) {
                    best.axis = axis;
                    best.cost = cost;
                    best.bin = b;
                    best.binned = true;
                }
            }
        }
        return best;
    }

    uint32_t binIndex(float centroid, float lower, float scale) const {
        const float position = (centroid - lower) * scale;
        return std::min(options_.binCount - 1, uint32_t(std::max(0.0f, position)));
    }

    void sortAlong(uint32_t begin, uint32_t end, int axis) {
        std::sort(references_.begin() + begin, references_.begin() + end,
                  [axis](const Reference& a, const Reference& b) {
                      if (a.centroid[axis] != b.centroid[axis])
                          return a.centroid[axis] < b.centroid[axis];
                      return a.triangle < b.triangle;
                  });
    }

    // The exact SAH over every position between references sorted along each axis.
    Split sweepSplit(uint32_t begin, uint32_t end) {
        Split best;
        const uint32_t count = end - begin;
        BvhBounds all;
        for (uint32_t i = begin; i < end; ++i) all.extend(references_[i].bounds);
        const float area = std::max(all.area(), 1e-30f);
        std::vector<float> rightAreas(count);
        for (int axis = 0; axis < 3; ++axis) {
            sortAlong(begin, end, axis);
            BvhBounds right;
            for (uint32_t k = count - 1; k > 0; --k) {
                right.extend(references_[begin + k].bounds);
                rightAreas[k] = right.area();
            }
            BvhBounds left;
            for (uint32_t k = 1; k < count; ++k) {
                left.extend(references_[begin + k - 1].bounds);
                const float cost = splitCost(left.area(), k, rightAreas[k], count - k, area);
                // Equal costs (coincident references): the most balanced split, so that such
                // nodes do not peel one reference off per level.
                const bool balancer = cost == best.cost &&
                                      std::abs(int(2 * k) - int(count)) <
                                          std::abs(int(2 * best.count) - int(count));
                if (best.axis < 0 || cost < best.cost || balancer) {
                    best.axis = axis;
                    best.cost = cost;
                    best.count = k;
                    best.binned = false;
                }
            }
        }
        return best;
    }

    uint32_t partition(uint32_t begin, uint32_t end, const Split& split, const BvhBounds& centroids) {
        if (!split.binned) {
            sortAlong(begin, end, split.axis);
            return begin + split.count;
        }
        const int axis = split.axis;
        const float scale =
            float(options_.binCount) / (centroids.upper[axis] - centroids.lower[axis]);
        const float lower = centroids.lower[axis];
        auto middle = std::partition(references_.begin() + begin, references_.begin() + end,
                                     [&](const Reference& reference) {
                                         return binIndex(reference.centroid[axis], lower, scale) <
                                                split.bin;
                                     });
        return uint32_t(middle - references_.begin());
    }

    // Halves the references along the widest centroid axis (keeps the depth logarithmic).
    uint32_t medianSplit(uint32_t begin, uint32_t end, const BvhBounds& centroids) {
        const glm::vec3 extent = centroids.upper - centroids.lower;
        const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
        const uint32_t middle = begin + (end - begin) / 2;
        std::nth_element(references_.begin() + begin, references_.begin() + middle,
                         references_.begin() + end, [axis](const Reference& a, const Reference& b) {
                             if (a.centroid[axis] != b.centroid[axis])
                                 return a.centroid[axis] < b.centroid[axis];
                             return a.triangle < b.triangle;
                         });
        return middle;
    }

    const BvhBuildOptions& options_;
    std::vector<Reference> references_;
    BinaryBvh bvh_;
};

}  // namespace

BinaryBvh buildBinnedSahBvh(const std::vector<BvhTriangle>& triangles,
                            const BvhBuildOptions& options) {
    if (triangles.empty()) return {};
    return BinnedSahBuilder(triangles, options).build();
}

}  // namespace pg
