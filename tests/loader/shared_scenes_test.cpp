// Every real scene in ../shared/scenes loads with the expected counts, settings and warnings,
// and passes validateScene.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "loader_test_helpers.h"

namespace pg::loader_test {
namespace {

using ::testing::HasSubstr;

std::string sharedScene(const std::string& relative) {
    return std::string(PG_SHARED_DIR) + "/scenes/" + relative;
}

struct ExpectedScene {
    const char* path;
    size_t meshes;
    size_t emitters;
    size_t materials;
    int width, height, spp, maxDepth;
};

class SharedScene : public ::testing::TestWithParam<ExpectedScene> {};

TEST_P(SharedScene, LoadsWithSensibleCounts) {
    const ExpectedScene& expected = GetParam();
    Scene scene = loadMitsubaScene(sharedScene(expected.path));
    EXPECT_EQ(scene.meshes.size(), expected.meshes);
    EXPECT_EQ(scene.emitters.size(), expected.emitters);
    EXPECT_EQ(scene.materials.size(), expected.materials);
    EXPECT_EQ(scene.film.width, expected.width);
    EXPECT_EQ(scene.film.height, expected.height);
    EXPECT_EQ(scene.settings.samplesPerPixel, expected.spp);
    EXPECT_EQ(scene.settings.maxDepth, expected.maxDepth);
    EXPECT_NO_THROW(validateScene(scene));
    for (const Mesh& mesh : scene.meshes) EXPECT_FALSE(mesh.triangles.empty()) << mesh.name;
    for (const std::string& warning : scene.warnings) std::printf("[warning] %s\n", warning.c_str());
}

INSTANTIATE_TEST_SUITE_P(
    AllSharedScenes, SharedScene,
    ::testing::Values(ExpectedScene{"cornell-box/scene.xml", 8, 1, 8, 1024, 1024, 64, 30},
                      ExpectedScene{"cornell-box/cornell-box-empty.xml", 6, 1, 4, 1024, 1024, 64, 30},
                      ExpectedScene{"veach-mis/scene.xml", 9, 3, 6, 1280, 720, 64, 3},
                      ExpectedScene{"torus/scene.xml", 5, 1, 4, 1024, 768, 64, 30},
                      ExpectedScene{"matpreview/matpreview.xml", 3, 1, 3, 683, 512, 64, -1},
                      ExpectedScene{"cbox-mitsuba3/cbox.xml", 8, 1, 5, 256, 256, 128, 6},
                      ExpectedScene{"cbox-mitsuba3/cbox-rgb.xml", 8, 1, 5, 256, 256, 256, 6},
                      ExpectedScene{"cbox-mitsuba3/cbox-spectral.xml", 8, 1, 5, 256, 256, 256, 6}),
    [](const ::testing::TestParamInfo<ExpectedScene>& info) {
        std::string name = info.param.path;
        for (char& c : name)
            if (!std::isalnum((unsigned char)c)) c = '_';
        return name;
    });

TEST(SharedScenes, CornellBoxDetails) {
    Scene scene = loadMitsubaScene(sharedScene("cornell-box/scene.xml"));
    EXPECT_EQ(scene.film.filter, FilterType::Tent);
    EXPECT_FLOAT_EQ(scene.camera.fovDegrees, 19.5f);
    // Camera at (0, 1, 6.8) looking down -z.
    EXPECT_NEAR(scene.camera.cameraToWorld[3].z, 6.8f, 1e-6f);
    EXPECT_NEAR(scene.camera.cameraToWorld[2].z, -1.0f, 1e-6f);
    const Emitter& light = scene.emitters[0];
    EXPECT_EQ(light.radiance, Rgb(17, 12, 4));
    EXPECT_EQ(scene.meshes[size_t(light.mesh)].name, "Light");
    for (const Material& material : scene.materials) {
        EXPECT_EQ(material.type, MaterialType::Diffuse);
        EXPECT_TRUE(material.twoSided);
    }
    // The light faces down into the box.
    const Mesh& lightMesh = scene.meshes[size_t(light.mesh)];
    glm::vec3 n = glm::cross(lightMesh.positions[lightMesh.triangles[0].y] - lightMesh.positions[lightMesh.triangles[0].x],
                             lightMesh.positions[lightMesh.triangles[0].z] - lightMesh.positions[lightMesh.triangles[0].x]);
    EXPECT_LT(n.y, 0.0f);
    EXPECT_EQ(countWarningsContaining(scene, "path_guiding_integrator"), 1);
}

TEST(SharedScenes, DepthOverrideReachesTheIntegrator) {
    MitsubaLoadOptions options;
    options.parameters["max_depth"] = "2";
    options.parameters["spp"] = "4";
    Scene scene = loadMitsubaScene(sharedScene("veach-mis/scene.xml"), options);
    EXPECT_EQ(scene.settings.maxDepth, 2);
    EXPECT_EQ(scene.settings.samplesPerPixel, 4);
    for (const Emitter& emitter : scene.emitters) EXPECT_EQ(emitter.type, EmitterType::Area);
    // The plates' Beckmann distribution is rendered as such (no warning).
    EXPECT_EQ(countWarningsContaining(scene, "beckmann"), 0);
    int beckmannPlates = 0;
    for (const Material& material : scene.materials) {
        if (material.type == MaterialType::RoughConductor &&
            material.distribution == MicrofacetDistribution::Beckmann)
            ++beckmannPlates;
    }
    EXPECT_EQ(beckmannPlates, 4);
    // Its spherical lights are analytic spheres (solid-angle sampling).
    int sphereLights = 0;
    for (const Emitter& emitter : scene.emitters) {
        if (emitter.mesh >= 0 && scene.meshes[size_t(emitter.mesh)].analyticSphere) ++sphereLights;
    }
    EXPECT_EQ(sphereLights, 3);
}

TEST(SharedScenes, TorusMaterialsAndSun) {
    Scene scene = loadMitsubaScene(sharedScene("torus/scene.xml"));
    bool sawGlass = false, sawMetal = false;
    for (const Material& material : scene.materials) {
        if (material.type == MaterialType::RoughDielectric) {
            sawGlass = true;
            EXPECT_FLOAT_EQ(material.intIor, 1.49f);
            EXPECT_FLOAT_EQ(material.alphaU, 0.01f);
        }
        if (material.type == MaterialType::Conductor) {
            sawMetal = true;
            EXPECT_NEAR(material.eta.x, 1.65746f, 1e-4f);  // Al
        }
    }
    EXPECT_TRUE(sawGlass);
    EXPECT_TRUE(sawMetal);
    ASSERT_EQ(scene.emitters.size(), 1u);
    EXPECT_EQ(scene.emitters[0].type, EmitterType::Directional);
    EXPECT_EQ(scene.emitters[0].radiance, Rgb(2, 2, 1.8f));
    EXPECT_LT(scene.emitters[0].direction.z, 0.0f);  // sunlight travels downwards
    EXPECT_EQ(scene.settings.russianRouletteDepth, 8);
}

TEST(SharedScenes, MatpreviewEnvmapAndCheckerboard) {
    Scene scene = loadMitsubaScene(sharedScene("matpreview/matpreview.xml"));
    ASSERT_EQ(scene.emitters.size(), 1u);
    EXPECT_EQ(scene.emitters[0].type, EmitterType::Envmap);
    EXPECT_FLOAT_EQ(scene.emitters[0].scale, 3.0f);
    EXPECT_EQ(scene.camera.fovAxis, FovAxis::Smaller);
    int checkerboards = 0;
    for (const Texture& texture : scene.textures) checkerboards += texture.type == TextureType::Checkerboard;
    EXPECT_EQ(checkerboards, 1);
}

TEST(SharedScenes, CboxSpectralAndRgbVariantsAgree) {
    Scene rgb = loadMitsubaScene(sharedScene("cbox-mitsuba3/cbox-rgb.xml"));
    Scene spectral = loadMitsubaScene(sharedScene("cbox-mitsuba3/cbox-spectral.xml"));
    ASSERT_EQ(rgb.materials.size(), spectral.materials.size());
    for (size_t i = 0; i < rgb.materials.size(); ++i) {
        ASSERT_EQ(rgb.materials[i].name, spectral.materials[i].name);
        if (rgb.materials[i].name == "box") continue;  // the RGB file recolours the boxes
        Rgb a = rgb.textures[size_t(rgb.materials[i].reflectance)].value;
        Rgb b = spectral.textures[size_t(spectral.materials[i].reflectance)].value;
        // The RGB file was converted before Mitsuba 3 weighted reflectance spectra by D65, which
        // shifts their chromaticity and their luminance by up to 8 % here (red), so only the
        // luminance is compared, loosely. The unweighted conversion is checked against the RGB
        // file's numbers in SpectrumToRgb.MatchesMitsubaDataRgbVersionsOfTheSameCornellBox.
        const auto luminance = [](Rgb c) { return 0.212671f * c.r + 0.715160f * c.g + 0.072169f * c.b; };
        EXPECT_NEAR(luminance(a), luminance(b), 0.1f * luminance(a)) << rgb.materials[i].name;
    }
    ASSERT_EQ(rgb.emitters.size(), 1u);
    ASSERT_EQ(spectral.emitters.size(), 1u);
    // Green and blue of the light agree; the RGB file's red is 11 % lower than the spectrum's
    // (see SpectrumToRgb.MatchesMitsubaDataRgbVersionsOfTheSameCornellBox).
    for (int c = 1; c < 3; ++c)
        EXPECT_NEAR(spectral.emitters[0].radiance[c], rgb.emitters[0].radiance[c],
                    0.02f * rgb.emitters[0].radiance[c]);
    EXPECT_EQ(rgb.film.filter, FilterType::Box);
    EXPECT_FLOAT_EQ(rgb.camera.nearClip, 10.0f);
}

}  // namespace
}  // namespace pg::loader_test
