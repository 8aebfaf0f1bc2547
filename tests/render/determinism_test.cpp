// The same scene, seed and spp give a bit-identical image whatever the thread count, and a
// different seed gives a different one.
#include <gtest/gtest.h>

#include "render_test_scenes.h"

namespace pg::test {
namespace {

TEST(Determinism, BitIdenticalForOneAndTwoThreads) {
    Scene scene = makeSmallCornellBox(32, 32);
    scene.film.filter = FilterType::Gaussian;
    scene.film.filterRadius = 2.0f;
    RenderOptions options;
    options.computeVariance = true;
    options.computeAlbedo = true;
    options.computeNormal = true;
    const RenderResult one = renderWith(scene, 4, 1, 7, options);
    const RenderResult two = renderWith(scene, 4, 2, 7, options);
    const RenderResult three = renderWith(scene, 4, 3, 7, options);
    EXPECT_EQ(one.color.rgb, two.color.rgb);
    EXPECT_EQ(one.color.rgb, three.color.rgb);
    EXPECT_EQ(one.variance, two.variance);
    EXPECT_EQ(one.albedo, two.albedo);
    EXPECT_EQ(one.normal, two.normal);
    EXPECT_EQ(one.stats.rays, two.stats.rays);
    EXPECT_EQ(one.stats.samplesPerPixel, 4);
    EXPECT_GT(imageMean(one.color.rgb), 0.0);
    EXPECT_TRUE(allFinite(one.color.rgb));
    EXPECT_EQ(one.stats.nonFiniteSamples, 0u);

    const RenderResult otherSeed = renderWith(scene, 4, 2, 8, options);
    EXPECT_NE(one.color.rgb, otherSeed.color.rgb);
}

}  // namespace
}  // namespace pg::test
