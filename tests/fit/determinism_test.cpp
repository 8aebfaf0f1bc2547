// The fit is a pure function of its inputs and seed: repeated and concurrent fits of the same
// data give bit-identical states (the field fits regions on several threads).
#include <gtest/gtest.h>

#include <thread>

#include "fit_test_support.h"

namespace fit_test {
namespace {

std::vector<uint8_t> fitAndSerialize(const std::vector<TrainingSample>& samples, uint64_t seed) {
    RegionFitState state;
    initializeRegion(state, FitConfig{}, glm::vec3(0.1f, 0.2f, 0.3f));
    const RegionBounds bounds{glm::vec3(-1.0f), glm::vec3(1.0f)};
    for (size_t start = 0; start < samples.size(); start += 1000) {
        const size_t count = std::min<size_t>(1000, samples.size() - start);
        updateRegionIncremental(state, std::span(samples).subspan(start, count), bounds,
                                FitConfig{}, seed + start);
    }
    std::vector<uint8_t> bytes;
    serializeRegionState(state, bytes);
    return bytes;
}

TEST(FitDeterminism, RepeatedAndConcurrentFitsAreBitIdentical) {
    const VMFMixture target = mixtureOf({VMFLobe{directionFromDegrees(40, 40), 80.0f, 0.5f},
                                         VMFLobe{directionFromDegrees(110, 200), 30.0f, 0.5f}});
    auto samples = drawWeightedSamples(target, blurredProposal(target), 6000, 12);
    FitRandom random(6);
    for (auto& sample : samples) {
        sample.position = glm::vec3{random.nextFloat(), random.nextFloat(), random.nextFloat()};
        sample.distance = 2.0f + random.nextFloat();
    }
    const std::vector<uint8_t> reference = fitAndSerialize(samples, 42);
    EXPECT_EQ(fitAndSerialize(samples, 42), reference);
    std::vector<std::vector<uint8_t>> results(4);
    std::vector<std::thread> threads;
    for (size_t t = 0; t < results.size(); ++t) {
        threads.emplace_back([&, t] { results[t] = fitAndSerialize(samples, 42); });
    }
    for (auto& thread : threads) thread.join();
    for (const auto& result : results) EXPECT_EQ(result, reference);
}

}  // namespace
}  // namespace fit_test
