#include "host/media/phase_function.h"

#include "shaders/shared/medium_shared.h"

namespace pg {

// Written once for both backends (shaders/shared/medium_shared.h).
float phaseValue(const PhaseFunction& phase, float cosTheta) {
    return pg_shared::pgPhaseValue(uint32_t(phase.type), phase.g, cosTheta);
}

float samplePhaseCosine(const PhaseFunction& phase, float u) {
    return pg_shared::pgSamplePhaseCosine(uint32_t(phase.type), phase.g, u);
}

glm::vec3 samplePhase(const PhaseFunction& phase, const glm::vec3& wIn, glm::vec2 u, float* pdf) {
    return pg_shared::pgSamplePhase(uint32_t(phase.type), phase.g, wIn, u, *pdf);
}

}  // namespace pg
