// serializeRegionState / deserializeRegionState: exact round trip, clear errors on bad data.
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>

#include "fit_test_support.h"

namespace fit_test {
namespace {

RegionFitState fittedParallaxState() {
    const VMFMixture target = mixtureOf({VMFLobe{directionFromDegrees(30, 40), 100.0f, 0.6f},
                                         VMFLobe{directionFromDegrees(120, 250), 40.0f, 0.4f}});
    auto samples = drawWeightedSamples(target, blurredProposal(target), 3000, 3);
    FitRandom random(1);
    for (auto& sample : samples) {
        sample.position = glm::vec3{random.nextFloat(), random.nextFloat(), random.nextFloat()};
        sample.distance = 1.0f + 3.0f * random.nextFloat();
    }
    RegionFitState state;
    initializeRegion(state, FitConfig{}, glm::vec3(0.5f, 0.25f, 0.125f));
    updateRegionIncremental(state, samples, unitBox(), FitConfig{}, 4);
    return state;
}

template <typename Array>
bool sameArray(const Array& a, const Array& b) {
    return std::memcmp(a, b, sizeof(Array)) == 0;
}

// Member by member (the structs have padding bytes that need not match).
bool sameBits(const VMFMixture& a, const VMFMixture& b) {
    return a.lobeCount == b.lobeCount && sameArray(a.weight, b.weight) &&
           sameArray(a.kappa, b.kappa) && sameArray(a.meanX, b.meanX) &&
           sameArray(a.meanY, b.meanY) && sameArray(a.meanZ, b.meanZ) &&
           sameArray(a.distance, b.distance);
}

bool sameBits(const SufficientStatistics& a, const SufficientStatistics& b) {
    bool same = a.lobeCount == b.lobeCount && sameArray(a.weightSum, b.weightSum) &&
                sameArray(a.directionSumX, b.directionSumX) &&
                sameArray(a.directionSumY, b.directionSumY) &&
                sameArray(a.directionSumZ, b.directionSumZ) &&
                sameArray(a.inverseDistanceSum, b.inverseDistanceSum) &&
                sameArray(a.distanceWeightSum, b.distanceWeightSum);
    for (int entry = 0; entry < kSecondMomentEntries; ++entry) {
        same = same && sameArray(a.secondMoment[entry], b.secondMoment[entry]);
    }
    return same;
}

TEST(RegionSerialization, RoundTripIsBitExact) {
    const RegionFitState state = fittedParallaxState();
    std::vector<uint8_t> bytes;
    serializeRegionState(state, bytes);
    serializeRegionState(state, bytes);  // appends: two records back to back
    size_t offset = 0;
    RegionFitState first, second;
    deserializeRegionState(bytes, offset, first);
    deserializeRegionState(bytes, offset, second);
    EXPECT_EQ(offset, bytes.size());
    for (const RegionFitState* loaded : {&first, &second}) {
        EXPECT_TRUE(sameBits(loaded->mixture, state.mixture));
        EXPECT_TRUE(sameBits(loaded->statistics, state.statistics));
        EXPECT_EQ(loaded->referencePoint, state.referencePoint);
        EXPECT_EQ(loaded->sampleCount, state.sampleCount);
        EXPECT_EQ(loaded->updateCount, state.updateCount);
        EXPECT_EQ(loaded->valid, state.valid);
    }
    std::vector<uint8_t> again;
    serializeRegionState(first, again);
    EXPECT_EQ(std::vector<uint8_t>(bytes.begin(), bytes.begin() + again.size()), again);
}

TEST(RegionSerialization, TruncatedOrForeignDataIsRejectedWithAMessage) {
    std::vector<uint8_t> bytes;
    serializeRegionState(fittedParallaxState(), bytes);
    for (size_t length : {size_t(0), size_t(3), size_t(8), bytes.size() / 2, bytes.size() - 1}) {
        size_t offset = 0;
        RegionFitState loaded;
        const std::span<const uint8_t> truncated(bytes.data(), length);
        try {
            deserializeRegionState(truncated, offset, loaded);
            ADD_FAILURE() << "truncated data of " << length << " bytes accepted";
        } catch (const std::runtime_error& error) {
            EXPECT_NE(std::string(error.what()).find("truncated"), std::string::npos) << error.what();
        }
    }
    std::vector<uint8_t> foreign = bytes;
    foreign[0] = 'X';
    size_t offset = 0;
    RegionFitState loaded;
    EXPECT_THROW(deserializeRegionState(foreign, offset, loaded), std::runtime_error);
    std::vector<uint8_t> badCount = bytes;
    const int32_t tooMany = 99;
    std::memcpy(badCount.data() + 8, &tooMany, sizeof tooMany);
    offset = 0;
    EXPECT_THROW(deserializeRegionState(badCount, offset, loaded), std::runtime_error);
}

}  // namespace
}  // namespace fit_test
