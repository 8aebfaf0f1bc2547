// Piecewise-constant distributions on [0, 1) and [0, 1)^2, sampled by CDF inversion: light
// selection (discrete), the triangles of an area light (discrete) and environment maps (2D).
// Pure data + pure functions, so the Vulkan path can upload the same tables.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace pg {

class PiecewiseConstant1D {
public:
    PiecewiseConstant1D() = default;
    // `values`: n >= 1 non-negative finite bin weights (throws std::invalid_argument otherwise).
    // When all are zero the distribution is uniform and integral() is 0.
    explicit PiecewiseConstant1D(std::vector<float> values);

    int size() const { return int(values_.size()); }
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

private:
    int findBin(float u) const;
    std::vector<float> values_;  // bin weights (uniform 1 when all inputs were zero)
    std::vector<float> cdf_;     // n + 1 entries, cdf_[0] = 0, cdf_[n] = 1
    float integral_ = 0.0f;
    float normalizer_ = 1.0f;    // 1 / mean of values_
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

private:
    int width_ = 0, height_ = 0;
    std::vector<PiecewiseConstant1D> conditionals_;  // one per row
    PiecewiseConstant1D marginal_;                  // over rows
};

}  // namespace pg
