// Image error metrics for convergence tests and the `compare` tool. relMSE is computed as the
// authors of the paper (Ruppert et al. 2020, Sec. 6) compute it: per channel
// (ref - x)^2 / (ref * (ref + 2e) + e^2) with e = 1e-3, the three channels summed per pixel,
// the per-pixel values sorted and the lowest int(0.999 * N) of the N kept (their reproduction
// script's rule, to the pixel: 0.999 * N in double, truncated), and the mean of those.
#pragma once

#include <cstddef>
#include <vector>

#include "scenes/scene.h"

namespace pg {

// e in the relMSE denominator (keeps black reference pixels from dividing by zero).
constexpr double kRelMseEpsilon = 1e-3;
// Fraction of the per-pixel relMSE values kept in the mean (the highest are fireflies).
constexpr double kRelMseKeptFraction = 0.999;
// e in the MAPE denominator |x - ref| / (|ref| + e).
constexpr double kMapeEpsilon = 1e-3;

// relMSE of one pixel: sum over R, G, B of (ref - x)^2 / (ref * (ref + 2e) + e^2).
// `test` and `reference` point at three floats each.
double relMsePixel(const float* test, const float* reference);

// How many of `pixelCount` per-pixel values the discard removes: pixelCount - int(0.999 *
// pixelCount), e.g. 17 of 128 x 128 (floor(0.001 * N) would be 16) and 1 of 6. At least one
// value is kept (for a single pixel the authors' rule keeps none and its mean is undefined).
size_t relMseDiscardCount(size_t pixelCount);

struct ImageComparison {
    double relMse = 0;         // mean per-pixel relMSE of the lowest int(0.999 N) values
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

// The pixels [x0, x0 + width) x [y0, y0 + height) of `image` (inside it; throws SceneError
// naming the image otherwise), with the same path.
Image cropImage(const Image& image, int x0, int y0, int width, int height);

// One cell of a columns x rows grid over the image and its comparison.
struct RegionComparison {
    int x0 = 0, y0 = 0, width = 0, height = 0;
    ImageComparison comparison;
};

// compareImages on each cell of a columns x rows grid (cells as equal as integer division
// makes them, row by row from the top left): means per region are how renders with different
// pixel filters are compared (a splatting filter correlates pixels, but keeps region means).
// Throws SceneError when the grid has a cell without pixels or the images differ in size.
std::vector<RegionComparison> compareRegions(const Image& test, const Image& reference, int columns,
                                             int rows);

}  // namespace pg
