#include "guiding/synthetic_samples.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "guiding/seed_hash.h"
#include "guiding/sphere_utils.h"
#include "guiding/vmf_lobe.h"
#include "guiding/vmm_math.h"

namespace guiding {

namespace {

glm::vec3 emitterMeanAt(const SyntheticEmitter& emitter, const glm::vec3& x) {
    if (emitter.atInfinity) return emitter.directionOrPosition;
    const glm::vec3 toEmitter = emitter.directionOrPosition - x;
    const float length = glm::length(toEmitter);
    return length > 0.0f ? toEmitter / length : glm::vec3(0.0f, 0.0f, 1.0f);
}

glm::vec3 uniformSphereDirection(float u0, float u1) {
    const float z = 1.0f - 2.0f * u0;
    const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    const float phi = 2.0f * kPi * u1;
    return glm::vec3(r * std::cos(phi), r * std::sin(phi), z);
}

}  // namespace

VMFMixture SyntheticTarget::mixtureAt(const glm::vec3& x) const {
    std::vector<VMFLobe> lobes;
    for (const SyntheticEmitter& emitter : emitters)
        lobes.push_back(VMFLobe{emitterMeanAt(emitter, x), emitter.kappa, emitter.weight});
    VMFMixture mixture{};
    makeMixture(lobes, mixture);
    normalizeWeights(mixture);
    return mixture;
}

float SyntheticTarget::pdf(const glm::vec3& x, const glm::vec3& direction) const {
    return mixturePdfScalar(mixtureAt(x), direction);
}

float SyntheticTarget::distance(const glm::vec3& x, const glm::vec3& direction) const {
    float best = -1.0f;
    float distanceOfBest = std::numeric_limits<float>::infinity();
    for (const SyntheticEmitter& emitter : emitters) {
        const VMFLobe lobe{emitterMeanAt(emitter, x), emitter.kappa, emitter.weight};
        const float value = vmfEvaluate(lobe, direction);
        if (value > best) {
            best = value;
            distanceOfBest = emitter.atInfinity
                                 ? std::numeric_limits<float>::infinity()
                                 : glm::length(emitter.directionOrPosition - x);
        }
    }
    return distanceOfBest;
}

std::vector<TrainingSample> generateSyntheticSamples(const SyntheticTarget& target,
                                                     const PositionBounds& box, size_t count,
                                                     uint64_t seed, float targetFraction,
                                                     uint64_t firstIndex) {
    std::vector<TrainingSample> samples(count);
    const glm::vec3 extent = box.extent();
    for (size_t i = 0; i < count; ++i) {
        const uint64_t sampleSeed = combineSeed(seed, firstIndex + i);
        auto u = [&](uint64_t stream) { return uniformFloat(sampleSeed, stream); };
        TrainingSample& sample = samples[i];
        sample.position = box.lower + extent * glm::vec3(u(0), u(1), u(2));
        const VMFMixture mixture = target.mixtureAt(sample.position);
        sample.direction = u(3) < targetFraction
                               ? sampleMixture(mixture, glm::vec3(u(4), u(5), u(6)))
                               : uniformSphereDirection(u(5), u(6));
        const float targetPdf = mixturePdfScalar(mixture, sample.direction);
        sample.pdf = targetFraction * targetPdf + (1.0f - targetFraction) * kInvFourPi;
        sample.radiance = targetPdf;
        sample.distance = target.distance(sample.position, sample.direction);
        sample.flags = TrainingSampleFlags::DirectLight;
    }
    return samples;
}

SyntheticTarget makeMultiLobeTarget(int lobeCount, const glm::vec3& center,
                                    float emitterDistance, uint64_t seed) {
    SyntheticTarget target;
    lobeCount = std::clamp(lobeCount, 1, kMaxLobes);
    const float goldenAngle = kPi * (3.0f - std::sqrt(5.0f));
    const float rotation = 2.0f * kPi * uniformFloat(seed, 0);
    for (int k = 0; k < lobeCount; ++k) {
        // Spherical Fibonacci point k of lobeCount.
        const float z = 1.0f - (2.0f * k + 1.0f) / static_cast<float>(lobeCount);
        const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
        const float phi = goldenAngle * k + rotation;
        const glm::vec3 direction(r * std::cos(phi), r * std::sin(phi), z);
        SyntheticEmitter emitter;
        emitter.kappa = 10.0f + 190.0f * uniformFloat(seed, 1 + 2 * k);
        emitter.weight = 0.5f + uniformFloat(seed, 2 + 2 * k);
        if (emitterDistance > 0.0f) {
            emitter.atInfinity = false;
            emitter.directionOrPosition = center + emitterDistance * direction;
        } else {
            emitter.directionOrPosition = direction;
        }
        target.emitters.push_back(emitter);
    }
    return target;
}

}  // namespace guiding
