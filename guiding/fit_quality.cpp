#include "guiding/fit_quality.h"

#include <algorithm>
#include <cmath>

#include "guiding/fit_random.h"
#include "guiding/vmf_lobe.h"
#include "guiding/vmm_math.h"

namespace guiding {
namespace {

glm::vec3 uniformSphereDirection(float u, float v) {
    const float z = 1.0f - 2.0f * u;
    const float radius = std::sqrt(std::max(0.0f, 1.0f - z * z));
    const float phi = 2.0f * kPi * v;
    return {radius * std::cos(phi), radius * std::sin(phi), z};
}

// mean and standard error of integrand(p, q) / h over directions drawn from h.
template <typename Integrand>
DivergenceEstimate estimate(const VMFMixture& fitted, const DirectionalPdf& targetPdf,
                            const DirectionalSampler& targetSampler, int sampleCount,
                            uint64_t seed, Integrand integrand) {
    const bool withTarget = static_cast<bool>(targetSampler);
    const double strategies = withTarget ? 3.0 : 2.0;
    FitRandom random(seed);
    const int count = std::max(1, sampleCount);
    double sum = 0.0, sumSquares = 0.0;
    for (int n = 0; n < count; ++n) {
        // Pick a strategy, then a direction from it (one-sample defensive mixture).
        const double pick = random.nextDouble() * strategies;
        const glm::vec3 u{random.nextFloat(), random.nextFloat(), random.nextFloat()};  // braces: in order
        glm::vec3 direction;
        if (pick < 1.0) {
            direction = sampleMixture(fitted, u);
        } else if (pick < 2.0) {
            direction = uniformSphereDirection(u.y, u.z);
        } else {
            direction = glm::normalize(targetSampler(u));
        }
        const double q = mixturePdf(fitted, direction);
        const double p = std::max(0.0, targetPdf(direction));
        const double h = (q + static_cast<double>(kInvFourPi) + (withTarget ? p : 0.0)) /
                         strategies;
        const double value = integrand(p, q) / h;
        sum += value;
        sumSquares += value * value;
    }
    const double mean = sum / count;
    const double variance = std::max(0.0, sumSquares / count - mean * mean);
    return {mean, std::sqrt(variance / count)};
}

}  // namespace

DivergenceEstimate chiSquareDivergence(const VMFMixture& fitted, const DirectionalPdf& targetPdf,
                                       const DirectionalSampler& targetSampler,
                                       int sampleCount, uint64_t seed) {
    // Eq. 19: integral (p - q)^2 / q.
    return estimate(fitted, targetPdf, targetSampler, sampleCount, seed, [](double p, double q) {
            return q > 0.0 ? (p - q) * (p - q) / q : (p > 0.0 ? HUGE_VAL : 0.0);
        });
}

DivergenceEstimate klDivergence(const VMFMixture& fitted, const DirectionalPdf& targetPdf,
                                const DirectionalSampler& targetSampler, int sampleCount,
                                uint64_t seed) {
    return estimate(fitted, targetPdf, targetSampler, sampleCount, seed,
                    [](double p, double q) {
                        if (p <= 0.0) return 0.0;
                        return q > 0.0 ? p * std::log(p / q) : HUGE_VAL;
                    });
}

DivergenceEstimate chiSquareDivergence(const VMFMixture& fitted, const VMFMixture& target,
                                       int sampleCount, uint64_t seed) {
    return chiSquareDivergence(
        fitted, [&target](glm::vec3 direction) { return double(mixturePdf(target, direction)); },
        [&target](glm::vec3 u) { return sampleMixture(target, u); }, sampleCount, seed);
}

DivergenceEstimate klDivergence(const VMFMixture& fitted, const VMFMixture& target,
                                int sampleCount, uint64_t seed) {
    return klDivergence(
        fitted, [&target](glm::vec3 direction) { return double(mixturePdf(target, direction)); },
        [&target](glm::vec3 u) { return sampleMixture(target, u); }, sampleCount, seed);
}

}  // namespace guiding
