#include "scenes/mitsuba/material_tables.h"

#include <cctype>
#include <cstring>
#include <string>

namespace pg::mitsuba {
namespace {

struct NamedIor {
    const char* name;
    float ior;
};

// Mitsuba's table of named IORs (documented with the dielectric plugin).
constexpr NamedIor kNamedIors[] = {
    {"vacuum", 1.0f},          {"helium", 1.000036f},        {"hydrogen", 1.000132f},
    {"air", 1.000277f},        {"carbon dioxide", 1.00045f}, {"water", 1.3330f},
    {"acetone", 1.36f},        {"ethanol", 1.361f},          {"carbon tetrachloride", 1.461f},
    {"glycerol", 1.4729f},     {"benzene", 1.501f},          {"silicone oil", 1.52045f},
    {"bromine", 1.661f},       {"water ice", 1.31f},         {"fused quartz", 1.458f},
    {"pyrex", 1.470f},         {"acrylic glass", 1.49f},     {"polypropylene", 1.49f},
    {"bk7", 1.5046f},          {"sodium chloride", 1.544f},  {"amber", 1.55f},
    {"pet", 1.5750f},          {"diamond", 2.419f},
};

// RGB reductions of the measured spectral complex IORs that Mitsuba ships for its conductor
// presets (the same reductions other RGB renderers use, e.g. Tungsten; veach-mis writes the Cu
// entry out by hand). "Fe" is not a Mitsuba preset; it is iron sampled at 650/550/450 nm.
const ConductorPreset kConductorPresets[] = {
    {"none", {0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f}},
    {"Ag", {0.155265f, 0.116723f, 0.138381f}, {4.828343f, 3.122246f, 2.146950f}},
    {"Al", {1.657460f, 0.880369f, 0.521229f}, {9.223869f, 6.269523f, 4.837001f}},
    {"Au", {0.143119f, 0.374957f, 1.442479f}, {3.983160f, 2.385721f, 1.603215f}},
    {"Be", {4.185059f, 3.185060f, 2.784091f}, {3.835440f, 3.010126f, 2.869009f}},
    {"Cr", {4.369683f, 2.916702f, 1.654701f}, {5.206434f, 4.231365f, 3.754947f}},
    {"Cu", {0.200438f, 0.924033f, 1.102212f}, {3.912949f, 2.452848f, 2.142188f}},
    {"Fe", {2.911400f, 2.949700f, 2.584500f}, {3.089300f, 2.931800f, 2.767000f}},
    {"Hg", {2.398931f, 1.440025f, 0.909551f}, {6.327627f, 4.371941f, 3.421790f}},
    {"Ir", {3.086410f, 2.082194f, 1.617887f}, {5.592151f, 4.067176f, 3.267261f}},
    {"K", {0.064049f, 0.046410f, 0.038184f}, {2.104216f, 1.348936f, 0.913211f}},
    {"Li", {0.265787f, 0.195610f, 0.220920f}, {3.540174f, 2.311131f, 1.668593f}},
    {"Mo", {4.483701f, 3.525458f, 2.776077f}, {4.111131f, 3.420872f, 3.150603f}},
    {"Na", {0.060267f, 0.056141f, 0.061991f}, {3.179291f, 2.112480f, 1.579094f}},
    {"Na_palik", {0.060267f, 0.056141f, 0.061991f}, {3.179291f, 2.112480f, 1.579094f}},
    {"Nb", {3.420135f, 2.790192f, 2.395586f}, {3.441382f, 2.737644f, 2.579913f}},
    {"Ni", {2.367275f, 1.663358f, 1.467055f}, {4.498833f, 3.050164f, 2.345427f}},
    {"Ni_palik", {2.367275f, 1.663358f, 1.467055f}, {4.498833f, 3.050164f, 2.345427f}},
    {"Rh", {2.585795f, 1.860187f, 1.554428f}, {6.782293f, 4.702950f, 3.976089f}},
    {"Ta", {2.062585f, 2.393092f, 2.628068f}, {2.408047f, 1.741371f, 1.947038f}},
    {"V", {4.277513f, 3.513154f, 2.761126f}, {3.491184f, 2.889358f, 3.111697f}},
    {"W", {4.370703f, 3.300297f, 2.998267f}, {3.500678f, 2.604865f, 2.273193f}},
};

}  // namespace

namespace {

std::string lowercase(std::string text) {
    for (char& c : text) c = char(std::tolower((unsigned char)c));
    return text;
}

}  // namespace

// Mitsuba (0.6 lookupIOR, 3 lookup_ior) lower-cases the name before the table lookup.
bool lookupNamedIor(const std::string& name, float* ior) {
    const std::string key = lowercase(name);
    for (const NamedIor& entry : kNamedIors) {
        if (key == entry.name) {
            *ior = entry.ior;
            return true;
        }
    }
    return false;
}

std::string namedIorList() {
    std::string list;
    for (const NamedIor& entry : kNamedIors) list += (list.empty() ? "" : ", ") + std::string(entry.name);
    return list;
}

// Element names as Mitsuba's data files spell them (case matters: "Cu", not "cu"); "none" in any
// case, as Mitsuba 0.6 compares it lower-cased.
const ConductorPreset* lookupConductorPreset(const std::string& name) {
    for (const ConductorPreset& preset : kConductorPresets)
        if (name == preset.name) return &preset;
    if (lowercase(name) == "none") return &kConductorPresets[0];
    return nullptr;
}

std::string conductorPresetList() {
    std::string list;
    for (const ConductorPreset& preset : kConductorPresets)
        list += (list.empty() ? "" : ", ") + std::string(preset.name);
    return list;
}

}  // namespace pg::mitsuba
