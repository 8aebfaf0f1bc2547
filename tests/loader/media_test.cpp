// Participating media in both dialects: homogeneous coefficients (Mitsuba 0.6's presets, its
// Skin1 defaults and (1 - g) reduction; Mitsuba 3's albedo / sigma_t / scale, constvolume),
// phase functions, where media attach (shape interior/exterior, sensor, scene-level ids), null
// interfaces, integrators that ignore media, and the errors for what is not supported.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "loader_test_helpers.h"

namespace pg::loader_test {
namespace {

using ::testing::HasSubstr;

void expectRgbNear(const Rgb& actual, const Rgb& expected, float tolerance = 1e-5f) {
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(actual[c], expected[c], tolerance * std::max(1.0f, std::fabs(expected[c])))
            << "channel " << c;
}

const char* const kVolpath = "<integrator type=\"volpath\"/>\n";

TEST(MediaLoader, LegacyHomogeneousOnShapeAndSensor) {
    const Scene scene = load(std::string(kVolpath) + R"(
<medium type="homogeneous" id="fog">
  <spectrum name="sigmaA" value="0.1"/>
  <rgb name="sigmaS" value="0.5, 0.25, 0.125"/>
  <phase type="hg"><float name="g" value="0.3"/></phase>
</medium>
<sensor type="perspective"><ref id="fog"/></sensor>
<shape type="cube"><ref name="interior" id="fog"/></shape>
<shape type="rectangle"><ref name="exterior" id="fog"/><bsdf type="diffuse"/></shape>)",
                             {}, "0.6.0");
    ASSERT_EQ(scene.media.size(), 1u);  // one element, built once
    const Medium& fog = scene.media[0];
    EXPECT_EQ(fog.name, "fog");
    expectRgbNear(fog.sigmaA, Rgb(0.1f));
    expectRgbNear(fog.sigmaS, Rgb(0.5f, 0.25f, 0.125f));
    EXPECT_EQ(fog.phase, PhaseFunctionType::HenyeyGreenstein);
    EXPECT_FLOAT_EQ(fog.g, 0.3f);
    EXPECT_EQ(fog.source.line, 4);  // line 2: the integrator, 3: empty
    EXPECT_EQ(scene.camera.medium, 0);
    EXPECT_TRUE(scene.settings.nullInterfacesCountDepth);  // 0.6's volpath
    ASSERT_EQ(scene.meshes.size(), 2u);
    // A shape without bsdf that bounds a medium is a null interface (Mitsuba's Shape::configure).
    EXPECT_EQ(scene.meshes[0].material, kNone);
    EXPECT_EQ(scene.meshes[0].interiorMedium, 0);
    EXPECT_EQ(scene.meshes[0].exteriorMedium, kNone);
    EXPECT_NE(scene.meshes[1].material, kNone);
    EXPECT_EQ(scene.meshes[1].exteriorMedium, 0);
    EXPECT_TRUE(scene.hasVolumetrics());
    EXPECT_THAT(scene.describeVolumetrics(), HasSubstr("'fog' (test.xml:4)"));
}

TEST(MediaLoader, LegacyPresetsScaleAndReducedScattering) {
    // Jensen's Ketchup: Mitsuba's table times 100, times scale.
    Scene scene = load(std::string(kVolpath) + R"(
<shape type="cube"><medium type="homogeneous" name="interior">
  <string name="material" value="ketchup"/><float name="scale" value="0.5"/>
</medium></shape>)", {}, "0.6.0");
    ASSERT_EQ(scene.media.size(), 1u);
    expectRgbNear(scene.media[0].sigmaS, Rgb(0.18f, 0.07f, 0.03f) * 50.0f);
    expectRgbNear(scene.media[0].sigmaA, Rgb(0.061f, 0.97f, 1.45f) * 50.0f);
    EXPECT_EQ(scene.media[0].phase, PhaseFunctionType::Isotropic);
    // Narasimhan's Regular Milk carries a mean cosine that reduces sigma_s by (1 - g).
    scene = load(std::string(kVolpath) + R"(
<shape type="cube"><medium type="homogeneous" name="interior">
  <string name="material" value="Regular Milk"/>
</medium></shape>)", {}, "0.6.0");
    expectRgbNear(scene.media[0].sigmaS,
                  Rgb(18.2052f * 0.25f, 20.3826f * 0.286f, 22.3698f * 0.319f) * 100.0f, 1e-4f);
    expectRgbNear(scene.media[0].sigmaA, Rgb(0.00153f, 0.00460f, 0.01993f) * 100.0f);
    // Without a preset the coefficients start from Skin1; what is given replaces them.
    scene = load(std::string(kVolpath) + R"(
<shape type="cube"><medium type="homogeneous" name="interior">
  <spectrum name="sigmaS" value="2"/>
</medium></shape>)", {}, "0.6.0");
    expectRgbNear(scene.media[0].sigmaS, Rgb(2.0f));
    expectRgbNear(scene.media[0].sigmaA, Rgb(0.032f, 0.17f, 0.48f) * 100.0f);
    // sigmaT and albedo.
    scene = load(std::string(kVolpath) + R"(
<shape type="cube"><medium type="homogeneous" name="interior">
  <spectrum name="sigmaT" value="4"/><rgb name="albedo" value="0.5, 0.25, 1"/>
</medium></shape>)", {}, "0.6.0");
    expectRgbNear(scene.media[0].sigmaS, Rgb(2.0f, 1.0f, 4.0f));
    expectRgbNear(scene.media[0].sigmaA, Rgb(2.0f, 3.0f, 0.0f));
}

TEST(MediaLoader, Mitsuba3HomogeneousNullBsdfAndConstVolume) {
    const Scene scene = load(std::string(kVolpath) + R"(
<medium type="homogeneous" id="smoke">
  <rgb name="albedo" value="0.5, 0.6, 0.7"/>
  <float name="sigma_t" value="2"/>
  <float name="scale" value="3"/>
  <phase type="isotropic"/>
</medium>
<medium type="homogeneous" id="haze">
  <volume type="constvolume" name="albedo"><float name="value" value="0.25"/></volume>
</medium>
<sensor type="perspective"><ref id="haze"/></sensor>
<shape type="sphere"><bsdf type="null"/><ref name="interior" id="smoke"/><ref name="exterior" id="haze"/></shape>)");
    ASSERT_EQ(scene.media.size(), 2u);
    const Medium& smoke = scene.media[size_t(scene.meshes[0].interiorMedium)];
    expectRgbNear(smoke.sigmaS, Rgb(0.5f, 0.6f, 0.7f) * 6.0f);
    expectRgbNear(smoke.sigmaT(), Rgb(6.0f));
    const Medium& haze = scene.media[size_t(scene.camera.medium)];
    EXPECT_EQ(scene.meshes[0].exteriorMedium, scene.camera.medium);
    expectRgbNear(haze.sigmaS, Rgb(0.25f));  // sigma_t defaults to 1
    expectRgbNear(haze.sigmaA, Rgb(0.75f));
    EXPECT_EQ(scene.meshes[0].material, kNone);
    EXPECT_FALSE(scene.settings.nullInterfacesCountDepth);  // Mitsuba 3's volpath
    // Defaults: albedo 0.75, sigma_t 1.
    const Scene defaults = load(std::string(kVolpath) +
                                "<shape type=\"cube\"><medium type=\"homogeneous\" name=\"interior\"/></shape>");
    expectRgbNear(defaults.media[0].sigmaS, Rgb(0.75f));
    expectRgbNear(defaults.media[0].sigmaA, Rgb(0.25f));
    // hg's default g is 0.8 (both dialects).
    const Scene hg = load(std::string(kVolpath) +
                          "<shape type=\"cube\"><medium type=\"homogeneous\" name=\"interior\">"
                          "<phase type=\"hg\"/></medium></shape>");
    EXPECT_FLOAT_EQ(hg.media[0].g, 0.8f);
}

TEST(MediaLoader, IntegratorsThatIgnoreMediaDropThemWithAWarning) {
    for (const std::string integrator : {"", "<integrator type=\"path\"/>", "<integrator type=\"direct\"/>"}) {
        const Scene scene = load(integrator + R"(
<sensor type="perspective"><medium type="homogeneous"/></sensor>
<shape type="cube"><bsdf type="null"/><medium type="homogeneous" name="interior"/></shape>)");
        EXPECT_TRUE(scene.media.empty()) << integrator;
        EXPECT_EQ(scene.camera.medium, kNone);
        EXPECT_EQ(scene.meshes[0].interiorMedium, kNone);
        EXPECT_EQ(scene.meshes[0].material, kNone);  // still a null interface: transparent
        EXPECT_EQ(countWarningsContaining(scene, "ignores participating media"), 1) << allWarnings(scene);
    }
    const Scene volpath = load("<integrator type=\"volpath_simple\"/>\n"
                               "<shape type=\"cube\"><medium type=\"homogeneous\" name=\"interior\"/></shape>");
    EXPECT_EQ(volpath.media.size(), 1u);
    EXPECT_EQ(countWarningsContaining(volpath, "ignores participating media"), 0);
}

// Shapes without a bsdf: Mitsuba 0.6 makes a medium boundary a null interface, Mitsuba 3 gives
// it a diffuse bsdf like every other shape (with a warning here); both give an emitter's shape
// a black diffuse one, and other shapes a 0.5 grey one.
TEST(MediaLoader, ShapesWithoutBsdfFollowTheirDialect) {
    const std::string body = std::string(kVolpath) + R"(
<shape type="cube"><medium type="homogeneous" name="interior"/></shape>
<shape type="rectangle"><emitter type="area"/></shape>
<shape type="sphere"/>)";
    for (const char* version : {"0.6.0", "3.0.0"}) {
        const Scene scene = load(body, {}, version);
        ASSERT_EQ(scene.meshes.size(), 3u);
        const bool legacy = std::string(version) == "0.6.0";
        EXPECT_EQ(scene.meshes[0].material == kNone, legacy) << version;
        EXPECT_EQ(scene.meshes[0].interiorMedium, 0);
        EXPECT_EQ(countWarningsContaining(scene, "bounds a medium but has no bsdf"), legacy ? 0 : 1)
            << allWarnings(scene);
        auto reflectance = [&](size_t mesh) {
            const Material& material = scene.materials[size_t(scene.meshes[mesh].material)];
            EXPECT_EQ(material.type, MaterialType::Diffuse);
            return scene.textures[size_t(material.reflectance)].value;
        };
        EXPECT_EQ(reflectance(1), Rgb(0.0f)) << version;
        EXPECT_EQ(reflectance(2), Rgb(0.5f)) << version;
        if (!legacy) {
            EXPECT_EQ(reflectance(0), Rgb(0.5f));
        }
    }
}

