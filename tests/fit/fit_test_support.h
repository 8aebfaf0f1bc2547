// Shared helpers of the fitting tests: target mixtures, weighted samples drawn from a proposal
// that differs from the target (so the weights of Eq. 16 matter), lobe matching.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <glm/glm.hpp>

#include "guiding/fit_batch.h"
#include "guiding/fit_random.h"
#include "guiding/region_fit.h"
#include "guiding/sphere_utils.h"
#include "guiding/training_sample.h"
#include "guiding/vmf_lobe.h"
#include "guiding/vmm_math.h"

namespace fit_test {

using namespace guiding;

inline glm::vec3 directionFromDegrees(float thetaDegrees, float phiDegrees) {
    const float theta = glm::radians(thetaDegrees), phi = glm::radians(phiDegrees);
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

inline double angleDegrees(glm::vec3 a, glm::vec3 b) {
    const double cosine = glm::dot(glm::dvec3(glm::normalize(a)), glm::dvec3(glm::normalize(b)));
    return glm::degrees(safeAcos(cosine));
}

inline VMFMixture mixtureOf(const std::vector<VMFLobe>& lobes) {
    VMFMixture mixture;
    makeMixture(lobes, mixture);
    normalizeWeights(mixture);
    return mixture;
}

// Defensive proposal that differs from the target: half uniform, half the target's lobes
// blurred to kappa / 8 (so densities and weights vary strongly over the sphere).
inline VMFMixture blurredProposal(const VMFMixture& target) {
    std::vector<VMFLobe> lobes{VMFLobe{{0.0f, 0.0f, 1.0f}, 0.0f, 0.5f}};
    for (int k = 0; k < target.lobeCount && lobes.size() < static_cast<size_t>(kMaxLobes); ++k) {
        VMFLobe lobe = getLobe(target, k);
        lobe.kappa = lobe.kappa / 8.0f;
        lobe.weight = 0.5f * lobe.weight;
        lobes.push_back(lobe);
    }
    return mixtureOf(lobes);
}

// `count` samples at `position` with directions from `proposal`, pdf = proposal density and
// radiance = radianceScale * target density (distance +inf: environment-like).
inline std::vector<TrainingSample> drawWeightedSamples(const VMFMixture& target,
                                                       const VMFMixture& proposal, int count,
                                                       uint64_t seed, float radianceScale = 1.0f,
                                                       glm::vec3 position = glm::vec3(0.0f)) {
    FitRandom random(seed);
    std::vector<TrainingSample> samples;
    samples.reserve(static_cast<size_t>(count));
    for (int n = 0; n < count; ++n) {
        const glm::vec3 u{random.nextFloat(), random.nextFloat(), random.nextFloat()};
        TrainingSample sample;
        sample.position = position;
        sample.direction = sampleMixture(proposal, u);
        sample.pdf = mixturePdf(proposal, sample.direction);
        sample.radiance = radianceScale * mixturePdf(target, sample.direction);
        sample.distance = std::numeric_limits<float>::infinity();
        samples.push_back(sample);
    }
    return samples;
}

// Number of lobes with weight >= minWeight.
inline int significantLobeCount(const VMFMixture& mixture, float minWeight) {
    int count = 0;
    for (int k = 0; k < mixture.lobeCount; ++k) count += mixture.weight[k] >= minWeight ? 1 : 0;
    return count;
}

// Index of the lobe (weight >= minWeight) whose mean is closest to `direction`; -1 if none.
inline int nearestLobe(const VMFMixture& mixture, glm::vec3 direction, float minWeight) {
    int best = -1;
    double bestAngle = 1e30;
    for (int k = 0; k < mixture.lobeCount; ++k) {
        if (mixture.weight[k] < minWeight) continue;
        const double angle = angleDegrees(getLobe(mixture, k).mean, direction);
        if (angle < bestAngle) {
            bestAngle = angle;
            best = k;
        }
    }
    return best;
}

inline bool mixtureIsNormalizedAndFinite(const VMFMixture& mixture) {
    if (mixture.lobeCount < 1 || mixture.lobeCount > kMaxLobes) return false;
    double sum = 0.0;
    for (int k = 0; k < mixture.lobeCount; ++k) {
        const VMFLobe lobe = getLobe(mixture, k);
        if (!std::isfinite(lobe.weight) || !std::isfinite(lobe.kappa) || lobe.weight < 0.0f ||
            lobe.kappa < 0.0f || lobe.kappa > kMaxKappa || std::isnan(mixture.distance[k]) ||
            std::fabs(glm::length(lobe.mean) - 1.0f) > 1e-4f) {
            return false;
        }
        sum += lobe.weight;
    }
    return std::fabs(sum - 1.0) < 1e-5;
}

// Infinite bounds-free region config helpers.
inline RegionBounds unitBox() { return RegionBounds{glm::vec3(-0.5f), glm::vec3(0.5f)}; }

// `samples` prepared for the E-step kernels without parallax (reference point at the origin).
inline PreparedBatch preparedBatchOf(const std::vector<TrainingSample>& samples) {
    PreparedBatch batch;
    FitReport report;
    prepareBatch(samples, glm::vec3(0.0f), false, batch, report);
    return batch;
}

}  // namespace fit_test
