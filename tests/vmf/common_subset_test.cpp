// The helpers of shaders/shared/common_subset.h that GLSL lacks, against the C library: expm1,
// log1p and the next float up/down, over the ranges where a naive formula loses precision.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "shaders/shared/common_subset.h"

namespace {

TEST(CommonSubset, Expm1AndLog1pKeepRelativePrecisionNearZero) {
    double worstExpm1 = 0.0, worstLog1p = 0.0;
    for (double magnitude = 1e-30; magnitude < 20.0; magnitude *= 1.37) {
        for (double sign : {-1.0, 1.0}) {
            const float x = float(sign * magnitude);
            const double wantExp = std::expm1(double(x));
            worstExpm1 = std::max(worstExpm1,
                                  std::abs(double(pg_shared::pgExpm1(x)) - wantExp) / std::abs(wantExp));
            if (x > -0.99f) {
                const double wantLog = std::log1p(double(x));
                worstLog1p = std::max(worstLog1p, std::abs(double(pg_shared::pgLog1p(x)) - wantLog) /
                                                      std::abs(wantLog));
            }
        }
    }
    EXPECT_LT(worstExpm1, 4e-7);
    EXPECT_LT(worstLog1p, 4e-7);
    EXPECT_EQ(pg_shared::pgExpm1(0.0f), 0.0f);
    EXPECT_EQ(pg_shared::pgLog1p(0.0f), 0.0f);
    EXPECT_EQ(pg_shared::pgExpm1(-200.0f), -1.0f);
}

TEST(CommonSubset, NextFloatMatchesNextafter) {
    const float inf = std::numeric_limits<float>::infinity();
    for (float x : {0.0f, -0.0f, 1.0f, -1.0f, 1e-40f, -1e-40f, 3.4e38f, -3.4e38f, 1e-3f}) {
        EXPECT_EQ(pg_shared::pgNextFloatUp(x), std::nextafter(x, inf)) << x;
        EXPECT_EQ(pg_shared::pgNextFloatDown(x), std::nextafter(x, -inf)) << x;
    }
    EXPECT_EQ(pg_shared::pgNextFloatUp(inf), inf);
    EXPECT_EQ(pg_shared::pgNextFloatDown(-inf), -inf);
    EXPECT_TRUE(std::isnan(pg_shared::pgNextFloatUp(std::nanf(""))));
}

}  // namespace
