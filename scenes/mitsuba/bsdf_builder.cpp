#include "scenes/mitsuba/bsdf_builder.h"

#include <cctype>
#include <cmath>
#include <functional>

#include "scenes/mitsuba/material_tables.h"
#include "scenes/mitsuba/plugin_properties.h"
#include "scenes/mitsuba/texture_builder.h"
#include "scenes/mitsuba/value_parsing.h"
#include "scenes/scene_error.h"
#include "shaders/shared/blend_shared.h"
#include "shaders/shared/bsdf/principled.h"

namespace pg::mitsuba {
namespace {

constexpr const char* kSupportedTypes =
    "diffuse, difftrans, phong, ward, twosided, conductor, roughconductor, dielectric, "
    "thindielectric, roughdielectric, plastic, roughplastic, principled, principledthin, "
    "coating, roughcoating, "
    "blendbsdf, mask, bumpmap, normalmap";

Material buildMaterialValue(BuildContext& context, const XmlNode& bsdf);

// Applies a wrapper's change (two-sidedness, a normal or bump map) to `material`, or, for a
// blend, to copies of the materials it picks: a blend shades with one of them, so the change
// belongs to each (Mitsuba's twosided/bumpmap around a blendbsdf change both BSDFs it blends).
void wrapMaterial(BuildContext& context, Material& material,
                  const std::function<void(Material&)>& wrap) {
    if (material.type != MaterialType::Blend) {
        wrap(material);
        return;
    }
    for (int32_t& picked : material.blendMaterials) {
        Material copy = context.scene.materials[size_t(picked)];
        wrapMaterial(context, copy, wrap);
        picked = context.scene.addMaterial(copy);
    }
}

// Mitsuba's blendbsdf: two nested bsdfs and `weight` (a float or texture, default 0.5; 0 picks
// the first, 1 the second). A constant weight of 0 or 1 is the picked bsdf itself.
Material buildBlend(BuildContext& context, PluginProperties& plugin) {
    std::vector<const XmlNode*> inner = plugin.takeNested("bsdf");
    if (inner.size() != 2)
        plugin.fail("expects exactly two nested <bsdf>s, found " + std::to_string(inner.size()));
    const TextureId weight = buildColorParameter(context, plugin, "weight", Rgb(0.5f), true);
    Material blend;
    blend.type = MaterialType::Blend;
    blend.blendWeight = weight;
    blend.blendWeightIsAverage = context.isLegacyDialect();  // 0.6 averages the channels
    for (int side = 0; side < 2; ++side) {
        blend.blendMaterials[side] = buildMaterial(context, *inner[size_t(side)]);
        const Material& picked = context.scene.materials[size_t(blend.blendMaterials[side])];
        if (picked.opacity != kNone)
            plugin.fail("the nested bsdf at " + inner[size_t(side)]->location.str() +
                        " is a mask: a mask inside a blendbsdf is not supported (put the mask "
                        "around the blendbsdf)");
    }
    const Texture& texture = context.scene.textures[size_t(weight)];
    if (texture.type == TextureType::Constant) {
        const float w = pg_shared::pgBlendWeight(texture.value, blend.blendWeightIsAverage);
        if (w == 0.0f || w == 1.0f)
            return context.scene.materials[size_t(blend.blendMaterials[w == 0.0f ? 0 : 1])];
    }
    return blend;
}

float readIor(PluginProperties& plugin, const std::string& name, float fallback) {
    PluginParameter* parameter = plugin.find(name);
    if (!parameter) return fallback;
    const XmlNode& value = *parameter->value;
    float ior = 0.0f;
    const std::string& text = value.requireAttribute("value");
    if (value.tag == "float" || value.tag == "integer") {
        ior = parseFiniteFloat(text, parameter->node->location, plugin.label() + ": " + name);
    } else if (value.tag == "string") {
        if (!lookupNamedIor(text, &ior))
            plugin.fail(*parameter, "unknown IOR name '" + text + "' (known: " + namedIorList() + ")");
    } else {
        plugin.fail(*parameter, "expected <float> or <string>, found <" + value.tag + ">");
    }
    if (!(ior > 0.0f)) plugin.fail(*parameter, "IOR must be positive, got " + text);
    return ior;
}

void readAlphas(PluginProperties& plugin, Material& material, bool allowAnisotropy);

// Microfacet roughness and distribution: Mitsuba's `distribution` (default beckmann, as both
// Mitsuba 0.6 and 3 have it; case-insensitive, as 0.6 reads it), `alpha` or `alpha_u`/`alpha_v`.
void readRoughness(PluginProperties& plugin, Material& material, bool allowAnisotropy) {
    std::string distribution = plugin.getString("distribution", "beckmann");
    for (char& c : distribution) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (distribution == "beckmann") {
        material.distribution = MicrofacetDistribution::Beckmann;
    } else if (distribution == "ggx") {
        material.distribution = MicrofacetDistribution::Ggx;
    } else {
        plugin.fail(*plugin.find("distribution"),
                    "unsupported distribution '" + distribution + "' (supported: beckmann, ggx)");
    }
    plugin.getBoolean("sample_visible", true);  // we always sample visible normals
    readAlphas(plugin, material, allowAnisotropy);
}

// `alpha`, or `alpha_u` and `alpha_v` where anisotropy is allowed (default 0.1), each > 0.
void readAlphas(PluginProperties& plugin, Material& material, bool allowAnisotropy) {
    float alpha = plugin.getFloat("alpha", 0.1f);
    float alphaU = alpha, alphaV = alpha;
    if (plugin.has("alpha_u") || plugin.has("alpha_v")) {
        if (!allowAnisotropy)
            plugin.fail("anisotropic roughness (alpha_u/alpha_v) is not supported by " + plugin.type());
        if (plugin.has("alpha")) plugin.fail("give either 'alpha' or 'alpha_u'/'alpha_v', not both");
        alphaU = plugin.getFloat("alpha_u", 0.1f);
        alphaV = plugin.getFloat("alpha_v", 0.1f);
    }
    if (!(alphaU > 0.0f) || !(alphaV > 0.0f))
        plugin.fail("roughness alpha must be > 0 (use the smooth variant for a perfect specular)");
    material.alphaU = alphaU;
    material.alphaV = alphaV;
}

void readConductor(BuildContext& context, PluginProperties& plugin, Material& material) {
    if (plugin.has("eta") || plugin.has("k")) {
        if (plugin.has("material"))
            plugin.fail("give either 'material' or 'eta'/'k', not both");
        material.eta = getColorParameter(context, plugin, "eta", Rgb(0.0f), false);
        material.k = getColorParameter(context, plugin, "k", Rgb(1.0f), false);
    } else {
        // Mitsuba 0.6 defaults to copper, 3.x to a perfect mirror ("none").
        std::string fallback = context.isLegacyDialect() ? "Cu" : "none";
        std::string name = plugin.getString("material", fallback);
        const ConductorPreset* preset = lookupConductorPreset(name);
        if (!preset)
            plugin.fail(*plugin.find("material"), "unknown conductor '" + name +
                                                      "' (known: " + conductorPresetList() + ")");
        material.eta = preset->eta;
        material.k = preset->k;
    }
    // 0.6: extEta (outside medium) divides the complex IOR.
    if (auto extEta = plugin.findFloat("ext_eta")) {
        if (!(*extEta > 0.0f)) plugin.fail(*plugin.find("ext_eta"), "must be positive");
        material.eta /= *extEta;
        material.k /= *extEta;
    }
    material.specularReflectance =
        buildColorParameter(context, plugin, "specular_reflectance", Rgb(1.0f));
}

void readDielectric(BuildContext& context, PluginProperties& plugin, Material& material) {
    material.intIor = readIor(plugin, "int_ior", 1.5046f);
    material.extIor = readIor(plugin, "ext_ior", 1.000277f);
    material.specularReflectance =
        buildColorParameter(context, plugin, "specular_reflectance", Rgb(1.0f));
    material.specularTransmittance =
        buildColorParameter(context, plugin, "specular_transmittance", Rgb(1.0f));
}

// diffuse_reflectance (default 0.5) and specular_reflectance: plastics' default 1, Mitsuba 0.6's
// phong and ward 0.2.
void readDiffuseAndSpecular(BuildContext& context, PluginProperties& plugin, Material& material,
                            float specularDefault) {
    material.reflectance = buildColorParameter(context, plugin, "diffuse_reflectance", Rgb(0.5f));
    material.specularReflectance =
        buildColorParameter(context, plugin, "specular_reflectance", Rgb(specularDefault));
}

void readPlastic(BuildContext& context, PluginProperties& plugin, Material& material) {
    readDiffuseAndSpecular(context, plugin, material, 1.0f);
    material.intIor = readIor(plugin, "int_ior", 1.49f);  // polypropylene
    material.extIor = readIor(plugin, "ext_ior", 1.000277f);
    material.nonlinear = plugin.getBoolean("nonlinear", false);
}

const XmlNode& singleInnerBsdf(PluginProperties& plugin) {
    std::vector<const XmlNode*> inner = plugin.takeNested("bsdf");
    if (inner.empty()) plugin.fail("needs a nested <bsdf>");
    if (inner.size() > 1) plugin.fail("expects exactly one nested <bsdf>, found " +
                                      std::to_string(inner.size()));
    return *inner[0];
}

// Mitsuba 0.6's coating / roughcoating: a dielectric layer (int_ior default bk7, ext_ior air,
// which must differ; thickness default 1 in the inverse units of sigma_a, default 0;
// specular_reflectance default 1; roughcoating: distribution, default beckmann, and an
// isotropic alpha) over one nested bsdf, which may not be transmissive or coated itself. Around a
// blend the layer goes onto each bsdf the blend picks (the layer's value is linear in the bsdf
// below it).
Material buildCoating(BuildContext& context, PluginProperties& plugin, bool rough) {
    const XmlNode& inner = singleInnerBsdf(plugin);
    Coating coating;
    coating.type = rough ? CoatingType::Rough : CoatingType::Smooth;
    coating.intIor = readIor(plugin, "int_ior", 1.5046f);
    coating.extIor = readIor(plugin, "ext_ior", 1.000277f);
    if (coating.intIor == coating.extIor)
        plugin.fail("the interior and exterior indices of refraction must differ (both " +
                    std::to_string(coating.intIor) + ")");
    coating.thickness = plugin.getFloat("thickness", 1.0f);
    if (!(coating.thickness >= 0.0f) || !std::isfinite(coating.thickness))
        plugin.fail(*plugin.find("thickness"), "must be a finite value >= 0");
    coating.sigmaA = buildColorParameter(context, plugin, "sigma_a", Rgb(0.0f), false);
    coating.specularReflectance =
        buildColorParameter(context, plugin, "specular_reflectance", Rgb(1.0f));
    if (rough) {
        Material roughness;
        readRoughness(plugin, roughness, false);
        coating.alpha = roughness.alphaU;
        coating.distribution = roughness.distribution;
    }
    Material material = buildMaterialValue(context, inner);
    wrapMaterial(context, material, [&](Material& m) {
        if (m.coating.type != CoatingType::None)
            plugin.fail("a coating over another coating is not supported");
        if (m.type == MaterialType::Dielectric || m.type == MaterialType::ThinDielectric ||
            m.type == MaterialType::RoughDielectric || m.type == MaterialType::DiffuseTransmitter)
            plugin.fail("a coating over a transmissive bsdf (" + inner.location.str() +
                        ") is not supported");
        if (m.opacity != kNone)
            plugin.fail("a coating over a mask is not supported (put the mask around the coating)");
        if (m.type == MaterialType::Principled)
            plugin.fail("a coating over a principled bsdf is not supported (use its clearcoat)");
        if (m.type == MaterialType::PrincipledThin)
            plugin.fail("a coating over a principledthin (a transmissive sheet) is not supported");
        m.coating = coating;
    });
    return material;
}

// One of principled's texturable scalars (a <float>, colour or <texture>; Mitsuba's eval_1 reads
// it): kNone when absent, which resolveBsdfParams reads as Mitsuba's default. A constant must lie
// in [0, 1] (Mitsuba's documented range). `given` tells whether Mitsuba's get_flag sees the
// lobe as present: given, and not a <float> equal to 0.
TextureId readPrincipledScalar(BuildContext& context, PluginProperties& plugin, const char* name,
                               bool* given = nullptr) {
    if (given) *given = false;
    PluginParameter* parameter = plugin.find(name);
    if (!parameter) return kNone;
    const TextureId id = buildColorParameter(context, plugin, name, Rgb(0.0f), false);
    const Texture& texture = context.scene.textures[size_t(id)];
    if (texture.type == TextureType::Constant) {
        const Rgb v = texture.value;
        for (int c = 0; c < 3; ++c) {
            if (!(v[c] >= 0.0f && v[c] <= 1.0f))
                plugin.fail(*parameter, std::string("must lie in [0, 1], got ") +
                                            std::to_string(v[c]));
        }
    }
    if (given) {
        const bool zeroFloat = parameter->value->tag == "float" &&
                               texture.type == TextureType::Constant && texture.value.x == 0.0f;
        *given = !zeroFloat;
    }
    return id;
}

// An anisotropy of constant 0 is isotropic (Mitsuba's get_flag): the frame of the normal.
void dropIsotropicAnisotropy(const BuildContext& context, Principled& p) {
    if (p.anisotropic == kNone) return;
    const Texture& texture = context.scene.textures[size_t(p.anisotropic)];
    if (texture.type == TextureType::Constant && texture.value == Rgb(0.0f)) p.anisotropic = kNone;
}

// Principled sampling rates (default 1, Mitsuba's code): each finite and >= 0.
template <size_t N>
void readSamplingRates(PluginProperties& plugin, const std::pair<const char*, float*> (&rates)[N]) {
    for (const auto& [name, rate] : rates) {
        *rate = plugin.getFloat(name, 1.0f);
        if (!(*rate >= 0.0f) || !std::isfinite(*rate))
            plugin.fail(*plugin.find(name), "must be finite and >= 0");
    }
}

// Mitsuba 3's principled: base_color (default 0.5), the texturable scalars, `eta` or `specular`
// (default 0.5; not both) and the three sampling rates (default 1, as Mitsuba's code has them).
void readPrincipled(BuildContext& context, PluginProperties& plugin, Material& material) {
    material.type = MaterialType::Principled;
    material.reflectance = buildColorParameter(context, plugin, "base_color", Rgb(0.5f));
    Principled& p = material.principled;
    bool hasSpecTrans = false;
    p.roughness = readPrincipledScalar(context, plugin, "roughness");
    p.anisotropic = readPrincipledScalar(context, plugin, "anisotropic");
    p.metallic = readPrincipledScalar(context, plugin, "metallic");
    p.specTrans = readPrincipledScalar(context, plugin, "spec_trans", &hasSpecTrans);
    p.specTint = readPrincipledScalar(context, plugin, "spec_tint");
    p.sheen = readPrincipledScalar(context, plugin, "sheen");
    p.sheenTint = readPrincipledScalar(context, plugin, "sheen_tint");
    p.flatness = readPrincipledScalar(context, plugin, "flatness");
    p.clearcoat = readPrincipledScalar(context, plugin, "clearcoat");
    p.clearcoatGloss = readPrincipledScalar(context, plugin, "clearcoat_gloss");
    dropIsotropicAnisotropy(context, p);
    if (plugin.has("eta") && plugin.has("specular"))
        plugin.fail("give either 'eta' or 'specular', not both (they set the same index of refraction)");
    if (plugin.has("eta")) {
        p.eta = plugin.getFloat("eta", 1.5f);
        if (!(p.eta > 0.0f) || !std::isfinite(p.eta))
            plugin.fail(*plugin.find("eta"), "must be positive and finite");
        if (hasSpecTrans && p.eta == 1.0f) p.eta = 1.001f;  // Mitsuba: eta 1 cannot transmit
    } else {
        float specular = plugin.getFloat("specular", 0.5f);
        if (!(specular >= 0.0f && specular < 12.5f))
            plugin.fail(*plugin.find("specular"), "must lie in [0, 12.5) (eta = 2 / (1 - sqrt(0.08 "
                                                  "specular)) - 1), got " + std::to_string(specular));
        if (hasSpecTrans && specular == 0.0f) specular = 1e-3f;  // Mitsuba's nudge
        p.eta = pg_shared::pgPrincipledEtaFromSpecular(specular);
    }
    const std::pair<const char*, float*> rates[] = {
        {"diffuse_reflectance_sampling_rate", &p.diffuseRate},
        {"main_specular_sampling_rate", &p.specularRate},
        {"clearcoat_sampling_rate", &p.clearcoatRate}};
    readSamplingRates(plugin, rates);
    if (!(p.specularRate > 0.0f))
        plugin.fail(*plugin.find("main_specular_sampling_rate"),
                    "must be > 0 (the main specular lobe is sampled nowhere else)");
}

// A texture whose every value must be positive and finite (principledthin's eta: the sheet's
// Fresnel terms have no meaning at eta <= 0). Constants, bitmaps and checkerboards are checked
// value by value (bilinear lookups of positive texels stay positive); a mesh attribute's values
// are known only once the meshes are bound, so those render with eta clamped to 1e-3 where
// they are not positive, and the loader says so.
void requirePositiveTexture(BuildContext& context, PluginProperties& plugin, const char* name,
                            const Texture& texture) {
    auto bad = [](float value) { return !(value > 0.0f) || !std::isfinite(value); };
    const PluginParameter& parameter = *plugin.find(name);
    switch (texture.type) {
        case TextureType::Constant:
            for (int c = 0; c < 3; ++c)
                if (bad(texture.value[c])) plugin.fail(parameter, "must be positive and finite");
            return;
        case TextureType::Checkerboard:
            for (const Rgb& colour : {texture.color0, texture.color1})
                for (int c = 0; c < 3; ++c)
                    if (bad(colour[c]))
                        plugin.fail(parameter, "must be positive and finite; its checkerboard has " +
                                                   std::to_string(colour[c]));
            return;
        case TextureType::Bitmap: {
            const Image& image = context.scene.images[size_t(texture.image)];
            for (size_t i = 0; i < image.rgb.size(); ++i) {
                if (!bad(image.rgb[i])) continue;
                const size_t pixel = i / 3;
                plugin.fail(parameter, "must be positive and finite; " + image.path + " has " +
                                           std::to_string(image.rgb[i]) + " at pixel (" +
                                           std::to_string(pixel % size_t(image.width)) + ", " +
                                           std::to_string(pixel / size_t(image.width)) + ")");
            }
            return;
        }
        case TextureType::MeshAttribute:
            context.warn(plugin.where() + ": " + name + " from the mesh attribute '" +
                         texture.attributeName +
                         "' is not checked at load; values that are not positive render as 0.001");
            return;
    }
}

// Mitsuba 3's principledthin: base_color (default 0.5), roughness, anisotropic, spec_trans,
// spec_tint, sheen, sheen_tint, flatness (each in [0, 1]), diff_trans (in [0, 2]), eta (a
// texture too; default 1.5), and the four sampling rates (default 1).
void readPrincipledThin(BuildContext& context, PluginProperties& plugin, Material& material) {
    material.type = MaterialType::PrincipledThin;
    material.reflectance = buildColorParameter(context, plugin, "base_color", Rgb(0.5f));
    Principled& p = material.principled;
    p.roughness = readPrincipledScalar(context, plugin, "roughness");
    p.anisotropic = readPrincipledScalar(context, plugin, "anisotropic");
    p.specTrans = readPrincipledScalar(context, plugin, "spec_trans");
    p.specTint = readPrincipledScalar(context, plugin, "spec_tint");
    p.sheen = readPrincipledScalar(context, plugin, "sheen");
    p.sheenTint = readPrincipledScalar(context, plugin, "sheen_tint");
    p.flatness = readPrincipledScalar(context, plugin, "flatness");
    dropIsotropicAnisotropy(context, p);
    if (plugin.has("diff_trans")) {
        p.diffTrans = buildColorParameter(context, plugin, "diff_trans", Rgb(0.0f), false);
        const Texture& texture = context.scene.textures[size_t(p.diffTrans)];
        for (int c = 0; c < 3; ++c)
            if (texture.type == TextureType::Constant && !(texture.value[c] >= 0.0f && texture.value[c] <= 2.0f))
                plugin.fail(*plugin.find("diff_trans"), "must lie in [0, 2], got " +
                                                            std::to_string(texture.value[c]));
    }
    if (plugin.has("eta")) {
        p.thinEta = buildColorParameter(context, plugin, "eta", Rgb(1.5f), false);
        requirePositiveTexture(context, plugin, "eta", context.scene.textures[size_t(p.thinEta)]);
    }
    const std::pair<const char*, float*> rates[] = {
        {"diffuse_reflectance_sampling_rate", &p.diffuseRate},
        {"specular_reflectance_sampling_rate", &p.specularRate},
        {"specular_transmittance_sampling_rate", &p.specularTransmittanceRate},
        {"diffuse_transmittance_sampling_rate", &p.diffuseTransmittanceRate}};
    readSamplingRates(plugin, rates);
    if (!(p.diffuseRate + p.specularRate > 0.0f))
        plugin.fail("the reflection sampling rates are both 0: nothing would sample the sheet's "
                    "reflection");
    if (!(p.specularTransmittanceRate + p.diffuseTransmittanceRate > 0.0f))
        plugin.fail("the transmission sampling rates are both 0: nothing would sample the sheet's "
                    "transmission");
}

Material buildTwoSided(BuildContext& context, PluginProperties& plugin) {
    std::vector<const XmlNode*> inner = plugin.takeNested("bsdf");
    if (inner.empty()) plugin.fail("needs a nested <bsdf>");
    if (inner.size() > 2) plugin.fail("expects one or two nested <bsdf>s");
    if (inner.size() == 2)
        context.warn(plugin.where() + ": different front and back bsdfs are not supported; "
                     "the front bsdf (" + inner[0]->location.str() + ") is used on both sides");
    Material material = buildMaterialValue(context, *inner[0]);
    wrapMaterial(context, material, [](Material& m) { m.twoSided = true; });
    return material;
}

Material buildMaterialValue(BuildContext& context, const XmlNode& bsdf) {
    BuildContext::CycleGuard guard(context, bsdf);
    PluginProperties plugin(bsdf, context);
    const std::string& type = plugin.type();
    Material material;
    material.source = bsdf.location;
    if (type == "twosided") {
        material = buildTwoSided(context, plugin);
    } else if (type == "normalmap") {
        // Mitsuba 3 (and 0.6 ports): <texture name="normalmap" type="bitmap" raw="true"/> and
        // the nested bsdf it perturbs.
        const XmlNode& inner = singleInnerBsdf(plugin);
        PluginParameter* map = plugin.find("normalmap");
        if (!map) plugin.fail("missing parameter 'normalmap' (a bitmap texture)");
        if (map->value->tag != "texture")
            plugin.fail(*map, "expected a <texture> (a bitmap of encoded normals)");
        const TextureId normals = buildTexture(context, *map->value);
        material = buildMaterialValue(context, inner);
        wrapMaterial(context, material, [&](Material& m) {
            if (m.normalMap != kNone || m.bumpMap != kNone)
                plugin.fail("a normalmap around another normalmap or bumpmap is not supported");
            m.normalMap = normals;
        });
    } else if (type == "bumpmap") {
        // Mitsuba 0.6 and 3: a nested height texture (any or no name) and the nested bsdf it
        // perturbs; 3's `scale` multiplies the gradient.
        const XmlNode& inner = singleInnerBsdf(plugin);
        std::vector<const XmlNode*> heights = plugin.takeNested("texture");
        for (const char* name : {"texture", "bumpmap", "displacement"}) {
            if (PluginParameter* named = plugin.find(name)) {
                if (named->value->tag != "texture")
                    plugin.fail(*named, "expected a <texture> (the height field)");
                heights.push_back(named->value);
            }
        }
        if (heights.size() != 1)
            plugin.fail("expects exactly one nested <texture> (the height field), found " +
                        std::to_string(heights.size()));
        const float scale = plugin.getFloat("scale", 1.0f);
        if (!std::isfinite(scale)) plugin.fail(*plugin.find("scale"), "must be finite");
        const TextureId height = buildTexture(context, *heights[0]);
        material = buildMaterialValue(context, inner);
        wrapMaterial(context, material, [&](Material& m) {
            if (m.normalMap != kNone || m.bumpMap != kNone)
                plugin.fail("a bumpmap around another bumpmap or normalmap is not supported");
            m.bumpMap = height;
            m.bumpScale = scale;
        });
    } else if (type == "mask") {
        // Mitsuba 0.6 and 3: `opacity` (a float, colour or texture; default 0.5) and the nested
        // bsdf; the opacity is the texture's luminance (opacity_mask_shared.h).
        const XmlNode& inner = singleInnerBsdf(plugin);
        const TextureId opacity = buildColorParameter(context, plugin, "opacity", Rgb(0.5f), true);
        material = buildMaterialValue(context, inner);
        if (material.opacity != kNone) plugin.fail("a mask around another mask is not supported");
        material.opacity = opacity;
    } else if (type == "coating" || type == "roughcoating") {
        material = buildCoating(context, plugin, type == "roughcoating");
    } else if (type == "blendbsdf") {
        material = buildBlend(context, plugin);
    } else if (type == "null") {
        plugin.fail("a null bsdf can only be a shape's own bsdf (it makes the shape a null "
                    "interface), not nested in another bsdf");
    } else if (type == "diffuse") {
        material.type = MaterialType::Diffuse;
        material.reflectance = buildColorParameter(context, plugin, "reflectance", Rgb(0.5f));
    } else if (type == "phong") {
        material.type = MaterialType::Phong;
        material.exponent = plugin.getFloat("exponent", 30.0f);
        if (!(material.exponent >= 0.0f) || !std::isfinite(material.exponent))
            plugin.fail(*plugin.find("exponent"), "exponent must be a finite value >= 0");
        readDiffuseAndSpecular(context, plugin, material, 0.2f);
    } else if (type == "ward") {
        material.type = MaterialType::Ward;
        const std::string variant = plugin.getString("variant", "balanced");
        if (variant == "ward") material.wardVariant = WardVariant::Original;
        else if (variant == "ward-duer") material.wardVariant = WardVariant::Duer;
        else if (variant == "balanced") material.wardVariant = WardVariant::Balanced;
        else plugin.fail(*plugin.find("variant"), "unknown variant '" + variant +
                                                      "' (expected ward, ward-duer or balanced)");
        readDiffuseAndSpecular(context, plugin, material, 0.2f);
        readAlphas(plugin, material, true);
    } else if (type == "difftrans") {
        material.type = MaterialType::DiffuseTransmitter;
        material.specularTransmittance =
            buildColorParameter(context, plugin, "transmittance", Rgb(0.5f));
    } else if (type == "conductor" || type == "roughconductor") {
        material.type = type == "conductor" ? MaterialType::Conductor : MaterialType::RoughConductor;
        readConductor(context, plugin, material);
        if (type == "roughconductor") readRoughness(plugin, material, true);
    } else if (type == "dielectric" || type == "thindielectric" || type == "roughdielectric") {
        material.type = type == "dielectric"       ? MaterialType::Dielectric
                        : type == "thindielectric" ? MaterialType::ThinDielectric
                                                   : MaterialType::RoughDielectric;
        readDielectric(context, plugin, material);
        if (type == "roughdielectric") readRoughness(plugin, material, true);
    } else if (type == "principled") {
        readPrincipled(context, plugin, material);
    } else if (type == "principledthin") {
        readPrincipledThin(context, plugin, material);
    } else if (type == "plastic" || type == "roughplastic") {
        material.type = type == "plastic" ? MaterialType::Plastic : MaterialType::RoughPlastic;
        readPlastic(context, plugin, material);
        if (type == "roughplastic") readRoughness(plugin, material, false);
    } else {
        plugin.fail(std::string("unsupported bsdf type (supported: ") + kSupportedTypes + ")");
    }
    plugin.reportUnused();
    material.source = bsdf.location;
    material.name = bsdf.attribute("id", type + "@" + bsdf.location.str());
    return material;
}

}  // namespace

int32_t buildMaterial(BuildContext& context, const XmlNode& bsdf) {
    if (auto it = context.materialsByNode.find(&bsdf); it != context.materialsByNode.end())
        return it->second;
    int32_t index = context.scene.addMaterial(buildMaterialValue(context, bsdf));
    context.materialsByNode.emplace(&bsdf, index);
    return index;
}

int32_t defaultMaterial(BuildContext& context, bool emitter) {
    int32_t& index = emitter ? context.defaultEmitterMaterial : context.defaultMaterial;
    if (index != kNone) return index;
    Material material;
    material.type = MaterialType::Diffuse;
    material.name = emitter ? "default-black-diffuse" : "default-diffuse";
    material.reflectance = context.scene.addConstantTexture(Rgb(emitter ? 0.0f : 0.5f));
    material.source = SourceLocation{context.document.mainPath, 0};
    index = context.scene.addMaterial(material);
    return index;
}

}  // namespace pg::mitsuba
