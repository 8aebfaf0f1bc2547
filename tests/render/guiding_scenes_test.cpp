// The scenes the project ships for guiding (scenes/guiding/, scenes/README.md): each opens
// without a warning, with the settings its header promises, and renders finite, non-black
// images unguided and guided on the CPU path.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "host/render_scene.h"
#include "scenes/mitsuba/mitsuba_loader.h"

namespace pg {
namespace {

class GuidingScene : public ::testing::TestWithParam<const char*> {};

double meanOf(const std::vector<float>& rgb) {
    double sum = 0.0;
    for (float value : rgb) sum += value;
    return rgb.empty() ? 0.0 : sum / double(rgb.size());
}

TEST_P(GuidingScene, OpensAndRendersUnguidedAndGuided) {
    const std::string path = std::string(PG_SOURCE_DIR) + "/scenes/guiding/" + GetParam();
    Scene scene = loadMitsubaScene(path);
    for (const std::string& warning : scene.warnings) ADD_FAILURE() << "warning: " << warning;
    EXPECT_EQ(scene.film.width, 256);
    EXPECT_EQ(scene.film.height, 256);
    EXPECT_EQ(scene.settings.samplesPerPixel, 64);
    EXPECT_GE(scene.settings.maxDepth, 10);
    EXPECT_EQ(scene.film.filter, FilterType::Box) << "box filter: compares per spp";
    scene.film.width = 32;
    scene.film.height = 32;

    RenderOptions options;
    options.backend = RenderBackendKind::Cpu;
    options.samplesPerPixel = 8;
    options.seed = 3;
    const RenderResult plain = renderScene(scene, options);
    EXPECT_EQ(plain.stats.nonFiniteSamples, 0u);
    const double plainMean = meanOf(plain.color.rgb);
    EXPECT_GT(plainMean, 0.0);
    for (float value : plain.color.rgb) ASSERT_TRUE(std::isfinite(value));

    options.guiding.enabled = true;
    options.guiding.trainingSamplesPerPixel = 8;
    options.guiding.field.splitSampleThreshold = 1000;
    const RenderResult guided = renderScene(scene, options);
    EXPECT_EQ(guided.stats.nonFiniteSamples, 0u);
    EXPECT_GT(guided.stats.guiding.regions, 1u);
    EXPECT_GT(guided.stats.guiding.guidedVertices, 0u);
    EXPECT_GT(meanOf(guided.color.rgb), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Shipped, GuidingScene,
                         ::testing::Values("box_light_facing_ceiling.xml", "ajar_door.xml",
                                           "glossy_small_lights.xml"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                             std::string name = info.param;
                             name = name.substr(0, name.find('.'));
                             for (char& c : name)
                                 if (c == '_') c = 'X';
                             return name;
                         });

}  // namespace
}  // namespace pg
