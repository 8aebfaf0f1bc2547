// Mitsuba's `direct` integrator with its sample counts (RenderSettings::directEmitterSamples /
// directBsdfSamples, PathTracer::directLighting): read from 0.6 and 3 scenes with Mitsuba's
// defaults and refusals; every count renders the image a path of two segments renders (whole
// image means within 4 combined standard errors) under an area light, a point light and a sky
// over diffuse and rough metal; more samples of both techniques lower the variance per pixel
// sample about as their count says, at the cost of the rays they trace; guiding and other
// lighting strategies refuse counts other than one of each, naming them; the Vulkan path renders
// the CPU path's image.
#include <cmath>
#include <cstdio>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "render_test_scenes.h"
#include "scenes/mitsuba/mitsuba_loader.h"
#include "scenes/scene_error.h"
#include "vulkan_availability.h"

namespace pg::test {
namespace {

using ::testing::HasSubstr;

std::string integratorXml(const std::string& parameters) {
    return "<integrator type=\"direct\">" + parameters + "</integrator>\n";
}

// A diffuse floor and a tilted rough-metal plate under an area light facing down, a point
// light and a dim sky (`withPointLight`: BSDF samples cannot find a point light, so a render
// without light samples leaves it out, as Mitsuba's does).
std::string sceneXml(const std::string& integrator, bool withPointLight = true) {
    return "<scene version=\"3.0.0\">\n" + integrator +
           "<sensor type=\"perspective\"><float name=\"fov\" value=\"60\"/><transform name=\"to_world\">"
           "<lookat origin=\"0, -3, 1.5\" target=\"0, 0, 0.3\" up=\"0, 0, 1\"/></transform>\n"
           "<film type=\"hdrfilm\"><integer name=\"width\" value=\"24\"/><integer name=\"height\" "
           "value=\"16\"/><rfilter type=\"box\"/></film></sensor>\n"
           "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"2\"/></transform>"
           "<bsdf type=\"diffuse\"/></shape>\n"
           "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"0.5\"/>"
           "<rotate x=\"1\" angle=\"-50\"/><translate x=\"0.6\" z=\"0.5\"/></transform>"
           "<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.25\"/></bsdf></shape>\n"
           "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"0.4\"/>"
           "<rotate x=\"1\" angle=\"180\"/><translate x=\"-0.5\" z=\"1.6\"/></transform>"
           "<emitter type=\"area\"><rgb name=\"radiance\" value=\"5\"/></emitter></shape>\n" +
           (withPointLight ? "<emitter type=\"point\"><point name=\"position\" x=\"0.8\" y=\"-0.5\" "
                             "z=\"1.2\"/><rgb name=\"intensity\" value=\"2\"/></emitter>\n"
                           : "") +
           "<emitter type=\"constant\"><rgb name=\"radiance\" value=\"0.2\"/></emitter>\n"
           "</scene>\n";
}

Scene loadScene(const std::string& xml) { return loadMitsubaSceneFromString(xml, "direct.xml"); }

std::string loadError(const std::string& xml) {
    try {
        loadScene(xml);
    } catch (const SceneError& error) {
        return error.what();
    }
    return "";
}

RenderResult render(const Scene& scene, int spp, uint64_t seed) {
    RenderOptions options;
    options.computeVariance = true;
    options.backend = RenderBackendKind::Cpu;
    RenderResult result = renderWith(scene, spp, 2, seed, options);
    EXPECT_TRUE(allFinite(result.color.rgb));
    EXPECT_EQ(result.stats.nonFiniteSamples, 0u);
    return result;
}

double meanVariance(const RenderResult& result) {
    double sum = 0.0;
    for (float v : result.variance) sum += v;
    return sum / double(result.variance.size());
}

TEST(DirectIntegrator, ReadsItsSampleCountsWithMitsubasDefaultsAndRefusals) {
    const Scene plain = loadScene(sceneXml(integratorXml("")));
    EXPECT_EQ(plain.settings.maxDepth, 2);
    EXPECT_EQ(plain.settings.directEmitterSamples, 1);
    EXPECT_EQ(plain.settings.directBsdfSamples, 1);
    EXPECT_TRUE(plain.warnings.empty());
    const Scene shading = loadScene(sceneXml(integratorXml("<integer name=\"shading_samples\" value=\"3\"/>")));
    EXPECT_EQ(shading.settings.directEmitterSamples, 3);
    EXPECT_EQ(shading.settings.directBsdfSamples, 3);
    const Scene counts = loadScene(sceneXml(integratorXml(
        "<integer name=\"emitter_samples\" value=\"4\"/><integer name=\"bsdf_samples\" value=\"0\"/>")));
    EXPECT_EQ(counts.settings.directEmitterSamples, 4);
    EXPECT_EQ(counts.settings.directBsdfSamples, 0);
    // Mitsuba 0.6's camelCase names, and its leniency with shadingSamples next to the others.
    const Scene legacy = loadMitsubaSceneFromString(
        "<scene version=\"0.6.0\"><integrator type=\"direct\"><integer name=\"shadingSamples\" "
        "value=\"2\"/><integer name=\"bsdfSamples\" value=\"5\"/></integrator></scene>",
        "legacy.xml");
    EXPECT_EQ(legacy.settings.directEmitterSamples, 2);
    EXPECT_EQ(legacy.settings.directBsdfSamples, 5);

    EXPECT_THAT(loadError(sceneXml(integratorXml("<integer name=\"shading_samples\" value=\"2\"/>"
                                                 "<integer name=\"bsdf_samples\" value=\"1\"/>"))),
                HasSubstr("cannot be given with emitter_samples or bsdf_samples"));
    EXPECT_THAT(loadError(sceneXml(integratorXml("<integer name=\"emitter_samples\" value=\"0\"/>"
                                                 "<integer name=\"bsdf_samples\" value=\"0\"/>"))),
                HasSubstr("needs at least one emitter or BSDF sample"));
    EXPECT_THAT(loadError(sceneXml(integratorXml("<integer name=\"bsdf_samples\" value=\"-1\"/>"))),
                HasSubstr("must be >= 0"));
    EXPECT_THAT(loadError(sceneXml(integratorXml("<integer name=\"emitter_samples\" value=\"65\"/>"))),
                HasSubstr("at most 64 emitter and 64 BSDF samples"));
}

// Whole-image means of `counts` and of the two-segment path (one sample of each) agree.
void expectSameImageAsTwoSegmentPaths(const std::string& counts, bool withPointLight) {
    SCOPED_TRACE(counts);
    const Scene reference = loadScene(sceneXml(integratorXml(""), withPointLight));
    const Scene direct = loadScene(sceneXml(integratorXml(counts), withPointLight));
    const MeanWithError a = imageMeanWithError(render(reference, 256, 3));
    const MeanWithError b = imageMeanWithError(render(direct, 64, 5));
    const double combined = std::hypot(a.standardError, b.standardError);
    EXPECT_NEAR(a.mean, b.mean, 4.0 * combined) << "path " << a.mean << " +- " << a.standardError
                                                << ", direct " << b.mean << " +- " << b.standardError;
    EXPECT_LT(combined, 0.01 * a.mean);  // tight enough to see a lost light or a doubled one
}

TEST(DirectIntegrator, EverySampleCountRendersTheImageOfTwoSegmentPaths) {
    expectSameImageAsTwoSegmentPaths("<integer name=\"emitter_samples\" value=\"4\"/>"
                                     "<integer name=\"bsdf_samples\" value=\"1\"/>", true);
    expectSameImageAsTwoSegmentPaths("<integer name=\"emitter_samples\" value=\"2\"/>"
                                     "<integer name=\"bsdf_samples\" value=\"5\"/>", true);
    expectSameImageAsTwoSegmentPaths("<integer name=\"emitter_samples\" value=\"3\"/>"
                                     "<integer name=\"bsdf_samples\" value=\"0\"/>", true);
    // BSDF samples alone: no point light (they cannot find it, in Mitsuba neither).
    expectSameImageAsTwoSegmentPaths("<integer name=\"emitter_samples\" value=\"0\"/>"
                                     "<integer name=\"bsdf_samples\" value=\"3\"/>", false);
}

TEST(DirectIntegrator, MoreSamplesOfBothTechniquesLowerTheVarianceAsTheirCountSays) {
    const Scene single = loadScene(sceneXml(integratorXml("")));
    const Scene four = loadScene(sceneXml(integratorXml("<integer name=\"shading_samples\" value=\"4\"/>")));
    const RenderResult a = render(single, 64, 7);
    const RenderResult b = render(four, 64, 7);
    // Four of each per pixel sample: a quarter of the shading noise; the pixel footprint's
    // share (one camera ray either way) keeps the ratio above that.
    const double ratio = meanVariance(b) / meanVariance(a);
    EXPECT_GT(ratio, 0.2);
    EXPECT_LT(ratio, 0.45);
    // Four light and four BSDF rays per camera ray that hits where one of each was (camera
    // rays that see the sky trace nothing more).
    const double raysPerPath = double(a.stats.rays) / double(a.stats.paths);
    const double fourRaysPerPath = double(b.stats.rays) / double(b.stats.paths);
    EXPECT_GT(fourRaysPerPath, 2.0 * raysPerPath) << raysPerPath << " vs " << fourRaysPerPath;
}

TEST(DirectIntegrator, GuidingAndOtherStrategiesRefuseCountsOtherThanOneOfEach) {
    const Scene scene = loadScene(sceneXml(integratorXml("<integer name=\"emitter_samples\" value=\"2\"/>")));
    RenderOptions options;
    options.samplesPerPixel = 1;
    options.backend = RenderBackendKind::Cpu;
    options.guiding.enabled = true;
    try {
        renderScene(scene, options);
        ADD_FAILURE() << "guiding rendered a direct integrator with 2 emitter samples";
    } catch (const std::runtime_error& error) {
        EXPECT_THAT(error.what(), HasSubstr("'direct' integrator with emitter_samples 2 and "
                                            "bsdf_samples 1 renders none past the first hit"));
    }
    options.guiding.enabled = false;
    options.lightingStrategy = LightingStrategy::BsdfSamplingOnly;
    EXPECT_THROW(renderScene(scene, options), std::runtime_error);
    // One of each is a path: guiding takes it.
    const Scene single = loadScene(sceneXml(integratorXml("")));
    options.lightingStrategy = LightingStrategy::NeeMis;
    options.guiding.enabled = true;
    options.guiding.trainingSamplesPerPixel = 2;
    EXPECT_NO_THROW(renderScene(single, options));
}

// The device runs the same estimator with the same sample dimensions: the CPU image's mean.
TEST(DirectIntegratorVulkan, RendersTheCpuImage) {
    PG_SKIP_WITHOUT_VULKAN();
    const Scene scene = loadScene(sceneXml(integratorXml(
        "<integer name=\"emitter_samples\" value=\"3\"/><integer name=\"bsdf_samples\" value=\"2\"/>")));
    RenderOptions options;
    options.computeVariance = true;
    options.backend = RenderBackendKind::Vulkan;
    const RenderResult gpu = renderWith(scene, 32, 2, 5, options);
    EXPECT_TRUE(gpu.stats.backendNotice.empty()) << gpu.stats.backendNotice;
    const MeanWithError a = imageMeanWithError(gpu);
    const MeanWithError b = imageMeanWithError(render(scene, 32, 5));
    std::printf("[direct] vulkan %.6f +- %.6f, cpu %.6f +- %.6f\n", a.mean, a.standardError, b.mean,
                b.standardError);
    EXPECT_NEAR(a.mean, b.mean, 4.0 * std::hypot(a.standardError, b.standardError) + 1e-6 * b.mean);
    EXPECT_GT(a.mean, 0.05);
    // More rays per path than one of each, as on the CPU path.
    EXPECT_GT(double(gpu.stats.rays) / double(gpu.stats.paths), 3.0);
}

}  // namespace
}  // namespace pg::test
