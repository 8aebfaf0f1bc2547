// Image error metrics (see image_metrics.h). Sums are in double, per-pixel relMSE values are
// sorted so that the discard is exact and the result does not depend on pixel order.
#include "host/image_metrics.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "scenes/scene_error.h"

namespace pg {
namespace {

std::string imageName(const Image& image, const char* role) {
    return image.path.empty() ? std::string(role) : image.path;
}

void requireUsable(const Image& image, const char* role) {
    const std::string name = imageName(image, role);
    if (image.width <= 0 || image.height <= 0)
        throw SceneError(name + ": " + role + " image is empty (" + std::to_string(image.width) +
                         " x " + std::to_string(image.height) + ")");
    if (image.rgb.size() != 3 * size_t(image.width) * size_t(image.height))
        throw SceneError(name + ": " + role + " image holds " + std::to_string(image.rgb.size()) +
                         " floats, expected " +
                         std::to_string(3 * size_t(image.width) * size_t(image.height)));
    for (size_t i = 0; i < image.rgb.size(); ++i) {
        if (!std::isfinite(image.rgb[i])) {
            const size_t pixel = i / 3;
            throw SceneError(name + ": " + role + " image pixel (" +
                             std::to_string(pixel % size_t(image.width)) + ", " +
                             std::to_string(pixel / size_t(image.width)) + ") is not finite");
        }
    }
}

}  // namespace

double relMsePixel(const float* test, const float* reference) {
    constexpr double e = kRelMseEpsilon;
    double sum = 0;
    for (int c = 0; c < 3; ++c) {
        const double ref = reference[c];
        const double diff = ref - double(test[c]);
        sum += diff * diff / (ref * (ref + 2.0 * e) + e * e);
    }
    return sum;
}

size_t relMseDiscardCount(size_t pixelCount) {
    if (pixelCount == 0) return 0;
    // int(0.999 * N) as the authors' Python computes it: a double product, truncated.
    const size_t kept = std::max<size_t>(1, size_t(kRelMseKeptFraction * double(pixelCount)));
    return pixelCount - kept;
}

ImageComparison compareImages(const Image& test, const Image& reference) {
    requireUsable(test, "test");
    requireUsable(reference, "reference");
    if (test.width != reference.width || test.height != reference.height)
        throw SceneError(imageName(test, "test") + " is " + std::to_string(test.width) + " x " +
                         std::to_string(test.height) + " but " +
                         imageName(reference, "reference") + " is " +
                         std::to_string(reference.width) + " x " +
                         std::to_string(reference.height) + ": images must have the same size");

    ImageComparison result;
    result.pixelCount = size_t(test.width) * size_t(test.height);
    std::vector<double> perPixel(result.pixelCount);
    double squaredError = 0, absolutePercentage = 0;
    double testSum[3] = {0, 0, 0}, referenceSum[3] = {0, 0, 0};
    for (size_t p = 0; p < result.pixelCount; ++p) {
        const float* x = &test.rgb[3 * p];
        const float* ref = &reference.rgb[3 * p];
        perPixel[p] = relMsePixel(x, ref);
        for (int c = 0; c < 3; ++c) {
            const double diff = double(x[c]) - double(ref[c]);
            squaredError += diff * diff;
            absolutePercentage += std::abs(diff) / (std::abs(double(ref[c])) + kMapeEpsilon);
            testSum[c] += x[c];
            referenceSum[c] += ref[c];
        }
    }
    // Keep the lowest int(0.999 N) values (the highest are fireflies), average them.
    std::sort(perPixel.begin(), perPixel.end());
    result.discardedPixels = relMseDiscardCount(result.pixelCount);
    const size_t kept = result.pixelCount - result.discardedPixels;
    double keptSum = 0;
    for (size_t i = 0; i < kept; ++i) keptSum += perPixel[i];
    result.relMse = keptSum / double(kept);

    const double valueCount = 3.0 * double(result.pixelCount);
    result.mse = squaredError / valueCount;
    result.mape = absolutePercentage / valueCount;
    for (int c = 0; c < 3; ++c) {
        result.testMean[c] = float(testSum[c] / double(result.pixelCount));
        result.referenceMean[c] = float(referenceSum[c] / double(result.pixelCount));
    }
    result.testMeanAll = (testSum[0] + testSum[1] + testSum[2]) / valueCount;
    result.referenceMeanAll = (referenceSum[0] + referenceSum[1] + referenceSum[2]) / valueCount;
    return result;
}

double relMse(const Image& test, const Image& reference) {
    return compareImages(test, reference).relMse;
}

Image cropImage(const Image& image, int x0, int y0, int width, int height) {
    if (x0 < 0 || y0 < 0 || width <= 0 || height <= 0 || x0 + width > image.width ||
        y0 + height > image.height)
        throw SceneError(imageName(image, "image") + ": region " + std::to_string(width) + " x " +
                         std::to_string(height) + " at (" + std::to_string(x0) + ", " +
                         std::to_string(y0) + ") is not inside its " + std::to_string(image.width) +
                         " x " + std::to_string(image.height) + " pixels");
    requireUsable(image, "image");
    Image crop;
    crop.width = width;
    crop.height = height;
    crop.path = image.path;
    crop.rgb.resize(3 * size_t(width) * size_t(height));
    for (int y = 0; y < height; ++y) {
        const float* row = &image.rgb[3 * (size_t(y0 + y) * size_t(image.width) + size_t(x0))];
        std::copy(row, row + 3 * size_t(width), &crop.rgb[3 * size_t(y) * size_t(width)]);
    }
    return crop;
}

std::vector<RegionComparison> compareRegions(const Image& test, const Image& reference, int columns,
                                             int rows) {
    compareImages(test, reference);  // the size and value checks, with their messages
    if (columns <= 0 || rows <= 0 || columns > test.width || rows > test.height)
        throw SceneError("a " + std::to_string(columns) + " x " + std::to_string(rows) +
                         " grid of regions does not fit " + std::to_string(test.width) + " x " +
                         std::to_string(test.height) + " pixels (at least one pixel per region)");
    std::vector<RegionComparison> regions;
    for (int row = 0; row < rows; ++row) {
        for (int column = 0; column < columns; ++column) {
            RegionComparison region;
            region.x0 = column * test.width / columns;
            region.y0 = row * test.height / rows;
            region.width = (column + 1) * test.width / columns - region.x0;
            region.height = (row + 1) * test.height / rows - region.y0;
            region.comparison = compareImages(
                cropImage(test, region.x0, region.y0, region.width, region.height),
                cropImage(reference, region.x0, region.y0, region.width, region.height));
            regions.push_back(region);
        }
    }
    return regions;
}

}  // namespace pg
