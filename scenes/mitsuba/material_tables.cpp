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
// presets, every name Mitsuba's data/ior folder has (the same reductions other RGB renderers
// use, e.g. Tungsten, kept as they come: a few are slightly negative where the measured k is ~0,
// and AlSb's red eta, which the Fresnel term handles; veach-mis writes the Cu entry out by hand).
// "Na", "Ni", "V" are Tungsten's names for Mitsuba's "*_palik"; "Fe" is not a Mitsuba preset, it
// is iron sampled at 650/550/450 nm.
const ConductorPreset kConductorPresets[] = {
    {"none", {0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f}},
    {"a-C", {2.944100f, 2.227150f, 1.968167f}, {0.887433f, 0.799322f, 0.815286f}},
    {"Ag", {0.155265f, 0.116723f, 0.138381f}, {4.828343f, 3.122246f, 2.146950f}},
    {"Al", {1.657460f, 0.880369f, 0.521229f}, {9.223869f, 6.269523f, 4.837001f}},
    {"AlAs", {3.605102f, 3.232937f, 2.217561f}, {0.000667f, -0.000500f, 0.007426f}},
    {"AlSb", {-0.048523f, 4.142755f, 4.669769f}, {-0.036374f, 0.093767f, 1.300739f}},
    {"Au", {0.143119f, 0.374957f, 1.442479f}, {3.983160f, 2.385721f, 1.603215f}},
    {"Be", {4.185059f, 3.185060f, 2.784091f}, {3.835440f, 3.010126f, 2.869009f}},
    {"Cr", {4.369683f, 2.916702f, 1.654701f}, {5.206434f, 4.231365f, 3.754947f}},
    {"CsI", {2.144903f, 1.702316f, 1.662419f}, {0.000000f, 0.000000f, 0.000000f}},
    {"Cu", {0.200438f, 0.924033f, 1.102212f}, {3.912949f, 2.452848f, 2.142188f}},
    {"Cu2O", {3.549283f, 2.952062f, 2.736920f}, {0.113218f, 0.194666f, 0.600168f}},
    {"CuO", {3.245382f, 2.449629f, 2.197411f}, {0.520274f, 0.570737f, 0.717225f}},
    {"d-C", {2.711252f, 2.318581f, 2.228857f}, {0.000000f, 0.000000f, 0.000000f}},
    {"Fe", {2.911400f, 2.949700f, 2.584500f}, {3.089300f, 2.931800f, 2.767000f}},
    {"Hg", {2.398931f, 1.440025f, 0.909551f}, {6.327627f, 4.371941f, 3.421790f}},
    {"HgTe", {4.779527f, 3.230998f, 2.660025f}, {1.631983f, 1.580819f, 1.729575f}},
    {"Ir", {3.086410f, 2.082194f, 1.617887f}, {5.592151f, 4.067176f, 3.267261f}},
    {"K", {0.064049f, 0.046410f, 0.038184f}, {2.104216f, 1.348936f, 0.913211f}},
    {"Li", {0.265787f, 0.195610f, 0.220920f}, {3.540174f, 2.311131f, 1.668593f}},
    {"MgO", {2.089589f, 1.650722f, 1.594876f}, {0.000000f, 0.000000f, 0.000000f}},
    {"Mo", {4.483701f, 3.525458f, 2.776077f}, {4.111131f, 3.420872f, 3.150603f}},
    {"Na", {0.060267f, 0.056141f, 0.061991f}, {3.179291f, 2.112480f, 1.579094f}},
    {"Na_palik", {0.060267f, 0.056141f, 0.061991f}, {3.179291f, 2.112480f, 1.579094f}},
    {"Nb", {3.420135f, 2.790192f, 2.395586f}, {3.441382f, 2.737644f, 2.579913f}},
    {"Ni", {2.367275f, 1.663358f, 1.467055f}, {4.498833f, 3.050164f, 2.345427f}},
    {"Ni_palik", {2.367275f, 1.663358f, 1.467055f}, {4.498833f, 3.050164f, 2.345427f}},
    {"Rh", {2.585795f, 1.860187f, 1.554428f}, {6.782293f, 4.702950f, 3.976089f}},
    {"Se", {4.059261f, 2.842695f, 2.820758f}, {0.754379f, 0.638515f, 0.521587f}},
    {"Se-e", {5.724272f, 4.165399f, 4.081610f}, {0.871375f, 1.105285f, 1.564779f}},
    {"SiC", {3.172345f, 2.525968f, 2.479362f}, {0.000001f, -0.000001f, 0.000010f}},
    {"SnTe", {4.525187f, 1.981153f, 1.281682f}, {0.000000f, 0.000000f, 0.000000f}},
    {"Ta", {2.062585f, 2.393092f, 2.628068f}, {2.408047f, 1.741371f, 1.947038f}},
    {"Te", {7.390840f, 4.482103f, 2.637071f}, {3.256141f, 3.527391f, 3.292168f}},
    {"Te-e", {7.509040f, 4.296460f, 2.369873f}, {5.584208f, 4.947623f, 3.997515f}},
    {"ThF4", {1.830719f, 1.442227f, 1.387649f}, {0.000000f, 0.000000f, 0.000000f}},
    {"TiC", {3.700467f, 2.837436f, 2.582303f}, {3.265691f, 2.351559f, 2.172786f}},
    {"TiN", {1.648469f, 1.150448f, 1.379780f}, {3.368460f, 1.943489f, 1.102012f}},
    {"TiO2", {3.456620f, 2.801708f, 2.905149f}, {0.000103f, -0.000090f, 0.000636f}},
    {"TiO2-e", {3.106557f, 2.513155f, 2.582384f}, {0.000029f, -0.000025f, 0.000178f}},
    {"V", {4.277513f, 3.513154f, 2.761126f}, {3.491184f, 2.889358f, 3.111697f}},
    {"V_palik", {4.277513f, 3.513154f, 2.761126f}, {3.491184f, 2.889358f, 3.111697f}},
    {"VC", {3.657567f, 2.752730f, 2.532681f}, {3.068352f, 2.198669f, 1.963182f}},
    {"VN", {2.865601f, 2.119182f, 1.940077f}, {3.032326f, 2.056108f, 1.616293f}},
    {"W", {4.370703f, 3.300297f, 2.998267f}, {3.500678f, 2.604865f, 2.273193f}},
};

}  // namespace

