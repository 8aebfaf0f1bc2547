// The film's exact, mergeable state: per pixel and channel an exact sum of the samples
// (shaders/shared/exact_sum_shared.h), of their squares when the variance layer is kept, and
// of the first-hit albedo and normal when those are kept, with the number of passes. Both
// backends accumulate it (host/film.h FilmAccumulator on the CPU, host/vulkan/device_film.h
// on the device); the image layers are pure functions of it, so a render split into sample
// ranges merges (mergeFilmSums) into the very image one process renders, bit for bit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "shaders/shared/exact_sum_shared.h"

namespace pg {

using ExactSum = pg_shared::PgExactSum;

// hi + lo, |lo| <= ulp(hi) / 2.
struct DoubleDouble {
    double hi = 0.0;
    double lo = 0.0;
};

// The value of an exact sum on the grid whose bit 0 is 2^-bias (PG_EXACT_SUM_VALUE_BIAS or
// PG_EXACT_SUM_SQUARE_BIAS), to about 106 bits. Pure.
DoubleDouble exactSumValue(const ExactSum& sum, int bias);
// Same state (the same samples, up to what the window drops).
bool exactSumsEqual(const ExactSum& a, const ExactSum& b);

// sum / count as a float (0 when count is 0). Pure.
float exactMean(const ExactSum& sum, uint64_t count);
// squares / count, the second moment of the samples, as a float (0 when count is 0). Pure.
float exactSecondMoment(const ExactSum& squares, uint64_t count);
// The variance of the mean, (S2 - S1^2 / n) / ((n - 1) n), from the sum S1 and the sum of
// squares S2 of n samples, as a float (0 while n < 2; never negative). Pure.
float exactVarianceOfMean(const ExactSum& sum, const ExactSum& squares, uint64_t count);

struct FilmSums {
    int width = 0, height = 0;
    uint32_t passes = 0;                // samples per pixel in the sums
    std::vector<ExactSum> color;        // 3 per pixel (R, G, B), rows top to bottom
    std::vector<ExactSum> colorSquares; // 3 per pixel, or empty (no variance layer)
    std::vector<ExactSum> albedo;       // 3 per pixel, or empty
    std::vector<ExactSum> normal;       // 3 per pixel, or empty

    // Zero sums for width x height pixels with the layers asked for.
    static FilmSums zero(int width, int height, bool variance, bool albedo, bool normal);
    size_t pixelCount() const { return size_t(width) * size_t(height); }
};

// Adds `other` (same size and layers) into `into`: the sums of both sample sets. Throws
// std::invalid_argument naming what differs when the two do not fit together.
void mergeFilmSums(FilmSums& into, const FilmSums& other);

// Bit-for-bit equality of two films' states.
bool filmSumsEqual(const FilmSums& a, const FilmSums& b);

// The film layers of everything added so far.
struct FilmImage {
    int passes = 0;
    std::vector<float> color;     // mean, 3 * w * h, rows top to bottom
    std::vector<float> variance;  // variance of the mean per channel (if the film keeps it)
    std::vector<float> secondMoment;  // mean of the squared samples per channel (the same)
    std::vector<float> albedo;    // first-hit albedo mean (if kept)
    std::vector<float> normal;    // first-hit shading-normal mean (if kept)
};

// The layers of a film state: exactMean of every sum, exactVarianceOfMean and
// exactSecondMoment where the squares are kept. Pure (the same state gives the same bits on every machine).
FilmImage filmImageFromSums(const FilmSums& sums);

}  // namespace pg
