// Product (Eq. 38-40), inverse (Eq. 41), the v_a v_b / v_c integral and the chi-square merge
// cost (Eq. 24-27) against direct evaluation and numerical integration.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <random>

#include "guiding/vmf_lobe.h"
#include "guiding/vmm_math.h"
#include "vmf_test_utils.h"

namespace guiding {
namespace {

using test::kPiLong;

double lobePdfDouble(const VMFLobe& lobe, glm::dvec3 direction) {
    return double(test::referenceVmfPdf(lobe.kappa,
                                        glm::dot(direction, glm::normalize(glm::dvec3(lobe.mean)))));
}

// log of Eq. 6 in long double, written out (no underflow for any kappa).
double logPdfDouble(const VMFLobe& lobe, glm::dvec3 direction) {
    const long double kappa = lobe.kappa;
    const long double cosTheta = glm::dot(direction, glm::normalize(glm::dvec3(lobe.mean)));
    if (kappa == 0.0L) return -std::log(4.0L * kPiLong);
    return double(std::log(kappa / (2.0L * kPiLong * (1.0L - std::exp(-2.0L * kappa)))) +
                  kappa * (cosTheta - 1.0L));
}

double angularScale(float kappa) {
    return std::min(kPiLong, 1.0 / std::sqrt(std::max(double(kappa), 1e-9)));
}

TEST(VmfProduct, MatchesPointwiseProductAndItsIntegral) {
    std::mt19937 rng(11);
    const glm::vec3 meanA = glm::normalize(glm::vec3(0.0f, 0.3f, 1.0f));
    for (float kappaA : test::stabilityKappas()) {
        for (float kappaB : {0.0f, 1e-4f, 1.0f, 10.0f, 1e3f, 1e6f}) {
            // Second mean: a few lobe widths away (so the product is not negligible).
            const double offset = std::min(1.0, 2.0 * angularScale(std::max(kappaA, kappaB)));
            const glm::vec3 meanB =
                glm::vec3(test::directionAroundAxis(glm::dvec3(meanA), offset, 1.1));
            const VMFLobe a{meanA, kappaA, 1.0f};
            const VMFLobe b{meanB, kappaB, 1.0f};
            const ScaledVMFLobe product = vmfProduct(a, b);
            ASSERT_TRUE(std::isfinite(product.scale) && std::isfinite(product.logScale));
            EXPECT_NEAR(glm::length(product.mean), 1.0f, 1e-6f);
            const VMFLobe productLobe{product.mean, product.kappa, 1.0f};
            // Pointwise at the product mean and around it.
            for (int probe = 0; probe < 8; ++probe) {
                const double theta = probe == 0 ? 0.0 : angularScale(product.kappa) * probe * 0.4;
                const glm::dvec3 direction =
                    test::directionAroundAxis(glm::dvec3(product.mean), theta, 0.9 * probe);
                const double direct = lobePdfDouble(a, direction) * lobePdfDouble(b, direction);
                const double viaProduct = std::exp(product.logScale) * lobePdfDouble(productLobe, direction);
                if (direct < 1e-250) continue;
                EXPECT_NEAR(viaProduct / direct, 1.0, 1e-3)
                    << kappaA << " x " << kappaB << " probe " << probe;
            }
            // s_ab is the integral of the product (Eq. 40).
            const double integral = test::polarIntegral(
                [&](glm::dvec3 d) { return lobePdfDouble(a, d) * lobePdfDouble(b, d); },
                glm::dvec3(product.mean), angularScale(product.kappa), 32);
            EXPECT_NEAR(integral / std::exp(product.logScale), 1.0, 1e-4)
                << kappaA << " x " << kappaB;
            EXPECT_NEAR(vmfProductIntegral(a, b) / float(std::exp(product.logScale)), 1.0f, 1e-6f);
        }
    }
}

TEST(VmfProduct, WeightedProductAndDegenerateCases) {
    const VMFLobe a{{0, 0, 1}, 5.0f, 0.25f};
    const VMFLobe b{glm::normalize(glm::vec3(1, 0, 1)), 3.0f, 2.0f};
    const VMFLobe weighted = vmfWeightedProduct(a, b);
    const ScaledVMFLobe product = vmfProduct(a, b);
    EXPECT_NEAR(weighted.weight, 0.5f * product.scale, 1e-6f * product.scale);
    const glm::vec3 probe = glm::normalize(glm::vec3(0.2f, 0.1f, 1.0f));
    EXPECT_NEAR(vmfEvaluate(weighted, probe), vmfEvaluate(a, probe) * vmfEvaluate(b, probe),
                1e-5f * vmfEvaluate(weighted, probe));
    // Uniform times anything: scale 1/(4 pi), lobe unchanged.
    const ScaledVMFLobe withUniform = vmfProduct(VMFLobe{{1, 0, 0}, 0.0f, 1.0f}, b);
    EXPECT_NEAR(withUniform.scale, kInvFourPi, 1e-7f);
    EXPECT_NEAR(withUniform.kappa, b.kappa, 1e-6f);
    // Exactly opposite equal lobes cancel to a uniform product (kappa 0), no NaN.
    const ScaledVMFLobe opposite = vmfProduct(VMFLobe{{0, 0, 1}, 7.0f, 1.0f}, VMFLobe{{0, 0, -1}, 7.0f, 1.0f});
    EXPECT_EQ(opposite.kappa, 0.0f);
    EXPECT_TRUE(std::isfinite(opposite.mean.x) && std::isfinite(opposite.scale));
    // Far-apart sharp lobes: the scale underflows to 0 in float but logScale stays exact.
    const ScaledVMFLobe far = vmfProduct(VMFLobe{{0, 0, 1}, 1e6f, 1.0f}, VMFLobe{{0, 0, -1}, 1e6f, 1.0f});
    EXPECT_EQ(far.scale, 0.0f);
    EXPECT_TRUE(std::isfinite(far.logScale));
    EXPECT_LT(far.logScale, -1e6);
}

TEST(VmfProduct, FloatFastPathAgreesWithTheDoubleVersion) {
    std::mt19937 rng(12);
    double worst = 0.0;
    for (float kappaA : test::stabilityKappas()) {
        for (float kappaB : {0.0f, 1e-3f, kClampedCosineKappa, 30.0f, 1e3f, 1e5f}) {
            for (int trial = 0; trial < 20; ++trial) {
                const glm::vec3 meanA = test::randomUnitVector(rng);
                const double spread = trial < 10 ? 3.0 : std::min(3.0, 3.0 / std::sqrt(std::max(1.0f, kappaA)));
                const glm::vec3 meanB = glm::normalize(
                    glm::vec3(test::directionAroundAxis(glm::dvec3(meanA), spread * test::uniformFloat(rng), 1.0 * trial)));
                const VMFLobe a{meanA, kappaA, 0.7f};
                const VMFLobe b{meanB, kappaB, 1.3f};
                const VMFLobe fast = vmfWeightedProductFloat(a, b);
                const VMFLobe reference = vmfWeightedProduct(a, b);
                ASSERT_TRUE(std::isfinite(fast.weight) && std::isfinite(fast.kappa));
                EXPECT_NEAR(fast.kappa, reference.kappa, 1e-5f * reference.kappa + 1e-6f);
                EXPECT_LT(glm::length(fast.mean - reference.mean), 1e-5f);
                if (reference.weight > 1e-30f) {
                    const double relative = std::abs(double(fast.weight) / reference.weight - 1.0);
                    worst = std::max(worst, relative);
                    // Two sharp lobes: float-rounded unit means shift the exponent by ~kappa*6e-8.
                    const double tolerance = 2e-5 + 2e-7 * std::min(kappaA, kappaB);
                    EXPECT_LT(relative, tolerance) << kappaA << " x " << kappaB;
                } else {
                    EXPECT_LE(fast.weight, 1e-29f);
                }
            }
        }
    }
    std::printf("[ metric   ] float vs double weighted product: max rel weight error %.3g\n", worst);
}

TEST(VmfInverse, MatchesReciprocalOfThePdf) {
    std::mt19937 rng(3);
    for (float kappa : test::stabilityKappas()) {
        const VMFLobe lobe{glm::normalize(glm::vec3(0.5f, -0.5f, 0.7f)), kappa, 1.0f};
        const ScaledVMFLobe inverse = vmfInverse(lobe);
        ASSERT_TRUE(std::isfinite(inverse.scale) && std::isfinite(inverse.logScale));
        EXPECT_EQ(inverse.mean, -lobe.mean);
        const VMFLobe inverseLobe{inverse.mean, inverse.kappa, 1.0f};
        for (int probe = 0; probe < 16; ++probe) {
            const glm::dvec3 direction = glm::dvec3(test::randomUnitVector(rng));
            // log(1 / v) = log S + log v(-mu), compared in log space so large kappas are testable.
            const double logReciprocal = -logPdfDouble(lobe, direction);
            const double logViaInverse = inverse.logScale + logPdfDouble(inverseLobe, direction);
            EXPECT_NEAR(logViaInverse, logReciprocal, 1e-9 * std::max(1.0, std::abs(logReciprocal)))
                << kappa;
        }
        if (kappa < 40.0f) {
            // Float scale is usable directly in this range.
            const glm::vec3 direction(0.0f, 0.0f, 1.0f);
            EXPECT_NEAR(inverse.scale * vmfPdf(inverseLobe, direction) * vmfPdf(lobe, direction), 1.0f,
                        1e-5f);
        } else {
            EXPECT_LE(inverse.scale, FLT_MAX);
        }
    }
}

TEST(VmfProduct, RatioIntegralMatchesQuadrature) {
    // integral v_a v_b / v_c with c broader than the product of a and b (finite integral).
    struct Case {
        VMFLobe a, b, c;
    };
    const glm::vec3 z(0, 0, 1);
    const glm::vec3 tilted = glm::normalize(glm::vec3(0.2f, 0.0f, 1.0f));
    const Case cases[] = {
        {{z, 2.0f, 1}, {tilted, 3.0f, 1}, {z, 1.0f, 1}},
        {{z, 0.0f, 1}, {z, 0.0f, 1}, {z, 0.0f, 1}},
        {{z, 1e-4f, 1}, {tilted, 1e-2f, 1}, {tilted, 1e-3f, 1}},
        {{z, 1e3f, 1}, {z, 1e3f, 1}, {z, 1.5e3f, 1}},
        {{z, 1e5f, 1}, {glm::normalize(glm::vec3(1e-3f, 0, 1)), 1e5f, 1},
         {glm::normalize(glm::vec3(5e-4f, 0, 1)), 1.5e5f, 1}},
    };
    for (const Case& test : cases) {
        const double logClosedForm = vmfLogProductRatioIntegral(test.a, test.b, test.c);
        // The integrand is proportional to exp(eta . w), eta = k_a mu_a + k_b mu_b - k_c mu_c.
        const glm::dvec3 eta = double(test.a.kappa) * glm::normalize(glm::dvec3(test.a.mean)) +
                               double(test.b.kappa) * glm::normalize(glm::dvec3(test.b.mean)) -
                               double(test.c.kappa) * glm::normalize(glm::dvec3(test.c.mean));
        const double etaLength = glm::length(eta);
        const glm::dvec3 axis = etaLength > 0.0 ? eta / etaLength : glm::dvec3(0, 0, 1);
        const double integral = test::polarIntegral(
            [&](glm::dvec3 d) {
                // Evaluate in log space: individual factors may over/underflow.
                const glm::dvec3 ma = glm::normalize(glm::dvec3(test.a.mean));
                const glm::dvec3 mb = glm::normalize(glm::dvec3(test.b.mean));
                const glm::dvec3 mc = glm::normalize(glm::dvec3(test.c.mean));
                const double logValue =
                    vmfLogNormalization(double(test.a.kappa)) + test.a.kappa * (glm::dot(d, ma) - 1.0) +
                    vmfLogNormalization(double(test.b.kappa)) + test.b.kappa * (glm::dot(d, mb) - 1.0) -
                    vmfLogNormalization(double(test.c.kappa)) - test.c.kappa * (glm::dot(d, mc) - 1.0);
                return std::exp(logValue - logClosedForm);
            },
            axis, angularScale(float(etaLength)), 48);
        EXPECT_NEAR(integral, 1.0, 1e-4) << test.a.kappa << " " << test.c.kappa;
    }
}

// Eq. 24 by quadrature, for comparison with the closed form.
double mergeCostByQuadrature(const VMFLobe& a, const VMFLobe& b, const VMFLobe& merged) {
    auto pdf = [](const VMFLobe& lobe, glm::dvec3 d) {
        return double(test::referenceVmfPdf(lobe.kappa, glm::dot(d, glm::normalize(glm::dvec3(lobe.mean)))));
    };
    const double scale = angularScale(std::max({a.kappa, b.kappa, merged.kappa}));
    return test::polarIntegral(
        [&](glm::dvec3 d) {
            const double difference = a.weight * pdf(a, d) + b.weight * pdf(b, d) - merged.weight * pdf(merged, d);
            return difference * difference / (merged.weight * pdf(merged, d));
        },
        glm::dvec3(merged.mean), std::max(scale, 0.05), 96);
}

TEST(VmfMergeCost, ClosedFormMatchesEq24ByQuadrature) {
    const glm::vec3 z(0, 0, 1);
    struct Pair {
        VMFLobe a, b;
    };
    const Pair pairs[] = {
        {{z, 10.0f, 0.3f}, {glm::normalize(glm::vec3(0.3f, 0, 1)), 12.0f, 0.2f}},
        {{z, 50.0f, 0.5f}, {glm::normalize(glm::vec3(0.05f, 0.05f, 1)), 40.0f, 0.5f}},
        {{z, 1.0f, 0.1f}, {glm::normalize(glm::vec3(1, 0, 0.2f)), 2.0f, 0.4f}},
        {{z, 1e-3f, 0.5f}, {glm::vec3(1, 0, 0), 1e-2f, 0.5f}},
    };
    for (const Pair& pair : pairs) {
        const VMFLobe merged = mergeLobes(pair.a, pair.b);
        const float closedForm = chiSquareMergeCost(pair.a, pair.b, merged);
        const double quadrature = mergeCostByQuadrature(pair.a, pair.b, merged);
        std::printf("[ metric   ] merge cost kappas %g,%g: closed %.6g quadrature %.6g\n",
                    pair.a.kappa, pair.b.kappa, closedForm, quadrature);
        EXPECT_NEAR(closedForm, quadrature, 1e-4 * std::max(1.0, quadrature) + 1e-6);
        EXPECT_EQ(chiSquareMergeCost(pair.a, pair.b), closedForm);
    }
    // Identical lobes merge at (numerically) zero cost, for every kappa.
    for (float kappa : test::stabilityKappas()) {
        const VMFLobe lobe{glm::normalize(glm::vec3(0.3f, 0.2f, -0.9f)), kappa, 0.5f};
        EXPECT_NEAR(chiSquareMergeCost(lobe, lobe), 0.0f, 1e-5f) << kappa;
    }
    // Far apart sharp lobes: huge but finite cost.
    const float far = chiSquareMergeCost(VMFLobe{z, 1e4f, 0.5f}, VMFLobe{-z, 1e4f, 0.5f});
    EXPECT_TRUE(std::isfinite(far));
    EXPECT_GT(far, 1.0f);
    EXPECT_EQ(chiSquareMergeCost(VMFLobe{z, 1, 0}, VMFLobe{z, 1, 0}, VMFLobe{z, 1, 0}), 0.0f);
}

}  // namespace
}  // namespace guiding
