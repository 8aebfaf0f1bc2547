// The float error function and its inverse of shaders/shared/special_functions.h against the
// C library's double-precision erf / erfc.
#include "shaders/shared/special_functions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace pg {
namespace {

using pg_shared::pgErf;
using pg_shared::pgErfc;
using pg_shared::pgErfInv;

TEST(SpecialFunctions, ErfcHasSmallRelativeErrorOnItsWholeRange) {
    // The fit's 1.2e-7, plus the float rounding of the exponent -z^2 + poly (relative to z^2).
    double worst = 0.0;
    for (int i = 0; i <= 2000; ++i) {
        const float z = 0.005f * float(i);  // [0, 10]: erfc(10) ~ 2e-45 (float denormal)
        const double expected = std::erfc(double(z));
        if (expected < 1e-37) break;
        const double relative = std::abs(double(pgErfc(z)) - expected) / expected;
        worst = std::max(worst, relative / (3e-7 + 1.2e-7 * double(z) * double(z)));
    }
    EXPECT_LT(worst, 1.0);
    EXPECT_EQ(pgErfc(20.0f), 0.0f);
    EXPECT_TRUE(std::isfinite(pgErfc(std::numeric_limits<float>::max())));
}

TEST(SpecialFunctions, ErfIsOddWithSmallAbsoluteError) {
    double worst = 0.0;
    for (int i = -1000; i <= 1000; ++i) {
        const float x = 0.005f * float(i);
        worst = std::max(worst, std::abs(double(pgErf(x)) - std::erf(double(x))));
        ASSERT_EQ(pgErf(-x), -pgErf(x)) << x;
    }
    EXPECT_LT(worst, 3e-7);
    EXPECT_EQ(pgErf(100.0f), 1.0f);
    EXPECT_EQ(pgErf(-100.0f), -1.0f);
}

TEST(SpecialFunctions, ErfInvInvertsErf) {
    double worst = 0.0;
    for (int i = -999; i <= 999; ++i) {
        const double y = 0.004 * i;  // (-4, 4)
        const double x = std::erf(y);
        if (std::abs(x) >= 1.0 - 1e-6) continue;  // where (1 - x) loses the digits in float
        const float inverse = pgErfInv(float(x));
        // Compare in the argument of erf: the float rounding of x moves y by eps / erf'(y).
        const double slope = 2.0 / std::sqrt(M_PI) * std::exp(-y * y);
        const double allowed = 2e-7 * std::abs(y) + 1.2e-7 * std::abs(x) / slope + 1e-7;
        worst = std::max(worst, std::abs(inverse - y) / allowed);
    }
    EXPECT_LT(worst, 1.0);
    EXPECT_EQ(pgErfInv(0.0f), 0.0f);
    EXPECT_EQ(pgErfInv(1.0f), 4.5f);
    EXPECT_EQ(pgErfInv(-1.0f), -4.5f);
    EXPECT_EQ(pgErfInv(2.0f), 4.5f);
    EXPECT_TRUE(std::isnan(pgErfInv(std::nanf(""))));
    EXPECT_TRUE(std::isfinite(pgErfInv(0.99999994f)));
    EXPECT_TRUE(std::isfinite(pgErfInv(-0.99999994f)));
}

}  // namespace
}  // namespace pg
