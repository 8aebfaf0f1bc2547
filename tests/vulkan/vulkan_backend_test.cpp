// The Vulkan path against the CPU path on the same scenes (host/vulkan/vulkan_backend.h): both
// render the same estimator with the same counter-based random numbers, so with the same seed
// the images agree up to float differences between the device's and the CPU's math (a rare path
// that takes another branch), and with different seeds they agree within the noise their own
// variance layers predict. Unguided and guided (cosine and BSDF products, overlapped training),
// training samples in the CPU path's order, layers, frame sizes, the training buffer's overflow.
// All on the shared validated context (no validation message allowed).
#include "host/vulkan/vulkan_backend.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "guiding/field_io.h"
#include "host/bsdf/rough_coating_tables.h"
#include "host/cpu/cpu_backend.h"
#include "host/render_session.h"
#include "host/scene_bounds.h"
#include "scenes/mitsuba/mitsuba_loader.h"
#include "scenes/scene.h"
#include "tests/render/instancing_test_scene.h"
#include "tests/render/same_sample_image.h"
#include "vulkan_test_support.h"

namespace pg::vk {
namespace {

using pg::test::expectSameSampleImage;

class VulkanBackendTest : public test::VulkanTest {
protected:
    RenderResult renderVulkan(const Scene& scene, const RenderOptions& options,
                              VulkanBackendOptions backendOptions = {}) {
        backendOptions.context = &context();
        backendOptions.guiding = options.guiding.enabled;
        backendOptions.product = options.guiding.product;
        backendOptions.maxLobes = options.guiding.field.fit.maxLobes;
        const auto start = std::chrono::steady_clock::now();
        VulkanRenderBackend backend(scene, resolveIntegratorSettings(scene, options),
                                    backendOptions);
        return runRenderSession(scene, options, backend, start);
    }
    static RenderResult renderCpu(const Scene& scene, const RenderOptions& options) {
        const auto start = std::chrono::steady_clock::now();
        CpuRenderBackend backend(scene, resolveIntegratorSettings(scene, options), 2);
        return runRenderSession(scene, options, backend, start);
    }
};

// A checkerboard of `color0` and `color1` with `scale` squares per unit of uv.
TextureId addCheckerboard(Scene& scene, Rgb color0, Rgb color1, float scale) {
    Texture checker;
    checker.type = TextureType::Checkerboard;
    checker.color0 = color0;
    checker.color1 = color1;
    checker.uvTransform = glm::mat3(scale, 0.0f, 0.0f, 0.0f, scale, 0.0f, 0.0f, 0.0f, 1.0f);
    return scene.addTexture(checker);
}

Scene smallScene(Scene scene, int width, int height) {
    scene.film.width = width;
    scene.film.height = height;
    return scene;
}

Scene sharedScene(const std::string& relativePath, int width, int height) {
    return smallScene(loadMitsubaScene(std::string(PG_SHARED_DIR) + "/scenes/" + relativePath),
                      width, height);
}

const char* const kSharedScenes[] = {"cornell-box/scene.xml", "cbox-mitsuba3/cbox.xml",
                                     "matpreview/matpreview.xml", "torus/scene.xml",
                                     "veach-mis/scene.xml"};

struct ChannelStatistics {
    double mean[3] = {0, 0, 0};
    double variance[3] = {0, 0, 0};  // of the channel mean, from the variance layer
};

ChannelStatistics channelStatistics(const RenderResult& result) {
    ChannelStatistics statistics;
    const size_t pixels = result.color.rgb.size() / 3;
    for (size_t i = 0; i < pixels; ++i) {
        for (int c = 0; c < 3; ++c) {
            statistics.mean[c] += result.color.rgb[3 * i + size_t(c)];
            if (!result.variance.empty())
                statistics.variance[c] += result.variance[3 * i + size_t(c)];
        }
    }
    for (int c = 0; c < 3; ++c) {
        statistics.mean[c] /= double(pixels);
        statistics.variance[c] /= double(pixels) * double(pixels);
    }
    return statistics;
}

// Different seeds: per-channel means within 1% and within 4.5 standard errors of each other.
void expectSameEstimator(const RenderResult& device, const RenderResult& cpu,
                         const std::string& what) {
    const ChannelStatistics a = channelStatistics(device), b = channelStatistics(cpu);
    for (int c = 0; c < 3; ++c) {
        const double difference = std::abs(a.mean[c] - b.mean[c]);
        const double sigma = std::sqrt(a.variance[c] + b.variance[c]);
        EXPECT_LE(difference, 4.5 * sigma + 1e-7) << what << " channel " << c;
        EXPECT_LE(difference, 0.01 * b.mean[c] + 4.5 * sigma) << what << " channel " << c;
    }
}

TEST_F(VulkanBackendTest, UnguidedImagesAreTheCpuPathsOnEverySharedScene) {
    for (const char* path : kSharedScenes) {
        const Scene scene = sharedScene(path, 32, 24);
        RenderOptions options;
        options.samplesPerPixel = 16;
        options.seed = 5;
        options.computeVariance = true;
        const RenderResult device = renderVulkan(scene, options);
        const RenderResult cpu = renderCpu(scene, options);
        EXPECT_EQ(device.stats.samplesPerPixel, 16) << path;
        EXPECT_EQ(device.stats.backend, "vulkan");
        EXPECT_EQ(device.stats.nonFiniteSamples, 0u) << path;
        expectSameSampleImage(device, cpu, path);
        // Rays and vertices counted the same way (equal up to the rare diverging path).
        EXPECT_NEAR(double(device.stats.rays), double(cpu.stats.rays), 0.01 * double(cpu.stats.rays))
            << path;
        options.seed = 6;
        expectSameEstimator(device, renderCpu(scene, options), path);
    }
}

// A far clip plane through the Cornell box (the back wall beyond it, the blocks before it):
// camera rays end there on both paths, the same samples.
TEST_F(VulkanBackendTest, FarClipPlaneIsTheCpuPaths) {
    Scene scene = smallScene(makeCornellBoxScene(), 32, 24);
    scene.camera.farClip = 1200.0f;  // camera-space z; the back wall is at ~1359
    RenderOptions options;
    options.samplesPerPixel = 4;
    options.seed = 8;
    const RenderResult device = renderVulkan(scene, options);
    const RenderResult cpu = renderCpu(scene, options);
    expectSameSampleImage(device, cpu, "far clip");
    size_t black = 0;
    for (size_t i = 0; i < cpu.color.rgb.size(); i += 3)
        if (cpu.color.rgb[i] == 0.0f && cpu.color.rgb[i + 1] == 0.0f && cpu.color.rgb[i + 2] == 0.0f)
            ++black;
    EXPECT_GT(black, cpu.color.rgb.size() / 3 / 10) << "the plane should hide the back wall";
}

// Normal- and bump-mapped walls (a checkerboard of two tilted normals, a bilinear height
// bitmap), an orthographic
// camera, and a Ward / Phong / difftrans / Beckmann set of materials: the same samples on both
// paths.
TEST_F(VulkanBackendTest, NormalMapsNewMaterialsAndTheOrthographicCameraAreTheCpuPaths) {
    Scene scene = smallScene(makeCornellBoxScene(), 24, 20);
    // Encoded normals: color0 tilted towards +s, color1 towards -t.
    const TextureId normals =
        addCheckerboard(scene, Rgb(0.75f, 0.5f, 0.93f), Rgb(0.5f, 0.2f, 0.9f), 4.0f);
    // A bilinear height bitmap for the bump-mapped materials.
    Image heights;
    heights.width = 7;
    heights.height = 5;
    for (int i = 0; i < 7 * 5 * 3; ++i) heights.rgb.push_back(float((i * 29) % 13) / 13.0f);
    scene.images.push_back(heights);
    Texture height;
    height.type = TextureType::Bitmap;
    height.image = int32_t(scene.images.size() - 1);
    height.wrap = TextureWrap::Mirror;
    height.uvTransform = glm::mat3(3.0f, 0.0f, 0.0f, 0.0f, 2.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    const TextureId bumps = scene.addTexture(height);
    const MaterialType types[] = {MaterialType::Ward, MaterialType::Phong,
                                  MaterialType::DiffuseTransmitter, MaterialType::RoughConductor};
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        Material& material = scene.materials[i];
        if (material.type != MaterialType::Diffuse) continue;
        if (i % 3 == 0) {
            material.bumpMap = bumps;
            material.bumpScale = 40.0f;
        } else {
            material.normalMap = normals;
        }
        if (i % 2 == 1) {
            material.type = types[(i / 2) % 4];
            material.alphaU = 0.1f;
            material.alphaV = 0.3f;
            material.exponent = 40.0f;
            material.distribution = MicrofacetDistribution::Beckmann;
            material.specularReflectance = scene.addConstantTexture(Rgb(0.3f));
            material.specularTransmittance = scene.addConstantTexture(Rgb(0.6f));
        }
    }
    RenderOptions options;
    options.samplesPerPixel = 8;
    options.seed = 9;
    expectSameSampleImage(renderVulkan(scene, options), renderCpu(scene, options), "normal maps");
    scene.camera.projection = CameraProjection::Orthographic;
    scene.camera.cameraToWorld[0] *= 300.0f;
    scene.camera.cameraToWorld[1] *= 300.0f;
    expectSameSampleImage(renderVulkan(scene, options), renderCpu(scene, options), "orthographic");
}

// Anisotropic rough conductors, dielectrics and Ward without normal or bump maps: their shading
// frame follows dp/du on both paths (isotropic ones keep the normal's frame), the same samples.
TEST_F(VulkanBackendTest, AnisotropicFramesAreTheCpuPaths) {
    Scene scene = smallScene(makeCornellBoxScene(), 24, 20);
    const MaterialType types[] = {MaterialType::RoughConductor, MaterialType::Ward,
                                  MaterialType::RoughDielectric};
    size_t changed = 0;
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        Material& material = scene.materials[i];
        if (material.type != MaterialType::Diffuse) continue;
        material.type = types[changed % 3];
        material.alphaU = 0.05f;
        material.alphaV = changed % 2 == 0 ? 0.4f : 0.05f;  // some stay isotropic
        material.specularReflectance = scene.addConstantTexture(Rgb(0.7f));
        material.specularTransmittance = scene.addConstantTexture(Rgb(0.8f));
        ++changed;
    }
    ASSERT_GE(changed, 3u);
    RenderOptions options;
    options.samplesPerPixel = 8;
    options.seed = 12;
    expectSameSampleImage(renderVulkan(scene, options), renderCpu(scene, options), "anisotropic");
}

// Opacity masks (a constant and a checkerboard opacity on some of the Cornell box's materials,
// the blocks and walls seen and lit through them): the same alpha tests and shadow-ray
// attenuation on both paths, guided (training included).
TEST_F(VulkanBackendTest, OpacityMasksAreTheCpuPaths) {
    Scene scene = smallScene(makeCornellBoxScene(), 24, 20);
    const TextureId checkered = addCheckerboard(scene, Rgb(1.0f), Rgb(0.1f), 6.0f);
    const TextureId half = scene.addConstantTexture(Rgb(0.6f));
    size_t masked = 0;
    for (size_t m = 0; m < scene.meshes.size(); ++m) {
        Mesh& mesh = scene.meshes[m];
        if (mesh.emitter != kNone || m % 2 == 1) continue;
        Material material = scene.materials[size_t(mesh.material)];
        material.opacity = masked % 2 == 0 ? checkered : half;
        mesh.material = scene.addMaterial(material);
        ++masked;
    }
    ASSERT_GE(masked, 2u);
    ASSERT_TRUE(scene.hasOpacityMasks());
    RenderOptions options;
    options.samplesPerPixel = 8;
    options.seed = 13;
    options.guiding.enabled = true;  // training records cross the masks too
    options.guiding.trainingSamplesPerPixel = 4;
    const RenderResult device = renderVulkan(scene, options);
    EXPECT_GT(device.stats.guiding.trainingSamples, 0u);
    expectSameSampleImage(device, renderCpu(scene, options), "masks, guided");
}

// Blended materials (a checkerboard-weighted blend of each wall's diffuse and a rough metal, one
// of them nested in a second blend): the same picks, the same image on both paths, guided.
TEST_F(VulkanBackendTest, BlendedMaterialsAreTheCpuPaths) {
    Scene scene = smallScene(makeCornellBoxScene(), 24, 20);
    const TextureId checkered = addCheckerboard(scene, Rgb(0.8f), Rgb(0.2f), 5.0f);
    Material metal;
    metal.type = MaterialType::RoughConductor;
    metal.name = "metal";
    metal.eta = Rgb(0.2f, 0.9f, 1.1f);
    metal.k = Rgb(3.9f, 2.4f, 2.2f);
    metal.alphaU = metal.alphaV = 0.25f;
    const int32_t metalIndex = scene.addMaterial(metal);
    size_t blended = 0;
    for (Mesh& mesh : scene.meshes) {
        if (mesh.emitter != kNone) continue;
        Material blend;
        blend.type = MaterialType::Blend;
        blend.name = "blend";
        blend.blendWeight = checkered;
        blend.blendMaterials[0] = mesh.material;
        blend.blendMaterials[1] = metalIndex;
        if (blended++ == 0) {  // a blend of that blend and the metal
            const int32_t inner = scene.addMaterial(blend);
            blend.blendWeight = scene.addConstantTexture(Rgb(0.4f));
            blend.blendMaterials[0] = inner;
        }
        mesh.material = scene.addMaterial(blend);
    }
    validateScene(scene);
    RenderOptions options;
    options.samplesPerPixel = 8;
    options.seed = 14;
    options.guiding.enabled = true;
    options.guiding.trainingSamplesPerPixel = 4;
    const RenderResult device = renderVulkan(scene, options);
    EXPECT_GT(device.stats.guiding.trainingSamples, 0u);
    expectSameSampleImage(device, renderCpu(scene, options), "blends, guided");
}

// Coated materials (Mitsuba 0.6's coating over the walls' diffuse, a rough coating with a
// checkerboard absorption over a rough metal on the blocks): the same image on both paths,
// guided.
TEST_F(VulkanBackendTest, CoatedMaterialsAreTheCpuPaths) {
    Scene scene = smallScene(makeCornellBoxScene(), 24, 20);
    const TextureId absorption = addCheckerboard(scene, Rgb(0.1f, 0.4f, 1.2f), Rgb(0.0f), 5.0f);
    size_t coatedCount = 0;
    for (Mesh& mesh : scene.meshes) {
        if (mesh.emitter != kNone) continue;
        Material material = scene.materials[size_t(mesh.material)];
        if (coatedCount++ % 2 == 0) {
            material.coating.type = CoatingType::Smooth;
            material.coating.intIor = 1.5f;
        } else {
            material.type = MaterialType::RoughConductor;
            material.eta = Rgb(0.2f, 0.9f, 1.1f);
            material.k = Rgb(3.9f, 2.4f, 2.2f);
            material.alphaU = material.alphaV = 0.3f;
            material.coating.type = CoatingType::Rough;
            material.coating.alpha = 0.1f;
            material.coating.sigmaA = absorption;
        }
        mesh.material = scene.addMaterial(material);
    }
    validateScene(scene);
    RenderOptions options;
    options.samplesPerPixel = 8;
    options.seed = 15;
    options.guiding.enabled = true;
    options.guiding.trainingSamplesPerPixel = 4;
    const RenderResult device = renderVulkan(scene, options);
    EXPECT_GT(device.stats.guiding.trainingSamples, 0u);
    expectSameSampleImage(device, renderCpu(scene, options), "coatings, guided");
}

// A projector (Mitsuba 3's, a checkerboard projected from below the ceiling onto the box): the
// same next-event estimates, the same image on both paths.
TEST_F(VulkanBackendTest, ProjectorLightsAreTheCpuPaths) {
    Scene scene = smallScene(makeCornellBoxScene(), 24, 20);
    const SceneBounds bounds = computeSceneBounds(scene);
    const glm::vec3 centre = 0.5f * (bounds.lower + bounds.upper);
    const glm::vec3 size = bounds.upper - bounds.lower;
    Emitter projector;
    projector.type = EmitterType::Projector;
    projector.texture = addCheckerboard(scene, Rgb(1.0f, 0.6f, 0.2f), Rgb(0.1f, 0.3f, 1.0f), 4.0f);
    projector.radiance = Rgb(0.5f * glm::dot(size, size));
    projector.position = centre + glm::vec3(0.0f, 0.4f * size.y, 0.0f);
    // Looking down (-y), tilted towards +z.
    projector.toWorld = glm::translate(glm::mat4(1.0f), projector.position) *
                        glm::rotate(glm::mat4(1.0f), 2.0f, glm::vec3(1, 0, 0));
    projector.direction = glm::vec3(projector.toWorld * glm::vec4(0, 0, 1, 0));
    projector.projectorCot = 1.0f;
    projector.projectorAspect = 1.25f;
    const Scene withoutProjector = scene;
    scene.addEmitter(projector);
    validateScene(scene);
    RenderOptions options;
    options.samplesPerPixel = 8;
    options.seed = 16;
    const RenderResult cpu = renderCpu(scene, options);
    expectSameSampleImage(renderVulkan(scene, options), cpu, "projector");
    // The projector lights the box (the comparison is not of two images without it).
    double with = 0.0, without = 0.0;
    for (float value : cpu.color.rgb) with += value;
    for (float value : renderCpu(withoutProjector, options).color.rgb) without += value;
    EXPECT_GT(with, 1.3 * without);
}

// Mitsuba's hide_emitters: the Cornell box's light seen directly renders black on the device as
// on the CPU, and the rest is the same image.
TEST_F(VulkanBackendTest, HiddenEmittersAreTheCpuPaths) {
    Scene scene = smallScene(makeCornellBoxScene(), 24, 20);
    RenderOptions options;
    options.samplesPerPixel = 4;
    options.seed = 17;
    const RenderResult shown = renderCpu(scene, options);
    scene.settings.hideEmitters = true;
    const RenderResult device = renderVulkan(scene, options);
    expectSameSampleImage(device, renderCpu(scene, options), "hidden emitters");
    double shownSum = 0.0, hiddenSum = 0.0;
    for (float value : shown.color.rgb) shownSum += value;
    for (float value : device.color.rgb) hiddenSum += value;
    EXPECT_LT(hiddenSum, shownSum);  // the light was in view
}

TEST_F(VulkanBackendTest, LayersAgreeAndFramesDoNotChangeTheImage) {
    const Scene scene = smallScene(makeCornellBoxScene(), 24, 20);
    RenderOptions options;
    options.samplesPerPixel = 6;
    options.seed = 11;
    options.computeVariance = options.computeAlbedo = options.computeNormal = true;
    VulkanBackendOptions onePass;
    onePass.maxRenderPassesPerFrame = 1;
    const RenderResult framesOfOne = renderVulkan(scene, options, onePass);
    VulkanBackendOptions manyPasses;
    manyPasses.maxRenderPassesPerFrame = 64;
    manyPasses.targetFrameSeconds = 1e9;  // one frame as soon as the pass time is measured
    const RenderResult largeFrames = renderVulkan(scene, options, manyPasses);
    EXPECT_EQ(framesOfOne.color.rgb, largeFrames.color.rgb);
    EXPECT_EQ(framesOfOne.variance, largeFrames.variance);
    const RenderResult cpu = renderCpu(scene, options);
    expectSameSampleImage(framesOfOne, cpu, "cornell box");
    ASSERT_EQ(framesOfOne.albedo.size(), cpu.albedo.size());
    ASSERT_EQ(framesOfOne.normal.size(), cpu.normal.size());
    ASSERT_EQ(framesOfOne.variance.size(), cpu.variance.size());
    size_t differing = 0;
    for (size_t i = 0; i < cpu.albedo.size(); ++i) {
        if (std::abs(framesOfOne.albedo[i] - cpu.albedo[i]) > 1e-4f ||
            std::abs(framesOfOne.normal[i] - cpu.normal[i]) > 1e-4f)
            ++differing;
    }
    EXPECT_LE(differing, cpu.albedo.size() / 100);
    double varianceDevice = 0.0, varianceCpu = 0.0;
    for (size_t i = 0; i < cpu.variance.size(); ++i) {
        varianceDevice += framesOfOne.variance[i];
        varianceCpu += cpu.variance[i];
    }
    EXPECT_NEAR(varianceDevice, varianceCpu, 1e-3 * varianceCpu);
}

TEST_F(VulkanBackendTest, SampleRangesMergeIntoTheSingleRenderBitForBit) {
    // The device film's exact sums (exact_sum_shared.h) are the CPU film's: shards of unequal
    // size, merged in any order, are the film of one render of all their samples, guided with
    // a field trained once (render --load-field's path: RenderOptions::loadedField).
    const Scene scene = smallScene(makeCornellBoxScene(), 20, 16);
    RenderOptions train;
    train.seed = 5;
    train.guiding.enabled = true;
    train.guiding.trainingSamplesPerPixel = 4;
    train.computeVariance = train.computeAlbedo = train.computeNormal = true;
    train.samplesPerPixel = 7;
    std::shared_ptr<const guiding::Field> field;
    train.onFieldTrained = [&](const guiding::Field& trained, const GuidingStats&) {
        // (Fields do not copy; a saved and loaded one is the same, field_io.h.)
        field = std::make_shared<guiding::Field>(
            guiding::deserializeField(guiding::serializeField(trained), "trained field"));
    };
    const RenderResult single = renderVulkan(scene, train);
    ASSERT_TRUE(field);
    RenderOptions shardOptions = train;
    shardOptions.onFieldTrained = nullptr;
    shardOptions.samplesPerPixel = -1;
    shardOptions.loadedField = field;
    shardOptions.loadedFieldTrainingPasses = 4;
    std::vector<FilmSums> shards;
    for (const auto& [begin, end] : {std::pair{4, 7}, std::pair{0, 1}, std::pair{1, 4}}) {
        shardOptions.sampleRangeBegin = begin;
        shardOptions.sampleRangeEnd = end;
        shards.push_back(renderVulkan(scene, shardOptions).filmSums);
        EXPECT_EQ(shards.back().passes, uint32_t(end - begin));
    }
    FilmSums merged = shards[0];
    mergeFilmSums(merged, shards[1]);
    mergeFilmSums(merged, shards[2]);
    EXPECT_TRUE(filmSumsEqual(merged, single.filmSums));
    const FilmImage image = filmImageFromSums(merged);
    EXPECT_EQ(image.color, single.color.rgb);
    EXPECT_EQ(image.variance, single.variance);
    EXPECT_EQ(image.albedo, single.albedo);
    EXPECT_EQ(image.normal, single.normal);
}

TEST_F(VulkanBackendTest, GuidedImagesAndFieldsAreTheCpuPaths) {
    // sampleTolerance: relative difference allowed between the training-sample counts. The
    // torus's glass (rough dielectric, alpha 0.01) turns the last-bit differences of lavapipe's
    // sin, cos and sqrt into other refraction branches; the field fitted from those samples then
    // differs slightly and guided paths differ from there (1-2% fewer or more samples measured).
    // guidedTolerance: the same for the count of guided decisions, which every difference in
    // the fitted field moves; regionTolerance: leaves of the two fields' kd-trees. Measured
    // over seeds 21-24 (device / CPU guided vertices): cornell box, matpreview and veach-mis
    // within 1.4%, cbox-mitsuba3 0.973-1.008, torus 0.954-1.062 with 14-18 regions each way.
    const struct {
        const char* path;
        GuidingProduct product;
        double sampleTolerance;
        double guidedTolerance;
        size_t regionTolerance;
    } cases[] = {{"cornell-box/scene.xml", GuidingProduct::Cosine, 1e-3, 0.04, 0},
                 {"cbox-mitsuba3/cbox.xml", GuidingProduct::Radiance, 1e-3, 0.05, 0},
                 {"matpreview/matpreview.xml", GuidingProduct::Bsdf, 1e-3, 0.04, 0},
                 {"torus/scene.xml", GuidingProduct::Cosine, 0.03, 0.10, 3},
                 {"veach-mis/scene.xml", GuidingProduct::Bsdf, 1e-3, 0.04, 0}};
    static_assert(std::size(cases) == std::size(kSharedScenes), "every shared scene, guided");
    for (const auto& item : cases) {
        const Scene scene = sharedScene(item.path, 32, 24);
        RenderOptions options;
        options.samplesPerPixel = 8;
        options.seed = 21;
        options.threads = 2;
        options.computeVariance = true;
        options.guiding.enabled = true;
        options.guiding.product = item.product;
        options.guiding.trainingSamplesPerPixel = 8;
        options.guiding.field.splitSampleThreshold = 500;
        const RenderResult device = renderVulkan(scene, options);
        const RenderResult cpu = renderCpu(scene, options);
        const GuidingStats& a = device.stats.guiding;
        const GuidingStats& b = cpu.stats.guiding;
        EXPECT_EQ(a.trainingIterations, b.trainingIterations) << item.path;
        EXPECT_NEAR(double(a.trainingSamples), double(b.trainingSamples),
                    item.sampleTolerance * double(b.trainingSamples))
            << item.path;
        EXPECT_EQ(a.droppedTrainingSamples, 0u) << item.path;
        EXPECT_LE(std::max(a.regions, b.regions) - std::min(a.regions, b.regions),
                  item.regionTolerance)
            << item.path << ": " << a.regions << " vs " << b.regions << " regions";
        EXPECT_GT(a.regions, 1u) << item.path;
        EXPECT_GT(a.guidedVertices, 0u) << item.path;
        EXPECT_NEAR(double(a.guidedVertices), double(b.guidedVertices),
                    item.guidedTolerance * double(b.guidedVertices))
            << item.path;
        expectSameEstimator(device, cpu, item.path);
        options.seed = 22;
        expectSameEstimator(device, renderCpu(scene, options), item.path);
    }
}

TEST_F(VulkanBackendTest, TrainingSamplesComeInTheCpuPathsOrder) {
    const Scene scene = smallScene(makeCornellBoxScene(), 16, 12);
    RenderOptions options;
    options.seed = 3;
    const IntegratorSettings settings = resolveIntegratorSettings(scene, options);
    guiding::Field field(guiding::PositionBounds{glm::vec3(-1000.0f), glm::vec3(1000.0f)},
                         guiding::FieldConfig{});
    GuidingSetup setup;
    setup.field = &field;
    FrameRequest request;
    request.firstSampleIndex = 0;
    request.passCount = 3;
    request.training = true;
    request.guided = true;
    request.misWeightedDirectLightFromSampleIndex = 1;

    VulkanBackendOptions backendOptions;
    backendOptions.context = &context();
    backendOptions.guiding = true;
    VulkanRenderBackend device(scene, settings, backendOptions);
    device.setGuiding(setup);
    const FrameResult onDevice = device.renderFrame(request, nullptr);
    CpuRenderBackend cpu(scene, settings, 2);
    cpu.setGuiding(setup);
    const FrameResult onCpu = cpu.renderFrame(request, nullptr);

    ASSERT_EQ(onDevice.trainingSamples.size(), onCpu.trainingSamples.size());
    EXPECT_GT(onCpu.trainingSamples.size(), 16u * 12u * 3u);
    size_t differing = 0;
    for (size_t i = 0; i < onCpu.trainingSamples.size(); ++i) {
        const guiding::TrainingSample& a = onDevice.trainingSamples[i];
        const guiding::TrainingSample& b = onCpu.trainingSamples[i];
        const bool same = glm::length(a.position - b.position) <= 1e-4f * (1.0f + glm::length(b.position)) &&
                          glm::length(a.direction - b.direction) <= 1e-4f &&
                          std::abs(a.pdf - b.pdf) <= 1e-4f * b.pdf &&
                          std::abs(a.radiance - b.radiance) <= 1e-3f * b.radiance + 1e-6f &&
                          a.flags == b.flags;
        if (!same) ++differing;
    }
    EXPECT_LE(differing, onCpu.trainingSamples.size() / 200);
    EXPECT_EQ(onDevice.droppedTrainingSamples, 0u);
    EXPECT_EQ(onDevice.counters.rays, onCpu.counters.rays);
}

TEST_F(VulkanBackendTest, OverlappedTrainingRendersTheSameEstimator) {
    const Scene scene = smallScene(makeCornellBoxScene(), 24, 18);
    RenderOptions options;
    options.samplesPerPixel = 8;
    options.seed = 31;
    options.computeVariance = true;
    options.guiding.enabled = true;
    options.guiding.trainingSamplesPerPixel = 12;
    options.guiding.overlapTraining = true;
    options.guiding.field.splitSampleThreshold = 2000;
    const RenderResult overlapped = renderVulkan(scene, options);
    EXPECT_TRUE(overlapped.stats.guiding.overlapped);
    EXPECT_EQ(overlapped.stats.guiding.trainingIterations, 3);
    EXPECT_GT(overlapped.stats.guiding.trainingFrameSeconds, 0.0);
    EXPECT_GE(overlapped.stats.guiding.deviceIdleSeconds, 0.0);
    options.guiding.overlapTraining = false;
    options.seed = 32;
    expectSameEstimator(overlapped, renderCpu(scene, options), "overlapped training");
}

// The guided kernels' mixture arrays sized to the field (capacity = max lobes x BSDF lobes)
// compute what the library-sized ones do: the same image bit for bit; a field with more lobes
// than the kernels were made for is refused, naming the region.
TEST_F(VulkanBackendTest, MixtureArraysSizedToTheFieldRenderTheSameImage) {
    const Scene scene = smallScene(makeCornellBoxScene(), 24, 18);
    RenderOptions options;
    options.samplesPerPixel = 4;
    options.seed = 41;
    options.guiding.enabled = true;
    options.guiding.product = GuidingProduct::Bsdf;  // the product needs max lobes x 2
    options.guiding.trainingSamplesPerPixel = 8;
    options.guiding.field.splitSampleThreshold = 2000;
    options.guiding.field.fit.maxLobes = 4;
    options.guiding.field.fit.initialLobes = 4;
    const IntegratorSettings settings = resolveIntegratorSettings(scene, options);
    RenderResult images[2];
    uint32_t capacities[2] = {0, 0};
    for (int sized = 0; sized < 2; ++sized) {
        VulkanBackendOptions backendOptions;
        backendOptions.context = &context();
        backendOptions.guiding = true;
        backendOptions.product = options.guiding.product;
        backendOptions.maxLobes = sized != 0 ? 4 : GUIDING_MAX_LOBES;
        VulkanRenderBackend backend(scene, settings, backendOptions);
        capacities[sized] = backend.mixtureCapacity();
        images[sized] = runRenderSession(scene, options, backend, std::chrono::steady_clock::now());
    }
    EXPECT_EQ(capacities[0], uint32_t(GUIDING_MAX_LOBES));
    EXPECT_EQ(capacities[1], 8u);
    EXPECT_GT(images[1].stats.guiding.guidedVertices, 0u);
    EXPECT_EQ(images[0].stats.guiding.guidedVertices, images[1].stats.guiding.guidedVertices);
    EXPECT_EQ(images[0].color.rgb, images[1].color.rgb);

    // Kernels made for 2 lobes (cosine product: capacity 2), a fit that may make 4: refused at
    // the first update.
    options.guiding.product = GuidingProduct::Cosine;
    VulkanBackendOptions tooSmall;
    tooSmall.context = &context();
    tooSmall.guiding = true;
    tooSmall.product = GuidingProduct::Cosine;
    tooSmall.maxLobes = 2;
    VulkanRenderBackend backend(scene, settings, tooSmall);
    EXPECT_EQ(backend.mixtureCapacity(), 2u);
    try {
        runRenderSession(scene, options, backend, std::chrono::steady_clock::now());
        ADD_FAILURE() << "a field with more lobes than the kernels hold was accepted";
    } catch (const std::runtime_error& error) {
        EXPECT_NE(std::string(error.what()).find("lobes, more than the 2"), std::string::npos)
            << error.what();
    }
}

TEST_F(VulkanBackendTest, AFullTrainingBufferIsCountedNotSilent) {
    const Scene scene = smallScene(makeCornellBoxScene(), 16, 12);
    RenderOptions options;
    options.samplesPerPixel = 1;
    options.guiding.enabled = true;
    options.guiding.trainingSamplesPerPixel = 4;
    VulkanBackendOptions small;
    small.maxTrainingRecords = 100;
    const RenderResult result = renderVulkan(scene, options, small);
    EXPECT_EQ(result.stats.guiding.trainingSamples, 100u);
    EXPECT_GT(result.stats.guiding.droppedTrainingSamples, 0u);
}

// The rough-coating table (about a second of CPU to integrate) is built and uploaded only for
// scenes whose materials read it: a rough plastic (or a coating) gets the whole table, the
// diffuse Cornell box a placeholder.
TEST_F(VulkanBackendTest, OnlyRoughPlasticsAndCoatingsGetTheRoughCoatingTable) {
    Scene diffuse = smallScene(makeCornellBoxScene(), 8, 6);
    Scene plastic = diffuse;
    Material rough;
    rough.type = MaterialType::RoughPlastic;
    rough.name = "rough plastic";
    rough.reflectance = plastic.addConstantTexture(Rgb(0.2f, 0.5f, 0.3f));
    rough.alphaU = rough.alphaV = 0.3f;
    plastic.meshes[0].material = plastic.addMaterial(rough);
    for (const Scene* scene : {&diffuse, &plastic}) {
        const IntegratorSettings settings = resolveIntegratorSettings(*scene, RenderOptions{});
        VulkanBackendOptions backendOptions;
        backendOptions.context = &context();
        const VulkanRenderBackend device(*scene, settings, backendOptions);
        EXPECT_EQ(device.roughCoatingTableBytes(),
                  scene == &plastic ? roughCoatingTableData().size_bytes() : sizeof(float));
    }
}

TEST_F(VulkanBackendTest, ASceneWithoutGeometryShowsItsEnvironment) {
    Scene scene;
    scene.film.width = 8;
    scene.film.height = 6;
    Emitter sky;
    sky.type = EmitterType::Constant;
    sky.radiance = Rgb(0.25f, 0.5f, 1.0f);
    scene.addEmitter(sky);
    RenderOptions options;
    options.samplesPerPixel = 2;
    const RenderResult result = renderVulkan(scene, options);
    for (size_t i = 0; i < result.color.rgb.size(); i += 3) {
        EXPECT_FLOAT_EQ(result.color.rgb[i], 0.25f);
        EXPECT_FLOAT_EQ(result.color.rgb[i + 1], 0.5f);
        EXPECT_FLOAT_EQ(result.color.rgb[i + 2], 1.0f);
    }
}

// An instanced Mitsuba scene (shapegroup + instances, flattened by the backend) renders on the
// device like the scene with the shapes written out at the instances' transforms (up to the
// rounding of placing shapes in two steps), and like the CPU path's image (Embree instancing).
TEST_F(VulkanBackendTest, InstancedScenesRenderLikeTheShapesWrittenOut) {
    const Scene instanced = loadMitsubaSceneFromString(
        pg::test::instancingTestSceneXml(true, 32, 24), "instanced.xml");
    const Scene direct = loadMitsubaSceneFromString(
        pg::test::instancingTestSceneXml(false, 32, 24), "direct.xml");
    ASSERT_EQ(instanced.instances.size(), 3u);
    ASSERT_EQ(direct.meshes.size(), 10u);
    RenderOptions options;
    options.samplesPerPixel = 8;
    options.seed = 4;
    const RenderResult device = renderVulkan(instanced, options);
    // The render says that the device holds every copy.
    EXPECT_NE(device.stats.backendNotice.find("the Vulkan path writes the 3 instance(s) out"),
              std::string::npos)
        << device.stats.backendNotice;
    const RenderResult writtenOut = renderVulkan(direct, options);
    EXPECT_EQ(writtenOut.stats.backendNotice, "");
    expectSameSampleImage(device, writtenOut, "instanced against written out");
    expectSameSampleImage(device, renderCpu(instanced, options), "instanced");
    const Scene mirrored = loadMitsubaSceneFromString(
        pg::test::instancingTestSceneXml(true, 32, 24, true), "mirrored.xml");
    expectSameSampleImage(renderVulkan(mirrored, options), renderCpu(mirrored, options),
                          "mirrored");
}

}  // namespace
}  // namespace pg::vk
