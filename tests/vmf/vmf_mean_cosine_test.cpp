// Mean cosine <-> kappa: Eq. 43 against a long-double reference, the Banerjee estimate
// (Eq. 15) and the exact inverse, round trips and clamping.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>

#include "guiding/vmf_lobe.h"
#include "vmf_test_utils.h"

namespace guiding {
namespace {

using test::referenceMeanCosine;
using test::stabilityKappas;

TEST(VmfMeanCosine, Eq43MatchesReference) {
    for (float kappa : stabilityKappas()) {
        const long double reference = referenceMeanCosine(kappa);
        if (kappa == 0.0f) {
            EXPECT_EQ(kappaToMeanCosine(0.0f), 0.0f);
            continue;
        }
        EXPECT_NEAR(kappaToMeanCosine(double(kappa)) / double(reference), 1.0, 1e-12) << kappa;
        EXPECT_NEAR(kappaToMeanCosine(kappa) / float(reference), 1.0f, 2e-7f) << kappa;
        EXPECT_NEAR(kappaToOneMinusMeanCosine(double(kappa)) / double(1.0L - reference), 1.0, 1e-9)
            << kappa;
    }
    // Also across the series / closed-form switch.
    for (double kappa = 1e-3; kappa < 30.0; kappa *= 1.37) {
        EXPECT_NEAR(kappaToMeanCosine(kappa) / double(referenceMeanCosine(kappa)), 1.0, 1e-12)
            << kappa;
    }
}

TEST(VmfMeanCosine, MonotonicAndBounded) {
    double previous = -1.0;
    for (double kappa = 0.0; kappa < 2e7; kappa = kappa * 1.5 + 1e-8) {
        const double rbar = kappaToMeanCosine(kappa);
        EXPECT_GE(rbar, previous);
        EXPECT_GE(rbar, 0.0);
        EXPECT_LT(rbar, 1.0);
        previous = rbar;
    }
}

TEST(VmfMeanCosine, ExactInverseRoundTrips) {
    for (float kappa : stabilityKappas()) {
        const double rbar = kappaToMeanCosine(double(kappa));
        const double back = meanCosineToKappaExact(rbar);
        if (kappa == 0.0f) {
            EXPECT_EQ(back, 0.0);
            continue;
        }
        // Above kappa ~ 1e4 rbar = 1 - 1/k holds ~12 digits in double.
        EXPECT_NEAR(back / kappa, 1.0, kappa > 1e3f ? 1e-9 : 1e-11) << kappa;
        // Through 1 - rbar, small kappas lose what double can hold of rbar = 1 - (1 - rbar):
        // a relative error of ~eps / rbar.
        const double viaOneMinus = oneMinusMeanCosineToKappaExact(kappaToOneMinusMeanCosine(kappa));
        EXPECT_NEAR(viaOneMinus / kappa, 1.0, std::max(1e-11, 1e-15 / rbar)) << kappa;
    }
    for (double kappa = 1e-6; kappa < 1e6; kappa *= 1.9) {
        const double rbar = kappaToMeanCosine(kappa);
        EXPECT_NEAR(oneMinusMeanCosineToKappaExact(kappaToOneMinusMeanCosine(kappa)) / kappa, 1.0,
                    std::max(1e-11, 1e-15 / rbar))
            << kappa;
        // rbar = 1 - 1/kappa holds 1 - rbar to ~eps * kappa relative in double.
        EXPECT_NEAR(meanCosineToKappaExact(rbar) / kappa, 1.0, std::max(1e-11, 1e-15 * kappa)) << kappa;
    }
}

TEST(VmfMeanCosine, BanerjeeEstimateIsCloseToTheExactInverse) {
    double worst = 0.0, worstKappa = 0.0;
    for (double kappa = 1e-6; kappa < 1e7; kappa *= 1.1) {
        const double estimate = meanCosineToKappa(kappaToMeanCosine(kappa));
        const double error = std::abs(estimate / kappa - 1.0);
        if (error > worst) {
            worst = error;
            worstKappa = kappa;
        }
    }
    std::printf("[ metric   ] Banerjee Eq. 15 max relative error %.4f at kappa %.3g\n", worst,
                worstKappa);
    EXPECT_LT(worst, 0.05);  // Eq. 15 is an approximation: ~4.9 % at kappa ~5
    // Float API round trip through Eq. 15 on the stability list.
    for (float kappa : stabilityKappas()) {
        const float back = meanCosineToKappa(kappaToMeanCosine(kappa));
        if (kappa == 0.0f) {
            EXPECT_EQ(back, 0.0f);
        } else if (kappa <= 1e5f) {
            EXPECT_NEAR(back / kappa, 1.0f, 0.05f) << kappa;  // Eq. 15 error + float rbar
        } else {
            // rbar = 1 - 1e-6 has only ~7 % resolution in float; the result stays bounded.
            EXPECT_GT(back, 0.5f * kappa);
            EXPECT_LE(back, kMaxKappa);
        }
    }
}

TEST(VmfMeanCosine, ClampsDegenerateMeanCosines) {
    EXPECT_EQ(meanCosineToKappa(0.0f), 0.0f);
    EXPECT_EQ(meanCosineToKappa(-0.5f), 0.0f);
    EXPECT_EQ(meanCosineToKappa(std::nanf("")), 0.0f);
    EXPECT_EQ(meanCosineToKappa(1.0f), kMaxKappa);
    EXPECT_EQ(meanCosineToKappa(1.5f), kMaxKappa);
    EXPECT_LE(meanCosineToKappa(0x1.fffffep-1f), kMaxKappa);
    EXPECT_EQ(meanCosineToKappaExact(1.0), double(kMaxKappa));
    EXPECT_EQ(meanCosineToKappaExact(-1.0), 0.0);
    EXPECT_EQ(oneMinusMeanCosineToKappa(0.0), double(kMaxKappa));
    EXPECT_EQ(oneMinusMeanCosineToKappa(1.0), 0.0);
    EXPECT_EQ(oneMinusMeanCosineToKappaExact(-1.0), double(kMaxKappa));
    EXPECT_EQ(oneMinusMeanCosineToKappaExact(2.0), 0.0);
    EXPECT_EQ(kappaToMeanCosine(-1.0f), 0.0f);
    EXPECT_LT(kappaToMeanCosine(FLT_MAX), 1.0f);
    EXPECT_TRUE(std::isfinite(kappaToOneMinusMeanCosine(1e300)));
}

TEST(VmfMeanCosine, SecondMomentMatchesQuadrature) {
    const glm::dvec3 mean = glm::normalize(glm::dvec3(0.4, 0.4, -0.8));
    for (float kappa : {0.0f, 1e-4f, 0.5f, 10.0f, 1e3f}) {
        const VMFLobe lobe{glm::vec3(mean), kappa, 2.0f};
        const glm::mat3 moment = vmfDirectionSecondMoment(lobe);
        const double scale = std::min(test::kPiLong, 1.0 / std::sqrt(std::max(double(kappa), 1e-9)));
        for (int row = 0; row < 3; ++row) {
            for (int column = 0; column < 3; ++column) {
                const double integral = test::polarIntegral(
                    [&](glm::dvec3 d) {
                        return 2.0 * double(test::referenceVmfPdf(kappa, glm::dot(d, mean))) * d[row] *
                               d[column];
                    },
                    mean, scale, 32);
                EXPECT_NEAR(moment[column][row], integral, 1e-5) << kappa << " " << row << column;
            }
        }
    }
}

}  // namespace
}  // namespace guiding
