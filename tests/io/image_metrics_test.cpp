// relMSE as the paper's authors compute it, checked against hand-computed values, including
// the authors' discard (keep the lowest int(0.999 N) of N per-pixel values); plus MSE, MAPE,
// means and the error cases.
#include "host/image_metrics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "io_test_files.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

Image constantImage(int width, int height, float value) {
    Image image;
    image.width = width;
    image.height = height;
    image.rgb.assign(3 * size_t(width) * size_t(height), value);
    return image;
}

void setPixel(Image& image, size_t pixel, float r, float g, float b) {
    image.rgb[3 * pixel + 0] = r;
    image.rgb[3 * pixel + 1] = g;
    image.rgb[3 * pixel + 2] = b;
}

TEST(ImageMetrics, PixelRelMseMatchesTheFormula) {
    const double e = 1e-3;
    // ref 0, x = e: e^2 / e^2 = 1 per channel.
    const float zero[3] = {0, 0, 0}, atEpsilon[3] = {1e-3f, 1e-3f, 1e-3f};
    EXPECT_NEAR(relMsePixel(atEpsilon, zero), 3.0, 1e-6);
    // ref 1, x = 2 + e: (1 + e)^2 / (1 (1 + 2e) + e^2) = 1; ref 0.5, x = 0.5: 0;
    // ref 2, x = 1: 1 / (2 (2 + 2e) + e^2).
    const float reference[3] = {1.0f, 0.5f, 2.0f}, test[3] = {2.001f, 0.5f, 1.0f};
    const double expected = double(2.001f - 1.0f) * double(2.001f - 1.0f) / (1.0 + 2 * e + e * e) +
                            0.0 + 1.0 / (2.0 * (2.0 + 2 * e) + e * e);
    EXPECT_NEAR(relMsePixel(test, reference), expected, 1e-12);
    EXPECT_NEAR(expected, 1.0 + 1.0 / 4.004001, 1e-6);  // the same by hand
}

TEST(ImageMetrics, DiscardCountIsTheAuthorsKeepTheLowestPointNineNineNine) {
    // N - int(0.999 * N), with 0.999 * N a double product as in the authors' Python.
    EXPECT_EQ(relMseDiscardCount(0), 0u);
    EXPECT_EQ(relMseDiscardCount(1), 0u);  // one value is always kept
    EXPECT_EQ(relMseDiscardCount(6), 1u);       // int(5.994) = 5
    EXPECT_EQ(relMseDiscardCount(999), 1u);     // int(998.001) = 998
    EXPECT_EQ(relMseDiscardCount(1000), 1u);    // 0.999 * 1000 rounds to 999.0
    EXPECT_EQ(relMseDiscardCount(2000), 2u);
    EXPECT_EQ(relMseDiscardCount(2999), 3u);    // int(2996.001); floor(0.001 N) would be 2
    EXPECT_EQ(relMseDiscardCount(128 * 128), 17u);    // int(16367.616); floor(0.001 N): 16
    EXPECT_EQ(relMseDiscardCount(1280 * 720), 922u);  // int(920678.4); floor(0.001 N): 921
    for (size_t n = 1; n <= 20000; ++n) {
        const size_t kept = n - relMseDiscardCount(n);
        ASSERT_EQ(kept, std::max<size_t>(1, size_t(0.999 * double(n)))) << n;
    }
}

TEST(ImageMetrics, At128By128TheSeventeenthFireflyIsDiscardedToo) {
    // 128 x 128 black reference pixels, 17 fireflies: the authors keep 16367 values, so all 17
    // go (keeping N - floor(0.001 N) = 16368 would keep one and give ~183 instead of 3 / 16367).
    const Image reference = constantImage(128, 128, 0.0f);
    Image test = constantImage(128, 128, 0.0f);
    setPixel(test, 100, 1e-3f, 1e-3f, 1e-3f);  // relMSE 3
    for (size_t k = 0; k < 17; ++k) setPixel(test, 1000 + 37 * k, 1.0f, 1.0f, 1.0f);
    const ImageComparison result = compareImages(test, reference);
    EXPECT_EQ(result.discardedPixels, 17u);
    EXPECT_NEAR(result.relMse, 3.0 / 16367.0, 1e-9);
}

TEST(ImageMetrics, HighestTenthOfAPercentIsDiscarded) {
    // 2000 black reference pixels. The test image has one pixel at e (relMSE 3) and two
    // fireflies at 1 (relMSE 3e6 each); the two fireflies are discarded.
    const Image reference = constantImage(50, 40, 0.0f);
    Image test = constantImage(50, 40, 0.0f);
    setPixel(test, 17, 1e-3f, 1e-3f, 1e-3f);
    setPixel(test, 1000, 1.0f, 1.0f, 1.0f);
    setPixel(test, 1999, 1.0f, 1.0f, 1.0f);
    const ImageComparison result = compareImages(test, reference);
    EXPECT_EQ(result.pixelCount, 2000u);
    EXPECT_EQ(result.discardedPixels, 2u);
    EXPECT_NEAR(result.relMse, 3.0 / 1998.0, 1e-9);
    const double e = double(1e-3f);
    EXPECT_NEAR(result.mse, (3 * e * e + 6.0) / 6000.0, 1e-12);
    EXPECT_NEAR(result.mape, (3 * e / 1e-3 + 6.0 / 1e-3) / 6000.0, 1e-6);
    EXPECT_NEAR(result.testMeanAll, (3 * e + 6.0) / 6000.0, 1e-9);
    EXPECT_NEAR(result.testMean.r, (e + 2.0) / 2000.0, 1e-9);
    EXPECT_EQ(result.referenceMeanAll, 0.0);

    // A third firefly is kept: 1998 values remain, one of them 3e6.
    setPixel(test, 5, 1.0f, 1.0f, 1.0f);
    const double firefly = 3.0 / (1e-3 * 1e-3);
    EXPECT_NEAR(relMse(test, reference), (3.0 + firefly) / 1998.0, 1e-6);
}

