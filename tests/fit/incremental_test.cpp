// Incremental fitting (Sec. 4.2, Eq. 28-30): per-batch updates on sufficient statistics, the
// decay on spatial split, and moving the reference point.
#include <gtest/gtest.h>

#include <iostream>

#include "fit_test_support.h"
#include "guiding/fit_batch.h"
#include "guiding/fit_estep.h"
#include "guiding/fit_quality.h"
#include "guiding/lobe_splitting.h"
#include "guiding/weighted_em.h"

namespace fit_test {
namespace {

VMFMixture fourLobeTarget() {
    return mixtureOf({VMFLobe{directionFromDegrees(30, 20), 60.0f, 0.4f},
                      VMFLobe{directionFromDegrees(80, 150), 120.0f, 0.25f},
                      VMFLobe{directionFromDegrees(140, 260), 30.0f, 0.2f},
                      VMFLobe{directionFromDegrees(100, 330), 300.0f, 0.15f}});
}

TEST(IncrementalFit, SixtyFourBatchesReachTheBatchFitDivergence) {
    const VMFMixture target = fourLobeTarget();
    const VMFMixture proposal = blurredProposal(target);
    constexpr int kBatches = 64, kBatchSize = 1000;
    std::vector<TrainingSample> all;
    RegionFitState incremental;
    initializeRegion(incremental, FitConfig{}, glm::vec3(0.0f));
    int totalIterations = 0;
    for (int batch = 0; batch < kBatches; ++batch) {
        const auto samples = drawWeightedSamples(target, proposal, kBatchSize, 1000 + batch);
        all.insert(all.end(), samples.begin(), samples.end());
        const FitReport report =
            updateRegionIncremental(incremental, samples, unitBox(), FitConfig{}, batch);
        ASSERT_TRUE(report.updated);
        totalIterations += report.emIterations;
        ASSERT_TRUE(mixtureIsNormalizedAndFinite(incremental.mixture));
    }
    EXPECT_DOUBLE_EQ(incremental.sampleCount, kBatches * kBatchSize);
    RegionFitState batchFit;
    initializeRegion(batchFit, FitConfig{}, glm::vec3(0.0f));
    fitRegionBatch(batchFit, all, unitBox(), FitConfig{}, 0);
    const DivergenceEstimate incrementalDivergence =
        chiSquareDivergence(incremental.mixture, target, 400000, 5);
    const DivergenceEstimate batchDivergence =
        chiSquareDivergence(batchFit.mixture, target, 400000, 5);
    std::cout << "[ measured ] chi-square incremental (64 x 1000) " << incrementalDivergence.value
              << " +- " << incrementalDivergence.standardError << " (" << totalIterations
              << " EM iterations, " << incremental.mixture.lobeCount << " lobes), batch (64000) "
              << batchDivergence.value << " +- " << batchDivergence.standardError << " ("
              << batchFit.mixture.lobeCount << " lobes)\n";
    EXPECT_LE(incrementalDivergence.value, 1.1 * batchDivergence.value);
}

TEST(IncrementalFit, EachUpdateOnlyNeedsTheNewBatchAndStatisticsAccumulate) {
    const VMFMixture target = fourLobeTarget();
    const VMFMixture proposal = blurredProposal(target);
    RegionFitState state;
    initializeRegion(state, FitConfig{}, glm::vec3(0.0f));
    updateRegionIncremental(state, drawWeightedSamples(target, proposal, 2000, 1), unitBox(),
                            FitConfig{}, 1);
    const double weightAfterFirst = totalWeight(state.statistics);
    EXPECT_NEAR(weightAfterFirst, 2000.0, 1.0);  // Eq. 16: weights sum to N per batch
    updateRegionIncremental(state, drawWeightedSamples(target, proposal, 500, 2), unitBox(),
                            FitConfig{}, 2);
    EXPECT_NEAR(totalWeight(state.statistics), 2500.0, 1.0);  // Eq. 29
    EXPECT_DOUBLE_EQ(state.sampleCount, 2500.0);
    EXPECT_EQ(state.updateCount, 2u);
}

TEST(IncrementalFit, DecayScalesStatisticsButNotThePriorSampleCount) {
    const VMFMixture target = fourLobeTarget();
    RegionFitState state;
    initializeRegion(state, FitConfig{}, glm::vec3(0.0f));
    updateRegionIncremental(state, drawWeightedSamples(target, blurredProposal(target), 3000, 4),
                            unitBox(), FitConfig{}, 4);
    const RegionFitState before = state;
    decayRegionStatistics(state, 0.25f);  // Eq. 30
    EXPECT_DOUBLE_EQ(state.sampleCount, before.sampleCount);
    for (int k = 0; k < state.statistics.lobeCount; ++k) {
        EXPECT_DOUBLE_EQ(state.statistics.weightSum[k], 0.25 * before.statistics.weightSum[k]);
        EXPECT_DOUBLE_EQ(state.statistics.directionSumX[k],
                         0.25 * before.statistics.directionSumX[k]);
    }
    for (int k = 0; k < state.mixture.lobeCount; ++k) {
        EXPECT_EQ(state.mixture.kappa[k], before.mixture.kappa[k]);
    }
}

TEST(IncrementalFit, DecayedStatisticsLetNewInformationTakeOver) {
    // After a spatial split the child sees a different distribution: with alpha = 0.25 the new
    // mode dominates after fewer batches than without decay.
    const VMFMixture oldTarget = mixtureOf({VMFLobe{directionFromDegrees(20, 0), 100.0f, 1.0f}});
    const VMFMixture newTarget = mixtureOf({VMFLobe{directionFromDegrees(120, 90), 100.0f, 1.0f}});
    auto weightOfNewMode = [&](float alpha) {
        RegionFitState state;
        initializeRegion(state, FitConfig{}, glm::vec3(0.0f));
        updateRegionIncremental(state,
                                drawWeightedSamples(oldTarget, blurredProposal(oldTarget), 8000, 1),
                                unitBox(), FitConfig{}, 1);
        decayRegionStatistics(state, alpha);
        for (int batch = 0; batch < 2; ++batch) {
            updateRegionIncremental(
                state, drawWeightedSamples(newTarget, blurredProposal(newTarget), 2000, 2 + batch),
                unitBox(), FitConfig{}, 2 + batch);
        }
        // Mass of the lobes representing the new mode (splits may share it between lobes).
        float mass = 0.0f;
        for (int k = 0; k < state.mixture.lobeCount; ++k) {
            if (angleDegrees(getLobe(state.mixture, k).mean, getLobe(newTarget, 0).mean) < 10.0) {
                mass += state.mixture.weight[k];
            }
        }
        return mass;
    };
    const float decayed = weightOfNewMode(0.25f), kept = weightOfNewMode(1.0f);
    std::cout << "[ measured ] weight of the new mode after a decay of 0.25: " << decayed
              << ", without decay: " << kept << "\n";
    // Share of the new samples: 4000 / (8000 + 4000) without decay, 4000 / (2000 + 4000) with
    // (plus what the weight prior of Eq. 37 gives the lobes on each side).
    EXPECT_NEAR(kept, 4000.0f / 12000.0f, 0.08f);
    EXPECT_NEAR(decayed, 4000.0f / 6000.0f, 0.08f);
}

TEST(IncrementalFit, MovingTheReferencePointWarpsLobesLikeTheQuery) {
    RegionFitState state;
    initializeRegion(state, FitConfig{}, glm::vec3(1.0f, 2.0f, 3.0f));
    // A point source 2 units above p.
    const glm::vec3 source(1.0f, 2.0f, 5.0f);
    FitRandom random(3);
    std::vector<TrainingSample> samples;
    for (int n = 0; n < 4000; ++n) {
        TrainingSample sample;
        sample.position = glm::vec3(1.0f, 2.0f, 3.0f) +
                          0.2f * glm::vec3{random.nextFloat() - 0.5f, random.nextFloat() - 0.5f,
                                           random.nextFloat() - 0.5f};
        const glm::vec3 toSource = source - sample.position;
        sample.direction = glm::normalize(toSource);
        sample.distance = glm::length(toSource);
        sample.pdf = 1.0f;
        sample.radiance = 1.0f;
        samples.push_back(sample);
    }
    updateRegionIncremental(state, samples, unitBox(), FitConfig{}, 1);
    const glm::vec3 newPoint(1.5f, 2.0f, 3.0f);
    const VMFMixture warped = warpMixture(state.mixture, state.referencePoint, newPoint);
    const SufficientStatistics before = state.statistics;
    moveReferencePoint(state, newPoint);
    for (int k = 0; k < state.mixture.lobeCount; ++k) {
        EXPECT_LT(angleDegrees(getLobe(state.mixture, k).mean, getLobe(warped, k).mean), 1e-3);
        if (std::isfinite(warped.distance[k])) {
            EXPECT_NEAR(state.mixture.distance[k], warped.distance[k], 1e-4f * warped.distance[k]);
        }
        // Mean cosines (|r_k| / W_k) are kept.
        EXPECT_NEAR(glm::length(directionSum(state.statistics, k)),
                    glm::length(directionSum(before, k)), 1e-9 * before.weightSum[k] + 1e-12);
    }
    const int main = nearestLobe(state.mixture, glm::normalize(source - newPoint), 0.5f);
    ASSERT_GE(main, 0);
    EXPECT_LT(angleDegrees(getLobe(state.mixture, main).mean, source - newPoint), 0.5);
}

}  // namespace
}  // namespace fit_test

