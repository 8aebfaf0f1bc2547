#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "guiding/position_statistics.h"
#include "guiding/seed_hash.h"

namespace guiding {
namespace {

// Exact reference in long double, two passes.
struct Reference {
    long double mean[3] = {0, 0, 0};
    long double variance[3] = {0, 0, 0};
};
Reference referenceOf(const std::vector<glm::vec3>& points) {
    Reference ref;
    for (int a = 0; a < 3; ++a) {
        long double sum = 0;
        for (const auto& p : points) sum += p[a];
        ref.mean[a] = sum / points.size();
        long double m2 = 0;
        for (const auto& p : points) m2 += (p[a] - ref.mean[a]) * (p[a] - ref.mean[a]);
        ref.variance[a] = m2 / points.size();
    }
    return ref;
}

// Points in a box [origin, origin + width]^3 (float), pseudo-random but fixed.
std::vector<glm::vec3> pointsNear(const glm::vec3& origin, float width, size_t count) {
    std::vector<glm::vec3> points;
    for (size_t i = 0; i < count; ++i)
        points.push_back(origin + width * glm::vec3(uniformFloat(7, 3 * i), uniformFloat(7, 3 * i + 1),
                                                    uniformFloat(7, 3 * i + 2)));
    return points;
}

TEST(PositionStatistics, EmptyAndSingle) {
    PositionStatistics statistics;
    EXPECT_EQ(statistics.count(), 0u);
    EXPECT_TRUE(statistics.bounds().empty());
    statistics.add(glm::vec3(1, 2, 3));
    EXPECT_EQ(statistics.count(), 1u);
    EXPECT_EQ(statistics.mean(), glm::dvec3(1, 2, 3));
    EXPECT_EQ(statistics.variance(), glm::dvec3(0.0));
    EXPECT_EQ(statistics.bounds().lower, glm::vec3(1, 2, 3));
    EXPECT_EQ(statistics.bounds().upper, glm::vec3(1, 2, 3));
}

// Coordinates around 1e6 with a region one unit wide (float spacing there is 1/16): mean and
// variance must match the exact values to ~1e-9 relative; a float one-pass sum of squares would
// lose every digit (E[x^2] - E[x]^2 = 1e12 - 1e12).
TEST(PositionStatistics, AccurateAtLargeCoordinatesWithTinyRegions) {
    const glm::vec3 origin(1.0e6f, -2.0e6f, 4.0e6f);
    const std::vector<glm::vec3> points = pointsNear(origin, 1.0f, 20000);
    const Reference ref = referenceOf(points);

    PositionStatistics perSample, batched, merged, half;
    for (const auto& p : points) perSample.add(p);
    batched.addBatch(points);
    merged.addBatch(std::span(points).first(7000));
    half.addBatch(std::span(points).subspan(7000));
    merged.merge(half);

    for (const PositionStatistics* s : {&perSample, &batched, &merged}) {
        EXPECT_EQ(s->count(), points.size());
        for (int a = 0; a < 3; ++a) {
            EXPECT_NEAR(s->mean()[a], static_cast<double>(ref.mean[a]), 1e-9 * std::abs(double(ref.mean[a])));
            EXPECT_GT(ref.variance[a], 0.0L);
            EXPECT_NEAR(s->variance()[a], static_cast<double>(ref.variance[a]),
                        1e-8 * static_cast<double>(ref.variance[a]))
                << "axis " << a;
        }
    }
    EXPECT_GE(batched.bounds().lower.x, origin.x);
    EXPECT_LE(batched.bounds().upper.x, origin.x + 1.0f);
}

TEST(PositionStatistics, StateRoundTripIsExact) {
    PositionStatistics statistics;
    statistics.addBatch(pointsNear(glm::vec3(5, 6, 7), 2.0f, 100));
    const PositionStatistics copy = PositionStatistics::fromState(statistics.state());
    EXPECT_EQ(copy.count(), statistics.count());
    EXPECT_EQ(copy.mean(), statistics.mean());
    EXPECT_EQ(copy.variance(), statistics.variance());
    EXPECT_EQ(copy.bounds().lower, statistics.bounds().lower);
}

TEST(PositionStatistics, IdenticalPointsHaveZeroVariance) {
    PositionStatistics statistics;
    std::vector<glm::vec3> points(1000, glm::vec3(1.0e6f, 3.0f, -1.0e6f));
    statistics.addBatch(points);
    statistics.addBatch(points);
    EXPECT_EQ(statistics.variance(), glm::dvec3(0.0));
    EXPECT_EQ(statistics.mean(), glm::dvec3(glm::vec3(1.0e6f, 3.0f, -1.0e6f)));
}

}  // namespace
}  // namespace guiding
