// Image error metrics for convergence tests and the `compare` tool. relMSE is computed as the
// authors of the paper (Ruppert et al. 2020, Sec. 6) compute it: per channel
// (ref - x)^2 / (ref * (ref + 2e) + e^2) with e = 1e-3, the three channels summed per pixel,
// the highest 0.1% of the per-pixel values discarded, and the mean of the rest.
#pragma once

#include <cstddef>

#include "scenes/scene.h"

namespace pg {

// e in the relMSE denominator (keeps black reference pixels from dividing by zero).
constexpr double kRelMseEpsilon = 1e-3;
// Fraction of the highest per-pixel relMSE values (fireflies) left out of the mean.
constexpr double kRelMseDiscardFraction = 0.001;
// e in the MAPE denominator |x - ref| / (|ref| + e).
constexpr double kMapeEpsilon = 1e-3;

// relMSE of one pixel: sum over R, G, B of (ref - x)^2 / (ref * (ref + 2e) + e^2).
// `test` and `reference` point at three floats each.
double relMsePixel(const float* test, const float* reference);

// How many of `pixelCount` per-pixel values the 0.1% discard removes: floor(0.001 * count).
// (Fewer than 1000 pixels: none.)
size_t relMseDiscardCount(size_t pixelCount);

struct ImageComparison {
    double relMse = 0;         // mean per-pixel relMSE after discarding the highest 0.1%
    double mse = 0;            // mean over pixels and channels of (x - ref)^2
    double mape = 0;           // mean over pixels and channels of |x - ref| / (|ref| + 1e-3)
    Rgb testMean{0.0f};        // per-channel mean of the test image
    Rgb referenceMean{0.0f};   // per-channel mean of the reference image
    double testMeanAll = 0;    // mean over all pixels and channels of the test image
    double referenceMeanAll = 0;
    size_t pixelCount = 0;
    size_t discardedPixels = 0;  // left out of relMse
};

// Compares `test` against `reference` (same width and height, finite values).
// Throws SceneError naming both images (their `path`, or "test"/"reference" when empty) when
// the sizes differ, an image is empty or its buffer size is wrong, or a value is NaN/Inf.
ImageComparison compareImages(const Image& test, const Image& reference);

// Shortcut: compareImages(test, reference).relMse.
double relMse(const Image& test, const Image& reference);

}  // namespace pg
