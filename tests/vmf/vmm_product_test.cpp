// Products of a mixture with the clamped-cosine lobe and with the BSDF approximation (Eq. 4
// right, Eq. 5, Sec. 5): exact against the numerically integrated product of the mixture and
// the approximating lobes, close to the product with the true clamped cosine, normalised, and
// sampled correctly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "guiding/vmm_math.h"
#include "vmf_test_utils.h"

namespace guiding {
namespace {

constexpr uint32_t kQuadraturePoints = 1u << 18;

VMFMixture randomMixture(std::mt19937& rng, int lobeCount, float maxKappa) {
    std::vector<VMFLobe> lobes;
    for (int i = 0; i < lobeCount; ++i) {
        lobes.push_back(VMFLobe{test::randomUnitVector(rng), maxKappa * test::uniformFloat(rng),
                                0.05f + test::uniformFloat(rng)});
    }
    VMFMixture mixture;
    EXPECT_TRUE(makeMixture(lobes, mixture));
    normalizeWeights(mixture);
    return mixture;
}

// max over random directions of |approx/exact - 1| where exact = f / integral(f).
double worstRelativeDeviation(const VMFMixture& product, const std::function<double(glm::vec3)>& f,
                              std::mt19937& rng) {
    const double normalization = test::fibonacciIntegral(f, kQuadraturePoints);
    double worst = 0.0;
    for (int probe = 0; probe < 200; ++probe) {
        const glm::vec3 direction = test::randomUnitVector(rng);
        const double exact = f(direction) / normalization;
        if (exact < 1e-3) continue;  // relative error is meaningless where the density vanishes
        worst = std::max(worst, std::abs(double(mixturePdf(product, direction)) / exact - 1.0));
    }
    return worst;
}

// L1 distance between the normalised product mixture and the normalised target f.
double l1Distance(const VMFMixture& product, const std::function<double(glm::vec3)>& f) {
    const double normalization = test::fibonacciIntegral(f, kQuadraturePoints);
    return test::fibonacciIntegral(
        [&](glm::vec3 d) { return std::abs(double(mixturePdf(product, d)) - f(d) / normalization); },
        kQuadraturePoints);
}

TEST(VmmProduct, CosineProductIsTheExactProductWithTheCosineLobe) {
    std::mt19937 rng(31);
    const glm::vec3 normal = glm::normalize(glm::vec3(0.3f, 0.4f, 0.87f));
    const VMFLobe cosineLobe{normal, kClampedCosineKappa, 1.0f};
    for (int trial = 0; trial < 4; ++trial) {
        const VMFMixture mixture = randomMixture(rng, 1 + 5 * trial, 30.0f);
        const VMFMixture product = productWithCosine(mixture, normal);
        EXPECT_EQ(product.lobeCount, mixture.lobeCount);
        const auto exactProduct = [&](glm::vec3 d) {
            return double(mixturePdfScalar(mixture, d)) * double(vmfPdf(cosineLobe, d));
        };
        const double deviation = worstRelativeDeviation(product, exactProduct, rng);
        EXPECT_LT(deviation, 1e-4) << trial;
        const double integral = test::fibonacciIntegral(
            [&](glm::vec3 d) { return double(mixturePdf(product, d)); }, kQuadraturePoints);
        EXPECT_NEAR(integral, 1.0, 1e-4);
        // Against the true clamped cosine (the quantity guiding wants): the one-lobe
        // approximation leaves a bounded L1 error.
        const double l1 = l1Distance(product, [&](glm::vec3 d) {
            return double(mixturePdfScalar(mixture, d)) * std::max(0.0f, glm::dot(d, normal));
        });
        std::printf("[ metric   ] cosine product, %d lobes: max rel dev to vMF product %.2e, "
                    "L1 to true cosine product %.3f\n",
                    mixture.lobeCount, deviation, l1);
        // The one-lobe cosine puts mass below the horizon (documented in vmm_math.h); for
        // mixtures with much mass near the horizon the L1 distance reaches ~0.7 (of at most 2).
        EXPECT_LT(l1, 1.0);
    }
}

TEST(VmmProduct, ClampedCosineLobeApproximation) {
    // The documented lobe: integral of A v(w | n, kappa) equals the integral pi of max(0, cos),
    // and kappa = 2.18853 is (close to) the least-squares optimum of A exp(k(cos-1)) C(k).
    auto squaredError = [](double kappa) {
        return test::polarIntegral(
            [&](glm::dvec3 d) {
                const double difference = kClampedCosineAmplitude *
                                              double(test::referenceVmfPdf(kappa, d.z)) -
                                          std::max(0.0, d.z);
                return difference * difference;
            },
            glm::dvec3(0, 0, 1), test::kPiLong, 8);
    };
    const double atFitted = squaredError(kClampedCosineKappa);
    EXPECT_LT(atFitted, squaredError(kClampedCosineKappa * 0.8));
    EXPECT_LT(atFitted, squaredError(kClampedCosineKappa * 1.25));
    std::printf("[ metric   ] clamped-cosine lobe: L2^2 error %.4f (kappa %.5f)\n", atFitted,
                kClampedCosineKappa);
}

TEST(VmmProduct, CosineProductSamplingPassesChiSquare) {
    std::mt19937 rng(77);
    const VMFMixture mixture = randomMixture(rng, 6, 40.0f);
    const glm::vec3 normal(0.0f, 0.0f, 1.0f);
    const VMFMixture product = productWithCosine(mixture, normal);
    const test::ChiSquareResult result = test::chiSquareTest(
        [&](std::mt19937& r) {
            return sampleMixture(product, glm::vec3{test::uniformFloat(r), test::uniformFloat(r),
                                                    test::uniformFloat(r)});
        },
        [&](glm::dvec3 d) { return double(mixturePdfScalar(product, glm::vec3(d))); },
        glm::dvec3(0, 0, 1), test::kPiLong, 40, 24, 400000, 1234);
    std::printf("[ metric   ] cosine product sampling chi2=%.1f dof=%d p=%.3g\n", result.statistic,
                result.degreesOfFreedom, result.pValue);
    EXPECT_NEAR(result.expectedTotal, 1.0, 1e-3);
    EXPECT_GT(result.pValue, 1e-3);
}

TEST(VmmProduct, BsdfProductIsExactWhenTheLobesFit) {
    std::mt19937 rng(5);
    const glm::vec3 normal = glm::normalize(glm::vec3(-0.2f, 0.1f, 1.0f));
    BsdfApproximation bsdf;
    bsdf.normal = normal;
    bsdf.diffuseWeight = 0.4f;
    bsdf.glossy = VMFLobe{glm::normalize(glm::vec3(0.5f, 0.0f, 0.8f)), 60.0f, 0.6f};
    const VMFMixture mixture = randomMixture(rng, 12, 25.0f);
    const VMFMixture product = productWithBsdfApproximation(mixture, bsdf);
    EXPECT_EQ(product.lobeCount, 24);
    const auto exactProduct = [&](glm::vec3 d) {
        const double approximation = bsdf.diffuseWeight * vmfPdf(VMFLobe{normal, kClampedCosineKappa, 1.0f}, d) +
                                     bsdf.glossy.weight * vmfPdf(bsdf.glossy, d);
        return double(mixturePdfScalar(mixture, d)) * approximation;
    };
    const double deviation = worstRelativeDeviation(product, exactProduct, rng);
    std::printf("[ metric   ] BSDF product max rel dev to exact product %.2e\n", deviation);
    EXPECT_LT(deviation, 1e-4);
    EXPECT_NEAR(test::fibonacciIntegral([&](glm::vec3 d) { return double(mixturePdf(product, d)); },
                                        kQuadraturePoints),
                1.0, 1e-4);
    // Diffuse only equals the cosine product.
    BsdfApproximation diffuseOnly = bsdf;
    diffuseOnly.glossy.weight = 0.0f;
    const VMFMixture diffuseProduct = productWithBsdfApproximation(mixture, diffuseOnly);
    const VMFMixture cosineProduct = productWithCosine(mixture, normal);
    ASSERT_EQ(diffuseProduct.lobeCount, cosineProduct.lobeCount);
    for (int lane = 0; lane < kMaxLobes; ++lane) {
        EXPECT_NEAR(diffuseProduct.weight[lane], cosineProduct.weight[lane], 1e-6f);
    }
}

TEST(VmmProduct, BsdfProductBeyond32LobesMergesTheLightestAndKeepsTheFirstMoment) {
    std::mt19937 rng(6);
    const VMFMixture mixture = randomMixture(rng, kMaxLobes, 20.0f);
    BsdfApproximation bsdf;
    bsdf.normal = glm::vec3(0, 0, 1);
    bsdf.diffuseWeight = 0.7f;
    bsdf.glossy = VMFLobe{glm::normalize(glm::vec3(0.3f, 0.3f, 0.9f)), 30.0f, 0.3f};
    const VMFMixture product = productWithBsdfApproximation(mixture, bsdf);
    EXPECT_EQ(product.lobeCount, kMaxLobes);
    // Reference: all 64 product lobes, normalised.
    std::vector<VMFLobe> all;
    double total = 0.0;
    for (int lane = 0; lane < mixture.lobeCount; ++lane) {
        all.push_back(vmfWeightedProduct(getLobe(mixture, lane),
                                         VMFLobe{bsdf.normal, kClampedCosineKappa, bsdf.diffuseWeight}));
        all.push_back(vmfWeightedProduct(getLobe(mixture, lane), bsdf.glossy));
        total += all[all.size() - 1].weight + all[all.size() - 2].weight;
    }
    glm::dvec3 expectedMoment(0.0), actualMoment(0.0);
    for (const VMFLobe& lobe : all) {
        expectedMoment += lobe.weight / total * kappaToMeanCosine(double(lobe.kappa)) * glm::dvec3(lobe.mean);
    }
    for (int lane = 0; lane < product.lobeCount; ++lane) {
        const VMFLobe lobe = getLobe(product, lane);
        actualMoment += double(lobe.weight) * kappaToMeanCosine(double(lobe.kappa)) * glm::dvec3(lobe.mean);
    }
    EXPECT_LT(glm::length(actualMoment - expectedMoment), 1e-5);
    EXPECT_NEAR(test::fibonacciIntegral([&](glm::vec3 d) { return double(mixturePdf(product, d)); },
                                        kQuadraturePoints),
                1.0, 1e-4);
    const double l1 = l1Distance(product, [&](glm::vec3 d) {
        double sum = 0.0;
        for (const VMFLobe& lobe : all) sum += vmfEvaluate(lobe, d);
        return sum;
    });
    std::printf("[ metric   ] 64 -> 32 lobe BSDF product: L1 to exact product %.4f\n", l1);
    EXPECT_LT(l1, 0.2);
}

TEST(VmmProduct, UnderflowAndEmptyApproximationFallBackToValidMixtures) {
    VMFMixture mixture;
    const VMFLobe sharp{{0, 0, -1}, 1e6f, 1.0f};
    ASSERT_TRUE(makeMixture(std::span<const VMFLobe>(&sharp, 1), mixture));
    BsdfApproximation bsdf;
    bsdf.diffuseWeight = 0.0f;
    bsdf.glossy = VMFLobe{{0, 0, 1}, 1e6f, 1.0f};  // opposite sharp lobe: product underflows
    const VMFMixture product = productWithBsdfApproximation(mixture, bsdf);
    ASSERT_EQ(product.lobeCount, 1);
    EXPECT_EQ(getLobe(product, 0).mean, bsdf.glossy.mean);
    EXPECT_FLOAT_EQ(product.weight[0], 1.0f);

    BsdfApproximation nothing;
    nothing.diffuseWeight = 0.0f;
    const VMFMixture unchanged = productWithBsdfApproximation(mixture, nothing);
    EXPECT_EQ(unchanged.lobeCount, 1);
    EXPECT_EQ(unchanged.kappa[0], 1e6f);

    // A sharp lobe below the horizon still gives a finite, normalised cosine product.
    const VMFMixture cosine = productWithCosine(mixture, glm::vec3(0, 0, 1));
    EXPECT_EQ(cosine.lobeCount, 1);
    EXPECT_FLOAT_EQ(cosine.weight[0], 1.0f);
    EXPECT_TRUE(std::isfinite(cosine.kappa[0]));
    // Empty input mixture: the cosine lobe itself.
    const VMFMixture fromEmpty = productWithCosine(VMFMixture(), glm::vec3(0, 1, 0));
    EXPECT_EQ(fromEmpty.lobeCount, 1);
    EXPECT_EQ(fromEmpty.kappa[0], kClampedCosineKappa);
}

}  // namespace
}  // namespace guiding
