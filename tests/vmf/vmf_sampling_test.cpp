// Jakob's stable vMF sampling: chi-square histogram tests and moments for several kappas,
// and finite, unit results for extreme random numbers.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>

#include "guiding/vmf_lobe.h"
#include "vmf_test_utils.h"

namespace guiding {
namespace {

using test::kPiLong;

constexpr double kSignificance = 1e-3;  // per test; seeds are fixed, so no flakiness either way

TEST(VmfSampling, ChiSquareHistogramForSeveralKappas) {
    const glm::dvec3 mean = glm::normalize(glm::dvec3(0.1, -0.9, 0.3));
    const float kappas[] = {0.0f, 1e-4f, 1.0f, 10.0f, 1e3f, 1e5f, 1e6f};
    uint32_t seed = 17;
    for (float kappa : kappas) {
        const double width = 1.0 / std::sqrt(std::max(double(kappa), 1e-9));
        const double thetaMax = std::min(kPiLong, 4.0 * width);
        const glm::vec3 meanFloat(mean);
        const test::ChiSquareResult result = test::chiSquareTest(
            [&](std::mt19937& rng) {
                const float u0 = test::uniformFloat(rng);
                const float u1 = test::uniformFloat(rng);
                return sampleVMF(meanFloat, kappa, glm::vec2(u0, u1));
            },
            [&](glm::dvec3 d) {
                // Density of the float lobe (mean rounded to float) in double precision.
                return double(test::referenceVmfPdf(kappa, glm::dot(d, glm::normalize(glm::dvec3(meanFloat)))));
            },
            mean, thetaMax, 16, 12, 200000, seed++);
        std::printf("[ metric   ] vMF sampling kappa=%g: chi2=%.1f dof=%d p=%.3g\n", kappa,
                    result.statistic, result.degreesOfFreedom, result.pValue);
        EXPECT_NEAR(result.expectedTotal, 1.0, 1e-4) << kappa;
        EXPECT_GT(result.pValue, kSignificance) << "kappa=" << kappa;
    }
}

TEST(VmfSampling, SampleMeanCosineMatchesEq43) {
    std::mt19937 rng(5);
    for (float kappa : test::stabilityKappas()) {
        double sum = 0.0;
        const int count = 50000;
        for (int i = 0; i < count; ++i) sum += sampleVMFCosine(kappa, test::uniformFloat(rng));
        const double expected = kappaToMeanCosine(double(kappa));
        // Standard error of the mean cosine is below 0.6 / sqrt(count).
        EXPECT_NEAR(sum / count, expected, 5.0 * 0.6 / std::sqrt(double(count))) << kappa;
        if (kappa >= 1e3f) {
            // Sharp lobes: check 1 - w relative to its expectation 1/kappa.
            double oneMinus = 0.0;
            for (int i = 0; i < count; ++i) oneMinus += sampleVMFOneMinusCosine(kappa, test::uniformFloat(rng));
            EXPECT_NEAR(oneMinus / count * kappa, 1.0, 0.05) << kappa;
        }
    }
}

TEST(VmfSampling, ExtremeUniformsGiveFiniteUnitDirections) {
    const float us[] = {0.0f, 1e-30f, 1e-7f, 0.5f, 0x1.fffffep-1f, 1.0f};
    const glm::vec3 means[] = {glm::vec3(0, 0, 1), glm::vec3(0, 0, -1),
                               glm::normalize(glm::vec3(1, -2, 0.001f))};
    const float kappas[] = {0.0f, 1e-38f, 1e-7f, 1.0f, 1e6f, kMaxKappa, 1e20f, FLT_MAX};
    for (const glm::vec3& mean : means) {
        for (float kappa : kappas) {
            for (float u0 : us) {
                for (float u1 : us) {
                    const glm::vec3 direction = sampleVMF(mean, kappa, glm::vec2(u0, u1));
                    ASSERT_TRUE(std::isfinite(direction.x) && std::isfinite(direction.y) &&
                                std::isfinite(direction.z))
                        << kappa << " " << u0 << " " << u1;
                    EXPECT_NEAR(glm::length(direction), 1.0f, 1e-5f);
                    // Never a zero-density direction: u0 = 0 is the mean itself.
                    if (u0 < 1.0f) {
                        EXPECT_GT(vmfPdf(VMFLobe{mean, kappa, 1.0f}, direction), 0.0f)
                            << kappa << " " << u0;
                    }
                }
            }
        }
    }
    EXPECT_EQ(sampleVMFCosine(1e6f, 0.0f), 1.0f);
    EXPECT_EQ(sampleVMFCosine(0.0f, 0.0f), 1.0f);
    EXPECT_EQ(sampleVMFCosine(0.0f, 1.0f), -1.0f);
}

}  // namespace
}  // namespace guiding
