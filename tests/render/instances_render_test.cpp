// Instanced Mitsuba scenes (shapegroup + instance, flattened by the loader) render bit for bit
// like the same scene written out with the shapes placed directly (CPU path).
#include <string>

#include <gtest/gtest.h>

#include "render_test_scenes.h"
#include "scenes/mitsuba/mitsuba_loader.h"

namespace pg::test {
namespace {

// Three placements: a rotation with a uniform scale, a non-uniform scale, a rotation about a
// tilted axis (none mirrors: a mirroring instance keeps its geometric normal, which a shape
// written with that to_world does not).
const char* const kPlacements[] = {
    "<rotate z=\"1\" angle=\"30\"/><scale value=\"0.7\"/><translate x=\"-1.2\" y=\"0.3\"/>",
    "<scale x=\"0.5\" y=\"1.3\" z=\"0.8\"/><translate x=\"1.1\" y=\"-0.2\" z=\"0.1\"/>",
    "<rotate x=\"0.3\" y=\"1\" z=\"0.2\" angle=\"-50\"/><translate y=\"1.2\" z=\"0.4\"/>",
};

// The group's shapes (no to_world of their own: the sphere is placed by center and radius,
// which Mitsuba applies before to_world) with `toWorld` inserted.
std::string groupShapes(const std::string& toWorld) {
    return "<shape type=\"cube\"><ref id=\"plastic\"/>" + toWorld + "</shape>\n"
           "<shape type=\"sphere\"><point name=\"center\" x=\"0.2\" y=\"0\" z=\"1.4\"/>"
           "<float name=\"radius\" value=\"0.45\"/><ref id=\"metal\"/>" + toWorld + "</shape>\n"
           "<shape type=\"cylinder\"><float name=\"radius\" value=\"0.2\"/><ref id=\"glass\"/>" +
           toWorld + "</shape>\n";
}

std::string sceneXml(bool instanced) {
    std::string xml =
        "<scene version=\"3.0.0\">\n"
        "<integrator type=\"path\"><integer name=\"max_depth\" value=\"6\"/></integrator>\n"
        "<sensor type=\"perspective\"><float name=\"fov\" value=\"45\"/>\n"
        "  <transform name=\"to_world\"><lookat origin=\"0, -6, 4\" target=\"0, 0, 0.5\" "
        "up=\"0, 0, 1\"/></transform>\n"
        "  <film type=\"hdrfilm\"><integer name=\"width\" value=\"40\"/>"
        "<integer name=\"height\" value=\"30\"/></film></sensor>\n"
        "<bsdf type=\"plastic\" id=\"plastic\"><rgb name=\"diffuse_reflectance\" "
        "value=\"0.7, 0.3, 0.2\"/></bsdf>\n"
        "<bsdf type=\"roughconductor\" id=\"metal\"><float name=\"alpha\" value=\"0.2\"/></bsdf>\n"
        "<bsdf type=\"dielectric\" id=\"glass\"/>\n"
        "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"5\"/></transform>"
        "<bsdf type=\"diffuse\"/></shape>\n"
        "<emitter type=\"point\"><point name=\"position\" x=\"1\" y=\"-2\" z=\"5\"/>"
        "<rgb name=\"intensity\" value=\"30\"/></emitter>\n"
        "<emitter type=\"constant\"><rgb name=\"radiance\" value=\"0.3\"/></emitter>\n";
    if (instanced) {
        xml += "<shape type=\"shapegroup\" id=\"group\">\n" + groupShapes("") + "</shape>\n";
        for (const char* placement : kPlacements)
            xml += "<shape type=\"instance\"><ref id=\"group\"/><transform name=\"to_world\">" +
                   std::string(placement) + "</transform></shape>\n";
    } else {
        for (const char* placement : kPlacements)
            xml += groupShapes("<transform name=\"to_world\">" + std::string(placement) +
                               "</transform>");
    }
    return xml + "</scene>\n";
}

TEST(InstancesRender, InstancedSceneRendersLikeTheShapesWrittenOut) {
    const Scene instanced = loadMitsubaSceneFromString(sceneXml(true), "instanced.xml");
    const Scene direct = loadMitsubaSceneFromString(sceneXml(false), "direct.xml");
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