namespace {

std::string lowercase(std::string text) {
    for (char& c : text) c = char(std::tolower((unsigned char)c));
    return text;
}

// The names of a table's entries, comma separated (for error messages).
template <typename Table>
std::string nameList(const Table& table) {
    std::string list;
    for (const auto& entry : table) list += (list.empty() ? "" : ", ") + std::string(entry.name);
    return list;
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

std::string namedIorList() { return nameList(kNamedIors); }

// Element names as Mitsuba's data files spell them (case matters: "Cu", not "cu"); "none" in any
// case, as Mitsuba 0.6 compares it lower-cased.
const ConductorPreset* lookupConductorPreset(const std::string& name) {
    for (const ConductorPreset& preset : kConductorPresets)
        if (name == preset.name) return &preset;
    if (lowercase(name) == "none") return &kConductorPresets[0];
    return nullptr;
}

std::string conductorPresetList() { return nameList(kConductorPresets); }

// Mitsuba 0.6's src/medium/materials.h, in its order and spelling ("Budweiser Beder" is
// Mitsuba's own typo). Jensen et al. 2001 first (g = 0), then Narasimhan et al. 2006.
const MediumPreset kMediumPresets[] = {
    {"Apple", {2.29f, 2.39f, 1.97f}, {0.0030f, 0.0034f, 0.046f}, {0.0f, 0.0f, 0.0f}},
    {"Chicken1", {0.15f, 0.21f, 0.38f}, {0.0015f, 0.077f, 0.19f}, {0.0f, 0.0f, 0.0f}},
    {"Chicken2", {0.19f, 0.25f, 0.32f}, {0.0018f, 0.088f, 0.20f}, {0.0f, 0.0f, 0.0f}},
    {"Cream", {7.38f, 5.47f, 3.15f}, {0.0002f, 0.0028f, 0.0163f}, {0.0f, 0.0f, 0.0f}},
    {"Ketchup", {0.18f, 0.07f, 0.03f}, {0.061f, 0.97f, 1.45f}, {0.0f, 0.0f, 0.0f}},
    {"Marble", {2.19f, 2.62f, 3.00f}, {0.0021f, 0.0041f, 0.0071f}, {0.0f, 0.0f, 0.0f}},
    {"Potato", {0.68f, 0.70f, 0.55f}, {0.0024f, 0.0090f, 0.12f}, {0.0f, 0.0f, 0.0f}},
    {"Skimmilk", {0.70f, 1.22f, 1.90f}, {0.0014f, 0.0025f, 0.0142f}, {0.0f, 0.0f, 0.0f}},
    {"Skin1", {0.74f, 0.88f, 1.01f}, {0.032f, 0.17f, 0.48f}, {0.0f, 0.0f, 0.0f}},
    {"Skin2", {1.09f, 1.59f, 1.79f}, {0.013f, 0.070f, 0.145f}, {0.0f, 0.0f, 0.0f}},
    {"Spectralon", {11.6f, 20.4f, 14.9f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}},
    {"Wholemilk", {2.55f, 3.21f, 3.77f}, {0.0011f, 0.0024f, 0.014f}, {0.0f, 0.0f, 0.0f}},
    {"Lowfat Milk", {13.1157f, 15.4445f, 17.9572f}, {0.00287f, 0.00575f, 0.01150f}, {0.932f, 0.902f, 0.859f}},
    {"Reduced Milk", {13.7335f, 15.6003f, 17.8007f}, {0.00256f, 0.00511f, 0.01278f}, {0.819f, 0.797f, 0.746f}},
    {"Regular Milk", {18.2052f, 20.3826f, 22.3698f}, {0.00153f, 0.00460f, 0.01993f}, {0.750f, 0.714f, 0.681f}},
    {"Espresso", {7.78262f, 8.13050f, 8.53875f}, {4.79838f, 6.57512f, 8.84925f}, {0.907f, 0.896f, 0.880f}},
    {"Mint Mocha Coffee", {3.51133f, 4.14383f, 5.59667f}, {3.77200f, 5.82283f, 7.82000f}, {0.910f, 0.907f, 0.914f}},
    {"Lowfat Soy Milk", {2.03838f, 2.32875f, 3.90281f}, {0.00144f, 0.00719f, 0.03594f}, {0.850f, 0.853f, 0.842f}},
    {"Regular Soy Milk", {4.66325f, 5.20183f, 8.74575f}, {0.00192f, 0.00958f, 0.06517f}, {0.873f, 0.858f, 0.832f}},
    {"Lowfat Chocolate Milk", {9.83710f, 11.4954f, 13.1629f}, {0.01150f, 0.03680f, 0.15640f}, {0.934f, 0.927f, 0.916f}},
    {"Regular Chocolate Milk", {10.5685f, 13.1416f, 15.2202f}, {0.01006f, 0.04313f, 0.14375f}, {0.862f, 0.838f, 0.806f}},
    {"Coke", {0.00254f, 0.00299f, 0.0f}, {0.10014f, 0.16503f, 0.24680f}, {0.965f, 0.972f, 0.0f}},
    {"Pepsi", {0.00083f, 0.00203f, 0.0f}, {0.09164f, 0.14158f, 0.20729f}, {0.926f, 0.979f, 0.0f}},
    {"Sprite", {0.00011f, 0.00014f, 0.00014f}, {0.00189f, 0.00183f, 0.00200f}, {0.943f, 0.953f, 0.952f}},
    {"Gatorade", {0.03668f, 0.04488f, 0.05742f}, {0.02479f, 0.01929f, 0.00888f}, {0.933f, 0.933f, 0.935f}},
    {"Chardonnay", {0.00021f, 0.00033f, 0.00048f}, {0.01078f, 0.01186f, 0.02400f}, {0.914f, 0.958f, 0.975f}},
    {"White Zinfandel", {0.00022f, 0.00033f, 0.00046f}, {0.01207f, 0.01618f, 0.01984f}, {0.919f, 0.943f, 0.972f}},
    {"Merlot", {0.00081f, 0.0f, 0.0f}, {0.11632f, 0.25191f, 0.29434f}, {0.974f, 0.0f, 0.0f}},
    {"Budweiser Beder", {0.00029f, 0.00055f, 0.00059f}, {0.01149f, 0.02491f, 0.05779f}, {0.917f, 0.956f, 0.982f}},
    {"Coors Light Beer", {0.00062f, 0.00127f, 0.0f}, {0.00616f, 0.01398f, 0.03498f}, {0.918f, 0.966f, 0.0f}},
    {"Clorox", {0.02731f, 0.03302f, 0.03695f}, {0.00335f, 0.01489f, 0.02630f}, {0.912f, 0.905f, 0.892f}},
    {"Apple Juice", {0.00257f, 0.00311f, 0.00413f}, {0.01296f, 0.02374f, 0.05218f}, {0.947f, 0.949f, 0.945f}},
    {"Cranberry Juice", {0.00196f, 0.00238f, 0.00301f}, {0.03944f, 0.09422f, 0.12426f}, {0.947f, 0.951f, 0.974f}},
    {"Grape Juice", {0.00138f, 0.0f, 0.0f}, {0.10404f, 0.23958f, 0.29325f}, {0.961f, 0.0f, 0.0f}},
    {"Ruby Grapefruit Juice", {0.15496f, 0.15391f, 0.15995f}, {0.08587f, 0.18314f, 0.25262f}, {0.929f, 0.929f, 0.931f}},
    {"White Grapefruit Juice", {0.50499f, 0.52742f, 0.75282f}, {0.01380f, 0.01883f, 0.05678f}, {0.548f, 0.545f, 0.565f}},
    {"Shampoo", {0.00797f, 0.00874f, 0.01127f}, {0.01411f, 0.04569f, 0.06172f}, {0.910f, 0.905f, 0.920f}},
    {"Strawberry Shampoo", {0.00215f, 0.00245f, 0.00253f}, {0.01449f, 0.05796f, 0.07582f}, {0.927f, 0.935f, 0.994f}},
    {"Head & Shoulders Shampoo", {0.26747f, 0.27696f, 0.29574f}, {0.08462f, 0.15688f, 0.20365f}, {0.911f, 0.896f, 0.884f}},
    {"Lemon Tea Powder", {0.74489f, 0.83823f, 1.00158f}, {2.42881f, 4.57573f, 7.21270f}, {0.946f, 0.946f, 0.949f}},
    {"Orange Juice Powder", {0.00193f, 0.00213f, 0.00226f}, {0.00145f, 0.00344f, 0.00786f}, {0.919f, 0.918f, 0.922f}},
    {"Pink Lemonade Powder", {0.00123f, 0.00133f, 0.00131f}, {0.00116f, 0.00237f, 0.00320f}, {0.902f, 0.902f, 0.904f}},
    {"Cappuccino Powder", {12.2094f, 16.4659f, 29.2727f}, {35.8441f, 49.5470f, 61.0844f}, {0.849f, 0.843f, 0.926f}},
    {"Salt Powder", {0.13805f, 0.15677f, 0.17865f}, {0.28415f, 0.32570f, 0.34148f}, {0.802f, 0.793f, 0.821f}},
    {"Sugar Powder", {0.00282f, 0.00315f, 0.00393f}, {0.01264f, 0.03105f, 0.05012f}, {0.921f, 0.919f, 0.931f}},
    {"Suisse Mocha Powder", {30.0848f, 33.4452f, 38.7191f}, {17.5020f, 27.0044f, 35.4334f}, {0.907f, 0.894f, 0.888f}},
    {"Pacific Ocean Surface Water", {0.00180f, 0.00183f, 0.00228f}, {0.03184f, 0.03132f, 0.03015f}, {0.902f, 0.825f, 0.914f}},
};

const MediumPreset* lookupMediumPreset(const std::string& name) {
    const std::string wanted = lowercase(name);
    for (const MediumPreset& preset : kMediumPresets)
        if (lowercase(preset.name) == wanted) return &preset;
    return nullptr;
}

std::string mediumPresetList() { return nameList(kMediumPresets); }

}  // namespace pg::mitsuba
