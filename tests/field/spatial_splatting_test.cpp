#include <cmath>

#include <gtest/gtest.h>

#include "field_test_support.h"
#include "guiding/seed_hash.h"
#include "guiding/spatial_splatting.h"

namespace guiding {
namespace {

TEST(SpatialSplatting, SemiAxesFollowTheSampleBoundingBox) {
    PositionBounds bounds;
    bounds.extend(glm::vec3(0.0f, 10.0f, -1.0f));
    bounds.extend(glm::vec3(2.0f, 10.5f, 3.0f));
    EXPECT_EQ(splattingSemiAxes(bounds, 0.25f), glm::vec3(0.5f, 0.125f, 1.0f));
    EXPECT_EQ(splattingSemiAxes(PositionBounds{}, 0.25f), glm::vec3(0.0f));
}

TEST(SpatialSplatting, DeterministicForSeedAndKey) {
    const glm::vec3 position(1.0f, 2.0f, 3.0f);
    const glm::vec3 semiAxes(0.1f, 0.2f, 0.3f);
    EXPECT_EQ(splatPosition(position, semiAxes, 42, 7), splatPosition(position, semiAxes, 42, 7));
    EXPECT_NE(splatPosition(position, semiAxes, 42, 7), splatPosition(position, semiAxes, 42, 8));
    EXPECT_NE(splatPosition(position, semiAxes, 42, 7), splatPosition(position, semiAxes, 43, 7));
    EXPECT_EQ(splatPosition(position, glm::vec3(0.0f), 42, 7), position);
}

// All splats lie inside the ellipsoid, and they fill it uniformly: the fraction inside the
// half-size ellipsoid is 1/8 and the mean offset is 0.
TEST(SpatialSplatting, UniformInsideTheEllipsoid) {
    const glm::vec3 position(1.0e3f, -5.0f, 0.5f);
    const glm::vec3 semiAxes(0.5f, 0.05f, 2.0f);
    const int count = 40000;
    int innerCount = 0;
    glm::dvec3 meanOffset(0.0);
    for (int i = 0; i < count; ++i) {
        const glm::vec3 splat = splatPosition(position, semiAxes, 99, i);
        const glm::dvec3 scaled = (glm::dvec3(splat) - glm::dvec3(position)) / glm::dvec3(semiAxes);
        const double radiusSquared = glm::dot(scaled, scaled);
        ASSERT_LE(radiusSquared, 1.0 + 1e-4) << "splat " << i << " outside the ellipsoid";
        innerCount += radiusSquared <= 0.25;
        meanOffset += scaled;
    }
    meanOffset /= count;
    // Binomial standard deviation of the fraction: sqrt(1/8 * 7/8 / 40000) = 0.0017.
    EXPECT_NEAR(innerCount / double(count), 0.125, 0.008);
    // Each scaled coordinate has variance 1/5 in the unit ball: sigma of the mean 0.0022.
    EXPECT_NEAR(meanOffset.x, 0.0, 0.012);
    EXPECT_NEAR(meanOffset.y, 0.0, 0.012);
    EXPECT_NEAR(meanOffset.z, 0.0, 0.012);
}

TEST(SpatialSplatting, UnitBallPointsHaveRadiusAtMostOne) {
    for (float u0 : {0.0f, 0.5f, 0.9999999f})
        for (float u2 : {0.0f, 0.3f, 0.9999999f}) {
            const glm::vec3 p = uniformPointInUnitBall(u0, 0.37f, u2);
            EXPECT_LE(glm::length(p), 1.0f + 1e-6f);
        }
}

// The seeded unit-ball point (rejection from the cube): inside the ball, uniform by volume (1/8
// inside radius 1/2, each octant 1/8), the same point for the same seed.
TEST(SpatialSplatting, SeededUnitBallPointsAreUniformInTheBall) {
    const int count = 40000;
    int inner = 0;
    int octants[8] = {};
    for (int i = 0; i < count; ++i) {
        const glm::vec3 p = uniformPointInUnitBall(combineSeed(7, i));
        ASSERT_LT(glm::dot(p, p), 1.0f) << "point " << i;
        ASSERT_EQ(p, uniformPointInUnitBall(combineSeed(7, i)));
        inner += glm::dot(p, p) <= 0.25f;
        ++octants[(p.x > 0.0f) + 2 * (p.y > 0.0f) + 4 * (p.z > 0.0f)];
    }
    EXPECT_NEAR(inner / double(count), 0.125, 0.008);  // binomial sigma 0.0017
    for (int octant : octants) EXPECT_NEAR(octant / double(count), 0.125, 0.008);
}

// Splatting moves samples across region borders: with splatting, a region that received no
// sample at its own positions can still be fitted from its neighbour's samples.
TEST(SpatialSplatting, SharesSamplesWithNeighbouringRegions) {
    PositionBounds scene;
    scene.lower = glm::vec3(0.0f);
    scene.upper = glm::vec3(2.0f, 1.0f, 1.0f);
    const SyntheticTarget target = makeMultiLobeTarget(2, glm::vec3(1.0f), 0.0f, 4);
    PositionBounds leftHalf = scene;
    leftHalf.upper.x = 0.85f;  // left of the split plane (~1) by more than float noise
    auto runWith = [&](bool splatting) {
        FieldConfig config = field_test::smallConfig(1000);
        config.spatialSplatting = splatting;
        config.splattingRelativeSize = 0.3f;
        Field field(scene, config);
        field.addSamples(field_test::withPositiveRadiance(
            generateSyntheticSamples(target, scene, 1200, 21)));
        field.update();  // splits at x ~ 1
        EXPECT_EQ(field.regions().size(), 2u);
        EXPECT_NEAR(field.tree().nodes()[0].splitPosition, 1.0f, 0.1f);
        const double before = field.regions()[1].fit.sampleCount;
        field.addSamples(generateSyntheticSamples(target, leftHalf, 800, 22));
        field.update();
        // Growth of N of the right region: samples it was fitted with in the second update.
        return field.regions()[1].fit.sampleCount - before;
    };
    const double withoutSplatting = runWith(false);
    const double withSplatting = runWith(true);
    EXPECT_EQ(withoutSplatting, 0.0);
    EXPECT_GT(withSplatting, 5.0);
}

}  // namespace
}  // namespace guiding
