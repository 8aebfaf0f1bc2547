// Eq. 6 in float against a long-double reference, and the pdf integral over the sphere.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>

#include "guiding/vmf_lobe.h"
#include "vmf_test_utils.h"

namespace guiding {
namespace {

using test::kPiLong;
using test::referenceVmfPdf;
using test::stabilityKappas;

// Relative error against a reference; reference values below the float range only require
// the float result to be (near) zero as well.
void expectCloseToReference(float value, long double reference, double relativeTolerance,
                            const char* what, float kappa) {
    ASSERT_TRUE(std::isfinite(value)) << what << " kappa=" << kappa;
    if (reference < 1e-36L) {
        EXPECT_LE(value, 1e-35f) << what << " kappa=" << kappa;
        return;
    }
    EXPECT_NEAR(double(value / reference), 1.0, relativeTolerance)
        << what << " kappa=" << kappa << " value=" << value << " reference=" << double(reference);
}

TEST(VmfPdf, NormalizationMatchesReferenceAndUniformLimit) {
    EXPECT_FLOAT_EQ(vmfNormalization(0.0f), kInvFourPi);
    EXPECT_FLOAT_EQ(vmfNormalization(-3.0f), kInvFourPi);
    for (float kappa : stabilityKappas()) {
        expectCloseToReference(vmfNormalization(kappa), referenceVmfPdf(kappa, 1.0L), 2e-7,
                               "C(kappa)", kappa);
        EXPECT_NEAR(vmfNormalization(double(kappa)) / double(referenceVmfPdf(kappa, 1.0L)), 1.0,
                    1e-12);
        EXPECT_NEAR(vmfLogNormalization(double(kappa)), std::log(double(referenceVmfPdf(kappa, 1.0L))),
                    1e-12);
    }
}

TEST(VmfPdf, CosineFormAtMeanAntipodeAndNinetyDegrees) {
    for (float kappa : stabilityKappas()) {
        expectCloseToReference(vmfPdf(kappa, 1.0f), referenceVmfPdf(kappa, 1.0L), 2e-7, "at mu",
                               kappa);
        expectCloseToReference(vmfPdf(kappa, 0.0f), referenceVmfPdf(kappa, 0.0L), 1e-6, "90 deg",
                               kappa);
        expectCloseToReference(vmfPdf(kappa, -1.0f), referenceVmfPdf(kappa, -1.0L), 1e-6,
                               "antipodal", kappa);
        // Out-of-range cosines are clamped, never NaN.
        EXPECT_EQ(vmfPdf(kappa, 1.5f), vmfPdf(kappa, 1.0f));
        EXPECT_EQ(vmfPdf(kappa, -7.0f), vmfPdf(kappa, -1.0f));
    }
}

TEST(VmfPdf, DirectionFormIsPreciseNearTheMeanForLargeKappa) {
    // Directions at mu, at one and three "standard deviations" 1/sqrt(kappa), at 90 degrees
    // and antipodal, built in double and rounded to float; the reference uses the exact angle.
    const glm::dvec3 mean = glm::normalize(glm::dvec3(0.3, -0.5, 0.8));
    double worstNearMean = 0.0;
    for (float kappa : stabilityKappas()) {
        const VMFLobe lobe{glm::vec3(mean), kappa, 1.0f};
        const double sigma = 1.0 / std::sqrt(std::max(double(kappa), 1e-12));
        const double angles[] = {0.0, std::min(sigma, 3.0), std::min(3.0 * sigma, 3.0),
                                 0.5 * kPiLong, kPiLong};
        for (double theta : angles) {
            const glm::vec3 direction = glm::vec3(test::directionAroundAxis(mean, theta, 0.7));
            const long double reference = referenceVmfPdf(kappa, std::cos((long double)theta));
            const float value = vmfPdf(lobe, direction);
            // Rounding the inputs to float moves the angle by ~6e-8 rad: the exponent kappa*theta^2/2
            // shifts by ~kappa*theta*6e-8, so allow that on top of float rounding.
            const double inputTolerance = 2e-6 + double(kappa) * theta * 1.2e-7;
            expectCloseToReference(value, reference, inputTolerance, "direction form", kappa);
            if (theta < 1.0 && reference > 1e-30L) {
                worstNearMean = std::max(worstNearMean, std::abs(double(value / reference) - 1.0));
            }
        }
        EXPECT_EQ(vmfEvaluate(VMFLobe{glm::vec3(mean), kappa, 0.25f}, glm::vec3(mean)),
                  0.25f * vmfPdf(lobe, glm::vec3(mean)));
    }
    std::printf("[ metric   ] max relative pdf error within 3 sigma of mu, all kappas: %.3g\n",
                worstNearMean);
}

TEST(VmfPdf, IntegratesToOneByFibonacciQuadrature) {
    // Broad lobes: dense spherical Fibonacci rule, mean not aligned with the point set.
    const glm::vec3 mean = glm::normalize(glm::vec3(0.2f, 0.7f, -0.4f));
    for (float kappa : stabilityKappas()) {
        if (kappa > 100.0f) continue;  // lobe narrower than the point spacing
        const VMFLobe lobe{mean, kappa, 1.0f};
        const double integral = test::fibonacciIntegral(
            [&](glm::vec3 direction) { return double(vmfPdf(lobe, direction)); }, 1u << 19);
        EXPECT_NEAR(integral, 1.0, 1e-4) << "kappa=" << kappa;
        std::printf("[ metric   ] Fibonacci integral kappa=%g: |1 - I| = %.2e\n", kappa,
                    std::abs(1.0 - integral));
    }
}

TEST(VmfPdf, IntegratesToOneByPolarQuadratureAroundTheMean) {
    // All kappas, including sharp lobes: Gauss-Legendre panels scaled to 1/sqrt(kappa).
    const glm::dvec3 mean = glm::normalize(glm::dvec3(-0.6, 0.1, 0.75));
    for (float kappa : stabilityKappas()) {
        const VMFLobe lobe{glm::vec3(mean), kappa, 1.0f};
        const double scale = std::min(kPiLong, 1.0 / std::sqrt(std::max(double(kappa), 1e-9)));
        const double integral = test::polarIntegral(
            [&](glm::dvec3 direction) { return double(vmfPdf(lobe, glm::vec3(direction))); }, mean,
            scale, 16);
        EXPECT_NEAR(integral, 1.0, 1e-4) << "kappa=" << kappa;
        std::printf("[ metric   ] polar integral kappa=%g: |1 - I| = %.2e\n", kappa,
                    std::abs(1.0 - integral));
    }
}

}  // namespace
}  // namespace guiding
