// Mitsuba 3's principled bsdf: its parameters and Mitsuba's defaults, constant and textured
// forms, eta from `specular`, Mitsuba's nudges with spec_trans, the sampling rates, the device
// scene's features, and errors naming file:line and parameter; principledthin's parameters,
// defaults and refusals.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "host/bsdf/bsdf.h"
#include "loader/loader_test_helpers.h"
#include "scenes/io/image_io.h"
#include "scenes/scene_error.h"

namespace pg::loader_test {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

const Material& firstMaterial(const Scene& scene) {
    return scene.materials.at(size_t(scene.meshes.at(0).material));
}
Scene loadPrincipled(const std::string& parameters) {
    return load("<shape type=\"cube\">\n<bsdf type=\"principled\">\n" + parameters +
                "\n</bsdf>\n</shape>");
}
std::string principledError(const std::string& parameters) {
    return loadError("<shape type=\"cube\">\n<bsdf type=\"principled\">\n" + parameters +
                     "\n</bsdf>\n</shape>");
}

TEST(Principled, DefaultsAreMitsubas) {
    const Scene scene = loadPrincipled("");
    const Material& m = firstMaterial(scene);
    EXPECT_EQ(m.type, MaterialType::Principled);
    const Principled& p = m.principled;
    for (TextureId id : {p.roughness, p.anisotropic, p.metallic, p.specTrans, p.specTint, p.sheen,
                         p.sheenTint, p.flatness, p.clearcoat, p.clearcoatGloss})
        EXPECT_EQ(id, kNone);
    EXPECT_FLOAT_EQ(p.eta, 1.5f);  // specular 0.5
    EXPECT_EQ(p.diffuseRate, 1.0f);
    EXPECT_EQ(p.specularRate, 1.0f);
    EXPECT_EQ(p.clearcoatRate, 1.0f);
    EXPECT_FALSE(isAnisotropic(m));
    const BsdfParams params = resolveBsdfParams(scene, m, glm::vec2(0.3f));
    EXPECT_EQ(params.reflectance, Rgb(0.5f));  // base_color
    EXPECT_EQ(params.principled.roughness, 0.5f);
    EXPECT_EQ(params.principled.metallic, 0.0f);
    EXPECT_EQ(params.principled.clearcoatGloss, 0.0f);
    EXPECT_FLOAT_EQ(params.alphaU, 0.25f);
    EXPECT_FLOAT_EQ(params.alphaV, 0.25f);
    EXPECT_NO_THROW(validateScene(scene));
}

TEST(Principled, ConstantParametersAndRates) {
    const Scene scene = loadPrincipled(
        "<rgb name=\"base_color\" value=\"0.8, 0.2, 0.1\"/>\n"
        "<float name=\"roughness\" value=\"0.2\"/><float name=\"anisotropic\" value=\"0.5\"/>\n"
        "<float name=\"metallic\" value=\"0.7\"/><float name=\"spec_trans\" value=\"0.4\"/>\n"
        "<float name=\"spec_tint\" value=\"0.4\"/><float name=\"sheen\" value=\"0.3\"/>\n"
        "<float name=\"sheen_tint\" value=\"0.2\"/><float name=\"flatness\" value=\"0.1\"/>\n"
        "<float name=\"clearcoat\" value=\"0.6\"/><float name=\"clearcoat_gloss\" value=\"0.3\"/>\n"
        "<float name=\"specular\" value=\"0.6\"/>\n"
        "<float name=\"main_specular_sampling_rate\" value=\"2\"/>\n"
        "<float name=\"clearcoat_sampling_rate\" value=\"0.5\"/>\n"
        "<float name=\"diffuse_reflectance_sampling_rate\" value=\"0.25\"/>");
    const Material& m = firstMaterial(scene);
    const BsdfParams params = resolveBsdfParams(scene, m, glm::vec2(0.0f));
    EXPECT_NEAR(params.reflectance.x, 0.8f, 1e-6f);
    const pg_shared::PrincipledParams& p = params.principled;
    EXPECT_FLOAT_EQ(p.roughness, 0.2f);
    EXPECT_FLOAT_EQ(p.metallic, 0.7f);
    EXPECT_FLOAT_EQ(p.specTrans, 0.4f);
    EXPECT_FLOAT_EQ(p.specTint, 0.4f);
    EXPECT_FLOAT_EQ(p.sheen, 0.3f);
    EXPECT_FLOAT_EQ(p.sheenTint, 0.2f);
    EXPECT_FLOAT_EQ(p.flatness, 0.1f);
    EXPECT_FLOAT_EQ(p.clearcoat, 0.6f);
    EXPECT_FLOAT_EQ(p.clearcoatGloss, 0.3f);
    EXPECT_EQ(p.specularRate, 2.0f);
    EXPECT_EQ(p.clearcoatRate, 0.5f);
    EXPECT_EQ(p.diffuseRate, 0.25f);
    EXPECT_NEAR(params.eta1, 2.0 / (1.0 - std::sqrt(0.08 * 0.6)) - 1.0, 1e-6);
    // calc_dist_params: aspect = sqrt(1 - 0.9 * 0.5).
    const double aspect = std::sqrt(1.0 - 0.45);
    EXPECT_NEAR(params.alphaU, 0.04 / aspect, 1e-7);
    EXPECT_NEAR(params.alphaV, 0.04 * aspect, 1e-7);
    EXPECT_TRUE(isAnisotropic(m));
    EXPECT_NO_THROW(validateScene(scene));
}

TEST(Principled, EtaAndMitsubasNudgesForTransmission) {
    EXPECT_FLOAT_EQ(firstMaterial(loadPrincipled("<float name=\"eta\" value=\"1.33\"/>")).principled.eta, 1.33f);
    // eta 1 / specular 0 cannot transmit: Mitsuba makes them 1.001 / 1e-3 when spec_trans is given.
    EXPECT_EQ(firstMaterial(loadPrincipled("<float name=\"eta\" value=\"1\"/>")).principled.eta, 1.0f);
    EXPECT_EQ(firstMaterial(loadPrincipled("<float name=\"eta\" value=\"1\"/><float name=\"spec_trans\" value=\"0.5\"/>"))
                  .principled.eta, 1.001f);
    EXPECT_EQ(firstMaterial(loadPrincipled("<float name=\"specular\" value=\"0\"/>")).principled.eta, 1.0f);
    EXPECT_NEAR(firstMaterial(loadPrincipled("<float name=\"specular\" value=\"0\"/><float name=\"spec_trans\" value=\"1\"/>"))
                    .principled.eta, 2.0 / (1.0 - std::sqrt(0.08 * 1e-3)) - 1.0, 1e-6);
    // A <float> spec_trans of 0 is no transmission lobe (Mitsuba's get_flag): no nudge.
    EXPECT_EQ(firstMaterial(loadPrincipled("<float name=\"eta\" value=\"1\"/><float name=\"spec_trans\" value=\"0\"/>"))
                  .principled.eta, 1.0f);
}

TEST(Principled, TexturedParameters) {
    const Scene scene = loadPrincipled(
        "<texture type=\"checkerboard\" name=\"roughness\"><float name=\"color0\" value=\"0.2\"/>"
        "<float name=\"color1\" value=\"0.8\"/></texture>\n"
        "<texture type=\"checkerboard\" name=\"base_color\"><rgb name=\"color0\" value=\"1, 0, 0\"/>"
        "<rgb name=\"color1\" value=\"0, 0, 1\"/></texture>\n"
        "<texture type=\"checkerboard\" name=\"metallic\"><rgb name=\"color0\" value=\"1, 0, 0\"/>"
        "<rgb name=\"color1\" value=\"0, 0, 0\"/></texture>\n"
        "<texture type=\"checkerboard\" name=\"anisotropic\"/>");
    const Material& m = firstMaterial(scene);
    EXPECT_EQ(scene.textures.at(size_t(m.principled.roughness)).type, TextureType::Checkerboard);
    EXPECT_TRUE(isAnisotropic(m));
    const BsdfParams a = resolveBsdfParams(scene, m, glm::vec2(0.25f, 0.25f));
    const BsdfParams b = resolveBsdfParams(scene, m, glm::vec2(0.75f, 0.25f));
    EXPECT_NE(a.principled.roughness, b.principled.roughness);
    EXPECT_NEAR(a.principled.roughness + b.principled.roughness, 1.0f, 1e-6f);
    // An RGB texture read as a scalar is its luminance (Mitsuba's eval_1).
    const float metallic = std::max(a.principled.metallic, b.principled.metallic);
    EXPECT_NEAR(metallic, 0.212671f, 1e-6f);
    EXPECT_NE(a.reflectance, b.reflectance);
    EXPECT_NO_THROW(validateScene(scene));
}

TEST(Principled, ErrorsNameLineAndParameter) {
    struct Bad {
        const char* parameters;
        const char* expected;
    };
    for (const Bad& bad : {Bad{"<float name=\"roughness\" value=\"1.5\"/>", "roughness"},
                           Bad{"<float name=\"metallic\" value=\"-0.1\"/>", "metallic"},
                           Bad{"<rgb name=\"sheen\" value=\"0.5, 2, 0.5\"/>", "sheen"},
                           Bad{"<float name=\"specular\" value=\"13\"/>", "specular"},
                           Bad{"<float name=\"eta\" value=\"-1\"/>", "eta"},
                           Bad{"<float name=\"clearcoat_sampling_rate\" value=\"-1\"/>", "clearcoat_sampling_rate"},
                           Bad{"<float name=\"main_specular_sampling_rate\" value=\"0\"/>", "main_specular_sampling_rate"}}) {
        const std::string message = principledError(bad.parameters);
        EXPECT_THAT(message, HasSubstr("test.xml:4")) << bad.parameters << ": " << message;
        EXPECT_THAT(message, HasSubstr(bad.expected)) << bad.parameters << ": " << message;
    }
    // A misspelt parameter is reported (as every unused one: a warning naming it).
    EXPECT_THAT(allWarnings(loadPrincipled("<float name=\"rougness\" value=\"0.5\"/>")),
                HasSubstr("rougness"));
    const std::string both = principledError("<float name=\"eta\" value=\"1.4\"/>\n<float name=\"specular\" value=\"0.5\"/>");
    EXPECT_THAT(both, HasSubstr("test.xml:3"));
    EXPECT_THAT(both, HasSubstr("either 'eta' or 'specular'"));
    const std::string coated = loadError(
        "<shape type=\"cube\">\n<bsdf type=\"coating\"><bsdf type=\"principled\"/></bsdf>\n</shape>", {}, "0.6.0");
    EXPECT_THAT(coated, HasSubstr("principled"));
}

Scene loadThin(const std::string& parameters) {
    return load("<shape type=\"cube\">\n<bsdf type=\"principledthin\">\n" + parameters +
                "\n</bsdf>\n</shape>");
}

TEST(PrincipledThin, DefaultsAreMitsubas) {
    const Scene scene = loadThin("");
    const Material& m = firstMaterial(scene);
    EXPECT_EQ(m.type, MaterialType::PrincipledThin);
    const Principled& p = m.principled;
    for (TextureId id : {p.roughness, p.anisotropic, p.specTrans, p.specTint, p.sheen, p.sheenTint,
                         p.flatness, p.diffTrans, p.thinEta})
        EXPECT_EQ(id, kNone);
    for (float rate : {p.diffuseRate, p.specularRate, p.specularTransmittanceRate, p.diffuseTransmittanceRate})
        EXPECT_EQ(rate, 1.0f);
    const BsdfParams params = resolveBsdfParams(scene, m, glm::vec2(0.3f));
    EXPECT_EQ(params.reflectance, Rgb(0.5f));
    EXPECT_EQ(params.principled.roughness, 0.5f);
    EXPECT_EQ(params.principled.diffTrans, 0.0f);
    EXPECT_EQ(params.eta1, 1.5f);
    EXPECT_FLOAT_EQ(params.alphaU, 0.25f);
    EXPECT_FALSE(isAnisotropic(m));
    EXPECT_NO_THROW(validateScene(scene));
}

TEST(PrincipledThin, ParametersTexturedEtaAndRates) {
    const Scene scene = loadThin(
        "<rgb name=\"base_color\" value=\"0.7, 0.1, 0.1\"/>\n"
        "<float name=\"roughness\" value=\"0.15\"/><float name=\"spec_tint\" value=\"0.1\"/>\n"
        "<float name=\"anisotropic\" value=\"0.5\"/><float name=\"spec_trans\" value=\"0.8\"/>\n"
        "<float name=\"diff_trans\" value=\"0.3\"/><float name=\"sheen\" value=\"0.2\"/>\n"
        "<texture type=\"checkerboard\" name=\"eta\"><rgb name=\"color0\" value=\"1.33\"/>"
        "<rgb name=\"color1\" value=\"1.6\"/></texture>\n"
        "<float name=\"specular_transmittance_sampling_rate\" value=\"2\"/>\n"
        "<float name=\"diffuse_transmittance_sampling_rate\" value=\"0.5\"/>");
    const Material& m = firstMaterial(scene);
    EXPECT_TRUE(isAnisotropic(m));
    EXPECT_EQ(m.principled.specularTransmittanceRate, 2.0f);
    EXPECT_EQ(m.principled.diffuseTransmittanceRate, 0.5f);
    const BsdfParams a = resolveBsdfParams(scene, m, glm::vec2(0.1f, 0.1f));
    const BsdfParams b = resolveBsdfParams(scene, m, glm::vec2(0.6f, 0.1f));
    EXPECT_FLOAT_EQ(a.principled.diffTrans, 0.15f);  // Mitsuba halves diff_trans
    EXPECT_FLOAT_EQ(a.principled.anisotropic, 0.5f);
    EXPECT_FLOAT_EQ(a.principled.specTrans, 0.8f);
    EXPECT_EQ(std::min(a.eta1, b.eta1), 1.33f);  // the textured eta, per hit
    EXPECT_EQ(std::max(a.eta1, b.eta1), 1.6f);
    EXPECT_NO_THROW(validateScene(scene));
}

TEST(PrincipledThin, ErrorsNameLineAndParameter) {
    struct Bad {
        const char* parameters;
        const char* expected;
    };
    for (const Bad& bad : {Bad{"<float name=\"spec_trans\" value=\"1.2\"/>", "spec_trans"},
                           Bad{"<float name=\"diff_trans\" value=\"2.5\"/>", "diff_trans"},
                           Bad{"<float name=\"eta\" value=\"0\"/>", "eta"},
                           Bad{"<float name=\"specular_transmittance_sampling_rate\" value=\"-1\"/>",
                               "specular_transmittance_sampling_rate"}}) {
        const std::string message = loadError("<shape type=\"cube\">\n<bsdf type=\"principledthin\">\n" +
                                              std::string(bad.parameters) + "\n</bsdf>\n</shape>");
        EXPECT_THAT(message, HasSubstr("test.xml:4")) << bad.parameters << ": " << message;
        EXPECT_THAT(message, HasSubstr(bad.expected)) << bad.parameters << ": " << message;
    }
    EXPECT_THAT(loadError("<shape type=\"cube\">\n<bsdf type=\"principledthin\">\n"
                          "<float name=\"specular_transmittance_sampling_rate\" value=\"0\"/>"
                          "<float name=\"diffuse_transmittance_sampling_rate\" value=\"0\"/>\n</bsdf>\n</shape>"),
                HasSubstr("nothing would sample the sheet's transmission"));
    EXPECT_THAT(loadError("<shape type=\"cube\">\n<bsdf type=\"coating\"><bsdf type=\"principledthin\"/>"
                          "</bsdf>\n</shape>", {}, "0.6.0"),
                HasSubstr("principledthin"));
}

// A textured eta is checked value by value: a checkerboard colour or a bitmap texel that is
// not positive is an error naming the parameter, the file and the pixel.
TEST(PrincipledThin, TexturedEtaMustBePositiveEverywhere) {
    EXPECT_THAT(loadError("<shape type=\"cube\">\n<bsdf type=\"principledthin\">\n"
                          "<texture type=\"checkerboard\" name=\"eta\"><rgb name=\"color0\" "
                          "value=\"1.4\"/><rgb name=\"color1\" value=\"0\"/></texture>\n"
                          "</bsdf>\n</shape>"),
                AllOf(HasSubstr("test.xml:4"), HasSubstr("eta"), HasSubstr("checkerboard")));
    TemporaryFolder folder;
    Image image;
    image.width = 2;
    image.height = 2;
    image.rgb = {1.5f, 1.5f, 1.5f, 1.5f, 1.5f, 1.5f, 1.5f, -0.25f, 1.5f, 1.5f, 1.5f, 1.5f};
    writeExr(folder.path("eta.exr"), image);
    const std::string xml =
        "<scene version=\"3.0.0\">\n<shape type=\"cube\">\n<bsdf type=\"principledthin\">\n"
        "<texture type=\"bitmap\" name=\"eta\"><string name=\"filename\" value=\"eta.exr\"/>"
        "<boolean name=\"raw\" value=\"true\"/></texture>\n</bsdf>\n</shape>\n</scene>";
    std::string message;
    try {
        loadMitsubaSceneFromString(xml, folder.path("scene.xml"));
    } catch (const SceneError& error) {
        message = error.what();
    }
    EXPECT_THAT(message, AllOf(HasSubstr("scene.xml:4"), HasSubstr("eta"), HasSubstr("eta.exr"),
                               HasSubstr("pixel (0, 1)"), HasSubstr("-0.25")));
    image.rgb[7] = 1.2f;  // all positive: loads
    writeExr(folder.path("eta.exr"), image);
    EXPECT_NO_THROW(loadMitsubaSceneFromString(xml, folder.path("scene.xml")));
}

TEST(Principled, ValidationRefusesBadFields) {
    Scene scene = loadPrincipled("");
    scene.materials.at(size_t(scene.meshes.at(0).material)).principled.eta = NAN;
    EXPECT_THROW(validateScene(scene), SceneError);
    scene = loadPrincipled("");
    scene.materials.at(size_t(scene.meshes.at(0).material)).principled.sheen = 9999;
    EXPECT_THROW(validateScene(scene), SceneError);
    scene = loadPrincipled("");
    scene.materials.at(size_t(scene.meshes.at(0).material)).principled.diffuseRate = -1.0f;
    EXPECT_THROW(validateScene(scene), SceneError);
}

}  // namespace
}  // namespace pg::loader_test
