// Named constants that Mitsuba scenes use instead of numbers: the dielectric IOR names of
// Mitsuba's documentation ("bk7", "acrylic glass", ...) and the conductor presets
// (material="Cu") as RGB complex indices of refraction, and Mitsuba 0.6's participating-medium
// presets (homogeneous material="Ketchup").
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace pg::mitsuba {

struct ConductorPreset {
    const char* name;
    glm::vec3 eta;  // real part of the IOR per RGB channel
    glm::vec3 k;    // imaginary part (absorption) per RGB channel
};

// Looks up a named IOR ("water", "bk7", ...; case-sensitive, as in Mitsuba). Returns false when
// the name is unknown.
bool lookupNamedIor(const std::string& name, float* ior);
// The known IOR names, comma separated (for error messages).
std::string namedIorList();

// Looks up a conductor preset ("Cu", "Au", ..., "none" = a perfect mirror, eta 0 and k 1).
// Returns nullptr when the name is unknown.
const ConductorPreset* lookupConductorPreset(const std::string& name);
// The known preset names, comma separated (for error messages).
std::string conductorPresetList();

// A measured scattering medium of Mitsuba 0.6 (src/medium/materials.h: Jensen et al. 2001 and
// Narasimhan et al. 2006), as the table lists it: coefficients before Mitsuba's factor of 100,
// and the mean cosine g that reduces the scattering coefficient (Medium::Medium).
struct MediumPreset {
    const char* name;
    glm::vec3 sigmaS;
    glm::vec3 sigmaA;
    glm::vec3 g;
};

// Looks up a medium preset by name, ignoring case ("skin1", "Lowfat Milk"). Returns nullptr
// when the name is unknown.
const MediumPreset* lookupMediumPreset(const std::string& name);
// The known preset names, comma separated (for error messages).
std::string mediumPresetList();

}  // namespace pg::mitsuba
