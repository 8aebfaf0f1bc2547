// Weighted EM with MAP priors (Sec. 4.1 Eq. 12-18, Sec. 5 Eq. 37).
#include <gtest/gtest.h>

#include "fit_test_support.h"
#include "guiding/fit_estep.h"
#include "guiding/weighted_em.h"

namespace fit_test {
namespace {

// Statistics of one lobe holding `weight` samples with mean cosine `rbar` along +z.
SufficientStatistics oneLobeStatistics(double weight, double rbar) {
    SufficientStatistics statistics;
    clearStatistics(statistics, 1);
    statistics.weightSum[0] = weight;
    statistics.directionSumZ[0] = weight * rbar;
    return statistics;
}

TEST(WeightedEmMStep, MapMeanCosinePriorFollowsEquation37) {
    FitConfig config;
    VMFMixture mixture = mixtureOf({VMFLobe{{1.0f, 0.0f, 0.0f}, 1.0f, 1.0f}});
    const double rbar = 0.9, samples = 2.0;
    maximizationStep(oneLobeStatistics(samples, rbar), samples, config, mixture);
    // K = 1: pi' = (1 + 0.01) / (1 + 0.01) = 1; rbar' = (rbar N + 0 * 0.2) / (N + 0.2).
    const double rbarMap = rbar * samples / (samples + 0.2);
    EXPECT_FLOAT_EQ(mixture.weight[0], 1.0f);
    EXPECT_NEAR(mixture.kappa[0], meanCosineToKappa(rbarMap), 1e-3 * meanCosineToKappa(rbarMap));
    EXPECT_NEAR(mixture.meanZ[0], 1.0f, 1e-6f);  // Eq. 15: mu = r / |r|
}

TEST(WeightedEmMStep, WeightPriorKeepsEmptyLobesAtPiPriorOverOnePlusKPiPrior) {
    FitConfig config;
    VMFMixture mixture = mixtureOf({VMFLobe{{0, 0, 1}, 5.0f, 0.5f}, VMFLobe{{1, 0, 0}, 5.0f, 0.5f},
                                    VMFLobe{{0, 1, 0}, 5.0f, 0.5f}});
    SufficientStatistics statistics;
    clearStatistics(statistics, 3);
    statistics.weightSum[0] = 100.0;
    statistics.directionSumZ[0] = 95.0;
    maximizationStep(statistics, 100.0, config, mixture);
    const double expectedEmpty = 0.01 / (1.0 + 3 * 0.01);
    EXPECT_NEAR(mixture.weight[1], expectedEmpty, 1e-6);
    EXPECT_NEAR(mixture.weight[2], expectedEmpty, 1e-6);
    EXPECT_NEAR(mixture.weight[0], (1.0 + 0.01) / (1.0 + 3 * 0.01), 1e-6);
    // Empty lobes: rbar' = rbar_prior = 0 -> uniform, mean kept.
    EXPECT_EQ(mixture.kappa[1], 0.0f);
    EXPECT_FLOAT_EQ(mixture.meanX[1], 1.0f);
}

TEST(WeightedEmMStep, HarmonicMeanDistanceOfEquation34) {
    FitConfig config;
    VMFMixture mixture = mixtureOf({VMFLobe{{0, 0, 1}, 5.0f, 1.0f}});
    SufficientStatistics statistics = oneLobeStatistics(10.0, 0.9);
    // Two samples with distance weights 1 and 3 at distances 2 and 4.
    statistics.distanceWeightSum[0] = 1.0 + 3.0;
    statistics.inverseDistanceSum[0] = 1.0 / 2.0 + 3.0 / 4.0;
    maximizationStep(statistics, 10.0, config, mixture);
    EXPECT_NEAR(mixture.distance[0], 4.0 / 1.25, 1e-5);
    config.parallax = false;
    maximizationStep(statistics, 10.0, config, mixture);
    EXPECT_TRUE(std::isinf(mixture.distance[0]));
}

TEST(WeightedEmMStep, ConvergenceTestIsRelative) {
    FitConfig config;  // threshold 0.005
    EXPECT_TRUE(logLikelihoodConverged(10.0, 10.04, config));
    EXPECT_FALSE(logLikelihoodConverged(10.0, 10.06, config));
    EXPECT_TRUE(logLikelihoodConverged(0.0, 0.004, config));  // guard scale 1 near 0
    EXPECT_FALSE(logLikelihoodConverged(0.0, 0.006, config));
}

// EM (with split and merge) recovers a known 3-lobe mixture from samples drawn with another
// pdf; the fitted lobes match in direction (degrees), weight and concentration.
TEST(WeightedEm, RecoversKnownMixtureFromWeightedSamples) {
    const std::vector<VMFLobe> truth{
        VMFLobe{directionFromDegrees(20, 30), 80.0f, 0.5f},
        VMFLobe{directionFromDegrees(100, 160), 150.0f, 0.3f},
        VMFLobe{directionFromDegrees(130, 290), 40.0f, 0.2f},
    };
    const VMFMixture target = mixtureOf(truth);
    const auto samples = drawWeightedSamples(target, blurredProposal(target), 20000, 11);
    RegionFitState state;
    initializeRegion(state, FitConfig{}, glm::vec3(0.0f));
    const FitReport report = fitRegionBatch(state, samples, unitBox(), FitConfig{}, 5);
    ASSERT_TRUE(report.updated);
    EXPECT_GE(report.emIterations, 2);
    EXPECT_TRUE(mixtureIsNormalizedAndFinite(state.mixture));
    EXPECT_EQ(significantLobeCount(state.mixture, 0.05f), 3);
    for (const VMFLobe& lobe : truth) {
        const int k = nearestLobe(state.mixture, lobe.mean, 0.05f);
        ASSERT_GE(k, 0);
        const VMFLobe fitted = getLobe(state.mixture, k);
        EXPECT_LT(angleDegrees(fitted.mean, lobe.mean), 2.0);
        // A mode may keep a light second lobe under its main one (different kappa, merge cost
        // above t_merge): the mass the fit puts on the mode is the sum of both.
        double massOnMode = 0.0;
        for (int j = 0; j < state.mixture.lobeCount; ++j)
            if (angleDegrees(getLobe(state.mixture, j).mean, lobe.mean) < 5.0)
                massOnMode += state.mixture.weight[j];
        EXPECT_NEAR(massOnMode, lobe.weight, 0.03);
        EXPECT_NEAR(fitted.kappa, lobe.kappa, 0.2f * lobe.kappa);
    }
}

// The same data fitted by plain wEM (no split/merge) still places its mass correctly: the
// weight of the lobes nearest to each true mode sums to the true weight.
TEST(WeightedEm, PlainWeightedEmDistributesMassLikeTheTarget) {
    const std::vector<VMFLobe> truth{
        VMFLobe{directionFromDegrees(30, 0), 60.0f, 0.6f},
        VMFLobe{directionFromDegrees(120, 180), 60.0f, 0.4f},
    };
    const VMFMixture target = mixtureOf(truth);
    const auto samples = drawWeightedSamples(target, blurredProposal(target), 10000, 3);
    FitConfig config;
    config.splitAndMerge = false;
    RegionFitState state;
    initializeRegion(state, config, glm::vec3(0.0f));
    const FitReport report = fitRegionBatch(state, samples, unitBox(), config, 1);
    ASSERT_TRUE(report.updated);
    EXPECT_EQ(state.mixture.lobeCount, 16);
    double massNearFirst = 0.0, massNearSecond = 0.0;
    for (int k = 0; k < state.mixture.lobeCount; ++k) {
        const glm::vec3 mean = getLobe(state.mixture, k).mean;
        if (angleDegrees(mean, truth[0].mean) < 10.0) massNearFirst += state.mixture.weight[k];
        if (angleDegrees(mean, truth[1].mean) < 10.0) massNearSecond += state.mixture.weight[k];
    }
    EXPECT_NEAR(massNearFirst, 0.6, 0.06);
    EXPECT_NEAR(massNearSecond, 0.4, 0.06);
}

}  // namespace
}  // namespace fit_test
