// classifyTrainingSample: every rejection reason, and the valid edge cases (environment
// distance +inf, zero radiance).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "guiding/training_sample.h"

namespace guiding {
namespace {

TrainingSample validSample() {
    TrainingSample sample;
    sample.position = glm::vec3(1.0f, 2.0f, 3.0f);
    sample.direction = glm::normalize(glm::vec3(0.2f, -0.4f, 0.9f));
    sample.pdf = 0.3f;
    sample.radiance = 2.5f;
    sample.distance = 4.0f;
    return sample;
}

TEST(TrainingSampleClassification, AcceptsValidSamples) {
    EXPECT_EQ(classifyTrainingSample(validSample()), SampleRejection::None);
    TrainingSample environment = validSample();
    environment.distance = std::numeric_limits<float>::infinity();
    EXPECT_EQ(classifyTrainingSample(environment), SampleRejection::None);
    TrainingSample black = validSample();
    black.radiance = 0.0f;
    EXPECT_EQ(classifyTrainingSample(black), SampleRejection::None);
    TrainingSample almostUnit = validSample();
    almostUnit.direction *= 1.0002f;
    EXPECT_EQ(classifyTrainingSample(almostUnit), SampleRejection::None);
}

TEST(TrainingSampleClassification, RejectsEachKindOfBadValue) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    auto with = [](auto modify) {
        TrainingSample sample = validSample();
        modify(sample);
        return classifyTrainingSample(sample);
    };
    EXPECT_EQ(with([&](TrainingSample& s) { s.position.y = nan; }), SampleRejection::NonFiniteValue);
    EXPECT_EQ(with([&](TrainingSample& s) { s.position.x = inf; }), SampleRejection::NonFiniteValue);
    EXPECT_EQ(with([&](TrainingSample& s) { s.direction.z = nan; }), SampleRejection::NonFiniteValue);
    EXPECT_EQ(with([&](TrainingSample& s) { s.pdf = inf; }), SampleRejection::NonFiniteValue);
    EXPECT_EQ(with([&](TrainingSample& s) { s.radiance = inf; }), SampleRejection::NonFiniteValue);
    EXPECT_EQ(with([&](TrainingSample& s) { s.radiance = nan; }), SampleRejection::NonFiniteValue);
    EXPECT_EQ(with([&](TrainingSample& s) { s.distance = nan; }), SampleRejection::NonFiniteValue);
    EXPECT_EQ(with([&](TrainingSample& s) { s.radiance = -1e-20f; }), SampleRejection::NegativeRadiance);
    EXPECT_EQ(with([&](TrainingSample& s) { s.pdf = 0.0f; }), SampleRejection::NonPositivePdf);
    EXPECT_EQ(with([&](TrainingSample& s) { s.pdf = -1.0f; }), SampleRejection::NonPositivePdf);
    EXPECT_EQ(with([&](TrainingSample& s) { s.direction = glm::vec3(0.0f); }),
              SampleRejection::NonUnitDirection);
    EXPECT_EQ(with([&](TrainingSample& s) { s.direction *= 1.01f; }), SampleRejection::NonUnitDirection);
    EXPECT_EQ(with([&](TrainingSample& s) { s.distance = 0.0f; }), SampleRejection::NonPositiveDistance);
    EXPECT_EQ(with([&](TrainingSample& s) { s.distance = -inf; }), SampleRejection::NonPositiveDistance);
}

}  // namespace
}  // namespace guiding
