// Beckmann distribution identities checked by numerical integration and against the closed form
// of Lambda in double precision, its visible-normal sampler by a chi-square test, the grazing
// and extreme-roughness behaviour, and the dispatch of microfacet.h.
#include "shaders/shared/bsdf/microfacet_beckmann.h"

#include <gtest/gtest.h>

#include <cmath>

#include "bsdf_test_support.h"
#include "chi_square.h"
#include "host/bsdf/microfacet.h"

namespace pg::test {
namespace {

MicrofacetRoughness beckmannRoughness(float alphaX, float alphaY) {
    return makeRoughness(alphaX, alphaY, MicrofacetDistribution::Beckmann);
}

const MicrofacetRoughness kRoughnesses[] = {
    beckmannRoughness(0.05f, 0.05f), beckmannRoughness(0.3f, 0.3f), beckmannRoughness(0.1f, 0.5f),
    beckmannRoughness(1.0f, 1.0f)};

// Lambda of Walter et al. 2007 (Eq. 27 before their rational fit), in double.
double exactLambda(double theta, double alpha) {
    const double a = 1.0 / (alpha * std::tan(theta));
    return 0.5 * (std::erf(a) - 1.0) + std::exp(-a * a) / (2.0 * a * std::sqrt(M_PI));
}

TEST(BeckmannDistribution, ProjectedAreaIntegratesToOne) {
    // integral D(wm) cos(theta_m) dwm = 1 (Walter et al. 2007, Eq. 4).
    for (MicrofacetRoughness r : kRoughnesses) {
        const double integral = integrateOverSphere(
            [&](glm::vec3 wm) {
                return double(microfacetDistribution(wm, r) * std::max(wm.z, 0.0f));
            },
            24, 8, 1e-9);
        EXPECT_NEAR(integral, 1.0, 2e-3) << r.alphaX << " " << r.alphaY;
    }
}

TEST(BeckmannDistribution, VisibleNormalsIntegrateToOne) {
    // integral G1(wo) max(0, wo.wm) D(wm) / cos(theta_o) dwm = 1 (Heitz 2014, Eq. 7): the masking
    // length and the distribution agree, also at grazing incidence.
    for (MicrofacetRoughness r : kRoughnesses) {
        for (float theta : {0.0f, 0.6f, 1.2f, 1.5f, 1.5707963f}) {
            const glm::vec3 wo = directionFromAngles(theta, 0.7f);
            const double integral = integrateOverSphere(
                [&](glm::vec3 wm) { return double(microfacetVisibleNormalPdf(wo, wm, r)); }, 24, 8,
                1e-7);
            EXPECT_NEAR(integral, 1.0, 3e-3) << r.alphaX << " " << r.alphaY << " theta " << theta;
        }
    }
}

TEST(BeckmannDistribution, LambdaMatchesTheClosedFormInDouble) {
    for (float alpha : {0.02f, 0.4f, 1.5f}) {
        for (float theta : {0.05f, 0.4f, 0.9f, 1.3f, 1.55f}) {
            const double expected = exactLambda(theta, alpha);
            const glm::vec3 w = directionFromAngles(theta, 2.0f);
            const float lambda = microfacetLambda(w, beckmannRoughness(alpha, alpha));
            EXPECT_NEAR(lambda, expected, 2e-6 + 2e-5 * expected) << alpha << " " << theta;
            EXPECT_NEAR(microfacetMasking(w, beckmannRoughness(alpha, alpha)),
                        1.0 / (1.0 + expected), 2e-6)
                << alpha << " " << theta;
        }
    }
    // Anisotropic: the projected roughness sqrt(cos^2 phi ax^2 + sin^2 phi ay^2).
    const float phi = 0.6f, theta = 1.1f;
    const double projected =
        std::sqrt(std::pow(std::cos(phi) * 0.1, 2) + std::pow(std::sin(phi) * 0.7, 2));
    EXPECT_NEAR(microfacetLambda(directionFromAngles(theta, phi), beckmannRoughness(0.1f, 0.7f)),
                exactLambda(theta, projected), 1e-5);
}

TEST(BeckmannDistribution, MaskingShadowingIsBoundedSymmetricAndFiniteAtGrazing) {
    const MicrofacetRoughness r = beckmannRoughness(0.2f, 0.6f);
    const glm::vec3 a = directionFromAngles(1.1f, 0.3f), b = directionFromAngles(0.4f, 2.5f);
    const glm::vec3 wm = glm::normalize(a + b);
    // Mitsuba's separable G = G1'(a) G1'(b) with its rational G1' (pinned in
    // microfacet_masking_test.cpp), within the fit's 0.35 % of the exact G1 product.
    const float g = microfacetMaskingShadowing(a, b, wm, r);
    EXPECT_FLOAT_EQ(g, microfacetMaskingShadowing(b, a, wm, r));
    EXPECT_FLOAT_EQ(g, microfacetSmithG1(a, wm, r) * microfacetSmithG1(b, wm, r));
    const float exactProduct = microfacetMasking(a, r) * microfacetMasking(b, r);
    EXPECT_NEAR(g, exactProduct, 7e-3f * exactProduct);
    EXPECT_NEAR(exactProduct,
                1.0f / ((1.0f + microfacetLambda(a, r)) * (1.0f + microfacetLambda(b, r))), 1e-6f);
    const glm::vec3 grazing(1.0f, 0.0f, 0.0f);
    EXPECT_EQ(microfacetMasking(grazing, r), 0.0f);
    EXPECT_EQ(microfacetMaskingShadowing(grazing, b, glm::normalize(grazing + b), r), 0.0f);
    EXPECT_EQ(microfacetLambda(grazing, r), 1e30f);
    const float grazingPdf =
        microfacetVisibleNormalPdf(grazing, glm::normalize(glm::vec3(1, 0, 1)), r);
    EXPECT_TRUE(std::isfinite(grazingPdf) && grazingPdf > 0.0f) << grazingPdf;
    // Normal incidence: no masking at all.
    EXPECT_EQ(microfacetLambda(glm::vec3(0, 0, 1), r), 0.0f);
    EXPECT_EQ(microfacetMasking(glm::vec3(0, 0, 1), r), 1.0f);
    for (MicrofacetRoughness extreme :
         {beckmannRoughness(1e-4f, 1e-4f), beckmannRoughness(1e4f, 1e4f),
          beckmannRoughness(1e-4f, 1e4f)}) {
        for (glm::vec3 w : {glm::vec3(0, 0, 1), grazing, directionFromAngles(1.5707f, 0.2f),
                            directionFromAngles(0.3f, 1.0f)}) {
            EXPECT_TRUE(std::isfinite(microfacetDistribution(w, extreme)));
            EXPECT_TRUE(std::isfinite(microfacetLambda(w, extreme)));
            const float g1 = microfacetMasking(w, extreme);
            EXPECT_TRUE(g1 >= 0.0f && g1 <= 1.0f) << g1;
            const float rational = microfacetSmithG1(w, glm::vec3(0, 0, 1), extreme);
            EXPECT_TRUE(rational >= 0.0f && rational <= 1.0f + 7e-5f) << rational;
            const glm::vec3 wm = microfacetSampleVisibleNormal(w, glm::vec2(0.3f, 0.8f), extreme);
            EXPECT_NEAR(glm::length(wm), 1.0f, 1e-5f);
            EXPECT_GE(wm.z, 0.0f);
            EXPECT_TRUE(std::isfinite(microfacetVisibleNormalPdf(w, wm, extreme)));
        }
    }
}

TEST(BeckmannDistribution, VisibleNormalSamplingMatchesItsPdf) {
    const MicrofacetRoughness cases[] = {beckmannRoughness(0.1f, 0.1f),
                                         beckmannRoughness(0.5f, 0.2f),
                                         beckmannRoughness(1.2f, 1.2f)};
    const float thetas[] = {0.0f, 0.7f, 1.45f};
    const double significance = sidakSignificance(0.01, 9);
    uint64_t seed = 91;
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
                    *wm = microfacetSampleVisibleNormal(wo, u, r);
                    return true;
                },
                [&](glm::vec3 wm) { return double(microfacetVisibleNormalPdf(wo, wm, r)); },
                config);
            EXPECT_TRUE(result.failure.empty()) << result.failure;
            EXPECT_GT(result.pValue, significance) << r.alphaX << " " << r.alphaY << " theta "
                                                   << theta << " chi2 " << result.statistic;
        }
    }
}

