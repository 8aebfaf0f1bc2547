// Mitsuba's hide_emitters (RenderSettings::hideEmitters) on the CPU path: the camera ray itself
// finds no emission (an area light or the environment seen directly renders black), and
// everything else is the very same estimate (the same random numbers): a pixel whose camera ray
// hits a lit surface has the bits it has without the option. Read by the loader from Mitsuba 3's
// hide_emitters and Mitsuba 0.6's hideEmitters.
#include <gtest/gtest.h>

#include "render_test_scenes.h"
#include "scenes/mitsuba/mitsuba_loader.h"

namespace pg::test {
namespace {

// A diffuse floor under a sky and a light facing down, seen from low at an angle so that some
// pixels see the sky, some the light's emitting side, most the floor.
std::string sceneXml(const std::string& version, const std::string& integrator) {
    return "<scene version=\"" + version + "\">\n" + integrator +
           "<sensor type=\"perspective\"><float name=\"fov\" value=\"70\"/><transform name=\"to_world\">"
           "<lookat origin=\"0, -2.5, 0.5\" target=\"0, 0, 0.9\" up=\"0, 0, 1\"/></transform>\n"
           "<film type=\"hdrfilm\"><integer name=\"width\" value=\"24\"/><integer name=\"height\" "
           "value=\"16\"/><rfilter type=\"box\"/></film></sensor>\n"
           "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"2\"/></transform>"
           "<bsdf type=\"diffuse\"/></shape>\n"
           "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"0.4\"/>"
           "<rotate x=\"1\" angle=\"180\"/><translate z=\"1.2\"/></transform>"
           "<emitter type=\"area\"><rgb name=\"radiance\" value=\"6\"/></emitter></shape>\n"
           "<emitter type=\"constant\"><rgb name=\"radiance\" value=\"0.5\"/></emitter>\n"
           "</scene>\n";
}

TEST(HideEmitters, CameraRaysSeeNoEmissionAndEverythingElseIsUnchanged) {
    const Scene shown = loadMitsubaSceneFromString(
        sceneXml("3.0.0", "<integrator type=\"path\"/>\n"), "shown.xml");
    const Scene hidden = loadMitsubaSceneFromString(
        sceneXml("3.0.0", "<integrator type=\"path\"><boolean name=\"hide_emitters\" "
                          "value=\"true\"/></integrator>\n"),
        "hidden.xml");
    EXPECT_FALSE(shown.settings.hideEmitters);
    ASSERT_TRUE(hidden.settings.hideEmitters);
    EXPECT_TRUE(hidden.warnings.empty());
    RenderOptions options;
    options.computeNormal = true;  // 0 where the camera ray escaped
    const RenderResult a = renderWith(shown, 1, 2, 7, options);
    const RenderResult b = renderWith(hidden, 1, 2, 7, options);
    int escapedPixels = 0, lightPixels = 0, same = 0;
    for (size_t p = 0; p < a.color.rgb.size() / 3; ++p) {
        const bool escaped = a.normal[3 * p] == 0.0f && a.normal[3 * p + 1] == 0.0f &&
                             a.normal[3 * p + 2] == 0.0f;
        const bool onLight = a.color.rgb[3 * p] > 5.0f;  // the light seen directly (radiance 6)
        for (int c = 0; c < 3; ++c) {
            const float x = a.color.rgb[3 * p + size_t(c)], y = b.color.rgb[3 * p + size_t(c)];
            if (escaped || onLight) {
                ASSERT_EQ(y, 0.0f) << "pixel " << p;
            } else {
                ASSERT_EQ(x, y) << "pixel " << p;
            }
        }
        if (escaped) ++escapedPixels;
        else if (onLight) ++lightPixels;
        else ++same;
    }
    EXPECT_GT(escapedPixels, 10);
    EXPECT_GT(lightPixels, 3);
    EXPECT_GT(same, 50);
    // Mitsuba 0.6 spells it hideEmitters.
    const Scene legacy = loadMitsubaSceneFromString(
        sceneXml("0.6.0", "<integrator type=\"path\"><boolean name=\"hideEmitters\" "
                          "value=\"true\"/></integrator>\n"),
        "legacy.xml");
    EXPECT_TRUE(legacy.settings.hideEmitters);
}

}  // namespace
}  // namespace pg::test
