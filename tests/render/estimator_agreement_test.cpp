// Different estimators of the same image agree in expectation: NEE + MIS, BSDF sampling only,
// light sampling only; Russian roulette on and off. The test scene mixes diffuse, rough
// conductor and rough plastic surfaces, a small area light and an environment, so that MIS
// weights, BSDF pdfs and light pdfs all matter. Means are compared with their standard errors
// from the variance layer.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "render_test_scenes.h"

namespace pg::test {
namespace {

Scene makeMixedMaterialBox() {
    Scene scene = makeSmallCornellBox(24, 24);
    Material conductor;
    conductor.type = MaterialType::RoughConductor;
    conductor.name = "rough gold-ish";
    conductor.eta = Rgb(0.2f, 0.4f, 1.4f);
    conductor.k = Rgb(3.6f, 2.4f, 1.8f);
    conductor.alphaU = conductor.alphaV = 0.15f;
    conductor.specularReflectance = scene.addConstantTexture(Rgb(1.0f));
    const int32_t conductorId = scene.addMaterial(conductor);
    Material plastic;
    plastic.type = MaterialType::RoughPlastic;
    plastic.name = "rough plastic";
    plastic.alphaU = plastic.alphaV = 0.2f;
    plastic.reflectance = scene.addConstantTexture(Rgb(0.3f, 0.4f, 0.7f));
    plastic.specularReflectance = scene.addConstantTexture(Rgb(1.0f));
    const int32_t plasticId = scene.addMaterial(plastic);
    for (Mesh& mesh : scene.meshes) {
        if (mesh.name == "back") mesh.material = conductorId;
        if (mesh.name == "block top" || mesh.name == "block front") mesh.material = plasticId;
    }
    Emitter sky;
    sky.type = EmitterType::Constant;
    sky.radiance = Rgb(0.3f, 0.35f, 0.4f);
    scene.addEmitter(sky);
    return scene;
}

void expectAgree(const MeanWithError& a, const MeanWithError& b, const char* what) {
    const double combined = std::sqrt(a.standardError * a.standardError +
                                      b.standardError * b.standardError);
    std::printf("%-34s %.5f +- %.5f vs %.5f +- %.5f (%.2f sigma)\n", what, a.mean,
                a.standardError, b.mean, b.standardError, std::abs(a.mean - b.mean) / combined);
    EXPECT_LT(std::abs(a.mean - b.mean), 4.0 * combined) << what;
    // The comparison must be meaningful: errors well below the mean.
    EXPECT_LT(combined, 0.05 * a.mean) << what;
}

RenderResult renderStrategy(const Scene& scene, LightingStrategy strategy, int rr, int spp,
                            uint64_t seed) {
    RenderOptions options;
    options.lightingStrategy = strategy;
    options.russianRoulette = rr;
    options.computeVariance = true;
    const RenderResult result = renderWith(scene, spp, 2, seed, options);
    EXPECT_TRUE(allFinite(result.color.rgb));
    EXPECT_EQ(result.stats.nonFiniteSamples, 0u);
    return result;
}

TEST(EstimatorAgreement, NeeMisBsdfOnlyAndLightOnlyAgree) {
    const Scene scene = makeMixedMaterialBox();
    const MeanWithError mis = imageMeanWithError(renderStrategy(scene, LightingStrategy::NeeMis, 1, 64, 1));
    const MeanWithError bsdf =
        imageMeanWithError(renderStrategy(scene, LightingStrategy::BsdfSamplingOnly, 1, 256, 2));
    const MeanWithError light =
        imageMeanWithError(renderStrategy(scene, LightingStrategy::LightSamplingOnly, 1, 64, 3));
    expectAgree(mis, bsdf, "NEE+MIS vs BSDF sampling only");
    expectAgree(mis, light, "NEE+MIS vs light sampling only");
    // MIS should not be worse than either pure strategy at equal spp (here: 4x fewer than BSDF).
    EXPECT_LT(mis.standardError, 2.0 * bsdf.standardError);
}

// The small box lit only by a small sphere (the ceiling quad's light switched off) near the
// back wall: the case where the sphere's solid-angle sampling matters.
Scene makeSphereLitBox(bool analytic) {
    Scene scene = makeSmallCornellBox(24, 24);
    for (Emitter& emitter : scene.emitters) emitter.radiance = Rgb(0.0f);
    addSphereLight(scene, glm::vec3(0.35f, 0.2f, 0.55f), 0.08f, Rgb(60.0f, 50.0f, 40.0f), analytic);
    return scene;
}

TEST(EstimatorAgreement, SphereLightsSampledBySolidAngleStayUnbiased) {
    // Cone sampling of the analytic sphere (what a Mitsuba sphere light gets) against BSDF
    // sampling alone (which never looks at the light) and against area sampling of the same
    // triangles (the variance is compared in lights_test.cpp, without the indirect light).
    const Scene cone = makeSphereLitBox(true);
    const Scene triangles = makeSphereLitBox(false);
    const MeanWithError mis = imageMeanWithError(renderStrategy(cone, LightingStrategy::NeeMis, 1, 128, 21));
    const MeanWithError bsdf =
        imageMeanWithError(renderStrategy(cone, LightingStrategy::BsdfSamplingOnly, 1, 256, 12));
    const MeanWithError coneLight =
        imageMeanWithError(renderStrategy(cone, LightingStrategy::LightSamplingOnly, 1, 64, 13));
    const MeanWithError areaLight =
        imageMeanWithError(renderStrategy(triangles, LightingStrategy::LightSamplingOnly, 1, 64, 13));
    expectAgree(mis, bsdf, "sphere light: NEE+MIS vs BSDF only");
    expectAgree(coneLight, bsdf, "sphere light: cone vs BSDF only");
    expectAgree(coneLight, areaLight, "sphere light: cone vs area sampling");
}

TEST(EstimatorAgreement, RussianRouletteOnAndOffAgree) {
    Scene scene = makeMixedMaterialBox();
    scene.settings.russianRouletteDepth = 1;  // roulette from the first bounce: a strong test
    const RenderResult on = renderStrategy(scene, LightingStrategy::NeeMis, 1, 64, 4);
    const RenderResult off = renderStrategy(scene, LightingStrategy::NeeMis, 0, 64, 5);
    expectAgree(imageMeanWithError(on), imageMeanWithError(off), "Russian roulette on vs off");
    // Roulette must actually shorten paths.
    EXPECT_LT(on.stats.averagePathLength, off.stats.averagePathLength);
}

}  // namespace
}  // namespace pg::test
