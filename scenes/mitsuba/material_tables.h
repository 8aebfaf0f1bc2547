// Named constants that Mitsuba scenes use instead of numbers: the dielectric IOR names of
// Mitsuba's documentation ("bk7", "acrylic glass", ...) and the conductor presets
// (material="Cu") as RGB complex indices of refraction.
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

}  // namespace pg::mitsuba
