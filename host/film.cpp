#include "host/film.h"

#include <algorithm>
#include <cmath>

#include "shaders/shared/filter_shared.h"

namespace pg {
namespace {

// CDF of the truncated Gaussian weight on [-r, x] (unnormalised), in double precision.
double gaussianCdf(double x, double r, double s) {
    const double scale = s * std::sqrt(0.5 * M_PI);
    const double bias = std::exp(-r * r / (2.0 * s * s));
    const double invSqrt2s = 1.0 / (std::sqrt(2.0) * s);
    return scale * (std::erf(x * invSqrt2s) - std::erf(-r * invSqrt2s)) - bias * (x + r);
}

// Solves cdf(x) = u * cdf(r) for x in the bracket [lo, hi] that contains the solution, starting
// at `start`: Newton steps, replaced by bisection whenever they leave the bracket.
float solveTruncatedGaussian(float radius, float stddev, float u, double lo, double hi,
                             double start) {
    const double r = radius, s = stddev;
    const double total = gaussianCdf(r, r, s);
    const double target = double(u) * total;
    const double bias = std::exp(-r * r / (2.0 * s * s));
    double x = start;
    for (int iteration = 0; iteration < 60; ++iteration) {
        const double value = gaussianCdf(x, r, s) - target;
        if (value > 0.0) hi = x; else lo = x;
        if (std::abs(value) < 1e-12 * total || hi - lo < 1e-9 * r) break;
        const double density = std::exp(-x * x / (2.0 * s * s)) - bias;
        double next = density > 0.0 ? x - value / density : 0.5 * (lo + hi);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket
        const bool converged = std::abs(next - x) < 1e-8 * r;  // far below a float's ulp of r
        x = next;
        if (converged) break;
    }
    return float(std::clamp(x, -r, r));
}

float sampleTruncatedGaussian(float radius, float stddev, float u) {
    return solveTruncatedGaussian(radius, stddev, u, -radius, radius, (double(u) - 0.5) * radius);
}

}  // namespace

float filterWeight1D(FilterType type, float radius, float gaussianStddev, float x) {
    if (!(std::abs(x) < radius)) return 0.0f;
    switch (type) {
        case FilterType::Box:
            return 1.0f;
        case FilterType::Tent:
            return 1.0f - std::abs(x) / radius;
        case FilterType::Gaussian: {
            const float alpha = -1.0f / (2.0f * gaussianStddev * gaussianStddev);
            return std::max(0.0f, std::exp(alpha * x * x) - std::exp(alpha * radius * radius));
        }
    }
    return 0.0f;
}

float sampleFilter1D(FilterType type, float radius, float gaussianStddev, float u) {
    switch (type) {
        case FilterType::Box:
            return pg_shared::pgSampleBoxFilter1D(radius, u);
        case FilterType::Tent:
            return pg_shared::pgSampleTentFilter1D(radius, u);
        case FilterType::Gaussian:
            return sampleTruncatedGaussian(radius, gaussianStddev, u);
    }
    return 0.0f;
}

FilmAccumulator::FilmAccumulator(int width, int height, bool variance, bool albedo, bool normal)
    : sums_(FilmSums::zero(width, height, variance, albedo, normal)) {}

FilmPass FilmAccumulator::makePass() const {
    FilmPass pass;
    const size_t pixels = sums_.pixelCount();
    pass.color.assign(pixels, glm::vec3(0.0f));
    if (!sums_.albedo.empty()) pass.albedo.assign(pixels, glm::vec3(0.0f));
    if (!sums_.normal.empty()) pass.normal.assign(pixels, glm::vec3(0.0f));
    return pass;
}

void FilmAccumulator::addPass(const FilmPass& pass) {
    ++sums_.passes;
    const bool squares = !sums_.colorSquares.empty();
    for (size_t i = 0; i < pass.color.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            pg_shared::pgExactSumAdd(sums_.color[3 * i + size_t(c)], pass.color[i][c]);
            if (squares) pg_shared::pgExactSumAddSquare(sums_.colorSquares[3 * i + size_t(c)],
                                                        pass.color[i][c]);
        }
    }
    // The first-hit layers: a non-finite value (degenerate geometry) counts as 0, as in the
    // megakernel; the exact sums take finite values only.
    auto finite = [](const glm::vec3& v) {
        return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) ? v
                                                                               : glm::vec3(0.0f);
    };
    for (size_t i = 0; i < pass.albedo.size(); ++i) {
        const glm::vec3 albedo = finite(pass.albedo[i]);
        for (int c = 0; c < 3; ++c)
            pg_shared::pgExactSumAdd(sums_.albedo[3 * i + size_t(c)], albedo[c]);
    }
    for (size_t i = 0; i < pass.normal.size(); ++i) {
        const glm::vec3 normal = finite(pass.normal[i]);
        for (int c = 0; c < 3; ++c)
            pg_shared::pgExactSumAdd(sums_.normal[3 * i + size_t(c)], normal[c]);
    }
}

std::vector<float> FilmAccumulator::colorMean() const { return filmImageFromSums(sums_).color; }

std::vector<float> FilmAccumulator::varianceOfMean() const {
    if (sums_.colorSquares.empty()) return std::vector<float>(sums_.color.size(), 0.0f);
    return filmImageFromSums(sums_).variance;
}

FilterSampler::FilterSampler(const Film& film)
    : type_(film.filter), radius_(film.filterRadius), stddev_(film.gaussianStddev) {
    if (type_ != FilterType::Gaussian) return;
    inverseCdf_.resize(kTableSize + 1);
    for (int i = 0; i <= kTableSize; ++i) {
        inverseCdf_[size_t(i)] = sampleFilter1D(type_, radius_, stddev_, float(i) / float(kTableSize));
    }
    inverseCdf_[0] = -radius_;
    inverseCdf_[kTableSize] = radius_;
}

float FilterSampler::sample1D(float u) const {
    if (type_ != FilterType::Gaussian) return sampleFilter1D(type_, radius_, stddev_, u);
    // The table brackets the solution; its linear interpolation is the Newton start.
    const float position = u * float(kTableSize);
    const int cell = std::min(int(position), kTableSize - 1);
    const double lo = inverseCdf_[size_t(cell)], hi = inverseCdf_[size_t(cell) + 1];
    const double start = lo + (hi - lo) * double(position - float(cell));
    return solveTruncatedGaussian(radius_, stddev_, u, lo, hi, start);
}

}  // namespace pg
