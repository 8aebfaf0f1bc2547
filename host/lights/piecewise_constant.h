// Piecewise-constant distributions on [0, 1) and [0, 1)^2, sampled by CDF inversion: light
// selection (discrete), the triangles of an area light (discrete) and environment maps (2D).
// Pure data + pure functions, so the Vulkan path can upload the same tables: the sampling
// arithmetic is shaders/shared/piecewise_constant_shared.h's, which the shaders run on the very
// same tables (host/vulkan/device_scene.cpp copies table()).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "shaders/shared/scene_layout.h"

namespace pg {

class PiecewiseConstant1D {
public:
    PiecewiseConstant1D() = default;
    // `values`: n >= 1 non-negative finite bin weights (throws std::invalid_argument otherwise).
    // When all are zero the distribution is uniform and integral() is 0.
    explicit PiecewiseConstant1D(std::vector<float> values);

    int size() const { return count_; }
    // Mean of the bin weights over [0, 1) (sum / n); 0 when all weights are zero.
    float integral() const { return integral_; }
    // Probability of bin `index` in sampleDiscrete.
    float discreteProbability(int index) const;
    // Density at x in [0, 1) of sampleContinuous (x outside gives 0).
    float pdf(float x) const;

    // Bin chosen with probability proportional to its weight; `probability` receives it and
    // `remapped` (optional) the position of u within the bin, again uniform in [0, 1).
    int sampleDiscrete(float u, float* probability, float* remapped = nullptr) const;
    // x in [0, 1) with density values[bin] / integral (piecewise constant); `density` receives
    // it and `bin` (optional) the bin.
    float sampleContinuous(float u, float* density, int* bin = nullptr) const;

    // The table the shared functions read: the n bin weights (uniform 1 when all inputs were
    // zero), then the n + 1 CDF values cdf[0] = 0 <= ... <= cdf[n] = 1.
    const std::vector<float>& table() const { return table_; }
    // The record of this distribution for a copy of table() placed at `offset` of a larger
    // table (the scene's distribution buffer).
    pg_shared::SceneDistribution record(uint32_t offset) const;

private:
    std::vector<float> table_;  // weights, then CDF (see table())
    int count_ = 0;
    float integral_ = 0.0f;
    float normalizer_ = 1.0f;   // 1 / mean of the stored weights
};

// Density over [0, 1)^2 proportional to a width x height table (row-major, row y covers
// y in [row / height, (row + 1) / height)): marginal over rows, conditional within a row.
class PiecewiseConstant2D {
public:
    PiecewiseConstant2D() = default;
    // `values`: width * height non-negative finite weights.
    PiecewiseConstant2D(const std::vector<float>& values, int width, int height);

    int width() const { return width_; }
    int height() const { return height_; }
    float integral() const { return marginal_.integral(); }
    // Density of sample() at p in [0, 1)^2.
    float pdf(glm::vec2 p) const;
    // A point with density pdf(point), written to `density`.
    glm::vec2 sample(glm::vec2 u, float* density) const;

    // The rows' conditionals and the marginal over rows (the Vulkan path uploads them).
    const PiecewiseConstant1D& conditional(int row) const { return conditionals_[size_t(row)]; }
    const PiecewiseConstant1D& marginal() const { return marginal_; }

private:
    int width_ = 0, height_ = 0;
    std::vector<PiecewiseConstant1D> conditionals_;  // one per row
    PiecewiseConstant1D marginal_;                  // over rows
};

}  // namespace pg
