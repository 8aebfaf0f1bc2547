// Invalid samples are rejected and counted; degenerate and extreme data give finite,
// normalised mixtures; a region without usable samples keeps its distribution.
#include <gtest/gtest.h>

#include <cstring>

#include "fit_test_support.h"
#include "guiding/parallax.h"

namespace fit_test {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

TrainingSample validSample(glm::vec3 direction) {
    TrainingSample sample;
    sample.direction = glm::normalize(direction);
    sample.pdf = kInvFourPi;
    sample.radiance = 1.0f;
    sample.distance = kInf;
    return sample;
}

bool sameMixture(const VMFMixture& a, const VMFMixture& b) {
    return a.lobeCount == b.lobeCount && std::memcmp(a.weight, b.weight, sizeof a.weight) == 0 &&
           std::memcmp(a.kappa, b.kappa, sizeof a.kappa) == 0 &&
           std::memcmp(a.meanX, b.meanX, sizeof a.meanX) == 0 &&
           std::memcmp(a.meanY, b.meanY, sizeof a.meanY) == 0 &&
           std::memcmp(a.meanZ, b.meanZ, sizeof a.meanZ) == 0 &&
           std::memcmp(a.distance, b.distance, sizeof a.distance) == 0;
}

RegionFitState fittedState() {
    const VMFMixture target = mixtureOf({VMFLobe{directionFromDegrees(45, 45), 50.0f, 1.0f}});
    RegionFitState state;
    initializeRegion(state, FitConfig{}, glm::vec3(0.0f));
    updateRegionIncremental(state, drawWeightedSamples(target, blurredProposal(target), 2000, 1),
                            unitBox(), FitConfig{}, 1);
    return state;
}

TEST(SampleRejection, InvalidSamplesAreCountedByReasonAndNeverFitted) {
    std::vector<TrainingSample> batch;
    auto add = [&](int count, auto modify) {
        for (int i = 0; i < count; ++i) {
            TrainingSample sample = validSample(glm::vec3(0.1f * i, 0.2f, 1.0f));
            modify(sample);
            batch.push_back(sample);
        }
    };
    add(100, [](TrainingSample&) {});
    add(3, [](TrainingSample& s) { s.radiance = kNaN; });
    add(2, [](TrainingSample& s) { s.radiance = kInf; });
    add(1, [](TrainingSample& s) { s.position.y = kNaN; });
    add(4, [](TrainingSample& s) { s.radiance = -1.0f; });
    add(5, [](TrainingSample& s) { s.pdf = 0.0f; });
    add(1, [](TrainingSample& s) { s.pdf = -2.0f; });
    add(6, [](TrainingSample& s) { s.direction *= 1.5f; });
    add(7, [](TrainingSample& s) { s.distance = 0.0f; });
    add(8, [](TrainingSample& s) { s.radiance = 0.0f; });  // valid, zero-valued
    RegionFitState state = fittedState();
    const FitReport report = updateRegionIncremental(state, batch, unitBox(), FitConfig{}, 2);
    EXPECT_TRUE(report.updated);
    EXPECT_EQ(report.validSamples, 108u);
    EXPECT_EQ(report.zeroValuedSamples, 8u);
    using R = SampleRejection;
    EXPECT_EQ(report.rejectedSamples[size_t(R::NonFiniteValue)], 6u);
    EXPECT_EQ(report.rejectedSamples[size_t(R::NegativeRadiance)], 4u);
    EXPECT_EQ(report.rejectedSamples[size_t(R::NonPositivePdf)], 6u);
    EXPECT_EQ(report.rejectedSamples[size_t(R::NonUnitDirection)], 6u);
    EXPECT_EQ(report.rejectedSamples[size_t(R::NonPositiveDistance)], 7u);
    EXPECT_EQ(report.rejectedSamples[size_t(R::None)], 0u);
    EXPECT_TRUE(mixtureIsNormalizedAndFinite(state.mixture));
    EXPECT_DOUBLE_EQ(state.sampleCount, 2000.0 + 108.0);
}

TEST(SampleRejection, RegionWithoutValidSamplesKeepsItsDistribution) {
    RegionFitState state = fittedState();
    const RegionFitState before = state;
    std::vector<TrainingSample> invalid(20, validSample(glm::vec3(0, 0, 1)));
    for (auto& sample : invalid) sample.pdf = kNaN;
    for (const auto& batch : {invalid, std::vector<TrainingSample>{},
                              std::vector<TrainingSample>(5, [] {
                                  TrainingSample zero = validSample(glm::vec3(1, 0, 0));
                                  zero.radiance = 0.0f;
                                  return zero;
                              }())}) {
        const FitReport report = updateRegionIncremental(state, batch, unitBox(), FitConfig{}, 3);
        EXPECT_FALSE(report.updated);
        EXPECT_TRUE(sameMixture(state.mixture, before.mixture));
        EXPECT_EQ(state.sampleCount, before.sampleCount);
        const FitReport batchReport = fitRegionBatch(state, batch, unitBox(), FitConfig{}, 3);
        EXPECT_FALSE(batchReport.updated);
        EXPECT_TRUE(sameMixture(state.mixture, before.mixture));
    }
}

TEST(DegenerateData, AllSamplesAlongOneDirection) {
    std::vector<TrainingSample> samples(5000, validSample(glm::vec3(0.3f, -0.4f, 0.5f)));
    for (bool incremental : {false, true}) {
        RegionFitState state;
        initializeRegion(state, FitConfig{}, glm::vec3(0.0f));
        const FitReport report =
            incremental ? updateRegionIncremental(state, samples, unitBox(), FitConfig{}, 1)
                        : fitRegionBatch(state, samples, unitBox(), FitConfig{}, 1);
        ASSERT_TRUE(report.updated);
        EXPECT_TRUE(mixtureIsNormalizedAndFinite(state.mixture));
        const int k = nearestLobe(state.mixture, samples[0].direction, 0.5f);
        ASSERT_GE(k, 0);
        EXPECT_LT(angleDegrees(getLobe(state.mixture, k).mean, samples[0].direction), 0.01);
        EXPECT_GT(state.mixture.kappa[k], 1000.0f);
        EXPECT_LT(state.mixture.lobeCount, 8);  // no runaway splitting of a delta
    }
}

TEST(DegenerateData, AllSamplesAtOnePointWithParallax) {
    // Every sample at the same position, sources at finite distances.
    const VMFMixture target = mixtureOf({VMFLobe{directionFromDegrees(60, 0), 200.0f, 0.5f},
                                         VMFLobe{directionFromDegrees(60, 180), 200.0f, 0.5f}});
    auto samples = drawWeightedSamples(target, blurredProposal(target), 5000, 7, 1.0f,
                                       glm::vec3(2.0f, 2.0f, 2.0f));
    for (auto& sample : samples) sample.distance = 3.0f;
    RegionFitState state;
    initializeRegion(state, FitConfig{}, glm::vec3(2.0f, 2.0f, 2.0f));  // p on the samples
    ASSERT_TRUE(fitRegionBatch(state, samples, unitBox(), FitConfig{}, 1).updated);
    EXPECT_TRUE(mixtureIsNormalizedAndFinite(state.mixture));
    EXPECT_EQ(significantLobeCount(state.mixture, 0.2f), 2);
    const int k = nearestLobe(state.mixture, getLobe(target, 0).mean, 0.2f);
    EXPECT_NEAR(state.mixture.distance[k], 3.0f, 1e-3f);
}

TEST(DegenerateData, SingleSample) {
    for (float distance : {kInf, 0.5f}) {
        const std::vector<TrainingSample> one{[&] {
            TrainingSample sample = validSample(glm::vec3(-0.2f, 0.9f, 0.1f));
            sample.distance = distance;
            sample.position = glm::vec3(0.1f, 0.0f, -0.1f);
            return sample;
        }()};
        RegionFitState state;
        initializeRegion(state, FitConfig{}, glm::vec3(0.0f));
        ASSERT_TRUE(updateRegionIncremental(state, one, unitBox(), FitConfig{}, 1).updated);
        EXPECT_TRUE(mixtureIsNormalizedAndFinite(state.mixture));
        EXPECT_DOUBLE_EQ(state.sampleCount, 1.0);
        RegionFitState batchState;
        initializeRegion(batchState, FitConfig{}, glm::vec3(0.0f));
        ASSERT_TRUE(fitRegionBatch(batchState, one, unitBox(), FitConfig{}, 1).updated);
        EXPECT_TRUE(mixtureIsNormalizedAndFinite(batchState.mixture));
        // The prior keeps the single-sample lobe broad (Eq. 37 with N = 1).
        for (int k = 0; k < batchState.mixture.lobeCount; ++k) {
            EXPECT_LT(batchState.mixture.kappa[k], 100.0f);
        }
    }
}

TEST(ExtremeData, WeightsFrom1e30To1e30) {
    // Radiance / pdf ratios spanning 1e-30 .. 1e30 (and beyond float range as a product).
    const VMFMixture target = mixtureOf({VMFLobe{directionFromDegrees(30, 40), 100.0f, 0.7f},
                                         VMFLobe{directionFromDegrees(120, 250), 100.0f, 0.3f}});
    for (float scale : {1e-30f, 1e-20f, 1.0f, 1e20f, 1e30f}) {
        SCOPED_TRACE(scale);
        auto samples = drawWeightedSamples(target, blurredProposal(target), 6000, 3, scale);
        RegionFitState state;
        initializeRegion(state, FitConfig{}, glm::vec3(0.0f));
        ASSERT_TRUE(fitRegionBatch(state, samples, unitBox(), FitConfig{}, 1).updated);
        EXPECT_TRUE(mixtureIsNormalizedAndFinite(state.mixture));
        const int k = nearestLobe(state.mixture, getLobe(target, 0).mean, 0.3f);
        ASSERT_GE(k, 0);
        EXPECT_NEAR(state.mixture.weight[k], 0.7f, 0.04f);
    }
    // Mixed magnitudes in one batch: the 1e30 samples dominate, nothing overflows.
    std::vector<TrainingSample> mixed;
    FitRandom random(4);
    for (int n = 0; n < 3000; ++n) {
        TrainingSample sample = validSample(n % 2 ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0));
        sample.direction = glm::normalize(sample.direction +
                                          0.05f * glm::vec3{random.nextFloat(), random.nextFloat(),
                                                            random.nextFloat()});
        sample.radiance = n % 2 ? 1e30f : 1e-30f;
        sample.pdf = n % 2 ? 1e-30f : 1e30f;  // weights 1e60 and 1e-60
        mixed.push_back(sample);
    }
    RegionFitState state;
    initializeRegion(state, FitConfig{}, glm::vec3(0.0f));
    ASSERT_TRUE(fitRegionBatch(state, mixed, unitBox(), FitConfig{}, 1).updated);
    EXPECT_TRUE(mixtureIsNormalizedAndFinite(state.mixture));
    const int k = nearestLobe(state.mixture, glm::vec3(0, 0, 1), 0.5f);
    ASSERT_GE(k, 0);
    EXPECT_LT(angleDegrees(getLobe(state.mixture, k).mean, glm::vec3(0, 0, 1)), 3.0);
}

