#include "host/lights/piecewise_constant.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "shaders/shared/piecewise_constant_shared.h"

namespace pg {

PiecewiseConstant1D::PiecewiseConstant1D(std::vector<float> values) {
    if (values.empty()) throw std::invalid_argument("PiecewiseConstant1D: no bins");
    double sum = 0.0;
    for (size_t i = 0; i < values.size(); ++i) {
        if (!std::isfinite(values[i]) || values[i] < 0.0f) {
            throw std::invalid_argument("PiecewiseConstant1D: bin " + std::to_string(i) +
                                        " has weight " + std::to_string(values[i]) +
                                        " (must be finite and >= 0)");
        }
        sum += values[i];
    }
    const size_t n = values.size();
    count_ = int(n);
    integral_ = float(sum / double(n));
    if (sum == 0.0) {
        std::fill(values.begin(), values.end(), 1.0f);
        sum = double(n);
    }
    normalizer_ = float(double(n) / sum);
    table_ = std::move(values);
    table_.resize(2 * n + 1);
    float* cdf = table_.data() + n;
    cdf[0] = 0.0f;
    double running = 0.0;
    for (size_t i = 0; i < n; ++i) {
        running += table_[i];
        cdf[i + 1] = float(running / sum);
    }
    cdf[n] = 1.0f;
}

pg_shared::SceneDistribution PiecewiseConstant1D::record(uint32_t offset) const {
    pg_shared::SceneDistribution distribution;
    distribution.offset = offset;
    distribution.count = uint32_t(count_);
    distribution.integral = integral_;
    distribution.normalizer = normalizer_;
    return distribution;
}

float PiecewiseConstant1D::discreteProbability(int index) const {
    return pg_shared::pgDistributionDiscreteProbability(table_.data(), record(0), index);
}

float PiecewiseConstant1D::pdf(float x) const {
    return pg_shared::pgDistributionPdf(table_.data(), record(0), x);
}

int PiecewiseConstant1D::sampleDiscrete(float u, float* probability, float* remapped) const {
    float width = 0.0f, within = 0.0f;
    const int bin = pg_shared::pgDistributionSampleDiscrete(table_.data(), record(0), u, width, within);
    if (probability != nullptr) *probability = width;
    if (remapped != nullptr) *remapped = within;
    return bin;
}

float PiecewiseConstant1D::sampleContinuous(float u, float* density, int* bin) const {
    float binDensity = 0.0f;
    int index = 0;
    const float x = pg_shared::pgDistributionSampleContinuous(table_.data(), record(0), u,
                                                              binDensity, index);
    if (density != nullptr) *density = binDensity;
    if (bin != nullptr) *bin = index;
    return x;
}

PiecewiseConstant2D::PiecewiseConstant2D(const std::vector<float>& values, int width, int height)
    : width_(width), height_(height) {
    if (width <= 0 || height <= 0 || values.size() != size_t(width) * size_t(height)) {
        throw std::invalid_argument("PiecewiseConstant2D: table of " +
                                    std::to_string(values.size()) + " values for " +
                                    std::to_string(width) + " x " + std::to_string(height));
    }
    conditionals_.reserve(size_t(height));
    std::vector<float> rowIntegrals(static_cast<size_t>(height));
    for (int row = 0; row < height; ++row) {
        auto begin = values.begin() + ptrdiff_t(row) * width;
        conditionals_.emplace_back(std::vector<float>(begin, begin + width));
        rowIntegrals[size_t(row)] = conditionals_.back().integral();
    }
    marginal_ = PiecewiseConstant1D(std::move(rowIntegrals));
}

float PiecewiseConstant2D::pdf(glm::vec2 p) const {
    if (!(p.y >= 0.0f && p.y < 1.0f)) return 0.0f;
    const int row = std::min(int(p.y * float(height_)), height_ - 1);
    return marginal_.pdf(p.y) * conditionals_[size_t(row)].pdf(p.x);
}

glm::vec2 PiecewiseConstant2D::sample(glm::vec2 u, float* density) const {
    float marginalDensity = 0.0f, conditionalDensity = 0.0f;
    int row = 0;
    const float y = marginal_.sampleContinuous(u.y, &marginalDensity, &row);
    const float x = conditionals_[size_t(row)].sampleContinuous(u.x, &conditionalDensity);
    if (density != nullptr) *density = marginalDensity * conditionalDensity;
    return glm::vec2(x, y);
}

}  // namespace pg