namespace fit_test {
namespace {

// FitConfig::incrementalEmSteps (Sec. 4.2 as Neal & Hinton's incremental EM): one E-step of the
// batch under the previous mixture, its statistics added to the earlier ones, one M-step.
TEST(IncrementalEmSteps, OneStepIsOneEStepUnderThePreviousMixtureThenOneMStep) {
    const VMFMixture target = fourLobeTarget();
    const VMFMixture proposal = blurredProposal(target);
    const auto samples = drawWeightedSamples(target, proposal, 3000, 31);
    const PreparedBatch batch = preparedBatchOf(samples);
    const VMFMixture previous = fourLobeTarget();
    SufficientStatistics prior;
    clearStatistics(prior, previous.lobeCount);
    for (int k = 0; k < previous.lobeCount; ++k) prior.weightSum[k] = 500.0 * previous.weight[k];
    const FitConfig config;
    VMFMixture mixture = previous;
    EStepResult current;
    EXPECT_EQ(runIncrementalEmSteps(mixture, prior, 5000.0, batch, config, 1, current), 1);
    // By hand: the E-step of the previous mixture, the M-step on prior + batch statistics.
    EStepResult expected;
    expectationStep(previous, batch, expected);
    SufficientStatistics combined = prior;
    addStatistics(combined, expected.statistics);
    VMFMixture expectedMixture = previous;
    maximizationStep(combined, 5000.0, config, expectedMixture);
    for (int k = 0; k < previous.lobeCount; ++k) {
        EXPECT_EQ(current.statistics.weightSum[k], expected.statistics.weightSum[k]) << k;
        EXPECT_EQ(current.splitSum[k], expected.splitSum[k]) << k;
        EXPECT_EQ(current.lobeWeight[k], previous.weight[k]) << "the E-step's own weights";
        EXPECT_EQ(mixture.weight[k], expectedMixture.weight[k]) << k;
        EXPECT_EQ(mixture.kappa[k], expectedMixture.kappa[k]) << k;
        EXPECT_EQ(mixture.meanX[k], expectedMixture.meanX[k]) << k;
    }
    EXPECT_EQ(current.logLikelihood, expected.logLikelihood);
    // Two steps: the second E-step runs with the first step's mixture.
    VMFMixture twice = previous;
    EXPECT_EQ(runIncrementalEmSteps(twice, prior, 5000.0, batch, config, 2, current), 2);
    expectationStep(expectedMixture, batch, expected);
    for (int k = 0; k < previous.lobeCount; ++k) {
        EXPECT_EQ(current.statistics.weightSum[k], expected.statistics.weightSum[k]) << k;
        EXPECT_EQ(current.lobeWeight[k], expectedMixture.weight[k]) << k;
    }
}

// A first fit iterates to convergence whatever incrementalEmSteps says; updates of a fitted
// region take the configured number of steps, and 0 iterates them too.
TEST(IncrementalEmSteps, FirstFitsIterateAndUpdatesTakeTheConfiguredSteps) {
    const VMFMixture target = fourLobeTarget();
    const VMFMixture proposal = blurredProposal(target);
    for (int steps : {0, 1, 3}) {
        FitConfig config;
        config.incrementalEmSteps = steps;
        config.splitAndMerge = false;  // partial wEM would add iterations of its own
        RegionFitState state;
        initializeRegion(state, config, glm::vec3(0.0f));
        const FitReport first = updateRegionIncremental(
            state, drawWeightedSamples(target, proposal, 4000, 40), unitBox(), config, 1);
        EXPECT_GE(first.emIterations, 2) << "steps " << steps;
        for (int batch = 0; batch < 3; ++batch) {
            const FitReport update = updateRegionIncremental(
                state, drawWeightedSamples(target, proposal, 1000, 41 + batch), unitBox(),
                config, 2 + batch);
            ASSERT_TRUE(update.updated);
            if (steps > 0) EXPECT_EQ(update.emIterations, steps);
            else EXPECT_GE(update.emIterations, 1);
        }
        EXPECT_TRUE(mixtureIsNormalizedAndFinite(state.mixture));
    }
}

// The split test reads the weights of the mixture its E-step ran with (EStepResult::lobeWeight),
// not those of the mixture passed in.
TEST(IncrementalEmSteps, TheSplitCriterionComparesWithTheWeightsOfItsEStep) {
    const VMFMixture target = fourLobeTarget();
    const auto samples = drawWeightedSamples(target, blurredProposal(target), 2000, 50);
    const PreparedBatch batch = preparedBatchOf(samples);
    EStepResult current;
    expectationStep(target, batch, current);
    VMFMixture reweighted = target;
    for (int k = 0; k < reweighted.lobeCount; ++k) reweighted.weight[k] = 0.25f;
    float criteria[kMaxLobes];
    splitCriteria(reweighted, current, criteria);
    for (int k = 0; k < target.lobeCount; ++k) {
        const double expected = current.splitSum[k] / current.weightSum - target.weight[k];
        EXPECT_FLOAT_EQ(criteria[k], static_cast<float>(expected)) << k;
    }
}

}  // namespace
}  // namespace fit_test
