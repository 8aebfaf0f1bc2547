// The film: filter importance sampling of pixel positions and per-pixel accumulation.
// Every camera sample draws its offset from the normalised reconstruction filter (box, tent or
// Gaussian truncated at the radius, all separable, as in Mitsuba) and contributes with weight 1
// to its own pixel only, so a pixel's value is the plain mean of its samples and the image does
// not depend on how pixels are distributed over threads.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "host/film_sums.h"
#include "scenes/scene.h"

namespace pg {

// One axis of a separable filter: the unnormalised weight at offset x (pixels), 0 outside the
// radius. Gaussian: exp(-x^2 / (2 s^2)) - exp(-r^2 / (2 s^2)) (Mitsuba / pbrt subtract the
// value at the radius so the weight reaches 0 there).
float filterWeight1D(FilterType type, float radius, float gaussianStddev, float x);

// One axis offset in (-radius, radius) distributed proportionally to filterWeight1D, by
// inverting the CDF (closed form for box and tent, shaders/shared/filter_shared.h's, and
// safeguarded Newton in double precision for the Gaussian). Pure.
float sampleFilter1D(FilterType type, float radius, float gaussianStddev, float u);

// sampleFilter1D for one film, fast: for the Gaussian a table of the inverse CDF gives the
// bracket and start of the same Newton solve, which then converges in one or two steps.
class FilterSampler {
public:
    explicit FilterSampler(const Film& film);
    // Same result as sampleFilter1D(film's filter, u) up to the solver's tolerance.
    float sample1D(float u) const;
    // Offset of a camera sample from the pixel centre, in pixels.
    glm::vec2 sampleOffset(glm::vec2 u) const { return glm::vec2(sample1D(u.x), sample1D(u.y)); }

    // What the Vulkan path uploads (host/vulkan/device_scene.h): the filter and, for the
    // Gaussian, the inverse-CDF table of tableSize() + 1 values x(u = i / tableSize()) that
    // brackets and starts the Newton solve (empty for box and tent).
    FilterType type() const { return type_; }
    float radius() const { return radius_; }
    float gaussianStddev() const { return stddev_; }
    static constexpr int tableSize() { return kTableSize; }
    const std::vector<float>& inverseCdfTable() const { return inverseCdf_; }

private:
    static constexpr int kTableSize = 256;
    FilterType type_;
    float radius_, stddev_;
    std::vector<float> inverseCdf_;  // Gaussian: x at u = i / kTableSize
};

// One sample per pixel of one pass, written by the worker threads (each pixel by exactly one).
struct FilmPass {
    std::vector<glm::vec3> color;
    std::vector<glm::vec3> albedo;  // empty unless requested
    std::vector<glm::vec3> normal;  // empty unless requested
};

// Per-pixel exact sums over whole passes (film_sums.h): the image does not depend on the order
// passes are added in, on threading, or on whether the passes were rendered in one process.
class FilmAccumulator {
public:
    FilmAccumulator(int width, int height, bool variance, bool albedo, bool normal);

    // A FilmPass with the right buffer sizes.
    FilmPass makePass() const;
    // Adds one completed pass (one sample for every pixel; finite values).
    void addPass(const FilmPass& pass);

    int width() const { return sums_.width; }
    int height() const { return sums_.height; }
    int passes() const { return int(sums_.passes); }
    const FilmSums& sums() const { return sums_; }

    // Mean of the samples per pixel (3 * w * h floats, rows top to bottom).
    std::vector<float> colorMean() const;
    // Variance of each pixel's mean, (S2 - S1^2 / n) / ((n - 1) n) per channel (0 while n < 2).
    std::vector<float> varianceOfMean() const;

private:
    FilmSums sums_;
};

}  // namespace pg
