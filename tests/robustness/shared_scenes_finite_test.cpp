// Every real scene in ../shared/scenes renders, at a tiny resolution and a few samples per pixel,
// to an image without NaN, Inf or negative values, in every layer the renderer can produce
// (color, variance, albedo, normal), and the renderer reports no non-finite path sample
// (RenderStats::nonFiniteSamples counts samples whose radiance was NaN/Inf before they were
// zeroed; a count above zero means an integrator bug hidden by that safety net).
//
// CPU path with guiding off and on: guided renders train a field first (a few iterations, with a
// tree threshold low enough that regions split) and then render with it, once per guiding
// product (radiance, cosine, BSDF). The training samples the integrator produced must all be
// valid (the field refuses and counts NaN/Inf/negative ones: that count must be 0), and some
// vertices must actually have been guided, so the guided code path is what was checked.
// The Vulkan path does not exist yet; its renders belong in this file once it does.
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "host/render_scene.h"
#include "scenes/mitsuba/mitsuba_loader.h"
#include "scenes/scene.h"

namespace pg {
namespace {

struct LayerCheck {
    size_t nonFinite = 0;
    size_t negative = 0;
    size_t firstBadIndex = size_t(-1);
    float firstBadValue = 0.0f;
};

// Counts non-finite and (when `mayBeNegative` is false) negative values of a layer.
LayerCheck checkLayer(const std::vector<float>& values, bool mayBeNegative) {
    LayerCheck check;
    for (size_t i = 0; i < values.size(); ++i) {
        const float v = values[i];
        const bool bad = !std::isfinite(v) || (!mayBeNegative && v < 0.0f);
        if (!std::isfinite(v)) ++check.nonFinite;
        else if (!mayBeNegative && v < 0.0f) ++check.negative;
        if (bad && check.firstBadIndex == size_t(-1)) {
            check.firstBadIndex = i;
            check.firstBadValue = v;
        }
    }
    return check;
}

void expectCleanLayer(const std::vector<float>& values, size_t expectedSize, bool mayBeNegative,
                      const std::string& what) {
    ASSERT_EQ(values.size(), expectedSize) << what;
    const LayerCheck check = checkLayer(values, mayBeNegative);
    EXPECT_EQ(check.nonFinite, 0u) << what << ": first bad value " << check.firstBadValue
                                   << " at float index " << check.firstBadIndex;
    EXPECT_EQ(check.negative, 0u) << what << ": first bad value " << check.firstBadValue
                                  << " at float index " << check.firstBadIndex;
}

enum class Guiding { Off, Radiance, Cosine, Bsdf };

const char* guidingName(Guiding guiding) {
    switch (guiding) {
        case Guiding::Off:
            return "GuidingOff";
        case Guiding::Radiance:
            return "GuidedRadiance";
        case Guiding::Cosine:
            return "GuidedCosine";
        case Guiding::Bsdf:
            return "GuidedBsdf";
    }
    return "?";
}

class SharedSceneFinite
    : public ::testing::TestWithParam<std::tuple<const char*, Guiding>> {};

TEST_P(SharedSceneFinite, RendersWithoutNanInfOrNegativePixels) {
    const char* const sceneName = std::get<0>(GetParam());
    const Guiding guiding = std::get<1>(GetParam());
    const std::string path = std::string(PG_SHARED_DIR) + "/scenes/" + sceneName;
    Scene scene = loadMitsubaScene(path);
    ASSERT_NO_THROW(validateScene(scene)) << path;
    const int width = 32, height = 24;
    scene.film.width = width;
    scene.film.height = height;

    RenderOptions options;
    options.samplesPerPixel = 4;
    options.threads = 2;
    options.seed = 7;
    // Long paths are where NaNs hide (grazing angles, deep dielectric chains): keep the scene's
    // depth but cap unbounded paths so the test stays fast; Russian roulette stays on.
    if (scene.settings.maxDepth < 0 || scene.settings.maxDepth > 12) options.maxDepth = 12;
    options.computeVariance = true;
    options.computeAlbedo = true;
    options.computeNormal = true;
    if (guiding != Guiding::Off) {
        options.guiding.enabled = true;
        options.guiding.trainingSamplesPerPixel = 12;  // 3 iterations of 4 spp
        options.guiding.neeBurnInSamplesPerPixel = 4;  // NEE-aware weights from iteration 2 on
        options.guiding.field.splitSampleThreshold = 1000;
        options.guiding.product = guiding == Guiding::Radiance ? GuidingProduct::Radiance
                                  : guiding == Guiding::Cosine ? GuidingProduct::Cosine
                                                               : GuidingProduct::Bsdf;
    }
    const RenderResult result = renderScene(scene, options);

    const size_t floats = size_t(3) * width * height;
    ASSERT_EQ(result.color.width, width);
    ASSERT_EQ(result.color.height, height);
    expectCleanLayer(result.color.rgb, floats, false, path + " color");
    expectCleanLayer(result.variance, floats, false, path + " variance");
    expectCleanLayer(result.albedo, floats, false, path + " albedo");
    // Normals have signed components but must be finite.
    expectCleanLayer(result.normal, floats, true, path + " normal");
    EXPECT_EQ(result.stats.samplesPerPixel, options.samplesPerPixel) << path;
    EXPECT_EQ(result.stats.paths, uint64_t(width) * height * options.samplesPerPixel) << path;
    EXPECT_EQ(result.stats.nonFiniteSamples, 0u)
        << path << ": the integrator produced NaN/Inf radiance (zeroed by the renderer)";
    const GuidingStats& guided = result.stats.guiding;
    if (guiding != Guiding::Off) {
        EXPECT_EQ(guided.trainingPasses, 12) << path;
        EXPECT_EQ(guided.trainingIterations, 3) << path;
        EXPECT_GT(guided.trainingSamples, 0u) << path;
        EXPECT_EQ(guided.rejectedSamples, 0u)
            << path << ": the integrator produced invalid training samples";
        EXPECT_GT(guided.validRegions, 0u) << path;
        EXPECT_GT(guided.guidedVertices, 0u) << path << ": no vertex was guided";
    }

    // Not all black: a scene that renders nothing would pass the checks above trivially.
    double sum = 0.0;
    for (float v : result.color.rgb) sum += v;
    EXPECT_GT(sum, 0.0) << path << " rendered an all-black image";
    std::printf("%-36s %-14s mean %.4g, %llu paths, %llu non-finite samples, %llu training "
                "samples, %zu regions, %llu guided vertices, %.2f s\n",
                sceneName, guidingName(guiding), sum / double(floats),
                (unsigned long long)result.stats.paths,
                (unsigned long long)result.stats.nonFiniteSamples,
                (unsigned long long)guided.trainingSamples, guided.regions,
                (unsigned long long)guided.guidedVertices, result.stats.wallSeconds);
}

INSTANTIATE_TEST_SUITE_P(
    AllSharedScenes, SharedSceneFinite,
    ::testing::Combine(::testing::Values("cornell-box/scene.xml",
                                         "cornell-box/cornell-box-empty.xml",
                                         "veach-mis/scene.xml", "torus/scene.xml",
                                         "matpreview/matpreview.xml", "cbox-mitsuba3/cbox.xml",
                                         "cbox-mitsuba3/cbox-rgb.xml",
                                         "cbox-mitsuba3/cbox-spectral.xml"),
                       ::testing::Values(Guiding::Off, Guiding::Radiance, Guiding::Cosine,
                                         Guiding::Bsdf)),
    [](const ::testing::TestParamInfo<std::tuple<const char*, Guiding>>& info) {
        std::string name = std::get<0>(info.param);
        for (char& c : name)
            if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
        return name + "_" + guidingName(std::get<1>(info.param));
    });

}  // namespace
}  // namespace pg
