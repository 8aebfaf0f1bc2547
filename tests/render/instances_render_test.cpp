// Instanced Mitsuba scenes (shapegroup + instance, flattened by the loader) render bit for bit
// like the same scene written out with the shapes placed directly (CPU path).
#include <string>

#include <gtest/gtest.h>

#include "instancing_test_scene.h"
#include "render_test_scenes.h"
#include "scenes/mitsuba/mitsuba_loader.h"

namespace pg::test {
namespace {

TEST(InstancesRender, InstancedSceneRendersLikeTheShapesWrittenOut) {
    const Scene instanced = loadMitsubaSceneFromString(instancingTestSceneXml(true, 40, 30), "instanced.xml");
    const Scene direct = loadMitsubaSceneFromString(instancingTestSceneXml(false, 40, 30), "direct.xml");
    ASSERT_EQ(instanced.meshes.size(), 10u);
    ASSERT_EQ(direct.meshes.size(), 10u);
    ASSERT_EQ(instanced.materials.size(), direct.materials.size());
    RenderOptions options;
    options.computeVariance = true;
    const RenderResult a = renderWith(instanced, 8, 2, 5, options);
    const RenderResult b = renderWith(direct, 8, 2, 5, options);
    EXPECT_GT(imageMean(a.color.rgb), 0.01);
    EXPECT_TRUE(allFinite(a.color.rgb));
    EXPECT_EQ(a.color.rgb, b.color.rgb);
    EXPECT_EQ(a.variance, b.variance);
    EXPECT_EQ(a.stats.rays, b.stats.rays);
}

}  // namespace
}  // namespace pg::test
