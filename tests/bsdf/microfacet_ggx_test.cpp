// GGX distribution identities checked by numerical integration, visible-normal sampling by a
// chi-square test, and the grazing-angle behaviour of the masking terms.
#include "host/bsdf/microfacet_ggx.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "bsdf_test_support.h"
#include "chi_square.h"

namespace pg::test {
namespace {

const MicrofacetRoughness kRoughnesses[] = {{0.05f, 0.05f, PG_MICROFACET_GGX},
                                            {0.3f, 0.3f, PG_MICROFACET_GGX},
                                            {0.1f, 0.5f, PG_MICROFACET_GGX},
                                            {1.0f, 1.0f, PG_MICROFACET_GGX}};

TEST(GgxDistribution, ProjectedAreaIntegratesToOne) {
    // integral D(wm) cos(theta_m) dwm = 1 (Walter et al. 2007, Eq. 4).
    for (MicrofacetRoughness r : kRoughnesses) {
        const double integral = integrateOverSphere(
            [&](glm::vec3 wm) { return double(ggxDistribution(wm, r) * std::max(wm.z, 0.0f)); }, 24,
            8, 1e-9);
        EXPECT_NEAR(integral, 1.0, 2e-3) << r.alphaX << " " << r.alphaY;
    }
}

TEST(GgxDistribution, VisibleNormalsIntegrateToOne) {
    // integral G1(wo) max(0, wo.wm) D(wm) / cos(theta_o) dwm = 1 (Heitz 2014, Eq. 7): the masking
    // function and the distribution agree.
    for (MicrofacetRoughness r : kRoughnesses) {
        for (float theta : {0.0f, 0.6f, 1.2f, 1.5f}) {
            const glm::vec3 wo = directionFromAngles(theta, 0.7f);
            const double integral = integrateOverSphere(
                [&](glm::vec3 wm) { return double(ggxVisibleNormalPdf(wo, wm, r)); }, 24, 8, 1e-7);
            EXPECT_NEAR(integral, 1.0, 3e-3) << r.alphaX << " " << r.alphaY << " theta " << theta;
        }
    }
}

TEST(GgxDistribution, LambdaMatchesTheIsotropicClosedForm) {
    const float alpha = 0.4f;
    for (float theta : {0.1f, 0.7f, 1.3f}) {
        const float tanTheta = std::tan(theta);
        const float expected =
            0.5f * (-1.0f + std::sqrt(1.0f + alpha * alpha * tanTheta * tanTheta));
        EXPECT_NEAR(ggxLambda(directionFromAngles(theta, 2.0f), {alpha, alpha, PG_MICROFACET_GGX}),
                    expected, 1e-5f);
        EXPECT_NEAR(ggxMasking(directionFromAngles(theta, 2.0f), {alpha, alpha, PG_MICROFACET_GGX}),
                    1.0f / (1.0f + expected), 1e-5f);
    }
}

TEST(GgxDistribution, MaskingShadowingIsBoundedSymmetricAndFiniteAtGrazing) {
    const MicrofacetRoughness r{0.2f, 0.6f, PG_MICROFACET_GGX};
    const glm::vec3 a = directionFromAngles(1.1f, 0.3f), b = directionFromAngles(0.4f, 2.5f);
    const glm::vec3 wm = glm::normalize(a + b);
    // Mitsuba's separable G = G1(a) G1(b) (tests/bsdf/microfacet_masking_test.cpp pins G1).
    const float g = ggxMaskingShadowing(a, b, wm, r);
    EXPECT_FLOAT_EQ(g, ggxMaskingShadowing(b, a, wm, r));
    EXPECT_LE(g, std::min(ggxMasking(a, r), ggxMasking(b, r)) + 1e-6f);
    EXPECT_NEAR(g, ggxMasking(a, r) * ggxMasking(b, r), 1e-6f);
    EXPECT_NEAR(g, 1.0f / ((1.0f + ggxLambda(a, r)) * (1.0f + ggxLambda(b, r))), 1e-6f);
    const glm::vec3 grazing(1.0f, 0.0f, 0.0f);
    EXPECT_EQ(ggxMasking(grazing, r), 0.0f);
    EXPECT_EQ(ggxMaskingShadowing(grazing, b, glm::normalize(grazing + b), r), 0.0f);
    EXPECT_TRUE(std::isfinite(ggxVisibleNormalPdf(grazing, glm::normalize(glm::vec3(1, 0, 1)), r)));
    const MicrofacetRoughness tiny{1e-4f, 1e-4f, PG_MICROFACET_GGX};
    EXPECT_TRUE(std::isfinite(ggxDistribution(glm::vec3(0, 0, 1), tiny)));
    EXPECT_TRUE(std::isfinite(ggxDistribution(glm::vec3(1, 0, 0), tiny)));
    EXPECT_TRUE(std::isfinite(ggxLambda(grazing, tiny)));
}

TEST(GgxDistribution, VisibleNormalSamplingMatchesItsPdf) {
    const MicrofacetRoughness cases[] = {{0.1f, 0.1f, PG_MICROFACET_GGX},
                                         {0.5f, 0.2f, PG_MICROFACET_GGX}};
    const float thetas[] = {0.3f, 1.4f, PG_MICROFACET_GGX};
    const double significance = sidakSignificance(0.01, 4);
    uint64_t seed = 77;
    for (MicrofacetRoughness r : cases) {
        for (float theta : thetas) {
            const glm::vec3 wo = directionFromAngles(theta, 1.0f);
            ChiSquareConfig config;
            config.sampleCount = 300000;
            config.thetaBins = 24;
            config.phiBins = 48;
            config.seed = ++seed;
            const ChiSquareResult result = runChiSquareTest(
                [&](float, glm::vec2 u, glm::vec3* wm) {
                    *wm = ggxSampleVisibleNormal(wo, u, r);
                    return true;
                },
                [&](glm::vec3 wm) { return double(ggxVisibleNormalPdf(wo, wm, r)); }, config);
            EXPECT_TRUE(result.failure.empty()) << result.failure;
            EXPECT_GT(result.pValue, significance) << r.alphaX << " " << r.alphaY << " theta "
                                                   << theta << " chi2 " << result.statistic;
        }
    }
}

TEST(GgxDistribution, SamplingFromBelowMirrorsTheDirection) {
    // For wo.z < 0 the sampler draws the normals visible from -wo (used by refraction from inside).
    const MicrofacetRoughness r{0.3f, 0.3f, PG_MICROFACET_GGX};
    const glm::vec3 wo = directionFromAngles(2.2f, 0.5f);
    TestRandom random(5);
    for (int i = 0; i < 1000; ++i) {
        const glm::vec2 u = random.uniform2();
        const glm::vec3 a = ggxSampleVisibleNormal(wo, u, r), b = ggxSampleVisibleNormal(-wo, u, r);
        EXPECT_NEAR(glm::length(a - b), 0.0f, 1e-6f);
        EXPECT_GE(a.z, 0.0f);
        EXPECT_NEAR(ggxVisibleNormalPdf(wo, a, r), ggxVisibleNormalPdf(-wo, a, r), 1e-3f);
    }
}

}  // namespace
}  // namespace pg::test
