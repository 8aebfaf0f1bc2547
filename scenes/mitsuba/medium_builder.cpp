#include "scenes/mitsuba/medium_builder.h"

#include <cmath>
#include <string>

#include "scenes/mitsuba/material_tables.h"
#include "scenes/mitsuba/plugin_properties.h"
#include "scenes/mitsuba/texture_builder.h"

namespace pg::mitsuba {
namespace {

// Mitsuba 0.6 multiplies its preset table by 100 (lookupMaterial), whatever the documentation
// says about units of 1/mm.
constexpr float kPresetFactor = 100.0f;

// A medium coefficient: a colour, or Mitsuba 3's constant volume around one.
Rgb getCoefficient(BuildContext& context, PluginProperties& plugin, const std::string& name,
                   Rgb fallback, bool bounded) {
    PluginParameter* parameter = plugin.find(name);
    if (parameter == nullptr) return fallback;
    if (parameter->value->tag != "volume") return getColorParameter(context, plugin, name, fallback, bounded);
    PluginProperties volume(*parameter->value, context);
    if (volume.type() != "constvolume")
        volume.fail("only 'constvolume' volumes are supported (homogeneous media); '" +
                    volume.type() + "' would make the medium heterogeneous");
    const Rgb value = getColorParameter(context, volume, "value", Rgb(0.75f), bounded);
    volume.reportUnused();
    return value;
}

void readPhaseFunction(BuildContext& context, PluginProperties& plugin, Medium* medium) {
    std::vector<const XmlNode*> phases = plugin.takeNested("phase");
    if (PluginParameter* named = plugin.find("phase")) phases.push_back(named->value);
    if (phases.size() > 1) plugin.fail("has more than one phase function");
    if (phases.empty()) return;  // isotropic
    BuildContext::CycleGuard guard(context, *phases[0]);
    PluginProperties phase(*phases[0], context);
    if (phase.type() == "isotropic") {
        medium->phase = PhaseFunctionType::Isotropic;
    } else if (phase.type() == "hg") {
        medium->phase = PhaseFunctionType::HenyeyGreenstein;
        medium->g = phase.getFloat("g", 0.8f);  // both dialects' default
        if (!(medium->g > -1.0f && medium->g < 1.0f))
            phase.fail(*phase.find("g"), "must be in (-1, 1), got " + std::to_string(medium->g));
    } else {
        phase.fail("unsupported phase function (supported: isotropic, hg)");
    }
    phase.reportUnused();
}

// Mitsuba 0.6's homogeneous medium (see the header for its defaults and quirks).
void readLegacyCoefficients(BuildContext& context, PluginProperties& plugin, Medium* medium) {
    const MediumPreset* preset = lookupMediumPreset("Skin1");
    const bool hasAS = plugin.has("sigma_a") || plugin.has("sigma_s");
    const bool hasTAlbedo = plugin.has("sigma_t") || plugin.has("albedo");
    if (PluginParameter* material = plugin.find("material")) {
        if (hasAS || hasTAlbedo)
            plugin.fail(*material, "give either a material preset or coefficients, not both");
        const std::string name = plugin.getString("material", "");
        preset = lookupMediumPreset(name);
        if (preset == nullptr)
            plugin.fail(*material, "unknown medium preset '" + name + "' (known: " +
                                       mediumPresetList() + ")");
    }
    if (hasAS && hasTAlbedo)
        plugin.fail("give either sigmaA and sigmaS or sigmaT and albedo, not both");
    Rgb sigmaS = preset->sigmaS * kPresetFactor;
    Rgb sigmaA = preset->sigmaA * kPresetFactor;
    if (hasTAlbedo) {
        const Rgb sigmaTDefault = sigmaS + sigmaA;
        Rgb albedoDefault(0.0f);
        for (int c = 0; c < 3; ++c)
            albedoDefault[c] = sigmaTDefault[c] > 0.0f ? sigmaS[c] / sigmaTDefault[c] : 0.0f;
        const Rgb sigmaT = getCoefficient(context, plugin, "sigma_t", sigmaTDefault, false);
        const Rgb albedo = getCoefficient(context, plugin, "albedo", albedoDefault, true);
        sigmaS = albedo * sigmaT;
        sigmaA = sigmaT - sigmaS;
    } else {
        sigmaA = getCoefficient(context, plugin, "sigma_a", sigmaA, false);
        sigmaS = getCoefficient(context, plugin, "sigma_s", sigmaS, false);
    }
    const float scale = plugin.getFloat("scale", 1.0f);
    if (!(scale >= 0.0f) || !std::isfinite(scale))
        plugin.fail(*plugin.find("scale"), "must be finite and >= 0");
    for (const char* deprecated : {"density_multiplier", "size_multiplier"})
        if (PluginParameter* old = plugin.find(deprecated))
            plugin.fail(*old, "is deprecated in Mitsuba 0.6 (use 'scale')");
    // The medium's own mean cosine: sigma_s becomes the reduced (1 - g) sigma_s.
    const Rgb g = getCoefficient(context, plugin, "g", preset->g, false);
    for (int c = 0; c < 3; ++c)
        if (!(g[c] > -1.0f && g[c] < 1.0f)) plugin.fail(*plugin.find("g"), "must be in (-1, 1)");
    medium->sigmaA = sigmaA * scale;
    medium->sigmaS = sigmaS * scale * (Rgb(1.0f) - g);
    // Free-flight sampling strategies: they change the noise, not the image (ours is spectral
    // MIS, 0.6's default 'balance').
    bool strategyGiven = false;
    for (const char* option : {"strategy", "channel", "monochromatic", "sampling_density",
                               "medium_sampling_weight"}) {
        if (plugin.find(option) != nullptr) strategyGiven = true;
    }
    if (strategyGiven)
        context.warnOnce("medium-strategy", plugin.where() + ": free-flight sampling options "
                         "(strategy, channel, ...) are ignored: they change the noise, not the "
                         "image; ours samples every channel (Mitsuba's 'balance')");
}

// Mitsuba 3's homogeneous medium.
void readCoefficients(BuildContext& context, PluginProperties& plugin, Medium* medium) {
    for (const char* legacy : {"sigma_a", "sigma_s", "material"})
        if (PluginParameter* old = plugin.find(legacy))
            plugin.fail(*old, "is a Mitsuba 0.6 parameter; Mitsuba 3's homogeneous medium takes "
                              "'albedo' and 'sigma_t' (or declare the scene version 0.6.0)");
    const Rgb albedo = getCoefficient(context, plugin, "albedo", Rgb(0.75f), true);
    const Rgb sigmaT = getCoefficient(context, plugin, "sigma_t", Rgb(1.0f), false);
    const float scale = plugin.getFloat("scale", 1.0f);
    if (!(scale >= 0.0f) || !std::isfinite(scale))
        plugin.fail(*plugin.find("scale"), "must be finite and >= 0");
    plugin.getBoolean("has_spectral_extinction", true);  // RGB extinction either way
    if (!plugin.getBoolean("sample_emitters", true))
        context.warnOnce("medium-sample-emitters",
                         plugin.where() + ": sample_emitters=false is ignored: it changes the "
                         "noise, not the image; medium vertices always sample emitters");
    medium->sigmaS = albedo * sigmaT * scale;
    medium->sigmaA = sigmaT * scale - medium->sigmaS;
}

}  // namespace

int32_t buildMedium(BuildContext& context, const XmlNode& node) {
    if (auto it = context.mediaByNode.find(&node); it != context.mediaByNode.end()) return it->second;
    BuildContext::CycleGuard guard(context, node);
    PluginProperties plugin(node, context);
    if (plugin.type() != "homogeneous")
        plugin.fail("unsupported medium type (supported: homogeneous); heterogeneous media are "
                    "not supported");
    Medium medium;
    medium.name = node.attribute("id", "medium@" + node.location.str());
    medium.source = node.location;
    if (context.isLegacyDialect()) readLegacyCoefficients(context, plugin, &medium);
    else readCoefficients(context, plugin, &medium);
    for (int c = 0; c < 3; ++c) {
        if (!(medium.sigmaA[c] >= 0.0f) || !(medium.sigmaS[c] >= 0.0f) ||
            !std::isfinite(medium.sigmaA[c]) || !std::isfinite(medium.sigmaS[c]))
            plugin.fail("coefficients must be finite and >= 0 (sigma_a " +
                        std::to_string(medium.sigmaA[c]) + ", sigma_s " +
                        std::to_string(medium.sigmaS[c]) + " in channel " + std::to_string(c) +
                        "; an albedo above 1?)");
    }
    readPhaseFunction(context, plugin, &medium);
    plugin.reportUnused();
    const int32_t index = context.scene.addMedium(medium);
    context.mediaByNode.emplace(&node, index);
    return index;
}

}  // namespace pg::mitsuba
