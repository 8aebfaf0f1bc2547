// Fresnel terms against closed forms and numerical integration.
#include "host/bsdf/fresnel.h"

#include <gtest/gtest.h>

#include <cmath>

#include "bsdf_test_support.h"

namespace pg::test {
namespace {

TEST(Fresnel, DielectricNormalIncidenceMatchesClosedForm) {
    for (float eta : {1.0f, 1.33f, 1.5f, 2.4f, 0.7f}) {
        const float expected = ((eta - 1.0f) / (eta + 1.0f)) * ((eta - 1.0f) / (eta + 1.0f));
        EXPECT_NEAR(fresnelDielectric(1.0f, eta), expected, 1e-6f) << eta;
        EXPECT_NEAR(fresnelDielectric(-1.0f, eta), expected, 1e-6f) << eta;
    }
}

TEST(Fresnel, DielectricTotalInternalReflectionAndGrazing) {
    const float eta = 1.5f;
    const float criticalCosine = std::sqrt(1.0f - 1.0f / (eta * eta));
    // From inside (cos < 0) beyond the critical angle everything is reflected.
    EXPECT_EQ(fresnelDielectric(-0.5f * criticalCosine, eta), 1.0f);
    EXPECT_LT(fresnelDielectric(-(criticalCosine + 0.05f), eta), 1.0f);
    EXPECT_NEAR(fresnelDielectric(0.0f, eta), 1.0f, 1e-6f);
    EXPECT_TRUE(std::isfinite(fresnelDielectric(0.0f, 1.0f)));
}

TEST(Fresnel, DielectricIsTheSameFromBothSidesOfARefraction) {
    // Reflectance is symmetric under exchanging the incident and transmitted directions.
    const float eta = 1.5f;
    for (float cosI : {0.1f, 0.4f, 0.8f, 1.0f}) {
        const float sinT = std::sqrt(1.0f - cosI * cosI) / eta;
        const float cosT = std::sqrt(1.0f - sinT * sinT);
        EXPECT_NEAR(fresnelDielectric(cosI, eta), fresnelDielectric(-cosT, eta), 1e-5f) << cosI;
    }
}

TEST(Fresnel, ConductorReducesToDielectricForZeroAbsorption) {
    for (float cosI : {0.05f, 0.3f, 0.7f, 1.0f})
        EXPECT_NEAR(fresnelConductor(cosI, 1.5f, 0.0f), fresnelDielectric(cosI, 1.5f), 1e-5f)
            << cosI;
}

TEST(Fresnel, ConductorNormalIncidenceMatchesClosedForm) {
    const float n = 0.2f, k = 3.9f;
    const float expected = ((n - 1) * (n - 1) + k * k) / ((n + 1) * (n + 1) + k * k);
    EXPECT_NEAR(fresnelConductor(1.0f, n, k), expected, 1e-5f);
}

TEST(Fresnel, PurelyImaginaryIorIsAPerfectReflector) {
    for (float k : {1.0f, 0.3f, 10.0f})
        for (float cosI : {0.0f, 0.01f, 0.5f, 1.0f})
            EXPECT_NEAR(fresnelConductor(cosI, 0.0f, k), 1.0f, 1e-5f) << k << " " << cosI;
    EXPECT_EQ(fresnelConductor(0.5f, 0.0f, 0.0f), 1.0f);  // degenerate limit, no NaN
}

TEST(Fresnel, ConductorIsFiniteAndInRangeEverywhere) {
    for (float eta : {0.0f, 0.05f, 0.2f, 1.0f, 3.0f})
        for (float k : {0.0f, 0.5f, 4.0f, 100.0f})
            for (float cosI : {-0.5f, 0.0f, 1e-7f, 0.5f, 1.0f}) {
                const float r = fresnelConductor(cosI, eta, k);
                EXPECT_TRUE(r >= 0.0f && r <= 1.0f) << eta << " " << k << " " << cosI << " " << r;
            }
}

// 2 * integral_0^1 F(mu) mu dmu by the composite Simpson rule (fine grid; F has a kink at
// the critical angle when eta < 1, so the grid is very fine).
double integrateDiffuseReflectance(float eta) {
    const int n = 200000;
    double sum = 0.0;
    for (int i = 0; i <= n; ++i) {
        const double mu = double(i) / n;
        const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        sum += w * double(fresnelDielectric(float(mu), eta)) * mu;
    }
    return 2.0 * sum / (3.0 * n);
}

TEST(Fresnel, DiffuseReflectanceMatchesNumericalIntegration) {
    for (float eta : {1.1f, 1.33f, 1.5f, 2.0f, 2.5f}) {
        EXPECT_NEAR(fresnelDiffuseReflectance(eta), integrateDiffuseReflectance(eta), 1.5e-3)
            << "eta " << eta;
        EXPECT_NEAR(fresnelDiffuseReflectance(1.0f / eta), integrateDiffuseReflectance(1.0f / eta),
                    1.5e-3)
            << "eta 1/" << eta;
    }
    EXPECT_NEAR(fresnelDiffuseReflectance(1.0f), 0.0f, 1e-3f);
}

TEST(Fresnel, ThinSlabSumsAllInterreflections) {
    for (float r : {0.0f, 0.04f, 0.3f, 0.9f, 1.0f}) {
        // R + T^2 R sum_k R^(2k), summed explicitly.
        double total = r, transmittedSquared = (1.0 - r) * (1.0 - r), bounce = r;
        for (int k = 0; k < 2000; ++k) {
            total += transmittedSquared * bounce;
            bounce *= double(r) * r;
        }
        EXPECT_NEAR(thinSlabReflectance(r), total, 1e-5) << r;
    }
}

}  // namespace
}  // namespace pg::test
