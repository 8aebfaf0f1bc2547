// Sampled spectra -> linear sRGB as Mitsuba 3 (scalar_rgb) and Mitsuba 0.6 (RGB build) convert
// them at load time (spectrum_to_rgb.h), against numbers computed independently by a short Python
// script (no numpy) from the tabulated CIE data:
//  - Mitsuba 3: its rule re-implemented in double precision (values times 1 / 106.7502593994140625,
//    1000 samples at 360 + 470 i / 999 nm each weighted 0.47 nm, 5 nm CIE 1931 table and, for
//    reflectances, 5 nm D65 / 98.99741751876255, linearly interpolated; XYZ -> sRGB matrix);
//  - Mitsuba 0.6: the zero-extended spectrum times the 1 nm CIE 1931 table integrated by the
//    midpoint rule at 0.005 nm steps, divided by the integral of y-bar at the same steps (the code
//    integrates exactly instead, so this checks it by a different method).
#include <algorithm>
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "loader_test_helpers.h"
#include "scenes/mitsuba/spectrum_to_rgb.h"

namespace pg::loader_test {
namespace {

using mitsuba::SpectrumDialect;
using mitsuba::SpectrumRole;
using ::testing::HasSubstr;

// Relative 1e-4 of the largest component (the smallest ones may be near 0).
void expectRgb(glm::vec3 actual, glm::vec3 expected) {
    const float scale = std::max({std::abs(expected.x), std::abs(expected.y), std::abs(expected.z)});
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(actual[i], expected[i], 1e-4f * scale) << "component " << i;
}

glm::vec3 mi3(const std::vector<float>& nm, const std::vector<float>& v, SpectrumRole role) {
    return mitsuba::sampledSpectrumToLinearSrgb(nm, v, role, SpectrumDialect::Mitsuba3);
}
glm::vec3 mi06(const std::vector<float>& nm, const std::vector<float>& v) {
    return mitsuba::sampledSpectrumToLinearSrgb(nm, v, SpectrumRole::Emission, SpectrumDialect::Mitsuba06);
}

const std::vector<float> kLightNm = {400, 500, 600, 700};
const std::vector<float> kLight = {0, 8, 15.6f, 18.4f};  // mitsuba-data's cbox light

TEST(SpectrumConversion, TablesAreTheCie1931AndD65Data) {
    using namespace mitsuba::cie;
    // Every fifth 1 nm entry is the CIE 5 nm value (spot checks) ...
    EXPECT_FLOAT_EQ(kXBar1nm[600 - 360], 1.0622f);
    EXPECT_FLOAT_EQ(kYBar1nm[555 - 360], 1.0f);
    EXPECT_FLOAT_EQ(kZBar1nm[445 - 360], 1.7826f);
    EXPECT_FLOAT_EQ(kXBar1nm[830 - 360], 1.251141e-06f);
    EXPECT_FLOAT_EQ(kD65At5nm[(560 - 360) / 5], 100.0f);
    // ... and the sums of the 1 nm tables are those of CIE 1931 over 360-830 nm.
    double x = 0, y = 0, z = 0;
    for (int i = 0; i < kCie1nmSamples; ++i) x += kXBar1nm[i], y += kYBar1nm[i], z += kZBar1nm[i];
    EXPECT_NEAR(x, 106.865469, 1e-4);
    EXPECT_NEAR(y, 106.856980, 1e-4);
    EXPECT_NEAR(z, 106.892251, 1e-4);
    // Mitsuba 3's curves are the 5 nm table, interpolated linearly.
    EXPECT_NEAR(mitsuba::cieColorMatching(552.5f).y, 0.5 * (0.9949501 + 1.0), 1e-6);  // 550, 555 nm
    EXPECT_EQ(mitsuba::cieColorMatching(359.0f), glm::vec3(0.0f));
}

TEST(SpectrumConversion, Mitsuba3ConstantSpectrum) {
    // An emitter's constant 1 is equal-energy white (XYZ ~ 1), purple in sRGB; a reflectance's is
    // weighted by D65 and comes out white.
    expectRgb(mi3({360, 830}, {1, 1}, SpectrumRole::Emission), {1.20488368f, 0.948228181f, 0.9092668f});
    expectRgb(mi3({360, 830}, {1, 1}, SpectrumRole::Reflectance), {0.998985332f, 0.998873715f, 0.998801526f});
    expectRgb(mi3({360, 830}, {1, 1}, SpectrumRole::UnboundedCoefficient),
              {0.998985332f, 0.998873715f, 0.998801526f});
}

TEST(SpectrumConversion, Mitsuba3NarrowSpectrum) {
    expectRgb(mi3({549, 550, 551}, {0, 1, 0}, SpectrumRole::Emission),
              {-0.00120387356f, 0.0134872178f, -0.00158078048f});
    expectRgb(mi3({549, 550, 551}, {0, 1, 0}, SpectrumRole::Reflectance),
              {-0.00126474906f, 0.014167713f, -0.00166053373f});
}

TEST(SpectrumConversion, Mitsuba3EmitterSpectrum) {
    expectRgb(mi3(kLightNm, kLight, SpectrumRole::Emission), {20.7108368f, 10.8546345f, 2.77115178f});
}

TEST(SpectrumConversion, Mitsuba06Spectra) {
    expectRgb(mi06({360, 830}, {1, 1}), {1.20488636f, 0.948228175f, 0.9092664f});
    expectRgb(mi06({549, 550, 551}, {0, 1, 0}), {-0.0012068583f, 0.0135377779f, -0.00158730279f});
    // Zero-extended to 800 nm: the last sample is not 0.
    expectRgb(mi06(kLightNm, kLight), {20.7797625f, 10.8475813f, 2.7705549f});
    // 0.6 weights nothing by D65, reflectances included.
    expectRgb(mitsuba::sampledSpectrumToLinearSrgb({400, 600, 700}, {0.2f, 1.4f, 1.6f},
                                                   SpectrumRole::Reflectance, SpectrumDialect::Mitsuba06),
              {1.83933892f, 1.01522381f, 0.387464469f});
}

TEST(SpectrumConversion, UniformSpectra) {
    // Mitsuba 3 in an emitter: v * xyz_to_srgb(1, 1, 1) (the matrix's row sums).
    expectRgb(mitsuba::uniformSpectrumToLinearSrgb(2.0f, SpectrumRole::Emission, SpectrumDialect::Mitsuba3),
              2.0f * glm::vec3(1.204794f, 0.948291f, 0.908916f));
    EXPECT_EQ(mitsuba::uniformSpectrumToLinearSrgb(0.3f, SpectrumRole::Reflectance, SpectrumDialect::Mitsuba3),
              glm::vec3(0.3f));
    EXPECT_EQ(mitsuba::uniformSpectrumToLinearSrgb(2.0f, SpectrumRole::Emission, SpectrumDialect::Mitsuba06),
              glm::vec3(2.0f));
    // A single sample is uniform too.
    EXPECT_EQ(mi3({550}, {0.3f}, SpectrumRole::Reflectance), glm::vec3(0.3f));
}

// Through the loader: the scene version picks the dialect, the parameter the role.
Scene emitterScene(const std::string& spectrum, const std::string& version) {
    return load("<shape type=\"rectangle\"><emitter type=\"area\">" + spectrum + "</emitter></shape>", {},
                version);
}

TEST(SpectrumConversion, LoaderUsesTheSceneDialectForEmitters) {
    const std::string light = "<spectrum name=\"radiance\" value=\"400:0, 500:8, 600:15.6, 700:18.4\"/>";
    expectRgb((emitterScene(light, "3.0.0")).emitters.at(0).radiance,
              {20.7108368f, 10.8546345f, 2.77115178f});
    expectRgb((emitterScene(light, "0.6.0")).emitters.at(0).radiance,
              {20.7797625f, 10.8475813f, 2.7705549f});
    const std::string uniform = "<spectrum name=\"radiance\" value=\"2\"/>";
    expectRgb((emitterScene(uniform, "3.0.0")).emitters.at(0).radiance,
              2.0f * glm::vec3(1.204794f, 0.948291f, 0.908916f));
    EXPECT_EQ((emitterScene(uniform, "0.6.0")).emitters.at(0).radiance, glm::vec3(2.0f));
}

TEST(SpectrumConversion, ReflectancesAreD65WeightedAndClamped) {
    auto reflectance = [](const std::string& values, std::string* warnings) {
        Scene scene = load("<shape type=\"cube\"><bsdf type=\"diffuse\"><spectrum name=\"reflectance\" value=\"" +
                           values + "\"/></bsdf></shape>");
        *warnings = allWarnings(scene);
        const Material& material = scene.materials.at(size_t(scene.meshes.at(0).material));
        return scene.textures.at(size_t(material.reflectance)).value;
    };
    std::string warnings;
    // Unclamped (1.56264933, 1.06389825, 0.444767019): R and G clamped to 1.
    expectRgb(reflectance("400:0.2, 600:1.4, 700:1.6", &warnings), {1.0f, 1.0f, 0.444767019f});
    EXPECT_THAT(warnings, HasSubstr("clamped"));
    // Unclamped (0.0261932215, 0.604396687, -0.0633013675): B clamped to 0.
    expectRgb(reflectance("400:0, 500:0, 550:1, 600:0, 700:0", &warnings), {0.0261932215f, 0.604396687f, 0.0f});
    EXPECT_THAT(warnings, HasSubstr("clamped"));
}

}  // namespace
}  // namespace pg::loader_test
