// Synthetic training data with a known incident-radiance distribution, for the field's tests,
// the benchmark and the sample-file tools: a mixture of vMF emitters, each either at infinity (a
// fixed direction) or at a point (seen from x in direction normalize(o - x): parallax, Sec. 4.3).
// The normalised target pdf at x is the mixture sum_k w_k v(w | mu_k(x), kappa_k) (weights
// normalised), and a sample's radiance equals that pdf, so the ideal fit is the target itself.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "guiding/position_statistics.h"
#include "guiding/training_sample.h"
#include "guiding/vmm.h"

namespace guiding {

struct SyntheticEmitter {
    bool atInfinity = true;
    glm::vec3 directionOrPosition{0.0f, 0.0f, 1.0f};  // unit direction, or world position
    float kappa = 50.0f;
    float weight = 1.0f;
};

struct SyntheticTarget {
    std::vector<SyntheticEmitter> emitters;  // at most kMaxLobes; weights need not sum to 1

    // The target as a mixture at point x (lobes pointing at the emitters, weights normalised).
    VMFMixture mixtureAt(const glm::vec3& x) const;
    // Target density of direction w at x (integrates to 1 over the sphere).
    float pdf(const glm::vec3& x, const glm::vec3& direction) const;
    // Distance to the emitter contributing most along w (+inf for emitters at infinity).
    float distance(const glm::vec3& x, const glm::vec3& direction) const;
};

// `count` samples with positions uniform in `box`, directions drawn with probability
// targetFraction from the target and otherwise uniformly (pdf = the mixture of both, as a
// guided renderer with BSDF sampling would produce), radiance = target pdf, distance as above.
// Deterministic for (seed, firstIndex): sample i uses the random stream keyed by firstIndex + i.
std::vector<TrainingSample> generateSyntheticSamples(const SyntheticTarget& target,
                                                     const PositionBounds& box, size_t count,
                                                     uint64_t seed, float targetFraction = 0.5f,
                                                     uint64_t firstIndex = 0);

// A target of `lobeCount` emitters with directions spread by a spherical Fibonacci set (rotated
// by `seed`), kappas between 10 and 200 and unequal weights. With emitterDistance > 0 the
// emitters are points at that distance from `center` (parallax); otherwise at infinity.
SyntheticTarget makeMultiLobeTarget(int lobeCount, const glm::vec3& center,
                                    float emitterDistance, uint64_t seed);

}  // namespace guiding
