// Instanced Mitsuba scenes (shapegroup + instance) on the CPU path, where Embree instances the
// group: they render like the same scene flattened (flattenInstances, what the Vulkan path
// renders) and like the shapes written out at the instances' transforms, up to the rare path
// that a float difference sends another way (Embree intersects the group's own triangles with
// the ray taken into group space); a mirroring instance too.
#include <gtest/gtest.h>

#include <string>

#include "host/cpu/embree_scene.h"
#include "host/surface_interaction.h"
#include "instancing_test_scene.h"
#include "render_test_scenes.h"
#include "same_sample_image.h"
#include "scenes/instances.h"
#include "scenes/mitsuba/mitsuba_loader.h"

namespace pg::test {
namespace {

TEST(InstancesRender, InstancedSceneRendersLikeTheShapesWrittenOut) {
    const Scene instanced = loadMitsubaSceneFromString(instancingTestSceneXml(true, 40, 30), "instanced.xml");
    const Scene direct = loadMitsubaSceneFromString(instancingTestSceneXml(false, 40, 30), "direct.xml");
    ASSERT_EQ(instanced.meshes.size(), 4u);  // the floor and the group's three shapes, once
    ASSERT_EQ(instanced.instances.size(), 3u);
    ASSERT_EQ(direct.meshes.size(), 10u);
    ASSERT_EQ(instanced.materials.size(), direct.materials.size());
    RenderOptions options;
    options.computeVariance = true;
    const RenderResult a = renderWith(instanced, 8, 2, 5, options);
    EXPECT_GT(imageMean(a.color.rgb), 0.01);
    EXPECT_TRUE(allFinite(a.color.rgb));
    expectSameSampleImage(a, renderWith(direct, 8, 2, 5, options), "written out");
    expectSameSampleImage(a, renderWith(flattenInstances(instanced), 8, 2, 5, options),
                          "flattened");
}

// A mirroring instance keeps its shapes' outsides outside: the glass cylinder refracts and the
// cube's plastic reflects as in the flattened scene, whose copies have their winding swapped.
TEST(InstancesRender, AMirroringInstanceRendersLikeItsFlattenedCopy) {
    const Scene mirrored =
        loadMitsubaSceneFromString(instancingTestSceneXml(true, 40, 30, true), "mirrored.xml");
    ASSERT_EQ(mirrored.instances.size(), 4u);
    ASSERT_TRUE(mirrored.instances[3].mirrors);
    const RenderResult a = renderWith(mirrored, 8, 2, 6);
    const RenderResult flat = renderWith(flattenInstances(mirrored), 8, 2, 6);
    expectSameSampleImage(a, flat, "mirrored");
    EXPECT_NEAR(double(a.stats.rays), double(flat.stats.rays), 0.01 * double(flat.stats.rays));
}

// The CPU path shades an instanced hit on the world triangle that flattenInstances writes for
// the device: position, normals and uv bit for bit (barycentrics b1, b2 exchanged on a mirroring
// instance's swapped winding), the error bound at least the flattened triangle's.
TEST(InstancesRender, InstancedHitsAreTheFlattenedTrianglesBitForBit) {
    const Scene scene = loadMitsubaSceneFromString(instancingTestSceneXml(true, 8, 6, true), "m.xml");
    const Scene flat = flattenInstances(scene);
    size_t copy = scene.meshes.size();  // flattenInstances appends the copies in instance order
    int checked = 0;
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        for (const int32_t mesh : scene.instanceGroups[size_t(scene.instances[i].group)].meshes) {
            const bool mirrors = scene.instances[i].mirrors;
            const size_t triangles = scene.meshes[size_t(mesh)].triangles.size();
            for (size_t t = 0; t < triangles; t += 1 + triangles / 7) {
                const float b1 = 0.2f, b2 = 0.35f;
                const SurfaceInteraction a =
                    surfaceAtBarycentrics(scene, uint32_t(mesh), uint32_t(t), b1, b2, int32_t(i));
                const SurfaceInteraction b = surfaceAtBarycentrics(
                    flat, uint32_t(copy), uint32_t(t), mirrors ? b2 : b1, mirrors ? b1 : b2);
                ASSERT_EQ(a.position.point, b.position.point) << i << " " << mesh << " " << t;
                EXPECT_EQ(a.geometricNormal, b.geometricNormal);
                EXPECT_EQ(a.shadingNormal, b.shadingNormal);
                EXPECT_EQ(a.uv, b.uv);
                EXPECT_TRUE(glm::all(glm::greaterThanEqual(a.position.error, b.position.error)));
                ++checked;
            }
            ++copy;
        }
    }
    EXPECT_GT(checked, 50);
    EXPECT_EQ(copy, flat.meshes.size());
}

// Embree holds one copy of the group however many instances place it: its memory for 40
// instances is far below the flattened scene's, which grows with them.
TEST(InstancesRender, EmbreeHoldsTheGroupOnce) {
    std::string xml =
        "<scene version=\"3.0.0\"><shape type=\"shapegroup\" id=\"g\">"
        "<shape type=\"sphere\"/></shape>\n";
    for (int i = 0; i < 40; ++i)
        xml +=
            "<shape type=\"instance\"><ref id=\"g\"/><transform name=\"to_world\"><translate x=\"" +
            std::to_string(3 * i) + "\"/></transform></shape>\n";
    const Scene scene = loadMitsubaSceneFromString(xml + "</scene>", "many.xml");
    const EmbreeScene instanced(scene);
    const EmbreeScene flattened(flattenInstances(scene));
    EXPECT_GT(instanced.embreeBytes(), 0u);
    EXPECT_LT(10 * instanced.embreeBytes(), flattened.embreeBytes());
    // The bounds are the instances' (the scene's and the flattened scene's, bit for bit).
    EXPECT_EQ(instanced.bounds().lower, flattened.bounds().lower);
    EXPECT_EQ(instanced.bounds().upper, flattened.bounds().upper);
    EXPECT_NEAR(instanced.bounds().upper.x, 3.0f * 39 + 1.0f, 1e-3f);
    // A ray along the row hits the first sphere; one from above hits the 21st's top.
    const RayHit along = instanced.intersect(glm::vec3(-10, 0, 0), glm::vec3(1, 0, 0), 0.0f, 1e30f);
    ASSERT_TRUE(along.hit);
    EXPECT_EQ(along.instanceIndex, 0);
    EXPECT_NEAR(along.t, 9.0f, 2e-2f);  // the tessellated sphere lies just inside radius 1
    const RayHit above =
        instanced.intersect(glm::vec3(3 * 20, 0, 10), glm::vec3(0, 0, -1), 0.0f, 1e30f);
    ASSERT_TRUE(above.hit);
    EXPECT_EQ(above.instanceIndex, 20);
    EXPECT_EQ(above.meshIndex, 0u);
    EXPECT_NEAR(above.t, 9.0f, 2e-2f);
}

}  // namespace
}  // namespace pg::test
