#include "host/media/phase_function.h"

#include <algorithm>
#include <cmath>

#include "host/sampling.h"
#include "host/surface_interaction.h"

namespace pg {
namespace {

// Below this |g| the Henyey-Greenstein inversion loses its digits to cancellation; the phase
// function differs from isotropic by O(g) there, and the isotropic inversion is used for both
// sampling and evaluation so that value == pdf holds exactly.
constexpr float kIsotropicG = 1e-4f;

bool isotropic(const PhaseFunction& phase) {
    return phase.type == PhaseFunctionType::Isotropic || std::fabs(phase.g) < kIsotropicG;
}

}  // namespace

float phaseValue(const PhaseFunction& phase, float cosTheta) {
    if (isotropic(phase)) return kInv4Pi;
    const float g = phase.g;
    const float denominator = std::max(1.0f + g * g - 2.0f * g * std::clamp(cosTheta, -1.0f, 1.0f), 1e-12f);
    return kInv4Pi * (1.0f - g * g) / (denominator * std::sqrt(denominator));
}

float samplePhaseCosine(const PhaseFunction& phase, float u) {
    if (isotropic(phase)) return 2.0f * u - 1.0f;  // increasing in u, as the formula below
    // Inverse CDF of Henyey-Greenstein in the cosine (pbrt-v3 SampleHG, written for travel
    // directions): cos = (1 + g^2 - ((1 - g^2) / (1 - g + 2 g u))^2) / (2 g).
    const float g = phase.g;
    const float ratio = (1.0f - g * g) / (1.0f - g + 2.0f * g * u);
    return std::clamp((1.0f + g * g - ratio * ratio) / (2.0f * g), -1.0f, 1.0f);
}

glm::vec3 samplePhase(const PhaseFunction& phase, const glm::vec3& wIn, glm::vec2 u, float* pdf) {
    const float cosTheta = samplePhaseCosine(phase, u.x);
    const float sinTheta = std::sqrt(std::max(0.0f, 1.0f - cosTheta * cosTheta));
    const float phi = 2.0f * kPi * u.y;
    const ShadingFrame frame = ShadingFrame::fromNormal(wIn);
    const glm::vec3 wOut = glm::normalize(
        frame.toWorld(glm::vec3(sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta)));
    *pdf = phaseValue(phase, cosTheta);
    return wOut;
}

}  // namespace pg
