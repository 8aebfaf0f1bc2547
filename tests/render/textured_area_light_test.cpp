// Area lights whose radiance is a texture (Mitsuba 3's `radiance` given as one): seen directly,
// the light shows its texture at the surface's uv (a rectangle's corners where Mitsuba puts
// them); lighting a floor, next-event estimation alone, BSDF sampling alone and their MIS agree
// (the light sample's radiance is the texture's at the sampled point); a textured sphere light
// is sampled by area (its cone samples carry no uv) and still agrees.
#include <cmath>

#include <gtest/gtest.h>

#include "render_test_scenes.h"
#include "scenes/builtin_shapes.h"
#include "scenes/mitsuba/mitsuba_loader.h"

namespace pg::test {
namespace {

TextureId addCheckerTexture(Scene& scene) {
    Texture checker;
    checker.type = TextureType::Checkerboard;
    checker.color0 = Rgb(4.0f, 2.0f, 1.0f);
    checker.color1 = Rgb(0.0f, 1.0f, 3.0f);
    checker.uvTransform = glm::mat3(3.0f, 0.0f, 0.0f, 0.0f, 3.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    return scene.addTexture(checker);
}

TEST(TexturedAreaLight, LoadsFromMitsuba3AndShowsItsTexture) {
    const Scene loaded = loadMitsubaSceneFromString(
        "<scene version=\"3.0.0\"><shape type=\"rectangle\"><emitter type=\"area\">"
        "<texture type=\"checkerboard\" name=\"radiance\"/></emitter></shape></scene>",
        "light.xml");
    ASSERT_EQ(loaded.emitters.size(), 1u);
    ASSERT_NE(loaded.emitters[0].texture, kNone);
    EXPECT_EQ(loaded.textures[size_t(loaded.emitters[0].texture)].type, TextureType::Checkerboard);
    EXPECT_EQ(loaded.emitters[0].radiance, Rgb(1.0f));

    // A rectangle light facing an orthographic camera, seen directly (max depth 1): each pixel
    // is the texture at its uv.
    Scene scene;
    const int32_t black = addDiffuseMaterial(scene, Rgb(0.0f));
    Mesh rectangle = makeRectangleMesh();
    rectangle.material = black;
    const int32_t mesh = scene.addMesh(rectangle);
    makeAreaLight(scene, mesh, Rgb(1.0f));
    scene.emitters[0].texture = addCheckerTexture(scene);
    scene.camera = orthographicCameraLookingDown(2.0f);
    scene.settings.maxDepth = 1;
    useBoxFilter(scene, 6);
    validateScene(scene);
    const RenderResult result = renderWith(scene, 1, 1, 2);
    for (int y = 0; y < 6; ++y) {
        for (int x = 0; x < 6; ++x) {
            // Film (x, y) sees world (-1 + (x + 0.5) / 3, 1 - (y + 0.5) / 3): uv = (x', y') / 2 + 0.5.
            const glm::vec2 uv((float(x) + 0.5f) / 6.0f, 1.0f - (float(y) + 0.5f) / 6.0f);
            const Rgb expected = evalTexture(scene, scene.emitters[0].texture, uv);
            const float* p = &result.color.rgb[size_t(3 * (y * 6 + x))];
            EXPECT_EQ(Rgb(p[0], p[1], p[2]), expected) << "pixel " << x << ", " << y;
        }
    }
}

// A floor under a textured light: the three lighting strategies' means agree.
TEST(TexturedAreaLight, LightAndBsdfSamplingAgree) {
    for (const bool sphere : {false, true}) {
        Scene scene;
        const int32_t grey = addDiffuseMaterial(scene, Rgb(0.5f));
        addQuad(scene, {-3.0f, -3.0f, 0.0f}, {3.0f, -3.0f, 0.0f}, {3.0f, 3.0f, 0.0f},
                {-3.0f, 3.0f, 0.0f}, grey, "floor");
        const int32_t black = addDiffuseMaterial(scene, Rgb(0.0f), false);
        Mesh light = sphere ? makeSphereMesh(24, 48) : makeRectangleMesh();
        for (glm::vec3& p : light.positions) p = p * 0.8f + glm::vec3(0.0f, 0.0f, 1.5f);
        if (!sphere) {  // facing down
            for (glm::uvec3& t : light.triangles) std::swap(t.y, t.z);
            for (glm::vec3& n : light.normals) n = -n;
        } else {
            light.analyticSphere = true;
            light.sphereCenter = glm::vec3(0.0f, 0.0f, 1.5f);
            light.sphereRadius = 0.8f;
        }
        light.material = black;
        const int32_t lightMesh = scene.addMesh(light);
        makeAreaLight(scene, lightMesh, Rgb(1.0f));
        scene.emitters[0].texture = addCheckerTexture(scene);
        scene.camera = orthographicCameraLookingDown(0.5f);
        scene.settings.maxDepth = 2;
        useBoxFilter(scene, 8);
        validateScene(scene);
        RenderOptions options;
        options.computeVariance = true;
        MeanWithError means[3];
        const LightingStrategy strategies[3] = {LightingStrategy::NeeMis, LightingStrategy::LightSamplingOnly,
                                                LightingStrategy::BsdfSamplingOnly};
        for (int i = 0; i < 3; ++i) {
            options.lightingStrategy = strategies[i];
            means[i] = imageMeanWithError(renderWith(scene, 256, 2, 7 + uint64_t(i), options));
        }
        EXPECT_GT(means[0].mean, 0.01);
        for (int i = 1; i < 3; ++i) {
            EXPECT_NEAR(means[i].mean, means[0].mean,
                        4.0 * std::hypot(means[i].standardError, means[0].standardError))
                << (sphere ? "sphere" : "rectangle") << " strategy " << i << ": " << means[i].mean
                << " vs " << means[0].mean;
        }
    }
}

}  // namespace
}  // namespace pg::test
