// The power heuristic (host/sampling.h, shaders/shared/sampling_shared.h) at ordinary densities
// and at finite densities whose squares overflow float (issue: an area light's pdf d^2 / cos at
// grazing angles on a small emitter gave inf / inf = NaN, and the sample was dropped).
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "host/sampling.h"

namespace pg {
namespace {

// The weight in double: pdfA^2 / (pdfA^2 + pdfB^2).
double referenceWeight(double pdfA, double pdfB) { return pdfA * pdfA / (pdfA * pdfA + pdfB * pdfB); }

TEST(PowerHeuristic, OrdinaryDensitiesAndTheCornerCases) {
    EXPECT_FLOAT_EQ(powerHeuristic(1.0f, 1.0f), 0.5f);
    EXPECT_FLOAT_EQ(powerHeuristic(3.0f, 1.0f), 0.9f);
    EXPECT_FLOAT_EQ(powerHeuristic(1.0f, 3.0f), 0.1f);
    EXPECT_EQ(powerHeuristic(0.0f, 0.0f), 0.0f);
    EXPECT_EQ(powerHeuristic(0.0f, 2.0f), 0.0f);
    EXPECT_EQ(powerHeuristic(2.0f, 0.0f), 1.0f);
    const float inf = std::numeric_limits<float>::infinity();
    EXPECT_EQ(powerHeuristic(inf, 1.0f), 1.0f);  // a delta strategy against a finite one
    EXPECT_EQ(powerHeuristic(inf, inf), 1.0f);
    EXPECT_EQ(powerHeuristic(1.0f, inf), 0.0f);
}

TEST(PowerHeuristic, FiniteDensitiesWhoseSquaresOverflowKeepTheirWeight) {
    const float big = 1e20f;  // big * big overflows float
    ASSERT_TRUE(std::isinf(big * big));
    const float inf = std::numeric_limits<float>::infinity();
    const struct {
        float a, b;
    } cases[] = {{big, big},          {big, 1.0f},         {1.0f, big},
                 {3e19f, 1e19f},      {1e19f, 3e19f},      {2e19f, 1.5e19f},
                 {3.4e38f, 3.4e38f},  {3.4e38f, 1e-30f},   {1e-30f, 3.4e38f},
                 {big, inf},          {2e19f, 0.0f},       {0.0f, 2e19f}};
    for (const auto& c : cases) {
        const float weight = powerHeuristic(c.a, c.b);
        const float complement = powerHeuristic(c.b, c.a);
        EXPECT_TRUE(std::isfinite(weight)) << c.a << " " << c.b;
        EXPECT_GE(weight, 0.0f);
        EXPECT_LE(weight, 1.0f);
        if (std::isfinite(c.b)) {
            EXPECT_NEAR(weight, referenceWeight(c.a, c.b), 2e-7) << c.a << " " << c.b;
            EXPECT_NEAR(weight + complement, 1.0f, 4e-7f) << c.a << " " << c.b;
        } else {
            EXPECT_EQ(weight, 0.0f);
        }
    }
    EXPECT_FLOAT_EQ(powerHeuristic(big, big), 0.5f);
    EXPECT_FLOAT_EQ(powerHeuristic(3e19f, 1e19f), 0.9f);
}

}  // namespace
}  // namespace pg
