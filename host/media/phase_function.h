// Phase functions of the homogeneous media (Mitsuba's `isotropic` and `hg`), as pure functions
// of the cosine between the direction the light travelled before scattering and after it:
//
//   p(cos) = (1 - g^2) / (4 pi (1 + g^2 - 2 g cos)^(3/2))      (Henyey & Greenstein 1941)
//
// so g > 0 scatters forwards (cos = 1 is the unscattered direction), as in Mitsuba 0.6 and 3
// (which write it with the reversed incident direction and + 2 g cos). g = 0 is isotropic,
// 1 / (4 pi). Sampling inverts the CDF exactly: the sample's value over its pdf is 1.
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