TEST(ExtremeData, MillimetreRegionAtCoordinatesAround1e6) {
    // Region 1 mm wide at (1e6, -1e6, 1e6); a source 0.5 m away. Float positions there are
    // 0.0625 apart, so all samples share (almost) one position: the fit must stay exact
    // relative to p.
    const glm::vec3 corner(1.0e6f, -1.0e6f, 1.0e6f);
    const glm::vec3 source = corner + glm::vec3(0.0f, 0.0f, 0.5f);
    const VMFMixture target = mixtureOf({VMFLobe{{0, 0, 1}, 500.0f, 1.0f}});
    auto samples = drawWeightedSamples(target, blurredProposal(target), 5000, 8, 1.0f, corner);
    FitRandom random(2);
    for (auto& sample : samples) {
        sample.position = corner + 1e-3f * glm::vec3{random.nextFloat(), random.nextFloat(),
                                                     random.nextFloat()};
        sample.distance = 0.5f;
    }
    const RegionBounds bounds{corner, corner + glm::vec3(1e-3f)};
    RegionFitState state;
    initializeRegion(state, FitConfig{}, meanSamplePosition(samples, corner));
    ASSERT_TRUE(fitRegionBatch(state, samples, bounds, FitConfig{}, 1).updated);
    EXPECT_TRUE(mixtureIsNormalizedAndFinite(state.mixture));
    const int k = nearestLobe(state.mixture, {0, 0, 1}, 0.5f);
    ASSERT_GE(k, 0);
    EXPECT_LT(angleDegrees(getLobe(state.mixture, k).mean, source - state.referencePoint), 1.0);
    EXPECT_NEAR(state.mixture.distance[k], 0.5f, 0.01f);
    EXPECT_GT(state.mixture.kappa[k], 250.0f);
}

}  // namespace
}  // namespace fit_test
