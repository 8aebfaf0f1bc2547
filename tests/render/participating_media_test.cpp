// Volumetric path tracing on the CPU path (homogeneous media, null interfaces), against what
// physics gives in closed form or by numerical integration:
//  - a purely absorbing slab seen orthographically in front of a uniform sky: Beer-Lambert,
//    exactly, per channel;
//  - white furnaces: a box of non-absorbing, chromatic, forward-scattering medium under a
//    uniform sky, bounded by a null interface or by glass, looks like the sky (energy is
//    conserved through any number of scattering events, spectral MIS and refractions);
//  - single scattering (max depth 2) in a slab of chromatic Henyey-Greenstein medium under a
//    uniform sky, against the slab's single-scattering integral;
//  - guiding: medium vertices make no training samples, and a guided render of a foggy box
//    agrees with the unguided one;
//  - the shipped media scene loads and renders on the CPU path, guided and not;
//  - the Vulkan path (the megakernel's media variant) passes the same closed-form checks, and
//    renders the shipped scene, guided, as the CPU path does from the same random numbers; it
//    refuses Mitsuba's direct estimator with sample counts in a volumetric scene, clearly.
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "host/camera_ray.h"
#include "host/cpu/embree_scene.h"
#include "host/cpu/path_tracer.h"
#include "host/lights/light_set.h"
#include "host/rng.h"
#include "render_test_scenes.h"
#include "scenes/mitsuba/mitsuba_loader.h"
#include "vulkan_availability.h"