TEST(ImageMetrics, IdenticalImagesHaveZeroError) {
    Image image = constantImage(3, 2, 0.25f);
    image.rgb[4] = 7.0f;
    const ImageComparison result = compareImages(image, image);
    EXPECT_EQ(result.relMse, 0.0);
    EXPECT_EQ(result.mse, 0.0);
    EXPECT_EQ(result.mape, 0.0);
    EXPECT_EQ(result.discardedPixels, 1u);  // int(0.999 * 6) = 5 of 6 kept
    EXPECT_NEAR(result.referenceMean.g, (0.25 * 5 + 7.0) / 6.0, 1e-7);
}

TEST(ImageMetrics, SizeMismatchAndBadImagesAreErrors) {
    Image a = constantImage(4, 4, 1.0f), b = constantImage(4, 3, 1.0f);
    a.path = "a.exr";
    b.path = "b.exr";
    EXPECT_SCENE_ERROR_CONTAINING(compareImages(a, b), "a.exr is 4 x 4", "b.exr is 4 x 3",
                                  "same size");
    EXPECT_SCENE_ERROR_CONTAINING(compareImages(Image{}, a), "test image is empty");
    Image nan = constantImage(4, 4, 1.0f);
    nan.rgb[3 * 6 + 2] = std::numeric_limits<float>::quiet_NaN();
    EXPECT_SCENE_ERROR_CONTAINING(compareImages(a, nan), "reference image pixel (2, 1)",
                                  "not finite");
    Image shortBuffer = constantImage(4, 4, 1.0f);
    shortBuffer.rgb.resize(5);
    EXPECT_SCENE_ERROR_CONTAINING(compareImages(shortBuffer, a), "holds 5 floats");
}

TEST(ImageMetrics, RegionsCoverTheImageAndCompareEachCell) {
    // 5 x 3 pixels in a 2 x 2 grid: cells of 2 and 3 columns, 1 and 2 rows; the test image is
    // twice the reference in the bottom-right cell only.
    Image reference = constantImage(5, 3, 1.0f);
    Image test = constantImage(5, 3, 1.0f);
    for (int y = 1; y < 3; ++y)
        for (int x = 2; x < 5; ++x) setPixel(test, size_t(y * 5 + x), 2.0f, 2.0f, 2.0f);
    const std::vector<RegionComparison> regions = compareRegions(test, reference, 2, 2);
    ASSERT_EQ(regions.size(), 4u);
    EXPECT_EQ(regions[0].x0, 0);
    EXPECT_EQ(regions[0].width, 2);
    EXPECT_EQ(regions[0].height, 1);
    EXPECT_EQ(regions[3].x0, 2);
    EXPECT_EQ(regions[3].y0, 1);
    EXPECT_EQ(regions[3].width, 3);
    EXPECT_EQ(regions[3].height, 2);
    size_t pixels = 0;
    for (const RegionComparison& region : regions) pixels += region.comparison.pixelCount;
    EXPECT_EQ(pixels, 15u);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(regions[size_t(i)].comparison.relMse, 0.0);
    EXPECT_DOUBLE_EQ(regions[3].comparison.testMeanAll, 2.0);
    EXPECT_DOUBLE_EQ(regions[3].comparison.referenceMeanAll, 1.0);
    // One discarded pixel of six (the authors' rule), the rest all relMSE 3 / (1 + 2e + e^2) ...
    EXPECT_NEAR(regions[3].comparison.relMse, 3.0 / (1.0 + 2e-3 + 1e-6), 1e-9);
    // A crop is the pixels themselves.
    const Image crop = cropImage(test, 2, 1, 3, 2);
    EXPECT_EQ(crop.rgb, std::vector<float>(18, 2.0f));
}

TEST(ImageMetrics, RegionGridsThatDoNotFitAreErrors) {
    const Image image = constantImage(4, 2, 1.0f);
    EXPECT_THROW(compareRegions(image, image, 5, 1), SceneError);
    EXPECT_THROW(compareRegions(image, image, 0, 1), SceneError);
    EXPECT_THROW(compareRegions(image, constantImage(4, 3, 1.0f), 1, 1), SceneError);
    EXPECT_THROW(cropImage(image, 3, 0, 2, 1), SceneError);
    EXPECT_NO_THROW(compareRegions(image, image, 4, 2));
}

}  // namespace
}  // namespace pg
