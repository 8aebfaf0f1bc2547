#include "host/lights/piecewise_constant.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pg {

PiecewiseConstant1D::PiecewiseConstant1D(std::vector<float> values) : values_(std::move(values)) {
    if (values_.empty()) throw std::invalid_argument("PiecewiseConstant1D: no bins");
    double sum = 0.0;
    for (size_t i = 0; i < values_.size(); ++i) {
        if (!std::isfinite(values_[i]) || values_[i] < 0.0f) {
            throw std::invalid_argument("PiecewiseConstant1D: bin " + std::to_string(i) +
                                        " has weight " + std::to_string(values_[i]) +
                                        " (must be finite and >= 0)");
        }
        sum += values_[i];
    }
    const size_t n = values_.size();
    integral_ = float(sum / double(n));
    if (sum == 0.0) {
        std::fill(values_.begin(), values_.end(), 1.0f);
        sum = double(n);
    }
    normalizer_ = float(double(n) / sum);
    cdf_.resize(n + 1);
    cdf_[0] = 0.0f;
    double running = 0.0;
    for (size_t i = 0; i < n; ++i) {
        running += values_[i];
        cdf_[i + 1] = float(running / sum);
    }
    cdf_[n] = 1.0f;
}

float PiecewiseConstant1D::discreteProbability(int index) const {
    if (index < 0 || index >= size()) return 0.0f;
    return cdf_[size_t(index) + 1] - cdf_[size_t(index)];
}

float PiecewiseConstant1D::pdf(float x) const {
    if (!(x >= 0.0f && x < 1.0f)) return 0.0f;
    const int bin = std::min(int(x * float(size())), size() - 1);
    return values_[size_t(bin)] * normalizer_;
}

int PiecewiseConstant1D::findBin(float u) const {
    // The bin o with cdf[o] <= u < cdf[o + 1]; never a bin of zero width.
    const auto after = std::upper_bound(cdf_.begin(), cdf_.end(), u);
    const int bin = int(after - cdf_.begin()) - 1;
    return std::clamp(bin, 0, size() - 1);
}

int PiecewiseConstant1D::sampleDiscrete(float u, float* probability, float* remapped) const {
    const int bin = findBin(u);
    const float width = cdf_[size_t(bin) + 1] - cdf_[size_t(bin)];
    if (probability != nullptr) *probability = width;
    if (remapped != nullptr) {
        *remapped = width > 0.0f ? std::min((u - cdf_[size_t(bin)]) / width, 0x1.fffffep-1f) : 0.0f;
    }
    return bin;
}

float PiecewiseConstant1D::sampleContinuous(float u, float* density, int* bin) const {
    const int index = findBin(u);
    const float width = cdf_[size_t(index) + 1] - cdf_[size_t(index)];
    float within = width > 0.0f ? (u - cdf_[size_t(index)]) / width : 0.0f;
    within = std::clamp(within, 0.0f, 0x1.fffffep-1f);
    if (density != nullptr) *density = values_[size_t(index)] * normalizer_;
    if (bin != nullptr) *bin = index;
    // Keep x inside the chosen bin despite rounding, so that pdf(x) reports this bin's density.
    float x = std::min((float(index) + within) / float(size()), 0x1.fffffep-1f);
    while (x > 0.0f && int(x * float(size())) > index) x = std::nextafter(x, 0.0f);
    while (x < 1.0f && int(x * float(size())) < index) x = std::nextafter(x, 1.0f);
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
