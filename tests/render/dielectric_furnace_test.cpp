// White furnace for the lossless dielectrics: a closed glass box (smooth and thin dielectric)
// under a uniform environment of radiance L looks exactly like the environment (L) from
// outside, whatever the refractions, total internal reflections and back faces inside it.
// Exercises the 1/eta^2 radiance scaling, etaScale in Russian roulette and inside/outside
// handling via the geometric normal.
#include <gtest/gtest.h>

#include "render_test_scenes.h"

namespace pg::test {
namespace {

Scene makeGlassBoxUnderSky(MaterialType type) {
    Scene scene;
    Material glass;
    glass.type = type;
    glass.name = "glass";
    glass.intIor = 1.5f;
    glass.extIor = 1.0f;
    glass.specularReflectance = scene.addConstantTexture(Rgb(1.0f));
    glass.specularTransmittance = scene.addConstantTexture(Rgb(1.0f));
    const int32_t material = scene.addMaterial(glass);
    addClosedBox(scene, {-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}, material, true);
    Emitter sky;
    sky.type = EmitterType::Constant;
    sky.radiance = Rgb(1.0f, 0.5f, 0.25f);
    scene.addEmitter(sky);
    scene.camera = lookAtCamera({1.2f, 0.9f, -2.0f}, {0, 0, 0}, {0, 1, 0}, 30.0f);
    scene.film.width = 24;
    scene.film.height = 24;
    scene.film.filter = FilterType::Box;
    scene.film.filterRadius = 0.5f;
    return scene;
}

TEST(DielectricFurnace, GlassBoxUnderUniformSkyIsInvisible) {
    for (MaterialType type : {MaterialType::Dielectric, MaterialType::ThinDielectric}) {
        const Scene scene = makeGlassBoxUnderSky(type);
        RenderOptions options;
        options.computeVariance = true;
        const RenderResult result = renderWith(scene, 32, 2, 3, options);
        EXPECT_TRUE(allFinite(result.color.rgb));
        const Rgb expected(1.0f, 0.5f, 0.25f);
        for (int c = 0; c < 3; ++c) {
            double sum = 0.0;
            for (size_t i = size_t(c); i < result.color.rgb.size(); i += 3) sum += result.color.rgb[i];
            const double mean = sum / double(result.color.rgb.size() / 3);
            EXPECT_NEAR(mean, expected[c], 0.01 * expected[c])
                << "material " << int(type) << " channel " << c;
        }
    }
}

}  // namespace
}  // namespace pg::test
