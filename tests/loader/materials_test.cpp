// <bsdf> and <texture> elements: every supported type, both dialects, presets, named IORs,
// fallbacks with warnings, and errors naming file:line, plugin and parameter.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "loader_test_helpers.h"
#include "scenes/io/image_io.h"
#include "host/bsdf/fresnel.h"
#include "scenes/mitsuba/material_tables.h"

namespace pg::loader_test {
namespace {

using ::testing::HasSubstr;

// The material of the first shape.
Material materialOf(const Scene& scene) { return scene.materials.at(size_t(scene.meshes.at(0).material)); }

// A cube (line 2) holding `bsdf` (from line 3 on).
Scene loadBsdf(const std::string& bsdf, const std::string& version = "3.0.0") {
    return load("<shape type=\"cube\">\n" + bsdf + "\n</shape>", {}, version);
}
std::string bsdfError(const std::string& bsdf) {
    return loadError("<shape type=\"cube\">\n" + bsdf + "\n</shape>");
}

Rgb constantOf(const Scene& scene, TextureId id) {
    EXPECT_EQ(scene.textures.at(size_t(id)).type, TextureType::Constant);
    return scene.textures.at(size_t(id)).value;
}

void expectRgbNear(Rgb actual, Rgb expected, float tolerance = 1e-5f) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

TEST(Materials, ShapeWithoutBsdfGetsMitsubasDefaultDiffuse) {
    Scene scene = load("<shape type=\"cube\"/>\n<shape type=\"rectangle\"/>");
    ASSERT_EQ(scene.materials.size(), 1u);  // one shared default
    EXPECT_EQ(scene.meshes[0].material, scene.meshes[1].material);
    EXPECT_EQ(materialOf(scene).type, MaterialType::Diffuse);
    EXPECT_EQ(constantOf(scene, materialOf(scene).reflectance), Rgb(0.5f));
}

TEST(Materials, DiffuseReflectanceInEveryColourForm) {
    auto reflectance = [](const std::string& element) {
        Scene scene = loadBsdf("<bsdf type=\"diffuse\">" + element + "</bsdf>");
        return constantOf(scene, materialOf(scene).reflectance);
    };
    expectRgbNear(reflectance("<rgb name=\"reflectance\" value=\"0.1, 0.2, 0.3\"/>"), {0.1f, 0.2f, 0.3f});
    expectRgbNear(reflectance("<rgb name=\"reflectance\" value=\"0.18 0.18 0.18\"/>"), Rgb(0.18f));
    expectRgbNear(reflectance("<rgb name=\"reflectance\" value=\"0.4\"/>"), Rgb(0.4f));
    expectRgbNear(reflectance("<srgb name=\"reflectance\" value=\"0.5, 1, 0\"/>"), {0.214041f, 1.0f, 0.0f});
    expectRgbNear(reflectance("<srgb name=\"reflectance\" value=\"#ff0000\"/>"), {1.0f, 0.0f, 0.0f});
    expectRgbNear(reflectance("<spectrum name=\"reflectance\" value=\"0.3\"/>"), Rgb(0.3f));
    expectRgbNear(reflectance("<float name=\"reflectance\" value=\"0.7\"/>"), Rgb(0.7f));
    Rgb spectral = reflectance("<spectrum name=\"reflectance\" value=\"400:0.78, 500:0.78, 600:0.78, 700:0.78\"/>");
    // Mitsuba 3 weights a reflectance spectrum by D65 (spectrum_list_to_srgb(..., d65 = true)):
    // numbers from an independent Python re-implementation (spectrum_conversion_test.cpp). (The
    // unweighted (0.936461, 0.740433, 0.705267) of mitsuba-data's cbox-rgb.xml is what Mitsuba
    // gave before that weighting, and what a 0.6 scene still gets, checked below.)
    expectRgbNear(spectral, {0.776367f, 0.77981f, 0.776029f}, 1e-4f);
    const Scene legacy = loadBsdf(
        "<bsdf type=\"diffuse\"><spectrum name=\"reflectance\" value=\"400:0.78, 500:0.78, 600:0.78, 700:0.78\"/></bsdf>",
        "0.6.0");
    expectRgbNear(constantOf(legacy, materialOf(legacy).reflectance), {0.939291f, 0.739718f, 0.708882f}, 1e-4f);
    Rgb listed = reflectance(
        "<spectrum name=\"reflectance\" wavelengths=\"400, 500, 600, 700\" values=\"0.78, 0.78, 0.78, 0.78\"/>");
    expectRgbNear(listed, spectral);
    EXPECT_EQ(materialOf(loadBsdf("<bsdf type=\"diffuse\"/>")).twoSided, false);
}

TEST(Materials, BadColoursNameLineAndParameter) {
    for (const char* element :
         {"<rgb name=\"reflectance\" value=\"0.1, 0.2\"/>", "<rgb name=\"reflectance\" value=\"nan\"/>",
          "<rgb name=\"reflectance\" value=\"1 2 inf\"/>", "<spectrum name=\"reflectance\" value=\"500:1, 400:1\"/>",
          "<spectrum name=\"reflectance\" value=\"400:x\"/>", "<srgb name=\"reflectance\" value=\"#12\"/>",
          "<string name=\"reflectance\" value=\"red\"/>"}) {
        std::string message = bsdfError(std::string("<bsdf type=\"diffuse\">\n") + element + "\n</bsdf>");
        EXPECT_THAT(message, HasSubstr("test.xml:4")) << element;
        EXPECT_THAT(message, HasSubstr("reflectance")) << element;
    }
}

TEST(Materials, OutOfRangeSpectralReflectanceIsClampedWithWarning) {
    Scene scene = loadBsdf("<bsdf type=\"diffuse\"><spectrum name=\"reflectance\" value=\"400:0, 600:5, 700:5\"/></bsdf>");
    Rgb value = constantOf(scene, materialOf(scene).reflectance);
    EXPECT_LE(value.x, 1.0f);
    EXPECT_EQ(countWarningsContaining(scene, "clamped"), 1);
}

TEST(Materials, DiffuseTransmitterReadsItsTransmittance) {
    const Material sheet = materialOf(loadBsdf(
        "<bsdf type=\"difftrans\"><rgb name=\"transmittance\" value=\"0.2, 0.4, 0.6\"/></bsdf>"));
    EXPECT_EQ(sheet.type, MaterialType::DiffuseTransmitter);
    Scene defaults = loadBsdf("<bsdf type=\"difftrans\"/>");
    EXPECT_EQ(constantOf(defaults, materialOf(defaults).specularTransmittance), Rgb(0.5f));
    EXPECT_THAT(bsdfError("<bsdf type=\"difftrans\">\n<rgb name=\"transmittance\" value=\"x\"/>\n</bsdf>"),
                HasSubstr("test.xml:4"));
}

TEST(Materials, PhongAndWardReadTheirParameters) {
    Scene phong = loadBsdf(
        "<bsdf type=\"phong\"><float name=\"exponent\" value=\"80\"/>"
        "<rgb name=\"specularReflectance\" value=\"0.3\"/><rgb name=\"diffuseReflectance\" value=\"0.1\"/></bsdf>");
    EXPECT_EQ(materialOf(phong).type, MaterialType::Phong);
    EXPECT_EQ(materialOf(phong).exponent, 80.0f);
    EXPECT_EQ(constantOf(phong, materialOf(phong).specularReflectance), Rgb(0.3f));
    EXPECT_EQ(constantOf(phong, materialOf(phong).reflectance), Rgb(0.1f));
    Scene defaults = loadBsdf("<bsdf type=\"phong\"/>");
    EXPECT_EQ(materialOf(defaults).exponent, 30.0f);
    EXPECT_EQ(constantOf(defaults, materialOf(defaults).specularReflectance), Rgb(0.2f));
    EXPECT_EQ(constantOf(defaults, materialOf(defaults).reflectance), Rgb(0.5f));
    EXPECT_THAT(bsdfError("<bsdf type=\"phong\">\n<float name=\"exponent\" value=\"-2\"/>\n</bsdf>"),
                HasSubstr("test.xml:4"));

    Scene ward = loadBsdf(
        "<bsdf type=\"ward\"><string name=\"variant\" value=\"ward-duer\"/>"
        "<float name=\"alphaU\" value=\"0.05\"/><float name=\"alphaV\" value=\"0.3\"/></bsdf>");
    EXPECT_EQ(materialOf(ward).type, MaterialType::Ward);
    EXPECT_EQ(materialOf(ward).wardVariant, WardVariant::Duer);
    EXPECT_FLOAT_EQ(materialOf(ward).alphaU, 0.05f);
    EXPECT_FLOAT_EQ(materialOf(ward).alphaV, 0.3f);
    EXPECT_EQ(materialOf(loadBsdf("<bsdf type=\"ward\"/>")).wardVariant, WardVariant::Balanced);
    EXPECT_EQ(materialOf(loadBsdf("<bsdf type=\"ward\"><string name=\"variant\" value=\"ward\"/></bsdf>"))
                  .wardVariant,
              WardVariant::Original);
    const std::string bad =
        bsdfError("<bsdf type=\"ward\">\n<string name=\"variant\" value=\"duer\"/>\n</bsdf>");
    EXPECT_THAT(bad, HasSubstr("test.xml:4"));
    EXPECT_THAT(bad, HasSubstr("ward, ward-duer or balanced"));
}

TEST(Materials, TwoSidedWrapsItsInnerBsdf) {
    Scene scene = load(
        "<bsdf type=\"twosided\" id=\"wall\"><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.2\"/></bsdf></bsdf>\n"
        "<shape type=\"rectangle\"><ref id=\"wall\"/></shape>\n<shape type=\"cube\"><ref id=\"wall\"/></shape>");
    ASSERT_EQ(scene.materials.size(), 1u);  // one material shared by both shapes
    EXPECT_TRUE(materialOf(scene).twoSided);
    EXPECT_EQ(materialOf(scene).name, "wall");
    EXPECT_EQ(constantOf(scene, materialOf(scene).reflectance), Rgb(0.2f));
    EXPECT_THAT(bsdfError("<bsdf type=\"twosided\"/>"), HasSubstr("test.xml:3"));
}

TEST(Materials, ConductorPresetsAndExplicitEtaK) {
    Material aluminium = materialOf(loadBsdf("<bsdf type=\"conductor\"><string name=\"material\" value=\"Al\"/></bsdf>"));
    EXPECT_EQ(aluminium.type, MaterialType::Conductor);
    expectRgbNear(aluminium.eta, mitsuba::lookupConductorPreset("Al")->eta);
    expectRgbNear(aluminium.k, mitsuba::lookupConductorPreset("Al")->k);
    for (const char* name : {"Cu", "Au", "Ag", "Al", "Cr", "Fe", "Ni", "W", "none"})
        EXPECT_NE(mitsuba::lookupConductorPreset(name), nullptr) << name;
    // veach-mis writes copper out by hand; the preset agrees with it.
    expectRgbNear(mitsuba::lookupConductorPreset("Cu")->eta, {0.200438f, 0.924033f, 1.10221f}, 1e-5f);
    // 3.x defaults to a perfect mirror, 0.6 to copper.
    Material mirror = materialOf(loadBsdf("<bsdf type=\"conductor\"/>"));
    expectRgbNear(mirror.eta, Rgb(0.0f));
    expectRgbNear(mirror.k, Rgb(1.0f));
    Material copper = materialOf(loadBsdf("<bsdf type=\"conductor\"/>", "0.6.0"));
    expectRgbNear(copper.eta, mitsuba::lookupConductorPreset("Cu")->eta);
    Material explicitIor = materialOf(loadBsdf(
        "<bsdf type=\"conductor\"><rgb name=\"eta\" value=\"0.2, 0.9, 1.1\"/><rgb name=\"k\" value=\"3.9, 2.4, 2.1\"/>"
        "<rgb name=\"specular_reflectance\" value=\"0.3\"/></bsdf>"));
    expectRgbNear(explicitIor.eta, {0.2f, 0.9f, 1.1f});
    expectRgbNear(explicitIor.k, {3.9f, 2.4f, 2.1f});
    std::string message = bsdfError("<bsdf type=\"conductor\">\n<string name=\"material\" value=\"Unobtainium\"/>\n</bsdf>");
    EXPECT_THAT(message, HasSubstr("test.xml:4"));
    EXPECT_THAT(message, HasSubstr("material"));
    EXPECT_THAT(message, HasSubstr("Unobtainium"));
}

TEST(Materials, RoughConductorGgxBeckmannAndAnisotropy) {
    Scene scene = load(
        "<shape type=\"cube\"><bsdf type=\"roughconductor\"><string name=\"distribution\" value=\"ggx\"/>"
        "<float name=\"alpha_u\" value=\"0.2\"/><float name=\"alpha_v\" value=\"0.05\"/></bsdf></shape>\n"
        "<shape type=\"cube\"><bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.3\"/></bsdf></shape>\n"
        "<shape type=\"cube\"><bsdf type=\"roughconductor\"><string name=\"distribution\" value=\"Beckmann\"/>"
        "<float name=\"alpha\" value=\"0.4\"/></bsdf></shape>");
    const Material& ggx = scene.materials[size_t(scene.meshes[0].material)];
    EXPECT_EQ(ggx.type, MaterialType::RoughConductor);
    EXPECT_FLOAT_EQ(ggx.alphaU, 0.2f);
    EXPECT_FLOAT_EQ(ggx.alphaV, 0.05f);
    EXPECT_EQ(ggx.distribution, MicrofacetDistribution::Ggx);
    const Material& beckmann = scene.materials[size_t(scene.meshes[1].material)];
    EXPECT_FLOAT_EQ(beckmann.alphaU, 0.3f);
    EXPECT_FLOAT_EQ(beckmann.alphaV, 0.3f);
    // Beckmann is Mitsuba's default (and read in any case, as Mitsuba 0.6 does); no warning.
    EXPECT_EQ(beckmann.distribution, MicrofacetDistribution::Beckmann);
    EXPECT_EQ(scene.materials[size_t(scene.meshes[2].material)].distribution,
              MicrofacetDistribution::Beckmann);
    EXPECT_EQ(countWarningsContaining(scene, "beckmann"), 0) << allWarnings(scene);
    const std::string phong = bsdfError(
        "<bsdf type=\"roughconductor\">\n<string name=\"distribution\" value=\"phong\"/>\n</bsdf>");
    EXPECT_THAT(phong, HasSubstr("test.xml:4"));
    EXPECT_THAT(phong, HasSubstr("'phong' (supported: beckmann, ggx)"));
    EXPECT_THAT(bsdfError("<bsdf type=\"roughconductor\">\n<float name=\"alpha\" value=\"-1\"/>\n</bsdf>"),
                HasSubstr("alpha"));
    // Textured roughness is not supported: an error naming the parameter.
    std::string textured = bsdfError(
        "<bsdf type=\"roughconductor\">\n<texture type=\"checkerboard\" name=\"alpha\"/>\n</bsdf>");
    EXPECT_THAT(textured, HasSubstr("test.xml:4"));
    EXPECT_THAT(textured, HasSubstr("alpha"));
}

TEST(Materials, DielectricsWithNamedAndNumericIors) {
    Scene scene = load(
        "<shape type=\"cube\"><bsdf type=\"dielectric\"><string name=\"int_ior\" value=\"water\"/>"
        "<string name=\"ext_ior\" value=\"vacuum\"/></bsdf></shape>\n"
        "<shape type=\"cube\"><bsdf type=\"thindielectric\"><float name=\"intIOR\" value=\"1.7\"/></bsdf></shape>\n"
        "<shape type=\"cube\"><bsdf type=\"roughdielectric\"><string name=\"int_ior\" value=\"acrylic glass\"/>"
        "<string name=\"distribution\" value=\"ggx\"/><float name=\"alpha\" value=\"0.01\"/></bsdf></shape>\n"
        "<shape type=\"cube\"><bsdf type=\"dielectric\"/></shape>");
    const Material& water = scene.materials[size_t(scene.meshes[0].material)];
    EXPECT_EQ(water.type, MaterialType::Dielectric);
    EXPECT_FLOAT_EQ(water.intIor, 1.333f);
    EXPECT_FLOAT_EQ(water.extIor, 1.0f);
    const Material& thin = scene.materials[size_t(scene.meshes[1].material)];
    EXPECT_EQ(thin.type, MaterialType::ThinDielectric);
    EXPECT_FLOAT_EQ(thin.intIor, 1.7f);
    const Material& rough = scene.materials[size_t(scene.meshes[2].material)];
    EXPECT_EQ(rough.type, MaterialType::RoughDielectric);
    EXPECT_FLOAT_EQ(rough.intIor, 1.49f);
    EXPECT_FLOAT_EQ(rough.alphaU, 0.01f);
    const Material& defaults = scene.materials[size_t(scene.meshes[3].material)];
    EXPECT_FLOAT_EQ(defaults.intIor, 1.5046f);  // bk7
    EXPECT_FLOAT_EQ(defaults.extIor, 1.000277f);  // air
    for (const char* name : {"vacuum", "air", "water", "acrylic glass", "bk7", "polypropylene", "diamond"}) {
        float ior = 0.0f;
        EXPECT_TRUE(mitsuba::lookupNamedIor(name, &ior)) << name;
    }
    std::string message = bsdfError("<bsdf type=\"dielectric\">\n<string name=\"int_ior\" value=\"jelly\"/>\n</bsdf>");
    EXPECT_THAT(message, HasSubstr("test.xml:4"));
    EXPECT_THAT(message, HasSubstr("int_ior"));
    EXPECT_THAT(message, HasSubstr("jelly"));
    EXPECT_THAT(bsdfError("<bsdf type=\"dielectric\">\n<float name=\"int_ior\" value=\"-2\"/>\n</bsdf>"),
                HasSubstr("int_ior"));
}

TEST(Materials, PlasticAndRoughPlastic) {
    Scene scene = load(
        "<shape type=\"cube\"><bsdf type=\"plastic\"><rgb name=\"diffuse_reflectance\" value=\"0.94, 0.27, 0.36\"/>"
        "<float name=\"int_ior\" value=\"1.9\"/><boolean name=\"nonlinear\" value=\"true\"/></bsdf></shape>\n"
        "<shape type=\"cube\"><bsdf type=\"roughplastic\"><string name=\"distribution\" value=\"ggx\"/>"
        "<float name=\"alpha\" value=\"0.2\"/></bsdf></shape>");
    const Material& plastic = scene.materials[size_t(scene.meshes[0].material)];
    EXPECT_EQ(plastic.type, MaterialType::Plastic);
    expectRgbNear(constantOf(scene, plastic.reflectance), {0.94f, 0.27f, 0.36f});
    EXPECT_FLOAT_EQ(plastic.intIor, 1.9f);
    EXPECT_TRUE(plastic.nonlinear);
    const Material& rough = scene.materials[size_t(scene.meshes[1].material)];
    EXPECT_EQ(rough.type, MaterialType::RoughPlastic);
    EXPECT_FLOAT_EQ(rough.intIor, 1.49f);  // polypropylene default
    EXPECT_FLOAT_EQ(rough.alphaU, 0.2f);
    expectRgbNear(constantOf(scene, rough.reflectance), Rgb(0.5f));
}

TEST(Materials, MaskGivesItsInnerBsdfAnOpacity) {
    Scene scene = load(
        "<shape type=\"cube\"><bsdf type=\"mask\"><float name=\"opacity\" value=\"0.25\"/>"
        "<bsdf type=\"conductor\"/></bsdf></shape>\n"
        "<shape type=\"cube\"><bsdf type=\"mask\"><texture name=\"opacity\" type=\"checkerboard\"/>"
        "<bsdf type=\"diffuse\"/></bsdf></shape>\n"
        "<shape type=\"cube\"><bsdf type=\"mask\"><bsdf type=\"diffuse\"/></bsdf></shape>");
    EXPECT_TRUE(scene.warnings.empty()) << allWarnings(scene);
    const Material& metal = scene.materials[size_t(scene.meshes[0].material)];
    EXPECT_EQ(metal.type, MaterialType::Conductor);
    expectRgbNear(constantOf(scene, metal.opacity), Rgb(0.25f));
    const Material& checkered = scene.materials[size_t(scene.meshes[1].material)];
    EXPECT_EQ(scene.textures[size_t(checkered.opacity)].type, TextureType::Checkerboard);
    expectRgbNear(constantOf(scene, scene.materials[size_t(scene.meshes[2].material)].opacity),
                  Rgb(0.5f));  // Mitsuba's default opacity
    EXPECT_TRUE(scene.hasOpacityMasks());
    EXPECT_FALSE(scene.hasVolumetrics());
    EXPECT_THAT(loadError("<shape type=\"cube\"><bsdf type=\"mask\"><bsdf type=\"mask\">"
                          "<bsdf type=\"diffuse\"/></bsdf></bsdf></shape>"),
                HasSubstr("a mask around another mask is not supported"));
    EXPECT_THAT(loadError("<shape type=\"rectangle\"><bsdf type=\"mask\"><bsdf type=\"diffuse\"/></bsdf>"
                          "<emitter type=\"area\"/></shape>"),
                HasSubstr("an area emitter cannot have an opacity mask"));
}

// blendbsdf (Mitsuba 0.6 and 3): two nested bsdfs (inline or by reference) and a weight; the
// blend stays a node over the two materials, which validateScene sees before it.
TEST(Materials, BlendbsdfBlendsTwoNestedBsdfsByItsWeight) {
    const std::string nested =
        "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.2\"/></bsdf>\n"
        "<bsdf type=\"conductor\"/>\n";
    Scene scene = loadBsdf("<bsdf type=\"blendbsdf\"><float name=\"weight\" value=\"0.3\"/>\n" +
                           nested + "</bsdf>");
    Material blend = materialOf(scene);
    ASSERT_EQ(blend.type, MaterialType::Blend);
    EXPECT_EQ(constantOf(scene, blend.blendWeight), Rgb(0.3f));
    EXPECT_FALSE(blend.blendWeightIsAverage);
    EXPECT_EQ(scene.materials.at(size_t(blend.blendMaterials[0])).type, MaterialType::Diffuse);
    EXPECT_EQ(scene.materials.at(size_t(blend.blendMaterials[1])).type, MaterialType::Conductor);
    EXPECT_LT(blend.blendMaterials[1], scene.meshes[0].material);
    EXPECT_EQ(materialTree(scene, scene.meshes[0].material),
              (std::vector<int32_t>{scene.meshes[0].material, blend.blendMaterials[0],
                                    blend.blendMaterials[1]}));

    // Default weight 0.5; a textured weight; Mitsuba 0.6 averages the weight's channels.
    blend = materialOf(loadBsdf("<bsdf type=\"blendbsdf\">" + nested + "</bsdf>"));
    ASSERT_EQ(blend.type, MaterialType::Blend);
    scene = loadBsdf("<bsdf type=\"blendbsdf\">" + nested + "</bsdf>");
    EXPECT_EQ(constantOf(scene, materialOf(scene).blendWeight), Rgb(0.5f));
    scene = loadBsdf("<bsdf type=\"blendbsdf\"><texture type=\"checkerboard\" name=\"weight\"/>" +
                     nested + "</bsdf>");
    EXPECT_EQ(scene.textures.at(size_t(materialOf(scene).blendWeight)).type, TextureType::Checkerboard);
    scene = loadBsdf("<bsdf type=\"blendbsdf\"><float name=\"weight\" value=\"0.3\"/>" + nested +
                         "</bsdf>",
                     "0.6.0");
    EXPECT_TRUE(materialOf(scene).blendWeightIsAverage);

    // A constant weight of 0 or 1 is the picked bsdf itself.
    scene = loadBsdf("<bsdf type=\"blendbsdf\"><float name=\"weight\" value=\"1\"/>" + nested + "</bsdf>");
    EXPECT_EQ(materialOf(scene).type, MaterialType::Conductor);
    scene = loadBsdf("<bsdf type=\"blendbsdf\"><float name=\"weight\" value=\"0\"/>" + nested + "</bsdf>");
    EXPECT_EQ(materialOf(scene).type, MaterialType::Diffuse);

    // Blends of blends, and nested bsdfs by reference.
    scene = load("<bsdf type=\"diffuse\" id=\"white\"/>\n"
                 "<shape type=\"cube\"><bsdf type=\"blendbsdf\"><ref id=\"white\"/>\n"
                 "<bsdf type=\"blendbsdf\"><ref id=\"white\"/><bsdf type=\"roughconductor\"/></bsdf>\n"
                 "</bsdf></shape>");
    blend = materialOf(scene);
    ASSERT_EQ(blend.type, MaterialType::Blend);
    EXPECT_EQ(scene.materials.at(size_t(blend.blendMaterials[1])).type, MaterialType::Blend);
    EXPECT_EQ(materialTree(scene, scene.meshes[0].material).size(), 5u);
}

// coating and roughcoating (Mitsuba 0.6): the layer's IORs, thickness, absorption, specular
// scale and (rough) roughness onto the nested bsdf; around a blend onto what it blends; refused
// over transmissive, coated or masked bsdfs, with equal IORs.
TEST(Materials, CoatingAndRoughcoatingLayerTheirNestedBsdf) {
    Scene scene = loadBsdf(
        "<bsdf type=\"coating\"><float name=\"intIOR\" value=\"1.7\"/><float name=\"thickness\" "
        "value=\"2\"/><rgb name=\"sigmaA\" value=\"0.1, 0.2, 0.3\"/>\n"
        "<bsdf type=\"roughconductor\"><string name=\"material\" value=\"Cu\"/></bsdf></bsdf>",
        "0.6.0");
    Material material = materialOf(scene);
    EXPECT_EQ(material.type, MaterialType::RoughConductor);
    EXPECT_EQ(material.coating.type, CoatingType::Smooth);
    EXPECT_FLOAT_EQ(material.coating.intIor, 1.7f);
    EXPECT_FLOAT_EQ(material.coating.extIor, 1.000277f);
    EXPECT_FLOAT_EQ(material.coating.thickness, 2.0f);
    expectRgbNear(constantOf(scene, material.coating.sigmaA), {0.1f, 0.2f, 0.3f});
    expectRgbNear(constantOf(scene, material.coating.specularReflectance), Rgb(1.0f));
    EXPECT_TRUE(scene.warnings.empty()) << allWarnings(scene);

    scene = loadBsdf("<bsdf type=\"roughcoating\"><float name=\"alpha\" value=\"0.3\"/>"
                     "<string name=\"distribution\" value=\"ggx\"/><bsdf type=\"diffuse\"/></bsdf>",
                     "0.6.0");
    material = materialOf(scene);
    EXPECT_EQ(material.type, MaterialType::Diffuse);
    EXPECT_EQ(material.coating.type, CoatingType::Rough);
    EXPECT_FLOAT_EQ(material.coating.alpha, 0.3f);
    EXPECT_EQ(material.coating.distribution, MicrofacetDistribution::Ggx);
    EXPECT_FLOAT_EQ(material.coating.intIor, 1.5046f);  // bk7
    scene = loadBsdf("<bsdf type=\"roughcoating\"><bsdf type=\"diffuse\"/></bsdf>", "0.6.0");
    EXPECT_EQ(materialOf(scene).coating.distribution, MicrofacetDistribution::Beckmann);
    EXPECT_FLOAT_EQ(materialOf(scene).coating.alpha, 0.1f);

    scene = loadBsdf("<bsdf type=\"coating\"><bsdf type=\"blendbsdf\"><bsdf type=\"diffuse\"/>"
                     "<bsdf type=\"conductor\"/></bsdf></bsdf>");
    material = materialOf(scene);
    ASSERT_EQ(material.type, MaterialType::Blend);
    EXPECT_EQ(material.coating.type, CoatingType::None);
    for (const int32_t picked : material.blendMaterials)
        EXPECT_EQ(scene.materials.at(size_t(picked)).coating.type, CoatingType::Smooth);

    EXPECT_THAT(bsdfError("<bsdf type=\"coating\"><bsdf type=\"dielectric\"/></bsdf>"),
                HasSubstr("a coating over a transmissive bsdf"));
    EXPECT_THAT(bsdfError("<bsdf type=\"coating\"><bsdf type=\"coating\"><bsdf type=\"diffuse\"/>"
                          "</bsdf></bsdf>"),
                HasSubstr("a coating over another coating is not supported"));
    EXPECT_THAT(bsdfError("<bsdf type=\"coating\"><bsdf type=\"mask\"><bsdf type=\"diffuse\"/>"
                          "</bsdf></bsdf>"),
                HasSubstr("a coating over a mask is not supported"));
    EXPECT_THAT(bsdfError("<bsdf type=\"coating\"><float name=\"int_ior\" value=\"1.2\"/>"
                          "<float name=\"ext_ior\" value=\"1.2\"/><bsdf type=\"diffuse\"/></bsdf>"),
                HasSubstr("test.xml:3: bsdf 'coating': the interior and exterior indices of "
                          "refraction must differ"));
    EXPECT_THAT(bsdfError("<bsdf type=\"coating\"><float name=\"thickness\" value=\"-1\"/>"
                          "<bsdf type=\"diffuse\"/></bsdf>"),
                HasSubstr("parameter 'thickness': must be a finite value >= 0"));
    EXPECT_THAT(bsdfError("<bsdf type=\"roughcoating\"><float name=\"alpha_u\" value=\"0.1\"/>"
                          "<bsdf type=\"diffuse\"/></bsdf>"),
                HasSubstr("anisotropic roughness (alpha_u/alpha_v) is not supported by roughcoating"));
}

// twosided, bumpmap and normalmap around a blendbsdf apply to both bsdfs it blends; a mask
// around it masks the surface, a mask inside it is refused; the count of nested bsdfs is checked.
TEST(Materials, WrappersAroundABlendApplyToWhatItBlends) {
    const std::string blend =
        "<bsdf type=\"blendbsdf\"><bsdf type=\"diffuse\"/><bsdf type=\"roughconductor\"/></bsdf>";
    Scene scene = loadBsdf("<bsdf type=\"twosided\">" + blend + "</bsdf>");
    Material material = materialOf(scene);
    ASSERT_EQ(material.type, MaterialType::Blend);
    EXPECT_FALSE(material.twoSided);
    for (const int32_t picked : material.blendMaterials)
        EXPECT_TRUE(scene.materials.at(size_t(picked)).twoSided);
    scene = loadBsdf("<bsdf type=\"bumpmap\"><texture type=\"checkerboard\"/>" + blend + "</bsdf>");
    material = materialOf(scene);
    EXPECT_EQ(material.bumpMap, kNone);
    for (const int32_t picked : material.blendMaterials)
        EXPECT_NE(scene.materials.at(size_t(picked)).bumpMap, kNone);
    scene = loadBsdf("<bsdf type=\"mask\"><float name=\"opacity\" value=\"0.25\"/>" + blend + "</bsdf>");
    EXPECT_NE(materialOf(scene).opacity, kNone);
    EXPECT_TRUE(scene.hasOpacityMasks());

    EXPECT_THAT(bsdfError("<bsdf type=\"blendbsdf\"><bsdf type=\"diffuse\"/>\n"
                          "<bsdf type=\"mask\"><bsdf type=\"diffuse\"/></bsdf></bsdf>"),
                HasSubstr("a mask inside a blendbsdf is not supported (put the mask around the blendbsdf)"));
    EXPECT_THAT(bsdfError("<bsdf type=\"blendbsdf\"><bsdf type=\"diffuse\"/></bsdf>"),
                HasSubstr("test.xml:3: bsdf 'blendbsdf': expects exactly two nested <bsdf>s, found 1"));
}

TEST(Materials, BumpmapDisplacesItsInnerBsdfByItsHeightTexture) {
    Scene scene = load(
        "<shape type=\"cube\"><bsdf type=\"bumpmap\"><texture type=\"checkerboard\"/>"
        "<float name=\"scale\" value=\"0.25\"/><bsdf type=\"plastic\"/></bsdf></shape>\n"
        "<shape type=\"cube\"><bsdf type=\"bumpmap\"><texture name=\"bumpmap\" type=\"checkerboard\"/>"
        "<bsdf type=\"diffuse\"/></bsdf></shape>");
    const Material& plastic = scene.materials[size_t(scene.meshes[0].material)];
    EXPECT_EQ(plastic.type, MaterialType::Plastic);
    ASSERT_NE(plastic.bumpMap, kNone);
    EXPECT_FLOAT_EQ(plastic.bumpScale, 0.25f);
    const Material& diffuse = scene.materials[size_t(scene.meshes[1].material)];
    ASSERT_NE(diffuse.bumpMap, kNone);
    EXPECT_FLOAT_EQ(diffuse.bumpScale, 1.0f);
    EXPECT_EQ(countWarningsContaining(scene, "bumpmap"), 0) << allWarnings(scene);
    EXPECT_THAT(bsdfError("<bsdf type=\"bumpmap\">\n<bsdf type=\"diffuse\"/>\n</bsdf>"),
                HasSubstr("exactly one nested <texture>"));
    EXPECT_THAT(bsdfError("<bsdf type=\"bumpmap\"><texture type=\"checkerboard\"/>\n"
                          "<bsdf type=\"normalmap\"><texture name=\"normalmap\" type=\"checkerboard\"/>"
                          "<bsdf type=\"diffuse\"/></bsdf></bsdf>"),
                HasSubstr("around another"));
}

TEST(Materials, NormalmapPerturbsItsInnerBsdfWithItsTexture) {
    Scene scene = load(
        "<shape type=\"cube\"><bsdf type=\"normalmap\"><texture name=\"normalmap\" type=\"checkerboard\"/>"
        "<bsdf type=\"roughplastic\"/></bsdf></shape>");
    const Material& material = scene.materials[size_t(scene.meshes[0].material)];
    EXPECT_EQ(material.type, MaterialType::RoughPlastic);
    ASSERT_NE(material.normalMap, kNone);
    EXPECT_EQ(scene.textures[size_t(material.normalMap)].type, TextureType::Checkerboard);
    EXPECT_EQ(countWarningsContaining(scene, "normalmap"), 0) << allWarnings(scene);
    EXPECT_THAT(bsdfError("<bsdf type=\"normalmap\">\n<bsdf type=\"diffuse\"/>\n</bsdf>"),
                HasSubstr("missing parameter 'normalmap'"));
    EXPECT_THAT(bsdfError("<bsdf type=\"normalmap\">\n<rgb name=\"normalmap\" value=\"0.5\"/><bsdf type=\"diffuse\"/>\n</bsdf>"),
                HasSubstr("test.xml:4"));
    EXPECT_THAT(bsdfError("<bsdf type=\"normalmap\"><texture name=\"normalmap\" type=\"checkerboard\"/>\n"
                          "<bsdf type=\"normalmap\"><texture name=\"normalmap\" type=\"checkerboard\"/>"
                          "<bsdf type=\"diffuse\"/></bsdf></bsdf>"),
                HasSubstr("around another normalmap"));
}

TEST(Materials, UnknownTypeAndUnusedParameters) {
    std::string message = bsdfError("<bsdf type=\"hair\"/>");
    EXPECT_THAT(message, HasSubstr("test.xml:3"));
    EXPECT_THAT(message, HasSubstr("hair"));
    EXPECT_THAT(message, HasSubstr("principled"));  // in the list of supported types
    Scene scene = loadBsdf("<bsdf type=\"diffuse\">\n<float name=\"sheen\" value=\"1\"/>\n</bsdf>");
    ASSERT_EQ(countWarningsContaining(scene, "sheen"), 1);
    EXPECT_EQ(countWarningsContaining(scene, "test.xml:4"), 1) << allWarnings(scene);
    EXPECT_EQ(countWarningsContaining(scene, "bsdf 'diffuse'"), 1) << allWarnings(scene);
    EXPECT_THAT(bsdfError("<bsdf type=\"diffuse\">\n<rgb name=\"reflectance\" value=\"1\"/>\n"
                          "<rgb name=\"reflectance\" value=\"1\"/></bsdf>"),
                HasSubstr("twice"));
    EXPECT_THAT(bsdfError("<bsdf type=\"diffuse\">\n<wobble/>\n</bsdf>"), HasSubstr("test.xml:4"));
}

TEST(Materials, LegacyCamelCaseDialect) {
    Scene scene = loadBsdf(
        "<bsdf type=\"roughplastic\"><srgb name=\"diffuseReflectance\" value=\"1, 1, 1\"/>"
        "<float name=\"intIOR\" value=\"1.6\"/><float name=\"extIOR\" value=\"1.1\"/>"
        "<float name=\"alpha\" value=\"0.3\"/><string name=\"distribution\" value=\"ggx\"/></bsdf>",
        "0.6.0");
    Material material = materialOf(scene);
    EXPECT_FLOAT_EQ(material.intIor, 1.6f);
    EXPECT_FLOAT_EQ(material.extIor, 1.1f);
    expectRgbNear(constantOf(scene, material.reflectance), Rgb(1.0f));
    EXPECT_TRUE(scene.warnings.empty()) << allWarnings(scene);
}

TEST(Textures, CheckerboardWithToUvAndRefByName) {
    Scene scene = load(
        "<texture type=\"checkerboard\" id=\"checks\"><rgb name=\"color0\" value=\"0.4\"/>"
        "<rgb name=\"color1\" value=\"0.2\"/><transform name=\"to_uv\"><scale x=\"8\" y=\"8\"/></transform></texture>\n"
        "<bsdf type=\"diffuse\" id=\"plane\"><ref name=\"reflectance\" id=\"checks\"/></bsdf>\n"
        "<shape type=\"rectangle\"><ref name=\"bsdf\" id=\"plane\"/></shape>");
    const Texture& texture = scene.textures[size_t(materialOf(scene).reflectance)];
    EXPECT_EQ(texture.type, TextureType::Checkerboard);
    EXPECT_EQ(texture.color0, Rgb(0.4f));
    EXPECT_EQ(texture.color1, Rgb(0.2f));
    glm::vec3 uv = texture.uvTransform * glm::vec3(0.5f, 0.25f, 1.0f);
    EXPECT_FLOAT_EQ(uv.x, 4.0f);
    EXPECT_FLOAT_EQ(uv.y, 2.0f);
    EXPECT_TRUE(scene.warnings.empty()) << allWarnings(scene);
}

TEST(Textures, BitmapReadsTheImageOnceWithFilterWrapAndUvScale) {
    TemporaryFolder folder;
    Image image;
    image.width = 2;
    image.height = 2;
    image.rgb = {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
    std::string path = folder.path("tex.exr");
    writeExr(path, image);
    std::string xml =
        "<scene version=\"0.6.0\">\n"
        "<texture type=\"bitmap\" id=\"t\"><string name=\"filename\" value=\"tex.exr\"/>"
        "<string name=\"filterType\" value=\"nearest\"/><string name=\"wrapMode\" value=\"clamp\"/>"
        "<float name=\"uscale\" value=\"2\"/><float name=\"voffset\" value=\"0.5\"/></texture>\n"
        "<shape type=\"cube\"><bsdf type=\"diffuse\"><ref name=\"reflectance\" id=\"t\"/></bsdf></shape>\n"
        "<shape type=\"cube\"><bsdf type=\"plastic\"><ref name=\"diffuseReflectance\" id=\"t\"/></bsdf></shape>\n"
        "</scene>";
    Scene scene = loadMitsubaSceneFromString(xml, folder.path("scene.xml"));
    ASSERT_EQ(scene.images.size(), 1u);
    ASSERT_EQ(scene.textures.size(), 2u);  // the bitmap once, plus the plastic's specular constant
    const Texture& texture = scene.textures[size_t(materialOf(scene).reflectance)];
    EXPECT_EQ(texture.type, TextureType::Bitmap);
    EXPECT_EQ(texture.filter, TextureFilter::Nearest);
    EXPECT_EQ(texture.wrap, TextureWrap::Clamp);
    glm::vec3 uv = texture.uvTransform * glm::vec3(0.25f, 0.25f, 1.0f);
    EXPECT_FLOAT_EQ(uv.x, 0.5f);
    EXPECT_FLOAT_EQ(uv.y, 0.75f);
    EXPECT_EQ(scene.images[0].width, 2);
}

TEST(Textures, MissingBitmapIsAnErrorNamingTheParameter) {
    std::string message = loadError(
        "<shape type=\"cube\"><bsdf type=\"diffuse\">\n<texture type=\"bitmap\" name=\"reflectance\">\n"
        "<string name=\"filename\" value=\"does-not-exist.png\"/></texture></bsdf></shape>");
    EXPECT_THAT(message, HasSubstr("test.xml:4"));
    EXPECT_THAT(message, HasSubstr("filename"));
    EXPECT_THAT(message, HasSubstr("does-not-exist.png"));
    TemporaryFolder folder;
    folder.write("garbage.png", "this is not an image");
    std::string unreadable = [&] {
        try {
            loadMitsubaSceneFromString(
                sceneXml("<shape type=\"cube\"><bsdf type=\"diffuse\">\n<texture type=\"bitmap\" name=\"reflectance\">"
                         "<string name=\"filename\" value=\"garbage.png\"/></texture></bsdf></shape>"),
                folder.path("scene.xml"));
        } catch (const SceneError& error) {
            return std::string(error.what());
        }
        return std::string();
    }();
    EXPECT_THAT(unreadable, HasSubstr("scene.xml:3"));
    EXPECT_THAT(unreadable, HasSubstr("garbage.png"));
    EXPECT_THAT(loadError("<texture type=\"gridtexture\" id=\"g\"/>\n"
                          "<shape type=\"cube\"><bsdf type=\"diffuse\"><ref name=\"reflectance\" id=\"g\"/></bsdf></shape>"),
                HasSubstr("gridtexture"));
}

// Mitsuba instantiates every declared object, used or not: an unused bsdf or texture with an
// unknown type or a bad parameter stops the load (naming the element and line); a good unused
// one is only reported, and the render carries none of it.
TEST(Materials, UnusedDeclarationsAreCheckedButNotRendered) {
    const std::string unknown = loadError(
        "<bsdf type=\"diffuse\" id=\"used\"/>\n<bsdf type=\"principledx\" id=\"spare\"/>\n"
        "<shape type=\"rectangle\"><ref id=\"used\"/></shape>");
    EXPECT_THAT(unknown, HasSubstr("test.xml:3"));
    EXPECT_THAT(unknown, HasSubstr("principledx"));
    EXPECT_THAT(unknown, HasSubstr("unsupported bsdf type"));
    EXPECT_THAT(loadError("<texture type=\"noise\" id=\"spare\"/>\n<shape type=\"rectangle\"/>"),
                HasSubstr("unsupported texture type"));
    EXPECT_THAT(loadError("<bsdf type=\"dielectric\" id=\"spare\">"
                          "<string name=\"int_ior\" value=\"unobtainium\"/></bsdf>\n"
                          "<shape type=\"rectangle\"/>"),
                HasSubstr("unobtainium"));
    const Scene scene = load(
        "<bsdf type=\"roughplastic\" id=\"spare\"/>\n<shape type=\"rectangle\"/>");
    EXPECT_EQ(countWarningsContaining(scene, "declared but never used"), 1);
    for (const Material& material : scene.materials)
        EXPECT_NE(material.type, MaterialType::RoughPlastic) << "the unused bsdf was rendered";
}

// Mitsuba's case rules for names: IOR names are looked up lower-cased, conductor presets by the
// data files' spelling ("Cu", not "cu"), and "none" in any case means no preset.
TEST(Materials, NamedIorsAndConductorPresetsFollowMitsubasCaseRules) {
    const Scene iors = load(
        "<bsdf type=\"dielectric\" id=\"glass\"><string name=\"int_ior\" value=\"BK7\"/>"
        "<string name=\"ext_ior\" value=\"Air\"/></bsdf>\n"
        "<shape type=\"rectangle\"><ref id=\"glass\"/></shape>");
    const Material& glass = iors.materials[size_t(iors.meshes[0].material)];
    EXPECT_FLOAT_EQ(glass.intIor, 1.5046f);
    EXPECT_FLOAT_EQ(glass.extIor, 1.000277f);
    for (const char* none : {"none", "None", "NONE"}) {
        const Scene scene = load(std::string("<bsdf type=\"conductor\" id=\"m\"><string name=\"material\" value=\"") +
                                 none + "\"/></bsdf>\n<shape type=\"rectangle\"><ref id=\"m\"/></shape>");
        const Material& mirror = scene.materials[size_t(scene.meshes[0].material)];
        EXPECT_EQ(mirror.eta, Rgb(0.0f)) << none;
        EXPECT_EQ(mirror.k, Rgb(1.0f)) << none;
    }
    EXPECT_THAT(loadError("<bsdf type=\"conductor\"><string name=\"material\" value=\"cu\"/></bsdf>\n"
                          "<shape type=\"rectangle\"/>"),
                HasSubstr("unknown conductor 'cu'"));
}

// Every conductor preset Mitsuba's data knows (a-C ... W, the *_palik names) loads, and its
// Fresnel reflectance is finite and in [0, 1] at every angle (some RGB reductions have k or, for
// AlSb, eta slightly below 0).
TEST(Materials, EveryConductorPresetLoadsWithAFiniteFresnelTerm) {
    for (const char* name : {"a-C", "Ag", "Al", "AlAs", "AlSb", "Au", "Be", "Cr", "CsI", "Cu",
                             "Cu2O", "CuO", "d-C", "Hg", "HgTe", "Ir", "K", "Li", "MgO", "Mo",
                             "Na_palik", "Nb", "Ni_palik", "Rh", "Se", "Se-e", "SiC", "SnTe", "Ta",
                             "Te", "Te-e", "ThF4", "TiC", "TiN", "TiO2", "TiO2-e", "VC",
                             "V_palik", "VN", "W"}) {
        const Scene scene = load(std::string("<bsdf type=\"roughconductor\" id=\"m\">"
                                             "<string name=\"material\" value=\"") +
                                 name + "\"/></bsdf>\n<shape type=\"rectangle\"><ref id=\"m\"/></shape>");
        const Material& metal = scene.materials[size_t(scene.meshes[0].material)];
        for (float cosine : {0.0f, 0.05f, 0.3f, 0.7f, 1.0f}) {
            const Rgb reflectance = fresnelConductorRgb(cosine, metal.eta, metal.k);
            for (int c = 0; c < 3; ++c) {
                EXPECT_TRUE(std::isfinite(reflectance[c])) << name << " at cos " << cosine;
                EXPECT_GE(reflectance[c], 0.0f) << name;
                EXPECT_LE(reflectance[c], 1.0f) << name;
            }
        }
    }
}

}  // namespace
}  // namespace pg::loader_test
