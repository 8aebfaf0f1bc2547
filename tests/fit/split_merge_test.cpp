// Chi-square split and merge (Sec. 4.1 Eq. 20-27, App. A.3-A.4, Sec. 5 parallax-aware merge).
#include <gtest/gtest.h>

#include "fit_test_support.h"
#include "guiding/fit_batch.h"
#include "guiding/fit_estep.h"
#include "guiding/lobe_merging.h"
#include "guiding/lobe_pruning.h"
#include "guiding/lobe_splitting.h"

namespace fit_test {
namespace {

// n well-separated lobes (>= 40 degrees apart) with equal weights.
VMFMixture separatedTarget(int lobeCount) {
    std::vector<VMFLobe> lobes;
    for (int k = 0; k < lobeCount; ++k) {
        const glm::vec3 mean = lobeCount == 1 ? glm::normalize(glm::vec3(0.3f, -0.2f, 0.9f))
                                              : sphericalFibonacciPoint(k, lobeCount);
        lobes.push_back(VMFLobe{mean, 150.0f + 40.0f * k, 1.0f});
    }
    return mixtureOf(lobes);
}

TEST(SplitMerge, FindsTheNumberOfWellSeparatedLobes) {
    for (int lobeCount : {1, 2, 3, 5, 8}) {
        SCOPED_TRACE(lobeCount);
        const VMFMixture target = separatedTarget(lobeCount);
        const auto samples =
            drawWeightedSamples(target, blurredProposal(target), 4000 * lobeCount, lobeCount);
        RegionFitState state;
        initializeRegion(state, FitConfig{}, glm::vec3(0.0f));
        const FitReport report = fitRegionBatch(state, samples, unitBox(), FitConfig{}, 9);
        ASSERT_TRUE(report.updated);
        EXPECT_GT(report.merges, 0);
        // One lobe per mode, and no other: the first fit prunes what the initialisation left
        // where there is no data (FitConfig::pruneShare).
        EXPECT_EQ(significantLobeCount(state.mixture, 0.25f / lobeCount), lobeCount);
        EXPECT_EQ(state.mixture.lobeCount, lobeCount);
        // Without pruning, such leftovers stay at about the weight prior pi_prior.
        FitConfig keepAll;
        keepAll.pruneShare = 0.0f;
        RegionFitState unpruned;
        initializeRegion(unpruned, keepAll, glm::vec3(0.0f));
        ASSERT_TRUE(fitRegionBatch(unpruned, samples, unitBox(), keepAll, 9).updated);
        EXPECT_EQ(significantLobeCount(unpruned.mixture, 0.25f / lobeCount), lobeCount);
        EXPECT_LE(unpruned.mixture.lobeCount, lobeCount + 2);
        for (int k = 0; k < target.lobeCount; ++k) {
            const int fitted = nearestLobe(state.mixture, getLobe(target, k).mean, 0.02f);
            ASSERT_GE(fitted, 0);
            EXPECT_LT(angleDegrees(getLobe(state.mixture, fitted).mean, getLobe(target, k).mean),
                      2.0);
        }
    }
}

// pruneLobesWithoutData removes the lobes below the share, with their statistics (the last
// lobe's moving into a freed slot), never the heaviest, and nothing for a share of 0 or
// statistics without weight.
TEST(LobePruning, RemovesLobesBelowTheShareWithTheirStatistics) {
    const VMFMixture four = mixtureOf({VMFLobe{directionFromDegrees(10, 0), 50.0f, 0.4f},
                                       VMFLobe{directionFromDegrees(60, 0), 20.0f, 0.1f},
                                       VMFLobe{directionFromDegrees(90, 90), 80.0f, 0.3f},
                                       VMFLobe{directionFromDegrees(130, 200), 5.0f, 0.2f}});
    SufficientStatistics statistics{};
    clearStatistics(statistics, 4);
    const double weights[4] = {500.0, 2.0, 300.0, 198.0};  // lobe 1: 0.2% of 1000
    for (int k = 0; k < 4; ++k) {
        statistics.weightSum[k] = weights[k];
        statistics.directionSumX[k] = 0.5 * weights[k];
    }
    VMFMixture mixture = four;
    SufficientStatistics pruned = statistics;
    EXPECT_EQ(pruneLobesWithoutData(mixture, pruned, 0.005f), 1);
    ASSERT_EQ(mixture.lobeCount, 3);
    ASSERT_EQ(pruned.lobeCount, 3);
    // Lobe 3 moved into slot 1, with its statistics.
    EXPECT_EQ(getLobe(mixture, 1).mean, getLobe(four, 3).mean);
    EXPECT_EQ(pruned.weightSum[1], 198.0);
    EXPECT_EQ(pruned.directionSumX[1], 99.0);
    EXPECT_EQ(pruned.weightSum[3], 0.0);
    EXPECT_EQ(getLobe(mixture, 2).mean, getLobe(four, 2).mean);

    mixture = four;
    pruned = statistics;
    EXPECT_EQ(pruneLobesWithoutData(mixture, pruned, 0.0f), 0);
    EXPECT_EQ(pruneLobesWithoutData(mixture, pruned, 0.001f), 0);  // 0.2% is above 0.1%
    // A share above every lobe's but the heaviest keeps the heaviest alone.
    EXPECT_EQ(pruneLobesWithoutData(mixture, pruned, 0.45f), 3);
    ASSERT_EQ(mixture.lobeCount, 1);
    EXPECT_EQ(getLobe(mixture, 0).mean, getLobe(four, 0).mean);
    EXPECT_EQ(pruned.weightSum[0], 500.0);
    // No weight at all: nothing to judge by.
    mixture = four;
    SufficientStatistics empty{};
    clearStatistics(empty, 4);
    EXPECT_EQ(pruneLobesWithoutData(mixture, empty, 0.5f), 0);
    EXPECT_EQ(mixture.lobeCount, 4);
}

TEST(SplitMerge, OverlappingLobesAreMergedIntoOne) {
    // Two kappa = 100 lobes 3 degrees apart (widths ~6 degrees): one lobe represents them.
    const VMFMixture target = mixtureOf({VMFLobe{directionFromDegrees(40, 10), 100.0f, 0.5f},
                                         VMFLobe{directionFromDegrees(43, 10), 100.0f, 0.5f}});
    const auto samples = drawWeightedSamples(target, blurredProposal(target), 8000, 2);
    RegionFitState state;
    initializeRegion(state, FitConfig{}, glm::vec3(0.0f));
    fitRegionBatch(state, samples, unitBox(), FitConfig{}, 3);
    EXPECT_EQ(significantLobeCount(state.mixture, 0.1f), 1);
    const int fitted = nearestLobe(state.mixture, directionFromDegrees(41.5f, 10), 0.1f);
    EXPECT_LT(angleDegrees(getLobe(state.mixture, fitted).mean, directionFromDegrees(41.5f, 10)),
              1.0);
}

TEST(LobeMerging, IdenticalLobesMergeAndDistantLobesDoNot) {
    FitConfig config;
    VMFMixture mixture = mixtureOf({VMFLobe{{0, 0, 1}, 50.0f, 0.3f}, VMFLobe{{1, 0, 0}, 50.0f, 0.3f},
                                    VMFLobe{{0, 0, 1}, 50.0f, 0.4f}});
    SufficientStatistics prior, batch;
    clearStatistics(prior, 3);
    clearStatistics(batch, 3);
    const int merges =
        mergeLobesIteratively(mixture, prior, batch, glm::vec3(0.0f), {}, config);
    EXPECT_EQ(merges, 1);
    ASSERT_EQ(mixture.lobeCount, 2);
    EXPECT_EQ(prior.lobeCount, 2);
    const int zLobe = nearestLobe(mixture, {0, 0, 1}, 0.0f);
    EXPECT_NEAR(mixture.weight[zLobe], 0.7f, 1e-6f);
    EXPECT_NEAR(mixture.kappa[zLobe], 50.0f, 0.5f);
}

TEST(LobeMerging, ParallaxCheckPreventsMergingLobesThatDifferAwayFromTheReferencePoint) {
    // Same direction and shape at p, but one lobe's source is 0.5 away and the other's is at
    // infinity: at other points of the region they point in different directions.
    VMFMixture mixture;
    const std::vector<VMFLobe> lobes{VMFLobe{{0, 0, 1}, 200.0f, 0.5f},
                                     VMFLobe{{0, 0, 1}, 200.0f, 0.5f}};
    const std::vector<float> distances{0.5f, std::numeric_limits<float>::infinity()};
    ASSERT_TRUE(makeMixture(lobes, mixture, distances));
    SufficientStatistics prior, batch;
    clearStatistics(prior, 2);
    clearStatistics(batch, 2);
    FitConfig config;
    const glm::vec3 checkPoints[3] = {{0.3f, 0.1f, 0.0f}, {-0.2f, 0.3f, 0.1f}, {0.1f, -0.3f, 0}};
    VMFMixture withCheck = mixture;
    EXPECT_EQ(mergeLobesIteratively(withCheck, prior, batch, glm::vec3(0.0f), checkPoints, config),
              0);
    EXPECT_EQ(withCheck.lobeCount, 2);
    VMFMixture withoutCheck = mixture;
    EXPECT_EQ(mergeLobesIteratively(withoutCheck, prior, batch, glm::vec3(0.0f), {}, config), 1);
}

TEST(LobeSplitting, BimodalDataSplitsOneLobeTowardsBothModes) {
    // One lobe fitted to two modes 40 degrees apart: C_split (Eq. 22) is far above t_split,
    // and the PCA split with partial wEM ends with a lobe on each mode.
    const glm::vec3 modeA = directionFromDegrees(20, 0), modeB = directionFromDegrees(20, 180);
    const VMFMixture target = mixtureOf({VMFLobe{modeA, 300.0f, 0.5f}, VMFLobe{modeB, 300.0f, 0.5f}});
    const auto samples = drawWeightedSamples(target, blurredProposal(target), 6000, 4);
    FitConfig config;
    config.initialLobes = 1;
    RegionFitState state;
    initializeRegion(state, config, glm::vec3(0.0f));
    config.splitAndMerge = false;
    fitRegionBatch(state, samples, unitBox(), config, 1);
    ASSERT_EQ(state.mixture.lobeCount, 1);
    EXPECT_LT(angleDegrees(getLobe(state.mixture, 0).mean, {0, 0, 1}), 3.0);  // collapsed
    const PreparedBatch batch = preparedBatchOf(samples);
    EStepResult current;
    expectationStep(state.mixture, batch, current);
    float criteria[kMaxLobes];
    splitCriteria(state.mixture, current, criteria);
    EXPECT_GT(criteria[0], config.splitThreshold);
    SufficientStatistics prior;
    clearStatistics(prior, 1);
    int partialIterations = 0;
    const int splits = splitLobesIteratively(state.mixture, prior, batch.validSampleCount, batch,
                                             config, current, partialIterations);
    EXPECT_GE(splits, 1);
    EXPECT_GT(partialIterations, 0);
    for (glm::vec3 mode : {modeA, modeB}) {
        const int k = nearestLobe(state.mixture, mode, 0.2f);
        ASSERT_GE(k, 0);
        EXPECT_LT(angleDegrees(getLobe(state.mixture, k).mean, mode), 2.0);
    }
    // After splitting, no lobe needs splitting any more.
    splitCriteria(state.mixture, current, criteria);
    for (int k = 0; k < state.mixture.lobeCount; ++k) EXPECT_LT(criteria[k], config.splitThreshold);
}

// The split test (lobe_splitting.h): C_split - z * error > t_split, where the error is the
// standard error of the mean of the Eq. 22 terms X_n, computed here directly per sample.
TEST(LobeSplitting, StandardErrorIsThatOfTheMeanOfTheTerms) {
    const VMFMixture mixture = mixtureOf({VMFLobe{directionFromDegrees(10, 0), 40.0f, 0.6f},
                                          VMFLobe{directionFromDegrees(80, 90), 5.0f, 0.4f}});
    const VMFMixture target = mixtureOf({VMFLobe{directionFromDegrees(15, 0), 200.0f, 0.5f},
                                         VMFLobe{directionFromDegrees(70, 90), 20.0f, 0.5f}});
    const auto samples = drawWeightedSamples(target, blurredProposal(target), 3000, 12);
    const PreparedBatch batch = preparedBatchOf(samples);
    EStepResult current;
    expectationStepScalar(mixture, batch, current);
    float criteria[kMaxLobes], errors[kMaxLobes];
    splitCriteria(mixture, current, criteria);
    splitStandardErrors(mixture, current, errors);
    const double n = static_cast<double>(batch.validSampleCount);
    for (int k = 0; k < 2; ++k) {
        double sum = 0.0, squares = 0.0;
        for (size_t i = 0; i < batch.size(); ++i) {
            const glm::vec3 w(batch.directionX[i], batch.directionY[i], batch.directionZ[i]);
            const double mixturePdfValue = mixturePdfScalar(mixture, w);
            const double lobe = mixture.weight[k] * vmfPdf(getLobe(mixture, k), w) /
                                mixture.weight[k] * mixture.weight[k];
            const double term = lobe / mixturePdfValue * double(batch.weight[i]) *
                                double(batch.weightTimesPdf[i]) / mixturePdfValue;
            sum += term;
            squares += term * term;
        }
        const double mean = sum / n;
        const double expectedError = std::sqrt((squares / n - mean * mean) / n);
        EXPECT_NEAR(criteria[k], mean - mixture.weight[k], 2e-4 * mean) << k;
        EXPECT_NEAR(errors[k], expectedError, 2e-3 * expectedError) << k;
        EXPECT_GT(errors[k], 0.0f);
    }
    EStepResult simd;
    expectationStepSse(mixture, batch, simd);
    for (int k = 0; k < 2; ++k)
        EXPECT_NEAR(simd.splitSquareSum[k], current.splitSquareSum[k], 1e-5 * current.splitSquareSum[k]);
}

TEST(LobeSplitting, TheTestNeedsSignificanceAndNeverSplitsOnANonFiniteError) {
    FitConfig config;
    config.splitThreshold = 0.5f;
    config.splitSignificance = 2.0f;
    EXPECT_TRUE(lobeShouldSplit(1.0f, 0.2f, config));    // 1.0 - 0.4 > 0.5
    EXPECT_FALSE(lobeShouldSplit(1.0f, 0.3f, config));   // 1.0 - 0.6 < 0.5
    EXPECT_FALSE(lobeShouldSplit(0.4f, 0.0f, config));   // below t_split
    EXPECT_FALSE(lobeShouldSplit(1e30f, std::numeric_limits<float>::infinity(), config));
    EXPECT_FALSE(lobeShouldSplit(1.0f, std::numeric_limits<float>::quiet_NaN(), config));
    EXPECT_FALSE(lobeShouldSplit(std::numeric_limits<float>::quiet_NaN(), 0.0f, config));
    config.splitSignificance = 0.0f;  // the paper's plain test
    EXPECT_TRUE(lobeShouldSplit(1.0f, 0.3f, config));
    EXPECT_TRUE(lobeShouldSplit(1.0f, std::numeric_limits<float>::quiet_NaN(), config));
    EXPECT_FALSE(lobeShouldSplit(0.5f, 0.0f, config));
}

// Path-traced training radiance is noisy: the Eq. 22 estimate of a well-fitted lobe holding a
// few hundred such samples is mostly their noise (E[L~^2] = L^2 (1 + relative variance)). With
// the significance test a 3-lobe target seen through heavy-tailed noise, 8 incremental
// batches of 600 samples, ends near 3 lobes; the plain test keeps splitting on the noise.
TEST(LobeSplitting, NoisyRadianceDoesNotSplitWithoutSignificance) {
    const VMFMixture target = separatedTarget(3);
    auto lobeCountAfterTraining = [&](float significance) {
        FitConfig config;
        config.splitSignificance = significance;
        RegionFitState state;
        initializeRegion(state, config, glm::vec3(0.0f));
        FitRandom noise(77);
        for (int batch = 0; batch < 8; ++batch) {
            auto samples = drawWeightedSamples(target, blurredProposal(target), 600, 40 + batch);
            for (TrainingSample& sample : samples) {
                // Log-normal noise of mean 1 and relative variance e^(1.5^2) - 1 = 8.5.
                const float u1 = std::max(noise.nextFloat(), 1e-7f), u2 = noise.nextFloat();
                const float gaussian =
                    std::sqrt(-2.0f * std::log(u1)) * std::cos(6.2831853f * u2);
                sample.radiance *= std::exp(1.5f * gaussian - 0.5f * 1.5f * 1.5f);
            }
            updateRegionIncremental(state, samples, unitBox(), config, batch);
        }
        return state.mixture.lobeCount;
    };
    const int withTest = lobeCountAfterTraining(2.0f);
    const int plain = lobeCountAfterTraining(0.0f);
    EXPECT_LE(withTest, 6);
    EXPECT_GE(withTest, 3);
    EXPECT_GT(plain, withTest) << "the plain test no longer splits on noise: revisit this test";
}

TEST(LobeSplitting, NeverExceedsTheLobeLimit) {
    // 40 sharp modes but at most 32 (and here 20) lobes.
    std::vector<VMFLobe> lobes;
    for (int k = 0; k < 40; ++k) lobes.push_back(VMFLobe{sphericalFibonacciPoint(k, 40), 2000.0f, 1.0f});
    // More lobes than a VMFMixture holds: the target is evaluated directly.
    FitRandom random(5);
    std::vector<TrainingSample> samples;
    for (int n = 0; n < 20000; ++n) {
        const VMFLobe& lobe = lobes[random.nextBits() % 40];
        TrainingSample sample;
        sample.direction = sampleVMF(lobe.mean, 300.0f, {random.nextFloat(), random.nextFloat()});
        double proposal = 0.0, value = 0.0;
        for (const VMFLobe& other : lobes) {
            proposal += vmfPdf(VMFLobe{other.mean, 300.0f, 1.0f}, sample.direction) / 40.0;
            value += vmfPdf(other, sample.direction) / 40.0;
        }
        sample.pdf = static_cast<float>(proposal);
        sample.radiance = static_cast<float>(value);
        sample.distance = std::numeric_limits<float>::infinity();
        samples.push_back(sample);
    }
    for (int limit : {20, 32}) {
        FitConfig config;
        config.maxLobes = limit;
        RegionFitState state;
        initializeRegion(state, config, glm::vec3(0.0f));
        const FitReport report = fitRegionBatch(state, samples, unitBox(), config, 2);
        EXPECT_LE(state.mixture.lobeCount, limit);
        EXPECT_GT(report.splits, 0);
        EXPECT_TRUE(mixtureIsNormalizedAndFinite(state.mixture));
    }
}

}  // namespace
}  // namespace fit_test
