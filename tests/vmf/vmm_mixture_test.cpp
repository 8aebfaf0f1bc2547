// Whole-mixture evaluation (Eq. 7), lobe selection, sampling and weight handling.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "guiding/vmm_math.h"
#include "vmf_test_utils.h"

namespace guiding {
namespace {

VMFMixture threeLobeMixture() {
    const std::vector<VMFLobe> lobes = {
        {glm::normalize(glm::vec3(0, 0, 1)), 20.0f, 0.5f},
        {glm::normalize(glm::vec3(1, 0.2f, 0.1f)), 3.0f, 0.3f},
        {glm::normalize(glm::vec3(-0.3f, -1, -0.5f)), 200.0f, 0.2f},
    };
    VMFMixture mixture;
    EXPECT_TRUE(makeMixture(lobes, mixture));
    return mixture;
}

TEST(VmmMixture, LobeAccessAndPadding) {
    VMFMixture mixture;
    EXPECT_EQ(mixture.lobeCount, 0);
    for (int lane = 0; lane < kMaxLobes; ++lane) {
        EXPECT_EQ(mixture.weight[lane], 0.0f);
        EXPECT_EQ(mixture.meanZ[lane], 1.0f);
        EXPECT_TRUE(std::isinf(mixture.distance[lane]));
    }
    const VMFLobe lobe{glm::normalize(glm::vec3(1, 1, 0)), 4.0f, 0.7f};
    setLobe(mixture, 3, lobe, 2.5f);
    const VMFLobe back = getLobe(mixture, 3);
    EXPECT_EQ(back.mean, lobe.mean);
    EXPECT_EQ(back.kappa, lobe.kappa);
    EXPECT_EQ(back.weight, lobe.weight);
    EXPECT_EQ(mixture.distance[3], 2.5f);
    mixture.lobeCount = 2;
    resetPadding(mixture);
    EXPECT_EQ(mixture.weight[3], 0.0f);
    EXPECT_TRUE(std::isinf(mixture.distance[3]));

    std::vector<VMFLobe> tooMany(kMaxLobes + 1);
    EXPECT_FALSE(makeMixture(tooMany, mixture));
    EXPECT_EQ(mixture.lobeCount, 0);
    const float distances[] = {1.0f, 2.0f};
    const VMFLobe two[] = {lobe, lobe};
    EXPECT_TRUE(makeMixture(two, mixture, distances));
    EXPECT_EQ(mixture.distance[1], 2.0f);
}

TEST(VmmMixture, NormalizeWeightsHandlesBadWeights) {
    VMFMixture mixture = threeLobeMixture();
    mixture.weight[0] = 3.0f;
    mixture.weight[1] = -1.0f;
    mixture.weight[2] = std::numeric_limits<float>::quiet_NaN();
    EXPECT_TRUE(normalizeWeights(mixture));
    EXPECT_EQ(mixture.weight[0], 1.0f);
    EXPECT_EQ(mixture.weight[1], 0.0f);
    EXPECT_EQ(mixture.weight[2], 0.0f);

    mixture.weight[0] = mixture.weight[1] = mixture.weight[2] = 0.0f;
    EXPECT_FALSE(normalizeWeights(mixture));
    EXPECT_FLOAT_EQ(mixture.weight[1], 1.0f / 3.0f);

    mixture.weight[0] = FLT_MAX;
    mixture.weight[1] = FLT_MAX;
    mixture.weight[2] = 1e-30f;
    EXPECT_TRUE(normalizeWeights(mixture));
    EXPECT_FLOAT_EQ(mixture.weight[0], 0.5f);
    EXPECT_FLOAT_EQ(mixture.weight[1], 0.5f);

    VMFMixture empty;
    EXPECT_FALSE(normalizeWeights(empty));
}

TEST(VmmMixture, PdfIsTheWeightedSumAndIntegratesToOne) {
    const VMFMixture mixture = threeLobeMixture();
    std::mt19937 rng(8);
    for (int probe = 0; probe < 100; ++probe) {
        const glm::vec3 direction = test::randomUnitVector(rng);
        float expected = 0.0f;
        for (int lane = 0; lane < mixture.lobeCount; ++lane) {
            expected += vmfEvaluate(getLobe(mixture, lane), direction);
        }
        EXPECT_NEAR(mixturePdfScalar(mixture, direction), expected, 1e-6f * expected);
        float perLobe[kMaxLobes];
        EXPECT_NEAR(mixtureLobePdfsScalar(mixture, direction, perLobe), expected, 1e-6f * expected);
        EXPECT_EQ(perLobe[5], 0.0f);
    }
    const double integral = test::fibonacciIntegral(
        [&](glm::vec3 d) { return double(mixturePdf(mixture, d)); }, 1u << 20);
    std::printf("[ metric   ] 3-lobe mixture Fibonacci integral |1 - I| = %.2e\n",
                std::abs(1.0 - integral));
    EXPECT_NEAR(integral, 1.0, 1e-4);
    // Empty mixture: uniform, consistent with its sampler.
    EXPECT_EQ(mixturePdf(VMFMixture(), glm::vec3(0, 1, 0)), kInvFourPi);
    EXPECT_EQ(mixturePdfScalar(VMFMixture(), glm::vec3(0, 1, 0)), kInvFourPi);
}

TEST(VmmMixture, SelectLobeFollowsTheWeightCdf) {
    VMFMixture mixture = threeLobeMixture();
    mixture.weight[1] = 0.0f;  // never chosen
    normalizeWeights(mixture);
    std::vector<int> counts(3, 0);
    const int draws = 100000;
    for (int i = 0; i < draws; ++i) counts[selectLobe(mixture, (i + 0.5f) / draws)]++;
    EXPECT_EQ(counts[1], 0);
    EXPECT_NEAR(counts[0] / double(draws), mixture.weight[0], 1e-4);
    EXPECT_NEAR(counts[2] / double(draws), mixture.weight[2], 1e-4);
    EXPECT_EQ(selectLobe(mixture, 1.0f), 2);
    EXPECT_EQ(selectLobe(mixture, 0.0f), 0);
    EXPECT_EQ(selectLobe(VMFMixture(), 0.5f), 0);
}

TEST(VmmMixture, SamplingPassesChiSquare) {
    const VMFMixture mixture = threeLobeMixture();
    const test::ChiSquareResult result = test::chiSquareTest(
        [&](std::mt19937& rng) {
            const glm::vec3 u(test::uniformFloat(rng), test::uniformFloat(rng), test::uniformFloat(rng));
            return sampleMixture(mixture, u);
        },
        [&](glm::dvec3 d) { return double(mixturePdfScalar(mixture, glm::vec3(d))); },
        glm::dvec3(0, 0, 1), test::kPiLong, 48, 24, 400000, 99);
    std::printf("[ metric   ] mixture sampling chi2=%.1f dof=%d p=%.3g\n", result.statistic,
                result.degreesOfFreedom, result.pValue);
    EXPECT_NEAR(result.expectedTotal, 1.0, 1e-3);
    EXPECT_GT(result.pValue, 1e-3);
    // Empty mixture samples the uniform sphere.
    const glm::vec3 direction = sampleMixture(VMFMixture(), glm::vec3(0.3f, 0.6f, 0.1f));
    EXPECT_NEAR(glm::length(direction), 1.0f, 1e-6f);
}

}  // namespace
}  // namespace guiding
