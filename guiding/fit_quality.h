// Monte Carlo estimates of how well a fitted mixture q matches a known target density p on the
// sphere: the Pearson chi-square divergence of Eq. 19, D = integral (p - q)^2 / q = E[p^2/q]-1
// (the normalised variance of sampling with q, i.e. what split/merge minimise), and the
// Kullback-Leibler divergence KL(p || q) = integral p log(p / q).
//
// Directions are drawn from the defensive mixture h = (q + p + u) / 3 (u uniform; the p term
// only when a target sampler is given, else h = (q + u) / 2) and each integral is estimated as
// mean(f / h). Deterministic for a given seed. Used by the fit tests and the field benchmark.
#pragma once

#include <cstdint>
#include <functional>

#include <glm/glm.hpp>

#include "guiding/vmm.h"

namespace guiding {

// Target density p(omega) over solid angle (normalised to 1 over the sphere), >= 0.
using DirectionalPdf = std::function<double(glm::vec3 direction)>;
// Draws a direction distributed as the target from three uniforms in [0, 1).
using DirectionalSampler = std::function<glm::vec3(glm::vec3 uniforms)>;

struct DivergenceEstimate {
    double value = 0.0;          // the estimate
    double standardError = 0.0;  // of the Monte Carlo mean (same units as value)
};

// Eq. 19: D_chi2(p || q) with q = `fitted` (weights normalised, as fitted; evaluated with
// mixturePdf). targetSampler may be empty ({}).
//   sampleCount: number of MC samples (>= 1).  seed: random stream.
DivergenceEstimate chiSquareDivergence(const VMFMixture& fitted, const DirectionalPdf& targetPdf,
                                       const DirectionalSampler& targetSampler,
                                       int sampleCount, uint64_t seed);

// KL(p || q), same conventions.
DivergenceEstimate klDivergence(const VMFMixture& fitted, const DirectionalPdf& targetPdf,
                                const DirectionalSampler& targetSampler, int sampleCount,
                                uint64_t seed);

// Convenience: the target as a (normalised) VMM, sampled with sampleMixture.
DivergenceEstimate chiSquareDivergence(const VMFMixture& fitted, const VMFMixture& target,
                                       int sampleCount, uint64_t seed);
DivergenceEstimate klDivergence(const VMFMixture& fitted, const VMFMixture& target,
                                int sampleCount, uint64_t seed);

}  // namespace guiding
