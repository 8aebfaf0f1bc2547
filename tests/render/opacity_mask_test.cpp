// Opacity masks (Mitsuba's `mask`, Material::opacity) on the CPU path: a masked surface in
// front of an emitter lets 1 - opacity of its light through on average (a stochastic alpha
// test), a shadow ray through it is attenuated by exactly 1 - opacity, a checkerboard mask is
// open where its texture is 0, and the opacity of a texture value is clamped (NaN: opaque).
#include <cmath>

#include <gtest/gtest.h>

#include "host/surface_interaction.h"
#include "render_test_scenes.h"
#include "shaders/shared/opacity_mask_shared.h"

namespace pg::test {
namespace {

// A black diffuse quad over [-2, 2]^2 at height z with the given opacity texture.
int32_t addMaskedQuad(Scene& scene, float z, TextureId opacity) {
    Material black;
    black.type = MaterialType::Diffuse;
    black.name = "masked";
    black.reflectance = scene.addConstantTexture(Rgb(0.0f));
    black.opacity = opacity;
    const int32_t material = scene.addMaterial(black);
    return addQuad(scene, {-2.0f, -2.0f, z}, {2.0f, -2.0f, z}, {2.0f, 2.0f, z}, {-2.0f, 2.0f, z},
                   material, "masked quad");
}

TEST(OpacityMask, LetsOneMinusOpacityOfTheLightBehindThrough) {
    for (const float opacity : {0.0f, 0.3f, 1.0f}) {
        Scene scene;
        addMaskedQuad(scene, 1.0f, scene.addConstantTexture(Rgb(opacity)));
        addFloorLight(scene);
        scene.camera = orthographicCameraLookingDown(3.0f);
        useBoxFilter(scene, 16);
        validateScene(scene);
        const RenderResult result = renderWith(scene, 64, 2, 4);
        const double mean = imageMean(result.color.rgb);
        const double n = 16.0 * 16.0 * 64.0;
        const double standardError = std::sqrt(opacity * (1.0 - opacity) / n);
        EXPECT_NEAR(mean, 1.0 - opacity, 4.0 * standardError + 1e-6) << "opacity " << opacity;
    }
}

// A floor lit by a point light above a masked quad, seen from between them at max depth 2:
// its direct light is 1 - opacity of the unmasked light, in every pixel.
TEST(OpacityMask, AttenuatesShadowRaysByOneMinusOpacity) {
    auto render = [](bool withMask) {
        Scene scene;
        if (withMask) addMaskedQuad(scene, 1.0f, scene.addConstantTexture(Rgb(0.25f)));
        addFloorUnderPointLight(scene);
        scene.camera = orthographicCameraLookingDown(0.5f);
        scene.settings.maxDepth = 2;
        useBoxFilter(scene, 8);
        validateScene(scene);
        return renderWith(scene, 2, 2, 6).color.rgb;
    };
    const std::vector<float> open = render(false), masked = render(true);
    ASSERT_EQ(open.size(), masked.size());
    for (size_t i = 0; i < open.size(); ++i) {
        ASSERT_GT(open[i], 0.0f);
        EXPECT_NEAR(masked[i], 0.75f * open[i], 1e-5f * open[i]) << "value " << i;
    }
}

TEST(OpacityMask, CheckerboardMaskIsOpenWhereItIsZero) {
    Scene scene;
    Texture checker;
    checker.type = TextureType::Checkerboard;
    checker.color0 = Rgb(1.0f);
    checker.color1 = Rgb(0.0f);
    const int32_t quad = addMaskedQuad(scene, 1.0f, scene.addTexture(checker));
    scene.meshes[size_t(quad)].uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    const Material& material = scene.materials[size_t(scene.meshes[size_t(quad)].material)];
    EXPECT_EQ(materialOpacity(scene, material, TextureLookup{{0.25f, 0.25f}}), 1.0f);
    EXPECT_EQ(materialOpacity(scene, material, TextureLookup{{0.75f, 0.25f}}), 0.0f);
    Material opaque;
    EXPECT_EQ(materialOpacity(scene, opaque, TextureLookup{{0.5f, 0.5f}}), 1.0f);
}

TEST(OpacityMask, OpacityIsTheClampedLuminance) {
    EXPECT_FLOAT_EQ(pg_shared::pgMaskOpacity(Rgb(0.5f)), 0.5f);
    EXPECT_NEAR(pg_shared::pgMaskOpacity(Rgb(1.0f, 0.0f, 0.0f)), 0.2126f, 1e-6f);
    EXPECT_EQ(pg_shared::pgMaskOpacity(Rgb(-1.0f)), 0.0f);
    EXPECT_EQ(pg_shared::pgMaskOpacity(Rgb(7.0f)), 1.0f);
    EXPECT_EQ(pg_shared::pgMaskOpacity(Rgb(NAN)), 1.0f);
    EXPECT_EQ(pg_shared::pgMaskOpacity(Rgb(INFINITY)), 1.0f);
    EXPECT_TRUE(pg_shared::pgMaskLetsThrough(0.0f, 0.0f));
    EXPECT_FALSE(pg_shared::pgMaskLetsThrough(1.0f, 0.99999994f));
    EXPECT_TRUE(pg_shared::pgMaskLetsThrough(0.3f, 0.3f));
    EXPECT_FALSE(pg_shared::pgMaskLetsThrough(0.3f, 0.29f));
}

}  // namespace
}  // namespace pg::test