namespace pg::test {
namespace {

constexpr double kPiD = 3.14159265358979323846;

// The six walls of [lower, upper] facing outwards (so the box's inside is their interior),
// bounding `medium`, with `material` (kNone: a null interface).
void addMediumBox(Scene& scene, const glm::vec3& lower, const glm::vec3& upper, int32_t material,
                  int32_t medium) {
    const int32_t first = addClosedBox(scene, lower, upper, material, true);
    for (int32_t i = first; i < first + 6; ++i) scene.meshes[size_t(i)].interiorMedium = medium;
}

Medium makeMedium(Rgb sigmaA, Rgb sigmaS, float g = 0.0f) {
    Medium medium;
    medium.name = "test medium";
    medium.sigmaA = sigmaA;
    medium.sigmaS = sigmaS;
    medium.phase = g != 0.0f ? PhaseFunctionType::HenyeyGreenstein : PhaseFunctionType::Isotropic;
    medium.g = g;
    return medium;
}

RenderOptions onBackend(RenderBackendKind backend) {
    RenderOptions options;
    options.backend = backend;
    return options;
}

void expectBeerLambertThroughAnAbsorbingSlab(RenderBackendKind backend) {
    Scene scene;
    const Rgb sigmaA(0.5f, 1.0f, 2.0f);
    const int32_t medium = scene.addMedium(makeMedium(sigmaA, Rgb(0.0f)));
    addMediumBox(scene, {-3.0f, -3.0f, -0.25f}, {3.0f, 3.0f, 0.75f}, kNone, medium);
    const Rgb sky(1.0f, 0.5f, 0.25f);
    addSky(scene, sky);
    scene.camera = orthographicCameraLookingDown(4.0f);
    useBoxFilter(scene, 8);
    validateScene(scene);
    const RenderResult result = renderWith(scene, 4, 2, 7, onBackend(backend));
    for (size_t i = 0; i < result.color.rgb.size(); ++i) {
        const int c = int(i % 3);
        const float expected = sky[c] * std::exp(-sigmaA[c] * 1.0f);
        ASSERT_NEAR(result.color.rgb[i], expected, 2e-6f * expected) << "value " << i;
    }
}

TEST(ParticipatingMedia, AbsorbingSlabFollowsBeerLambertExactly) {
    expectBeerLambertThroughAnAbsorbingSlab(RenderBackendKind::Cpu);
}

void expectWhiteFurnacesThroughNullAndGlassBoundaries(RenderBackendKind backend) {
    const Rgb sky(1.0f, 0.5f, 0.25f);
    for (const bool glass : {false, true}) {
        Scene scene;
        int32_t material = kNone;
        if (glass) {
            Material dielectric;
            dielectric.type = MaterialType::Dielectric;
            dielectric.name = "glass";
            dielectric.intIor = 1.5f;
            dielectric.extIor = 1.0f;
            dielectric.specularReflectance = scene.addConstantTexture(Rgb(1.0f));
            dielectric.specularTransmittance = scene.addConstantTexture(Rgb(1.0f));
            material = scene.addMaterial(dielectric);
        }
        // No absorption, chromatic extinction (optical depth 1 to 4 across), forward scattering.
        const int32_t medium =
            scene.addMedium(makeMedium(Rgb(0.0f), Rgb(1.0f, 2.0f, 4.0f), 0.6f));
        addMediumBox(scene, {-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}, material, medium);
        addSky(scene, sky);
        scene.camera = lookAtCamera({1.2f, 0.9f, -2.0f}, {0, 0, 0}, {0, 1, 0}, 30.0f);
        useBoxFilter(scene, 16);
        validateScene(scene);
        RenderOptions options = onBackend(backend);
        options.computeVariance = true;
        const RenderResult result = renderWith(scene, 64, 2, 3, options);
        EXPECT_TRUE(allFinite(result.color.rgb));
        EXPECT_EQ(result.stats.nonFiniteSamples, 0u);
        const ChannelMeans means = channelMeans(result);
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(means.mean[c], sky[c], 4.0f * means.standardError[c] + 1e-3f * sky[c])
                << (glass ? "glass" : "null") << " boundary, channel " << c
                << ", standard error " << means.standardError[c];
        }
    }
}

TEST(ParticipatingMedia, WhiteFurnaceThroughNullAndGlassBoundaries) {
    expectWhiteFurnacesThroughNullAndGlassBoundaries(RenderBackendKind::Cpu);
}

// Single-scattered plus unscattered radiance leaving the top of a slab [0, h] (infinite in x
// and y) straight up, under a uniform sky of radiance 1, by numerical integration:
//   L = exp(-sigma_t h) + int_0^h sigma_s exp(-sigma_t s) S(s) ds,
//   S(s) = 2 pi int_{-1}^{1} p(-mu) exp(-sigma_t l(mu, s)) dmu,
// s the depth below the top, mu the z of the scattered direction, l its way out of the slab
// (s / mu upwards, (h - s) / |mu| downwards), p(-mu) the phase function for the angle between
// the downward view ray and it.
double singleScatteringSlab(double sigmaT, double sigmaS, float g, double h) {
    const PhaseFunctionType type = g != 0.0f ? PhaseFunctionType::HenyeyGreenstein : PhaseFunctionType::Isotropic;
    auto phase = [&](double cosine) {
        if (type == PhaseFunctionType::Isotropic) return 1.0 / (4.0 * kPiD);
        const double d = 1.0 + double(g) * g - 2.0 * double(g) * cosine;
        return (1.0 - double(g) * g) / (4.0 * kPiD * d * std::sqrt(d));
    };
    const int depthSteps = 800, cosineSteps = 2000;
    double total = 0.0;
    for (int i = 0; i < depthSteps; ++i) {
        const double s = (i + 0.5) * h / depthSteps;
        double inscatter = 0.0;
        for (int j = 0; j < cosineSteps; ++j) {
            const double mu = (j + 0.5) / cosineSteps;  // |mu| in (0, 1)
            inscatter += phase(-mu) * std::exp(-sigmaT * s / mu) +        // upwards
                         phase(mu) * std::exp(-sigmaT * (h - s) / mu);   // downwards
        }
        inscatter *= 2.0 * kPiD / cosineSteps;
        total += sigmaS * std::exp(-sigmaT * s) * inscatter;
    }
    return std::exp(-sigmaT * h) + total * h / depthSteps;
}

void expectSingleScatteringOfTheSlabIntegral(RenderBackendKind backend) {
    Scene scene;
    const Rgb sigmaT(0.5f, 1.0f, 2.0f), albedo(0.9f, 0.6f, 0.3f);
    const float g = 0.5f;
    const int32_t medium = scene.addMedium(makeMedium(sigmaT * (Rgb(1.0f) - albedo), sigmaT * albedo, g));
    addMediumBox(scene, {-200.0f, -200.0f, 0.0f}, {200.0f, 200.0f, 1.0f}, kNone, medium);
    addSky(scene, Rgb(1.0f));
    scene.camera = orthographicCameraLookingDown(3.0f);
    useBoxFilter(scene, 8);
    scene.settings.maxDepth = 2;  // emission seen, or after one scattering event
    validateScene(scene);
    RenderOptions options = onBackend(backend);
    options.computeVariance = true;
    const RenderResult result = renderWith(scene, 512, 2, 11, options);
    const ChannelMeans means = channelMeans(result);
    for (int c = 0; c < 3; ++c) {
        const double expected = singleScatteringSlab(sigmaT[c], sigmaT[c] * albedo[c], g, 1.0);
        EXPECT_NEAR(means.mean[c], expected, 4.0 * means.standardError[c] + 2e-3 * expected)
            << "channel " << c << ", standard error " << means.standardError[c];
    }
}

TEST(ParticipatingMedia, SingleScatteringInASlabMatchesTheIntegral) {
    expectSingleScatteringOfTheSlabIntegral(RenderBackendKind::Cpu);
}

// A scene of nothing but a medium behind a null interface: a recording path tracer makes no
// training sample, since medium vertices are not guided (their samples would land in surface
// regions), and a surface under the medium does record them.
TEST(ParticipatingMedia, MediumVerticesMakeNoTrainingSamples) {
    for (const bool withFloor : {false, true}) {
        Scene scene;
        const int32_t medium = scene.addMedium(makeMedium(Rgb(0.05f), Rgb(0.5f)));
        addMediumBox(scene, {-1.0f, -1.0f, -1.0f}, {1.0f, 1.0f, 1.0f}, kNone, medium);
        if (withFloor) {
            const int32_t grey = addDiffuseMaterial(scene, Rgb(0.5f));
            addQuad(scene, {-0.5f, -0.5f, -0.5f}, {0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, -0.5f},
                    {-0.5f, 0.5f, -0.5f}, grey, "floor");
        }
        addSky(scene, Rgb(1.0f));
        scene.camera = orthographicCameraLookingDown(3.0f);
        validateScene(scene);
        const EmbreeScene embree(scene);
        const LightSet lights(scene, embree.bounds().center(), embree.bounds().radius());
        const PathTracer tracer(scene, embree, lights, PathTracerSettings{});
        const CameraRayGenerator camera(scene.camera, 32, 32);
        TrainingPathRecorder recorder;
        std::vector<guiding::TrainingSample> samples;
        PathGuiding guiding;  // recording only: no field, so nothing is guided
        guiding.recorder = &recorder;
        guiding.trainingSamples = &samples;
        PathCounters counters;
        uint64_t pathsThroughTheMedium = 0;
        for (uint32_t pixel = 0; pixel < 1024; ++pixel) {
            const SampleRng rng(5, pixel, 0);
            const Ray ray = camera.generate(glm::vec2(float(pixel % 32) + 0.5f, float(pixel / 32) + 0.5f));
            const uint64_t before = counters.vertices;
            tracer.trace(ray, rng, &counters, nullptr, &guiding);
            if (counters.vertices > before) ++pathsThroughTheMedium;
        }
        EXPECT_GT(pathsThroughTheMedium, 400u);
        if (withFloor) {
            EXPECT_GT(samples.size(), 50u);
            for (const guiding::TrainingSample& sample : samples)
                EXPECT_NEAR(sample.position.z, -0.5f, 1e-4f) << "a sample off the floor";
        } else {
            EXPECT_TRUE(samples.empty()) << samples.size() << " samples";
        }
    }
}

// A foggy closed box lit by a ceiling light: guiding (surface vertices only) does not change
// the expected image.
TEST(ParticipatingMedia, GuidedFoggyBoxAgreesWithUnguided) {
    Scene scene = makeSmallCornellBox(24, 24);
    scene.camera.medium = scene.addMedium(makeMedium(Rgb(0.05f), Rgb(0.4f), 0.3f));
    validateScene(scene);
    RenderOptions plain;
    plain.computeVariance = true;
    const RenderResult unguided = renderWith(scene, 256, 2, 21, plain);
    RenderOptions guidedOptions = plain;
    guidedOptions.guiding.enabled = true;
    guidedOptions.guiding.trainingSamplesPerPixel = 16;
    const RenderResult guided = renderWith(scene, 256, 2, 21, guidedOptions);
    const MeanWithError a = imageMeanWithError(unguided), b = imageMeanWithError(guided);
    EXPECT_GT(a.mean, 0.01);
    EXPECT_NEAR(a.mean, b.mean, 4.0 * std::hypot(a.standardError, b.standardError))
        << "unguided " << a.mean << " +- " << a.standardError << ", guided " << b.mean << " +- "
        << b.standardError;
    EXPECT_GT(guided.stats.guiding.guidedVertices, 0u);
}

// Max depth through null interfaces: Mitsuba 3 counts them not at all; Mitsuba 0.6 counts each
// crossing as a vertex, for the camera path and for the null interfaces a shadow ray may cross
// (maxDepth - k - 2 from vertex k).
// The emitter behind a null box's two faces, or a floor lit by a point light through them, at
// max depth `maxDepth` (Mitsuba 0.6's semantics when countNulls): the image's mean.
double meanBehindANullBox(RenderBackendKind backend, int maxDepth, bool countNulls, bool shadow) {
    Scene scene;
    addMediumBox(scene, {-2.0f, -2.0f, 0.5f}, {2.0f, 2.0f, 1.0f}, kNone, kNone);
    if (shadow) {  // a floor lit by a point light above the null box, seen directly
        addFloorUnderPointLight(scene);
        scene.camera = orthographicCameraLookingDown(0.25f);  // below the box
    } else {  // an emitter seen through the box's two faces
        addFloorLight(scene);
        scene.camera = orthographicCameraLookingDown(3.0f);
    }
    scene.settings.maxDepth = maxDepth;
    scene.settings.nullInterfacesCountDepth = countNulls;
    useBoxFilter(scene, 4);
    validateScene(scene);
    return imageMean(renderWith(scene, 1, 1, 1, onBackend(backend)).color.rgb);
}

TEST(ParticipatingMedia, NullInterfacesCountDepthOnlyWithMitsuba06Semantics) {
    auto render = [](int maxDepth, bool countNulls, bool shadow) {
        return meanBehindANullBox(RenderBackendKind::Cpu, maxDepth, countNulls, shadow);
    };
    // The emitter behind two null faces.
    EXPECT_NEAR(render(1, false, false), 1.0, 1e-6);
    EXPECT_EQ(render(1, true, false), 0.0);
    EXPECT_EQ(render(2, true, false), 0.0);
    EXPECT_NEAR(render(3, true, false), 1.0, 1e-6);
    EXPECT_NEAR(render(-1, true, false), 1.0, 1e-6);
    // Direct light from the point light through the box's two faces (0.5 / pi * cos / d^2,
    // 1 / (8 pi) under the light).
    const double lit = render(2, false, true);
    EXPECT_GT(lit, 0.02);
    EXPECT_LT(lit, 0.5 / kPiD / 4.0);
    EXPECT_EQ(render(2, true, true), 0.0);  // budget 0
    EXPECT_EQ(render(3, true, true), 0.0);  // budget 1
    EXPECT_NEAR(render(4, true, true), lit, 1e-3 * lit);  // budget 2
}

TEST(ParticipatingMedia, ShippedSceneRendersGuidedAndNot) {
    MitsubaLoadOptions load;
    load.parameters = {{"res", "24"}, {"spp", "8"}};
    const Scene scene =
        loadMitsubaScene(std::string(PG_SOURCE_DIR) + "/scenes/media/foggy_room_milk_glass.xml", load);
    ASSERT_EQ(scene.media.size(), 2u);
    EXPECT_NE(scene.camera.medium, kNone);
    EXPECT_TRUE(scene.warnings.empty()) << scene.warnings[0];
    RenderOptions options;
    options.computeVariance = true;
    const RenderResult plain = renderWith(scene, 16, 2, 1, options);
    options.guiding.enabled = true;
    options.guiding.trainingSamplesPerPixel = 8;
    const RenderResult guided = renderWith(scene, 16, 2, 1, options);
    for (const RenderResult* result : {&plain, &guided}) {
        EXPECT_TRUE(allFinite(result->color.rgb));
        EXPECT_GT(imageMean(result->color.rgb), 0.05);
    }
    EXPECT_GT(guided.stats.guiding.trainingSamples, 0u);
}

// ---- The Vulkan path (the megakernel's media variant) ----------------------------------------

TEST(ParticipatingMediaVulkan, AbsorbingSlabFollowsBeerLambertExactly) {
    PG_SKIP_WITHOUT_VULKAN();
    expectBeerLambertThroughAnAbsorbingSlab(RenderBackendKind::Vulkan);
}

TEST(ParticipatingMediaVulkan, WhiteFurnaceThroughNullAndGlassBoundaries) {
    PG_SKIP_WITHOUT_VULKAN();
    expectWhiteFurnacesThroughNullAndGlassBoundaries(RenderBackendKind::Vulkan);
}

TEST(ParticipatingMediaVulkan, SingleScatteringInASlabMatchesTheIntegral) {
    PG_SKIP_WITHOUT_VULKAN();
    expectSingleScatteringOfTheSlabIntegral(RenderBackendKind::Vulkan);
}

// The depth rules of null interfaces where they decide (each render compiles the kernel, so the
// CPU test's other cases are left to it): the emitter two counted faces away, and the shadow
// ray's budget of counted faces.
TEST(ParticipatingMediaVulkan, NullInterfacesCountDepthOnlyWithMitsuba06Semantics) {
    PG_SKIP_WITHOUT_VULKAN();
    const RenderBackendKind vulkan = RenderBackendKind::Vulkan;
    EXPECT_NEAR(meanBehindANullBox(vulkan, 1, false, false), 1.0, 1e-6);
    EXPECT_EQ(meanBehindANullBox(vulkan, 2, true, false), 0.0);
    EXPECT_NEAR(meanBehindANullBox(vulkan, 3, true, false), 1.0, 1e-6);
    const double lit = meanBehindANullBox(RenderBackendKind::Cpu, 2, false, true);
    EXPECT_NEAR(meanBehindANullBox(vulkan, 2, false, true), lit, 1e-4 * lit);
    EXPECT_EQ(meanBehindANullBox(vulkan, 3, true, true), 0.0);  // budget 1
    EXPECT_NEAR(meanBehindANullBox(vulkan, 4, true, true), lit, 1e-4 * lit);  // budget 2
}

// The shipped scene (a foggy room, a milk-glass box with its own medium, null and glass
// interfaces), guided with training on the device: the same random numbers as the CPU path,
// so the same training samples (to float rounding of the paths), the same field and the same
// image but for rounding.
TEST(ParticipatingMediaVulkan, ShippedSceneRendersGuidedAsTheCpuPath) {
    PG_SKIP_WITHOUT_VULKAN();
    MitsubaLoadOptions load;
    load.parameters = {{"res", "24"}, {"spp", "8"}};
    const Scene scene =
        loadMitsubaScene(std::string(PG_SOURCE_DIR) + "/scenes/media/foggy_room_milk_glass.xml", load);
    RenderOptions options;
    options.computeVariance = true;
    options.guiding.enabled = true;
    options.guiding.trainingSamplesPerPixel = 8;
    const RenderResult cpu = renderWith(scene, 16, 2, 1, options);
    options.backend = RenderBackendKind::Vulkan;
    const RenderResult device = renderWith(scene, 16, 2, 1, options);
    ASSERT_EQ(device.stats.backend, "vulkan");
    EXPECT_TRUE(allFinite(device.color.rgb));
    EXPECT_EQ(device.stats.nonFiniteSamples, 0u);
    const GuidingStats& a = device.stats.guiding;
    const GuidingStats& b = cpu.stats.guiding;
    EXPECT_GT(b.trainingSamples, 1000u);
    EXPECT_NEAR(double(a.trainingSamples), double(b.trainingSamples), 1e-3 * double(b.trainingSamples));
    EXPECT_EQ(a.regions, b.regions);
    EXPECT_GT(a.guidedVertices, 0u);
    EXPECT_NEAR(double(a.guidedVertices), double(b.guidedVertices), 0.02 * double(b.guidedVertices));
    const ChannelMeans onDevice = channelMeans(device), onCpu = channelMeans(cpu);
    for (int c = 0; c < 3; ++c) {
        EXPECT_GT(onCpu.mean[c], 0.05);
        EXPECT_NEAR(onDevice.mean[c], onCpu.mean[c], 0.5 * onCpu.standardError[c]) << "channel " << c;
    }
}

// The media variant has no direct estimator: Mitsuba's direct with sample counts in a scene
// with a medium is refused by name on --backend vulkan, and auto renders it on the CPU path.
TEST(ParticipatingMediaVulkan, DirectSampleCountsWithMediaFallBackToTheCpu) {
    PG_SKIP_WITHOUT_VULKAN();
    Scene scene = makeSmallCornellBox(8, 8);
    scene.camera.medium = scene.addMedium(makeMedium(Rgb(0.1f), Rgb(0.1f)));
    scene.media[0].source = {"fog.xml", 9};
    scene.settings.maxDepth = 2;
    scene.settings.directEmitterSamples = 4;
    RenderOptions vulkan;
    vulkan.backend = RenderBackendKind::Vulkan;
    vulkan.samplesPerPixel = 1;
    try {
        renderScene(scene, vulkan);
        FAIL() << "the Vulkan backend rendered the direct estimator with a medium";
    } catch (const std::runtime_error& error) {
        EXPECT_THAT(error.what(),
                    ::testing::HasSubstr("--backend vulkan: the Vulkan path does not render "
                                         "Mitsuba's direct integrator with emitter_samples 4"));
        EXPECT_THAT(error.what(), ::testing::HasSubstr("'test medium' (fog.xml:9)"));
    }
    RenderOptions automatic = vulkan;
    automatic.backend = RenderBackendKind::Auto;
    const RenderResult result = renderScene(scene, automatic);
    EXPECT_EQ(result.stats.backend, "cpu");
    EXPECT_THAT(result.stats.backendNotice, ::testing::HasSubstr("rendering on the CPU path"));
}

}  // namespace
}  // namespace pg::test