TEST(BeckmannDistribution, SamplingFromBelowMirrorsTheDirection) {
    const MicrofacetRoughness r = beckmannRoughness(0.3f, 0.3f);
    const glm::vec3 wo = directionFromAngles(2.2f, 0.5f);
    TestRandom random(5);
    for (int i = 0; i < 1000; ++i) {
        const glm::vec2 u = random.uniform2();
        const glm::vec3 a = microfacetSampleVisibleNormal(wo, u, r);
        const glm::vec3 b = microfacetSampleVisibleNormal(-wo, u, r);
        EXPECT_NEAR(glm::length(a - b), 0.0f, 1e-6f);
        EXPECT_GE(a.z, 0.0f);
        EXPECT_NEAR(microfacetVisibleNormalPdf(wo, a, r), microfacetVisibleNormalPdf(-wo, a, r),
                    1e-3f);
    }
}

TEST(MicrofacetDispatch, GgxIsTheGgxCodeAndBeckmannDiffers) {
    // The GGX branch of the dispatch is the GGX code itself (same bits); a Beckmann roughness
    // gives the Beckmann functions.
    const MicrofacetRoughness ggx{0.3f, 0.2f, PG_MICROFACET_GGX};
    const MicrofacetRoughness beck = beckmannRoughness(0.3f, 0.2f);
    const glm::vec3 wo = directionFromAngles(0.9f, 0.4f), wi = directionFromAngles(0.5f, 3.0f);
    const glm::vec3 wm = glm::normalize(wo + wi);
    EXPECT_EQ(microfacetDistribution(wm, ggx), pg_shared::pgGgxDistribution(wm, ggx));
    EXPECT_EQ(microfacetMaskingShadowing(wo, wi, wm, ggx),
              pg_shared::pgGgxMaskingShadowing(wo, wi, wm, ggx));
    EXPECT_EQ(microfacetMaskingShadowing(wo, wi, wm, beck),
              pg_shared::pgBeckmannMaskingShadowing(wo, wi, wm, beck));
    EXPECT_NE(microfacetMaskingShadowing(wo, wi, wm, beck),
              microfacetMaskingShadowing(wo, wi, wm, ggx));
    EXPECT_EQ(microfacetVisibleNormalPdf(wo, wm, ggx),
              pg_shared::pgGgxVisibleNormalPdf(wo, wm, ggx));
    const glm::vec3 sampled = microfacetSampleVisibleNormal(wo, glm::vec2(0.2f, 0.7f), ggx);
    EXPECT_EQ(sampled, pg_shared::pgGgxSampleVisibleNormal(wo, glm::vec2(0.2f, 0.7f), ggx));
    EXPECT_EQ(microfacetDistribution(wm, beck), pg_shared::pgBeckmannDistribution(wm, beck));
    EXPECT_NE(microfacetDistribution(wm, beck), microfacetDistribution(wm, ggx));
    // The fused terms reproduce the separate calls bit for bit, for both distributions.
    for (MicrofacetRoughness r : {ggx, beck}) {
        const pg_shared::MicrofacetTerms terms = pg_shared::pgMicrofacetTerms(wo, wi, wm, r);
        EXPECT_EQ(terms.distribution, microfacetDistribution(wm, r));
        EXPECT_EQ(terms.maskingShadowing, microfacetMaskingShadowing(wo, wi, wm, r));
        EXPECT_EQ(pg_shared::pgMicrofacetVisibleNormalPdfFromTerms(wo, wm, terms, r),
                  microfacetVisibleNormalPdf(wo, wm, r));
    }
}

TEST(BeckmannDistribution, NarrowerTailsThanGgxAtTheSameAlpha) {
    // The reason scenes must render with the distribution they name: at the same alpha the
    // two share the peak value 1 / (pi alpha^2), Beckmann's lobe is fuller around it and its
    // tails are far lower than GGX's.
    const MicrofacetRoughness ggx{0.2f, 0.2f, PG_MICROFACET_GGX};
    const MicrofacetRoughness beck = beckmannRoughness(0.2f, 0.2f);
    const glm::vec3 up(0.0f, 0.0f, 1.0f);
    EXPECT_FLOAT_EQ(microfacetDistribution(up, beck), microfacetDistribution(up, ggx));
    const glm::vec3 nearPeak = directionFromAngles(0.1f, 0.0f);
    EXPECT_GT(microfacetDistribution(nearPeak, beck), microfacetDistribution(nearPeak, ggx));
    const glm::vec3 tail = directionFromAngles(0.8f, 0.0f);
    EXPECT_LT(microfacetDistribution(tail, beck), 0.05f * microfacetDistribution(tail, ggx));
}

}  // namespace
}  // namespace pg::test
