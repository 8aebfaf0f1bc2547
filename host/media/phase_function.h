// Phase functions of the homogeneous media (Mitsuba's `isotropic` and `hg`), the C++ face of
// shaders/shared/medium_shared.h (which gives the Henyey-Greenstein convention: a function of the
// cosine between the travel directions before and after scattering, g > 0 forwards).
#pragma once

#include <glm/glm.hpp>

#include "scenes/scene.h"

namespace pg {

// The phase function of one medium.
struct PhaseFunction {
    PhaseFunctionType type = PhaseFunctionType::Isotropic;
    float g = 0.0f;
    static PhaseFunction of(const Medium& medium) { return PhaseFunction{medium.phase, medium.g}; }
};

// Density per steradian of scattering by the angle whose cosine is cosTheta = dot(wIn, wOut),
// wIn the direction of travel before the scattering event and wOut after it.
float phaseValue(const PhaseFunction& phase, float cosTheta);

// A scattered direction for travel direction `wIn` (unit) from the two numbers `u` in
// [0, 1)^2; `*pdf` receives its density (equal to its phase value).
glm::vec3 samplePhase(const PhaseFunction& phase, const glm::vec3& wIn, glm::vec2 u, float* pdf);

// The cosine of the scattering angle that samplePhase draws for `u`: exposed for tests.
float samplePhaseCosine(const PhaseFunction& phase, float u);

}  // namespace pg
