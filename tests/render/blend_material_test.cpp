// Blended materials (Mitsuba's blendbsdf, MaterialType::Blend) on the CPU path: a hit picks one
// of the two materials with the blend's weights (blend_shared.h), and the image is the one the
// blended BSDF (1 - w) f0 + w f1 gives. Checked where the answer is known independently: a blend
// of two diffuse materials is the diffuse material of the blended reflectance, at every bounce of
// a closed box (with a constant and a textured weight); on a convex object under a uniform sky
// (one bounce) the blend of any two materials is the weighted sum of their images; the pick
// frequencies of nested blends are the products of their weights.
#include <cmath>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "host/surface_interaction.h"
#include "render_test_scenes.h"
#include "scenes/builtin_shapes.h"
#include "shaders/shared/blend_shared.h"

namespace pg::test {
namespace {

RenderResult renderWithVariance(const Scene& scene, int spp, uint64_t seed) {
    RenderOptions options;
    options.computeVariance = true;
    return renderWith(scene, spp, 2, seed, options);
}

// |a - b| within 4.5 standard errors of the difference, per channel.
void expectSameMeans(const ChannelMeans& a, const ChannelMeans& b, const std::string& what) {
    for (int c = 0; c < 3; ++c) {
        const double tolerance = 4.5 * std::hypot(a.standardError[c], b.standardError[c]);
        EXPECT_GT(a.mean[c], 0.01) << what;
        EXPECT_NEAR(a.mean[c], b.mean[c], tolerance) << what << " channel " << c;
    }
}

Material blendOf(Scene& scene, TextureId weight, int32_t first, int32_t second) {
    Material blend;
    blend.type = MaterialType::Blend;
    blend.name = "blend";
    blend.blendWeight = weight;
    blend.blendMaterials[0] = first;
    blend.blendMaterials[1] = second;
    return blend;
}

// A closed box whose six walls all emit `emitted` and scatter with `material(scene)` (one
// material per wall), seen from its centre: with a diffuse albedo rho everywhere the radiance is
// emitted / (1 - rho) in every direction (the series of all bounces), per channel.
Scene emittingBox(const std::function<int32_t(Scene&)>& material, Rgb emitted) {
    Scene scene;
    scene.sourcePath = "<emitting box>";
    const int32_t first = int32_t(scene.meshes.size());
    addClosedBox(scene, glm::vec3(-1.0f), glm::vec3(1.0f), kNone);
    for (int32_t m = first; m < int32_t(scene.meshes.size()); ++m) {
        scene.meshes[size_t(m)].material = material(scene);
        makeAreaLight(scene, m, emitted);
    }
    scene.camera = lookAtCamera({0.0f, 0.0f, 0.0f}, {0.3f, 1.0f, 0.2f}, {0.0f, 0.0f, 1.0f}, 90.0f);
    useBoxFilter(scene, 16);
    validateScene(scene);
    return scene;
}

// Blend of two diffuse materials: a pick per vertex makes every bounce see the blended albedo
// (1 - w) a + w b, so the box's radiance is emitted / (1 - that); one pick per path would give
// (1 - w) / (1 - a) + w / (1 - b) instead, which the test tells apart by far.
TEST(BlendMaterial, BlendOfDiffusesIsTheDiffuseOfTheBlendedReflectance) {
    const Rgb a(0.8f, 0.9f, 0.3f), b(0.2f, 0.1f, 0.9f), emitted(0.5f);
    const float weight = 0.3f;
    const Scene scene = emittingBox([&](Scene& s) {
        const int32_t first = addDiffuseMaterial(s, a), second = addDiffuseMaterial(s, b);
        return s.addMaterial(blendOf(s, s.addConstantTexture(Rgb(weight)), first, second));
    }, emitted);
    const ChannelMeans means = channelMeans(renderWithVariance(scene, 128, 3));
    for (int c = 0; c < 3; ++c) {
        const double blendedAlbedo = (1.0 - weight) * a[c] + weight * b[c];
        const double expected = emitted[c] / (1.0 - blendedAlbedo);
        const double perPath = emitted[c] * ((1.0 - weight) / (1.0 - a[c]) + weight / (1.0 - b[c]));
        const double standardError = means.standardError[c];
        EXPECT_NEAR(means.mean[c], expected, 4.5 * standardError) << "channel " << c;
        EXPECT_LT(standardError, 0.01 * expected) << "channel " << c;
        EXPECT_GT(std::abs(perPath - expected), 10.0 * standardError) << "channel " << c;
    }
}

// A checkerboard weight against the diffuse material whose reflectance is the checkerboard of
// the blended reflectances, in the same emitting box (no closed form: the texels exchange light).
TEST(BlendMaterial, TexturedWeightBlendsPerTexel) {
    const Rgb a(0.8f, 0.7f, 0.1f), b(0.1f, 0.3f, 0.9f), emitted(0.5f);
    const float weights[2] = {0.15f, 0.85f};
    auto checker = [](Rgb color0, Rgb color1) {
        Texture texture;
        texture.type = TextureType::Checkerboard;
        texture.color0 = color0;
        texture.color1 = color1;
        texture.uvTransform = glm::mat3(4.0f, 0.0f, 0.0f, 0.0f, 4.0f, 0.0f, 0.0f, 0.0f, 1.0f);
        return texture;
    };
    const Scene blended = emittingBox([&](Scene& s) {
        const int32_t first = addDiffuseMaterial(s, a), second = addDiffuseMaterial(s, b);
        const TextureId weight = s.addTexture(checker(Rgb(weights[0]), Rgb(weights[1])));
        return s.addMaterial(blendOf(s, weight, first, second));
    }, emitted);
    const Scene mixed = emittingBox([&](Scene& s) {
        Material diffuse;
        diffuse.name = "mixed";
        diffuse.twoSided = true;
        diffuse.reflectance = s.addTexture(checker((1.0f - weights[0]) * a + weights[0] * b,
                                                   (1.0f - weights[1]) * a + weights[1] * b));
        return s.addMaterial(diffuse);
    }, emitted);
    expectSameMeans(channelMeans(renderWithVariance(blended, 256, 5)),
                    channelMeans(renderWithVariance(mixed, 256, 6)), "checkerboard weight");
}

// A one-sided material of `type` on a sphere under a uniform sky: every path leaves after one
// bounce (the sphere is convex), so the image is linear in the BSDF.
TEST(BlendMaterial, OnOneBounceTheImageIsTheWeightedSumOfTheTwo) {
    auto sphereScene = [](const std::function<int32_t(Scene&)>& material) {
        Scene scene;
        scene.sourcePath = "<blend sphere>";
        Mesh sphere = makeSphereMesh(24, 48);
        sphere.name = "sphere";
        sphere.material = material(scene);
        scene.addMesh(std::move(sphere));
        addSky(scene, Rgb(1.0f, 0.8f, 0.6f));
        Emitter point;  // above the camera's side, for a glossy highlight
        point.type = EmitterType::Point;
        point.position = glm::vec3(1.0f, -2.0f, 2.0f);
        point.radiance = Rgb(4.0f);
        scene.addEmitter(point);
        scene.camera = lookAtCamera({0.0f, -3.0f, 0.5f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f}, 45.0f);
        useBoxFilter(scene, 24);
        validateScene(scene);
        return scene;
    };
    auto metal = [](Scene& scene) {
        Material m;
        m.type = MaterialType::RoughConductor;
        m.name = "metal";
        m.eta = Rgb(0.2f, 0.9f, 1.1f);
        m.k = Rgb(3.9f, 2.4f, 2.2f);
        m.alphaU = m.alphaV = 0.2f;
        return scene.addMaterial(m);
    };
    auto plastic = [](Scene& scene) {
        Material m;
        m.type = MaterialType::RoughPlastic;
        m.name = "plastic";
        m.reflectance = scene.addConstantTexture(Rgb(0.2f, 0.5f, 0.3f));
        m.alphaU = m.alphaV = 0.3f;
        return scene.addMaterial(m);
    };
    const float weight = 0.4f;
    const ChannelMeans blended = channelMeans(renderWithVariance(sphereScene([&](Scene& scene) {
        const int32_t first = metal(scene), second = plastic(scene);
        return scene.addMaterial(blendOf(scene, scene.addConstantTexture(Rgb(weight)), first, second));
    }), 96, 7));
    const ChannelMeans first = channelMeans(renderWithVariance(sphereScene(metal), 96, 8));
    const ChannelMeans second = channelMeans(renderWithVariance(sphereScene(plastic), 96, 9));
    ChannelMeans sum;
    for (int c = 0; c < 3; ++c) {
        sum.mean[c] = (1.0 - weight) * first.mean[c] + weight * second.mean[c];
        sum.standardError[c] = std::hypot((1.0 - weight) * first.standardError[c],
                                          weight * second.standardError[c]);
        // The two materials differ enough for the check to tell them apart.
        EXPECT_GT(std::abs(first.mean[c] - second.mean[c]),
                  20.0 * std::hypot(first.standardError[c], second.standardError[c]));
    }
    expectSameMeans(blended, sum, "metal / plastic");
}

// pgBlendWeight reads the luminance (Mitsuba 3) or the channel average (Mitsuba 0.6), clamped,
// NaN as 0; the picks of a blend nested in a blend, over a fine grid of u, have the products of
// the weights as frequencies.
TEST(BlendMaterial, WeightsAndPickFrequencies) {
    const glm::vec3 red(1.0f, 0.0f, 0.0f);
    EXPECT_FLOAT_EQ(pg_shared::pgBlendWeight(red, false), 0.2126f);
    EXPECT_FLOAT_EQ(pg_shared::pgBlendWeight(red, true), 1.0f / 3.0f);
    EXPECT_EQ(pg_shared::pgBlendWeight(glm::vec3(2.0f), false), 1.0f);
    EXPECT_EQ(pg_shared::pgBlendWeight(glm::vec3(-1.0f), false), 0.0f);
    EXPECT_EQ(pg_shared::pgBlendWeight(glm::vec3(NAN), true), 0.0f);

    Scene scene;
    const int32_t a = addDiffuseMaterial(scene, Rgb(0.1f));
    const int32_t b = addDiffuseMaterial(scene, Rgb(0.2f));
    const int32_t c = addDiffuseMaterial(scene, Rgb(0.3f));
    const int32_t inner = scene.addMaterial(blendOf(scene, scene.addConstantTexture(Rgb(0.5f)), a, b));
    const Material outer = blendOf(scene, scene.addConstantTexture(Rgb(0.25f)), inner, c);
    int counts[3] = {0, 0, 0};
    const int n = 1 << 16;
    for (int i = 0; i < n; ++i) {
        const float u = (float(i) + 0.5f) / float(n);
        const Material& picked = blendedMaterial(scene, outer, TextureLookup{glm::vec2(0.5f)}, u);
        const int32_t index = int32_t(&picked - scene.materials.data());
        ASSERT_TRUE(index == a || index == b || index == c) << index;
        ++counts[index == a ? 0 : index == b ? 1 : 2];
    }
    EXPECT_NEAR(counts[0], 0.375 * n, 2.0);
    EXPECT_NEAR(counts[1], 0.375 * n, 2.0);
    EXPECT_NEAR(counts[2], 0.25 * n, 2.0);
    // A weight of exactly 0 or 1 always picks one side, and u stays in [0, 1).
    for (const float u : {0.0f, 0.5f, 0.99999994f}) {
        float v = u;
        EXPECT_FALSE(pg_shared::pgBlendPicksSecond(0.0f, v));
        EXPECT_LT(v, 1.0f);
        v = u;
        EXPECT_TRUE(pg_shared::pgBlendPicksSecond(1.0f, v));
        EXPECT_EQ(v, u);
    }
}

}  // namespace
}  // namespace pg::test
