// Scenes of Mitsuba 0.2-0.4 read through Mitsuba's own upgrade rules (upgrade_0.3.0.xsl ..
// upgrade_0.5.0.xsl): each rename checked on a small scene, the handedness fixes against the
// same camera written in 0.6, and what cannot be upgraded is refused with its line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "loader_test_helpers.h"

namespace pg {
namespace {

using loader_test::allWarnings;
using loader_test::countWarningsContaining;
using loader_test::load;
using loader_test::loadError;
using ::testing::HasSubstr;

TEST(LegacyUpgrade, A030SceneReadsAsMitsubaUpgradesIt) {
    const Scene scene = load(
        "<camera type=\"perspective\"><float name=\"fov\" value=\"40\"/>"
        "<boolean name=\"mapSmallerSide\" value=\"false\"/>"
        "<float name=\"focusDepth\" value=\"3\"/>"
        "<transform name=\"toWorld\"><lookAt origin=\"0, 0, -5\" target=\"0, 0, 0\" up=\"0, 1, 0\"/></transform>"
        "<sampler type=\"independent\"><integer name=\"sampleCount\" value=\"8\"/><integer name=\"depth\" value=\"4\"/></sampler>"
        "<film type=\"exrfilm\"><integer name=\"width\" value=\"32\"/><integer name=\"height\" value=\"16\"/>"
        "<boolean name=\"alpha\" value=\"false\"/></film></camera>\n"
        "<shape type=\"rectangle\"><bsdf type=\"diffuse\"/><luminaire type=\"area\"><rgb name=\"intensity\" value=\"4\"/></luminaire></shape>\n"
        "<luminaire type=\"directional\"><vector name=\"direction\" x=\"0\" y=\"-1\" z=\"0\"/><rgb name=\"intensity\" value=\"2\"/></luminaire>\n"
        "<luminaire type=\"constant\"><rgb name=\"intensity\" value=\"0.5\"/></luminaire>",
        {}, "0.3.0");
    EXPECT_EQ(scene.camera.fovAxis, FovAxis::Larger);  // mapSmallerSide false
    EXPECT_FLOAT_EQ(scene.camera.fovDegrees, 40.0f);
    EXPECT_EQ(scene.film.width, 32);
    EXPECT_EQ(scene.settings.samplesPerPixel, 8);
    ASSERT_EQ(scene.emitters.size(), 3u);
    EXPECT_EQ(scene.emitters[0].type, EmitterType::Area);
    EXPECT_EQ(scene.emitters[0].radiance, Rgb(4.0f));
    EXPECT_EQ(scene.emitters[1].type, EmitterType::Directional);
    EXPECT_EQ(scene.emitters[1].radiance, Rgb(2.0f));
    EXPECT_EQ(scene.emitters[2].type, EmitterType::Constant);
    EXPECT_EQ(scene.emitters[2].radiance, Rgb(0.5f));
    EXPECT_EQ(countWarningsContaining(scene, "upgraded as Mitsuba's stylesheets do (0.4.0, 0.5.0)"), 1)
        << allWarnings(scene);
    // The 0.4.0 handedness fix: the 0.3 camera's toWorld gains a leading scale x = -1, so the
    // same lookAt in 0.6 has the opposite x axis.
    const Scene modern = load(
        "<sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/>"
        "<transform name=\"toWorld\"><lookAt origin=\"0, 0, -5\" target=\"0, 0, 0\" up=\"0, 1, 0\"/></transform></sensor>",
        {}, "0.6.0");
    for (int row = 0; row < 3; ++row) {
        EXPECT_NEAR(scene.camera.cameraToWorld[0][row], -modern.camera.cameraToWorld[0][row], 1e-6f);
        EXPECT_NEAR(scene.camera.cameraToWorld[1][row], modern.camera.cameraToWorld[1][row], 1e-6f);
        EXPECT_NEAR(scene.camera.cameraToWorld[2][row], modern.camera.cameraToWorld[2][row], 1e-6f);
    }
}

TEST(LegacyUpgrade, Pre030RenamesOfPluginsAndParameters) {
    const Scene scene = load(
        "<shape type=\"cube\"><bsdf type=\"lambertian\"><rgb name=\"reflectance\" value=\"0.3\"/></bsdf></shape>\n"
        "<shape type=\"cube\"><bsdf type=\"roughmetal\"><float name=\"alphaB\" value=\"0.2\"/></bsdf></shape>\n"
        "<shape type=\"cube\"><bsdf type=\"roughglass\"><float name=\"alphaB\" value=\"0.1\"/></bsdf></shape>\n"
        "<shape type=\"cube\"><bsdf type=\"microfacet\"><float name=\"alphaB\" value=\"0.3\"/></bsdf></shape>\n"
        "<shape type=\"cube\"><bsdf type=\"mirror\"/></shape>\n"
        "<shape type=\"cube\"><bsdf type=\"ward\"><float name=\"alphaX\" value=\"0.05\"/><float name=\"alphaY\" value=\"0.2\"/></bsdf></shape>\n"
        "<shape type=\"sphere\"><boolean name=\"inverted\" value=\"true\"/></shape>\n"
        "<shape type=\"cylinder\"><point name=\"p1\" x=\"0\" y=\"0\" z=\"0\"/><point name=\"p2\" x=\"0\" y=\"2\" z=\"0\"/></shape>\n"
        "<shape type=\"rectangle\"/>",
        {}, "0.2.1");
    ASSERT_EQ(scene.meshes.size(), 9u);
    auto materialOf = [&](size_t mesh) { return scene.materials[size_t(scene.meshes[mesh].material)]; };
    EXPECT_EQ(materialOf(0).type, MaterialType::Diffuse);
    EXPECT_EQ(materialOf(1).type, MaterialType::RoughConductor);
    EXPECT_FLOAT_EQ(materialOf(1).alphaU, 0.2f);
    EXPECT_EQ(materialOf(2).type, MaterialType::RoughDielectric);
    EXPECT_FLOAT_EQ(materialOf(2).alphaU, 0.1f);
    EXPECT_EQ(materialOf(3).type, MaterialType::RoughPlastic);
    EXPECT_EQ(materialOf(4).type, MaterialType::Conductor);  // chrome
    EXPECT_EQ(materialOf(5).type, MaterialType::Ward);
    EXPECT_FLOAT_EQ(materialOf(5).alphaU, 0.05f);
    EXPECT_FLOAT_EQ(materialOf(5).alphaV, 0.2f);
    EXPECT_FALSE(scene.meshes[6].analyticSphere);  // inverted: normals flipped
    float lowest = 1e9f, highest = -1e9f;
    for (const glm::vec3& p : scene.meshes[7].positions) {
        lowest = std::min(lowest, p.y);
        highest = std::max(highest, p.y);
    }
    EXPECT_NEAR(lowest, 0.0f, 1e-6f);
    EXPECT_NEAR(highest, 2.0f, 1e-6f);  // p1 / p2 became p0 / p1
    EXPECT_EQ(materialOf(8).type, MaterialType::Diffuse);  // shapes without a bsdf get one
    EXPECT_EQ(countWarningsContaining(scene, "(0.3.0, 0.4.0, 0.5.0)"), 1) << allWarnings(scene);
}

TEST(LegacyUpgrade, OldLookAtAttributesAndWhatCannotBeUpgraded) {
    const Scene scene = load(
        "<camera type=\"perspective\"><transform name=\"toWorld\">"
        "<lookAt ox=\"0\" oy=\"0\" oz=\"-5\" tx=\"0\" ty=\"0\" tz=\"0\" ux=\"0\" uy=\"1\" uz=\"0\"/></transform></camera>",
        {}, "0.2.0");
    // Two handedness fixes (0.3.0's for the old lookAt, 0.4.0's for cameras): x as in 0.6.
    const Scene modern = load(
        "<sensor type=\"perspective\"><transform name=\"toWorld\"><lookAt origin=\"0, 0, -5\" target=\"0, 0, 0\" "
        "up=\"0, 1, 0\"/></transform></sensor>",
        {}, "0.6.0");
    for (int column = 0; column < 4; ++column)
        for (int row = 0; row < 3; ++row)
            EXPECT_NEAR(scene.camera.cameraToWorld[column][row], modern.camera.cameraToWorld[column][row], 1e-6f);
    const std::string amount = loadError(
        "<shape type=\"cube\"><bsdf type=\"phong\">\n<float name=\"diffuseAmount\" value=\"0.5\"/></bsdf></shape>",
        {}, "0.2.0");
    EXPECT_THAT(amount, HasSubstr("test.xml:3"));
    EXPECT_THAT(amount, HasSubstr("diffuseAmount"));
    // 0.4 -> 0.5: bump became bumpmap.
    const Scene bump = load(
        "<shape type=\"cube\"><bsdf type=\"bump\"><texture type=\"checkerboard\"/><bsdf type=\"diffuse\"/></bsdf></shape>",
        {}, "0.4.2");
    EXPECT_NE(bump.materials[size_t(bump.meshes[0].material)].bumpMap, kNone);
    // 0.5 and later: untouched.
    EXPECT_EQ(countWarningsContaining(load("<shape type=\"cube\"/>", {}, "0.5.0"), "upgraded"), 0);
}

}  // namespace
}  // namespace pg
