// Running statistics of the sample positions that fell into one spatial region (Sec. 5,
// "Spatial Subdivision Structure"): count, mean, per-axis variance and bounding box. They decide
// where a region is split (mean, axis of largest variance) and how far samples are splatted
// (bounding box).
//
// Numerics: everything is accumulated in double relative to a pivot (the first position ever
// added), batches are combined with Chan et al.'s pairwise update of (count, mean, M2). With
// scene coordinates around 1e6 and regions a millimetre wide the variance keeps ~9 significant
// digits, where float sums of squares would return noise or negative values.
#pragma once

#include <cstdint>
#include <limits>
#include <span>

#include <glm/glm.hpp>

namespace guiding {

// Axis-aligned box; empty when lower > upper on any axis (the default).
struct PositionBounds {
    glm::vec3 lower{std::numeric_limits<float>::infinity()};
    glm::vec3 upper{-std::numeric_limits<float>::infinity()};

    bool empty() const { return lower.x > upper.x || lower.y > upper.y || lower.z > upper.z; }
    void extend(const glm::vec3& point) {
        lower = glm::min(lower, point);
        upper = glm::max(upper, point);
    }
    void extend(const PositionBounds& other) {
        lower = glm::min(lower, other.lower);
        upper = glm::max(upper, other.upper);
    }
    // The intersection with `other` (empty if they do not overlap).
    PositionBounds intersect(const PositionBounds& other) const {
        PositionBounds result;
        result.lower = glm::max(lower, other.lower);
        result.upper = glm::min(upper, other.upper);
        return result;
    }
    // Extent per axis (0 for an empty box).
    glm::vec3 extent() const { return empty() ? glm::vec3(0.0f) : upper - lower; }
};

class PositionStatistics {
public:
    // Adds one position (finite coordinates expected; the field filters samples before).
    void add(const glm::vec3& position);

    // Adds a batch of positions: two passes (batch mean, then batch M2) and one pairwise merge,
    // which is both faster and more accurate than one Welford step per sample.
    // Returns nothing; positions must be finite.
    void addBatch(std::span<const glm::vec3> positions);

    // Merges the statistics of another, disjoint set of positions (Chan et al. 1979).
    void merge(const PositionStatistics& other);

    uint64_t count() const { return count_; }
    // Mean position (double; undefined for count() == 0, returns the pivot then).
    glm::dvec3 mean() const { return pivot_ + meanOffset_; }
    // Population variance per axis (0 when count() < 2).
    glm::dvec3 variance() const;
    const PositionBounds& bounds() const { return bounds_; }

    // Raw state, for exact save/load.
    struct State {
        uint64_t count = 0;
        glm::dvec3 pivot{0.0};
        glm::dvec3 meanOffset{0.0};  // mean - pivot
        glm::dvec3 m2{0.0};          // sum of squared deviations from the mean
        PositionBounds bounds;
    };
    State state() const { return {count_, pivot_, meanOffset_, m2_, bounds_}; }
    static PositionStatistics fromState(const State& state);

private:
    uint64_t count_ = 0;
    glm::dvec3 pivot_{0.0};
    glm::dvec3 meanOffset_{0.0};
    glm::dvec3 m2_{0.0};
    PositionBounds bounds_;
};

}  // namespace guiding
