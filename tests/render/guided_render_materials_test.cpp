// Guided rendering with every kind of material the guided sampler distinguishes (Sec. 5
// "Materials, Mirrors and Glass"): a rough conductor, smooth plastic (delta coating + diffuse
// base), rough plastic, a rough dielectric (guided transmission), a mirror (pure delta:
// never guided, its vertices make no training sample), Mitsuba 3's principled (reflecting:
// its BSDF-product approximation) and principledthin (a translucent ceiling: radiance-guided
// transmission) and an environment (escaped training rays at +inf distance), under NEE + MIS
// and BSDF sampling only. The guided image means must
// agree with an unguided reference, the training must produce only valid samples.
#include <cmath>
#include <cstdio>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "render_test_scenes.h"

namespace pg::test {
namespace {

constexpr int kSide = 20;

Scene makeAllMaterialsBox() {
    Scene scene = makeSmallCornellBox(kSide, kSide);
    const TextureId white = scene.addConstantTexture(Rgb(1.0f));

    Material conductor;
    conductor.type = MaterialType::RoughConductor;
    conductor.name = "rough copper-ish";
    conductor.eta = Rgb(0.2f, 0.9f, 1.1f);
    conductor.k = Rgb(3.9f, 2.5f, 2.4f);
    conductor.alphaU = conductor.alphaV = 0.15f;
    conductor.specularReflectance = white;
    const int32_t conductorId = scene.addMaterial(conductor);

    Material plastic;
    plastic.type = MaterialType::Plastic;
    plastic.name = "smooth plastic";
    plastic.reflectance = scene.addConstantTexture(Rgb(0.5f, 0.4f, 0.2f));
    plastic.specularReflectance = white;
    const int32_t plasticId = scene.addMaterial(plastic);

    Material roughPlastic;
    roughPlastic.type = MaterialType::RoughPlastic;
    roughPlastic.name = "rough plastic";
    roughPlastic.alphaU = roughPlastic.alphaV = 0.25f;
    roughPlastic.reflectance = scene.addConstantTexture(Rgb(0.3f, 0.4f, 0.6f));
    roughPlastic.specularReflectance = white;
    const int32_t roughPlasticId = scene.addMaterial(roughPlastic);

    Material glass;
    glass.type = MaterialType::RoughDielectric;
    glass.name = "rough glass";
    glass.alphaU = glass.alphaV = 0.3f;
    glass.specularReflectance = white;
    glass.specularTransmittance = white;
    const int32_t glassId = scene.addMaterial(glass);

    Material mirror;
    mirror.type = MaterialType::Conductor;
    mirror.name = "mirror";
    mirror.eta = Rgb(0.2f);
    mirror.k = Rgb(3.0f);
    mirror.specularReflectance = white;
    const int32_t mirrorId = scene.addMaterial(mirror);

    Material principled;
    principled.type = MaterialType::Principled;
    principled.name = "principled";
    principled.reflectance = scene.addConstantTexture(Rgb(0.7f, 0.3f, 0.2f));
    principled.principled.roughness = scene.addConstantTexture(Rgb(0.3f));
    principled.principled.metallic = scene.addConstantTexture(Rgb(0.3f));
    principled.principled.clearcoat = scene.addConstantTexture(Rgb(0.5f));
    const int32_t principledId = scene.addMaterial(principled);

    Material thin;
    thin.type = MaterialType::PrincipledThin;
    thin.name = "principledthin";
    thin.reflectance = scene.addConstantTexture(Rgb(0.8f));
    thin.principled.roughness = scene.addConstantTexture(Rgb(0.4f));
    thin.principled.specTrans = scene.addConstantTexture(Rgb(0.5f));
    thin.principled.diffTrans = scene.addConstantTexture(Rgb(0.8f));
    const int32_t thinId = scene.addMaterial(thin);

    for (Mesh& mesh : scene.meshes) {
        if (mesh.name == "left (+x)") mesh.material = principledId;
        if (mesh.name == "ceiling") mesh.material = thinId;
        if (mesh.name == "back") mesh.material = conductorId;
        if (mesh.name == "block front") mesh.material = plasticId;
        if (mesh.name == "floor") mesh.material = roughPlasticId;
        if (mesh.name == "block top") mesh.material = glassId;
        if (mesh.name == "right (-x)") mesh.material = mirrorId;
    }
    Emitter sky;
    sky.type = EmitterType::Constant;
    sky.radiance = Rgb(0.2f, 0.25f, 0.3f);
    scene.addEmitter(sky);
    return scene;
}

RenderResult renderAllMaterials(const GuidingOptions& guiding, LightingStrategy strategy, int spp,
                                uint64_t seed) {
    RenderOptions options;
    options.guiding = guiding;
    options.lightingStrategy = strategy;
    options.computeVariance = true;
    return renderWith(makeAllMaterialsBox(), spp, 2, seed, options);
}

TEST(GuidedRenderMaterials, EveryMaterialKindStaysUnbiased) {
    const MeanWithError reference =
        imageMeanWithError(renderAllMaterials(GuidingOptions{}, LightingStrategy::NeeMis, 1024, 1));
    struct Case {
        GuidingProduct product;
        LightingStrategy strategy;
        const char* name;
    };
    const Case cases[] = {
        {GuidingProduct::Radiance, LightingStrategy::NeeMis, "radiance, NEE + MIS"},
        {GuidingProduct::Cosine, LightingStrategy::NeeMis, "cosine, NEE + MIS"},
        {GuidingProduct::Bsdf, LightingStrategy::NeeMis, "bsdf, NEE + MIS"},
        {GuidingProduct::Bsdf, LightingStrategy::BsdfSamplingOnly, "bsdf, BSDF sampling only"},
    };
    uint64_t seed = 20;
    double pooledMean = 0.0, pooledVariance = 0.0;
    for (const Case& c : cases) {
        GuidingOptions guiding;
        guiding.enabled = true;
        guiding.trainingSamplesPerPixel = 12;
        guiding.samplesPerIteration = 4;
        guiding.neeBurnInSamplesPerPixel = 4;
        guiding.product = c.product;
        guiding.field.splitSampleThreshold = 1500;
        const RenderResult guided = renderAllMaterials(guiding, c.strategy, 96, seed++);
        const MeanWithError mean = imageMeanWithError(guided);
        const double combined = std::hypot(mean.standardError, reference.standardError);
        std::printf("all materials, guided %-26s mean %.5f +- %.5f vs reference %.5f +- %.5f "
                    "(%.2f sigma); %llu of %llu vertices guided, %zu regions\n",
                    c.name, mean.mean, mean.standardError, reference.mean,
                    reference.standardError, std::abs(mean.mean - reference.mean) / combined,
                    (unsigned long long)guided.stats.guiding.guidedVertices,
                    (unsigned long long)guided.stats.guiding.guidableVertices,
                    guided.stats.guiding.regions);
        // 4 sigma over 5 comparisons (fixed seeds); one image alone sees a bias of ~3.5%.
        EXPECT_LT(std::abs(mean.mean - reference.mean), 4.0 * combined) << c.name;
        EXPECT_LT(combined, 0.02 * reference.mean) << c.name << ": the comparison must be sharp";
        EXPECT_EQ(guided.stats.nonFiniteSamples, 0u) << c.name;
        EXPECT_EQ(guided.stats.guiding.rejectedSamples, 0u) << c.name;
        EXPECT_GT(guided.stats.guiding.trainingSamples, 0u) << c.name;
        EXPECT_GT(guided.stats.guiding.guidedVertices, 0u) << c.name;
        EXPECT_GT(guided.stats.guiding.regions, 1u) << c.name;
        pooledMean += mean.mean / double(std::size(cases));
        pooledVariance += mean.standardError * mean.standardError;
    }
    // The four guided images together: a common bias of 1% of the mean is ~2 sigma, 2% ~4.
    const double pooledError = std::sqrt(pooledVariance) / double(std::size(cases));
    const double combined = std::hypot(pooledError, reference.standardError);
    std::printf("all materials, four guided images together       mean %.5f +- %.5f (%.2f sigma)\n",
                pooledMean, pooledError, std::abs(pooledMean - reference.mean) / combined);
    EXPECT_LT(std::abs(pooledMean - reference.mean), 4.0 * combined);
}

}  // namespace
}  // namespace pg::test