TEST(MediaLoader, UnusedDeclarationsAreBuiltAndReported) {
    const Scene scene = load(std::string(kVolpath) +
                             "<medium type=\"homogeneous\" id=\"unused\"/>\n<shape type=\"cube\"/>");
    EXPECT_TRUE(scene.media.empty());
    EXPECT_EQ(countWarningsContaining(scene, "declared but never used"), 1);
    EXPECT_THAT(loadError("<medium type=\"heterogeneous\" id=\"unused\"/>\n<shape type=\"cube\"/>"),
                HasSubstr("test.xml:2: medium 'heterogeneous' (id \"unused\"): unsupported medium type"));
}

TEST(MediaLoader, ErrorsNameFileLineAndValue) {
    auto inShape = [](const std::string& medium) {
        return std::string(kVolpath) + "<shape type=\"cube\">" + medium + "</shape>";
    };
    EXPECT_THAT(loadError(inShape("<medium type=\"homogeneous\"/>")),
                HasSubstr("needs name=\"interior\" or name=\"exterior\""));
    EXPECT_THAT(loadError(inShape("<medium type=\"homogeneous\" name=\"interior\"><phase type=\"rayleigh\"/></medium>")),
                HasSubstr("unsupported phase function (supported: isotropic, hg)"));
    EXPECT_THAT(loadError(inShape("<medium type=\"homogeneous\" name=\"interior\"><phase type=\"hg\"><float name=\"g\" value=\"1\"/></phase></medium>")),
                HasSubstr("parameter 'g': must be in (-1, 1), got 1"));
    EXPECT_THAT(loadError(inShape("<medium type=\"homogeneous\" name=\"interior\"><float name=\"sigma_t\" value=\"-1\"/></medium>")),
                HasSubstr("must be finite and >= 0"));
    EXPECT_THAT(loadError(inShape("<medium type=\"homogeneous\" name=\"interior\"><float name=\"sigma_a\" value=\"1\"/></medium>")),
                HasSubstr("is a Mitsuba 0.6 parameter"));
    EXPECT_THAT(loadError(inShape("<medium type=\"homogeneous\" name=\"interior\"><volume type=\"gridvolume\" name=\"albedo\"/></medium>")),
                HasSubstr("only 'constvolume' volumes are supported"));
    EXPECT_THAT(loadError(inShape("<medium type=\"homogeneous\" name=\"interior\"><string name=\"material\" value=\"Mud\"/></medium>"),
                          {}, "0.6.0"),
                HasSubstr("unknown medium preset 'Mud' (known: Apple, Chicken1"));
    EXPECT_THAT(loadError(inShape("<medium type=\"homogeneous\" name=\"interior\"><string name=\"material\" value=\"Apple\"/><float name=\"sigmaS\" value=\"1\"/></medium>"),
                          {}, "0.6.0"),
                HasSubstr("either a material preset or coefficients"));
    EXPECT_THAT(loadError(inShape("<medium type=\"homogeneous\" name=\"interior\"><float name=\"sigmaS\" value=\"1\"/><float name=\"albedo\" value=\"0.5\"/></medium>"),
                          {}, "0.6.0"),
                HasSubstr("either sigmaA and sigmaS or sigmaT and albedo"));
    EXPECT_THAT(loadError(std::string(kVolpath) + "<shape type=\"cube\"><bsdf type=\"null\"/><emitter type=\"area\"/></shape>"),
                HasSubstr("a shape with a null bsdf cannot be an area emitter"));
    EXPECT_THAT(loadError(std::string(kVolpath) + "<shape type=\"cube\"><bsdf type=\"twosided\"><bsdf type=\"null\"/></bsdf></shape>"),
                HasSubstr("a null bsdf can only be a shape's own bsdf"));
    EXPECT_THAT(loadError("<subsurface type=\"dipole\"/>"), HasSubstr("subsurface scattering"));
}

}  // namespace
}  // namespace pg::loader_test
