// Parallax-aware fitting (Sec. 4.3, Eq. 31-34): a small emitter seen from positions spread
// through a region is sampled from every position with a warped lobe pointing at it, where
// the marginalised (non-parallax) lobe is blurred.
#include <gtest/gtest.h>

#include <iostream>

#include "fit_test_support.h"
#include "guiding/parallax.h"

namespace fit_test {
namespace {

constexpr float kSourceRadius = 0.02f;
const glm::vec3 kSourceCenter(0.4f, 2.2f, 0.3f);

// Distance along the ray to a sphere (center, radius), or +inf when it misses.
float raySphereDistance(glm::vec3 origin, glm::vec3 direction, glm::vec3 center, float radius) {
    const glm::vec3 offset = origin - center;
    const float b = glm::dot(offset, direction);
    const float c = glm::dot(offset, offset) - radius * radius;
    const float discriminant = b * b - c;
    if (discriminant < 0.0f) return std::numeric_limits<float>::infinity();
    const float t = -b - std::sqrt(discriminant);
    return t > 0.0f ? t : std::numeric_limits<float>::infinity();
}

// Samples at positions uniform in the unit box around the origin; directions from a proposal
// that is 10% uniform, 90% a kappa = 300 lobe around the direction from the sample position to
// the source centre. Radiance 1 when the ray hits the small spherical source, else 0.
std::vector<TrainingSample> pointSourceSamples(int count, uint64_t seed) {
    FitRandom random(seed);
    std::vector<TrainingSample> samples;
    samples.reserve(count);
    constexpr float kProposalKappa = 300.0f;
    for (int n = 0; n < count; ++n) {
        TrainingSample sample;
        sample.position = glm::vec3{random.nextFloat(), random.nextFloat(), random.nextFloat()} -
                          glm::vec3(0.5f);
        const glm::vec3 toSource = glm::normalize(kSourceCenter - sample.position);
        const glm::vec2 u{random.nextFloat(), random.nextFloat()};
        if (random.nextFloat() < 0.1f) {
            const float z = 1.0f - 2.0f * u.x, r = std::sqrt(std::max(0.0f, 1.0f - z * z));
            sample.direction = glm::vec3(r * std::cos(2 * kPi * u.y), r * std::sin(2 * kPi * u.y), z);
        } else {
            sample.direction = sampleVMF(toSource, kProposalKappa, u);
        }
        sample.pdf = 0.1f * kInvFourPi +
                     0.9f * vmfPdf(kProposalKappa, glm::dot(toSource, sample.direction));
        sample.distance =
            raySphereDistance(sample.position, sample.direction, kSourceCenter, kSourceRadius);
        sample.radiance = std::isfinite(sample.distance) ? 1.0f : 0.0f;
        samples.push_back(sample);
    }
    return samples;
}

struct ParallaxErrors {
    double maxAngleDegrees = 0.0;
    double meanAngleDegrees = 0.0;
    float dominantKappa = 0.0f;
    double hitFraction = 0.0;  // directions sampled from the warped mixture hitting the source
};

// Angle between the dominant warped lobe and the true direction to the source, over a 3x3x3
// grid of query points covering the region.
ParallaxErrors measure(const RegionFitState& state) {
    ParallaxErrors errors;
    int count = 0;
    for (int i = 0; i < 27; ++i) {
        const glm::vec3 query = glm::vec3(float(i % 3), float(i / 3 % 3), float(i / 9)) * 0.45f -
                                glm::vec3(0.45f);
        const VMFMixture warped = warpMixture(state.mixture, state.referencePoint, query);
        int dominant = 0;
        for (int k = 1; k < warped.lobeCount; ++k) {
            if (warped.weight[k] > warped.weight[dominant]) dominant = k;
        }
        const double angle = angleDegrees(getLobe(warped, dominant).mean, kSourceCenter - query);
        errors.maxAngleDegrees = std::max(errors.maxAngleDegrees, angle);
        errors.meanAngleDegrees += angle;
        errors.dominantKappa = warped.kappa[dominant];
        // Sampling the warped mixture as a renderer would: how often does it hit the source?
        FitRandom random(100 + i);
        constexpr int kDraws = 2000;
        int hits = 0;
        for (int draw = 0; draw < kDraws; ++draw) {
            const glm::vec3 direction = sampleMixture(
                warped, glm::vec3{random.nextFloat(), random.nextFloat(), random.nextFloat()});
            hits += std::isfinite(raySphereDistance(query, direction, kSourceCenter,
                                                    kSourceRadius)) ? 1 : 0;
        }
        errors.hitFraction += static_cast<double>(hits) / kDraws;
        ++count;
    }
    errors.meanAngleDegrees /= count;
    errors.hitFraction /= count;
    return errors;
}

TEST(Parallax, WarpedLobePointsAtTheSourceFromEveryPositionWhileMarginalisedLobeIsBlurred) {
    const auto samples = pointSourceSamples(60000, 17);
    const RegionBounds bounds{glm::vec3(-0.5f), glm::vec3(0.5f)};
    FitConfig parallaxConfig;
    FitConfig marginalConfig;
    marginalConfig.parallax = false;
    RegionFitState parallaxState, marginalState;
    initializeRegion(parallaxState, parallaxConfig, meanSamplePosition(samples, glm::vec3(0.0f)));
    initializeRegion(marginalState, marginalConfig, parallaxState.referencePoint);
    ASSERT_TRUE(fitRegionBatch(parallaxState, samples, bounds, parallaxConfig, 3).updated);
    ASSERT_TRUE(fitRegionBatch(marginalState, samples, bounds, marginalConfig, 3).updated);
    const ParallaxErrors withParallax = measure(parallaxState);
    const ParallaxErrors marginal = measure(marginalState);
    std::cout << "[ measured ] parallax: max " << withParallax.maxAngleDegrees << " deg, mean "
              << withParallax.meanAngleDegrees << " deg, kappa " << withParallax.dominantKappa
              << "; marginalised: max " << marginal.maxAngleDegrees << " deg, mean "
              << marginal.meanAngleDegrees << " deg, kappa " << marginal.dominantKappa
              << "; sampled directions hitting the source: " << withParallax.hitFraction
              << " vs " << marginal.hitFraction << "\n";
    EXPECT_LT(withParallax.maxAngleDegrees, 1.0);
    EXPECT_GT(marginal.maxAngleDegrees, 5.0);
    EXPECT_LT(marginal.dominantKappa, 0.25f * withParallax.dominantKappa);
    EXPECT_GT(withParallax.hitFraction, 0.5);
    EXPECT_LT(marginal.hitFraction, 0.2 * withParallax.hitFraction);
    // The fitted distance of the dominant lobe is close to the source distance.
    int dominant = 0;
    for (int k = 1; k < parallaxState.mixture.lobeCount; ++k) {
        if (parallaxState.mixture.weight[k] > parallaxState.mixture.weight[dominant]) dominant = k;
    }
    const float trueDistance = glm::length(kSourceCenter - parallaxState.referencePoint);
    EXPECT_NEAR(parallaxState.mixture.distance[dominant], trueDistance, 0.05f * trueDistance);
    for (int k = 0; k < marginalState.mixture.lobeCount; ++k) {
        EXPECT_TRUE(std::isinf(marginalState.mixture.distance[k]));  // no parallax: d = inf
    }
}

TEST(Parallax, ReprojectionOfEquation33) {
    // A sample at x looking at o from distance d is seen from p along (o - p) / |o - p|.
    const glm::vec3 position(1.0f, 0.0f, 0.0f), origin(0.0f, 0.0f, 2.0f), reference(0.0f);
    const float distance = glm::length(origin - position);
    const ReprojectedSample reprojected = reprojectToReferencePoint(
        position, glm::normalize(origin - position), distance, reference);
    EXPECT_LT(angleDegrees(reprojected.direction, origin - reference), 1e-4);
    EXPECT_NEAR(reprojected.inverseDistance, 0.5f, 1e-6f);
    // Environment: direction unchanged, 1/d' = 0.
    const ReprojectedSample environment = reprojectToReferencePoint(
        position, glm::vec3(0, 0, 1), std::numeric_limits<float>::infinity(), reference);
    EXPECT_EQ(environment.direction, glm::vec3(0, 0, 1));
    EXPECT_EQ(environment.inverseDistance, 0.0f);
    // Origin exactly on p: no NaN.
    const ReprojectedSample onReference =
        reprojectToReferencePoint(position, glm::vec3(-1, 0, 0), 1.0f, reference);
    EXPECT_TRUE(std::isfinite(onReference.direction.x) && std::isfinite(onReference.inverseDistance));
}

TEST(Parallax, EnvironmentSamplesKeepInfiniteDistancesWithoutNaN) {
    const VMFMixture target = mixtureOf({VMFLobe{directionFromDegrees(10, 10), 80.0f, 1.0f}});
    auto samples = drawWeightedSamples(target, blurredProposal(target), 4000, 5,
                                       1.0f, glm::vec3(3.0f, -2.0f, 1.0f));
    FitRandom random(9);
    for (auto& sample : samples) {
        sample.position += glm::vec3{random.nextFloat(), random.nextFloat(), random.nextFloat()};
    }
    RegionFitState state;
    initializeRegion(state, FitConfig{}, glm::vec3(3.5f, -1.5f, 1.5f));
    const RegionBounds bounds{glm::vec3(3.0f, -2.0f, 1.0f), glm::vec3(4.0f, -1.0f, 2.0f)};
    ASSERT_TRUE(fitRegionBatch(state, samples, bounds, FitConfig{}, 1).updated);
    EXPECT_TRUE(mixtureIsNormalizedAndFinite(state.mixture));
    for (int k = 0; k < state.mixture.lobeCount; ++k) EXPECT_TRUE(std::isinf(state.mixture.distance[k]));
    const VMFMixture warped = warpMixture(state.mixture, state.referencePoint, bounds.lower);
    EXPECT_TRUE(mixtureIsNormalizedAndFinite(warped));
}

}  // namespace
}  // namespace fit_test
