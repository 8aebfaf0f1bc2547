// Mitsuba 3's projector emitter (EmitterType::Projector) on the CPU path, read from Mitsuba 3
// XML: a projector at height h above a white diffuse plane, looking straight down, lights the
// plane within its frustum with irradiance pi * scale * E / h^2 (Mitsuba's projector.cpp scales
// the texture so that a constant one projects to a constant irradiance on a plane), so the
// plane's radiance is scale * E / h^2 there and 0 outside; a 2 x 2 bitmap lands upright (its
// top-left texel where a camera at the projector sees its top-left), its aspect ratio setting
// the frustum's, and the loader's errors name the parameter.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include "render_test_scenes.h"
#include "scenes/io/image_io.h"
#include "scenes/mitsuba/mitsuba_loader.h"
#include "scenes/scene_error.h"

namespace pg::test {
namespace {

// An orthographic camera looking down at a white diffuse square of half size 3 at z = 0, its
// film 32 x 32 pixels over [-2, 2]^2 (world x to the right, world y up), max depth 2 (direct
// light only), and the given emitter.
std::string planeScene(const std::string& emitter) {
    return "<scene version=\"3.0.0\">\n"
           "<integrator type=\"path\"><integer name=\"max_depth\" value=\"2\"/></integrator>\n"
           "<sensor type=\"orthographic\"><transform name=\"to_world\"><scale x=\"2\" y=\"2\"/>"
           "<lookat origin=\"0, 0, 5\" target=\"0, 0, 0\" up=\"0, 1, 0\"/></transform>\n"
           "<film type=\"hdrfilm\"><integer name=\"width\" value=\"32\"/><integer name=\"height\" "
           "value=\"32\"/><rfilter type=\"box\"/></film></sensor>\n"
           "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"3\"/></transform>"
           "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"1\"/></bsdf></shape>\n" +
           emitter + "\n</scene>\n";
}

// World position (x, y) of the centre of pixel (px, py) of that film.
glm::vec2 pixelCentre(int px, int py) {
    return glm::vec2(-2.0f + 4.0f * (float(px) + 0.5f) / 32.0f, 2.0f - 4.0f * (float(py) + 0.5f) / 32.0f);
}

RenderResult render(const std::string& xml) {
    const Scene scene = loadMitsubaSceneFromString(xml, "projector.xml");
    return renderWith(scene, 4, 2, 3);
}

Rgb pixel(const RenderResult& result, int px, int py) {
    const size_t i = 3 * (size_t(py) * 32 + size_t(px));
    return Rgb(result.color.rgb[i], result.color.rgb[i + 1], result.color.rgb[i + 2]);
}

std::string projectorAt(float height, const std::string& irradiance, const std::string& extra) {
    return "<emitter type=\"projector\">" + irradiance +
           "<float name=\"scale\" value=\"2\"/>" + extra +
           "<transform name=\"to_world\"><lookat origin=\"0, 0, " + std::to_string(height) +
           "\" target=\"0, 0, 0\" up=\"0, 1, 0\"/></transform></emitter>";
}

TEST(Projector, ConstantIrradianceLightsItsFrustumEvenly) {
    const Rgb irradiance(0.2f, 0.5f, 0.8f);
    for (const float height : {1.0f, 1.5f}) {
        // fov 90 along x of a 1 x 1 texture: the frustum's footprint is |x|, |y| < height.
        const RenderResult result = render(planeScene(projectorAt(
            height, "<rgb name=\"irradiance\" value=\"0.2, 0.5, 0.8\"/>",
            "<float name=\"fov\" value=\"90\"/>")));
        int inside = 0, outside = 0;
        for (int py = 0; py < 32; ++py) {
            for (int px = 0; px < 32; ++px) {
                const glm::vec2 p = pixelCentre(px, py);
                const float margin = 4.0f / 32.0f;  // pixels the frustum's edge crosses
                const float edge = std::max(std::abs(p.x), std::abs(p.y));
                const Rgb value = pixel(result, px, py);
                if (edge < height - margin) {
                    const Rgb expected = 2.0f * irradiance / (height * height);
                    for (int c = 0; c < 3; ++c)
                        ASSERT_NEAR(value[c], expected[c], 2e-5f * expected[c]) << px << ", " << py;
                    ++inside;
                } else if (edge > height + margin) {
                    ASSERT_EQ(value, Rgb(0.0f)) << px << ", " << py;
                    ++outside;
                }
            }
        }
        EXPECT_GT(inside, 100);
        EXPECT_GT(outside, 100);
    }
}

TEST(Projector, BitmapLandsUprightAndSetsTheAspect) {
    const std::filesystem::path folder =
        std::filesystem::temp_directory_path() / ("pg_projector_" + std::to_string(::getpid()));
    std::filesystem::create_directories(folder);
    // 2 x 1 texels: red on the left, green on the right; a 2:1 image makes the frustum twice as
    // wide as high (fov 90 along x: |x| < h, |y| < h / 2).
    Image image;
    image.width = 2;
    image.height = 1;
    image.rgb = {1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f};
    const std::string file = (folder / "two_texels.exr").string();
    writeExr(file, image);
    const RenderResult result = render(planeScene(projectorAt(
        1.0f,
        "<texture type=\"bitmap\" name=\"irradiance\"><string name=\"filename\" value=\"" + file +
            "\"/><string name=\"filter_type\" value=\"nearest\"/></texture>",
        "<float name=\"fov\" value=\"90\"/>")));
    std::filesystem::remove_all(folder);
    // Pixel centres at world (-0.5, 0.2) and (0.5, 0.2): the left and the right texel; at
    // (0, 0.8) outside the frustum's height.
    auto at = [&](float x, float y) {
        return pixel(result, int((x + 2.0f) / 4.0f * 32.0f), int((2.0f - y) / 4.0f * 32.0f));
    };
    EXPECT_NEAR(at(-0.5f, 0.2f).x, 2.0f, 1e-4f);
    EXPECT_EQ(at(-0.5f, 0.2f).y, 0.0f);
    EXPECT_NEAR(at(0.5f, 0.2f).y, 2.0f, 1e-4f);
    EXPECT_EQ(at(0.5f, 0.2f).x, 0.0f);
    EXPECT_EQ(at(0.0f, 0.8f), Rgb(0.0f));
    EXPECT_EQ(at(-1.4f, 0.0f), Rgb(0.0f));
}

TEST(Projector, LoaderReadsItsParametersAndNamesErrors) {
    const Scene scene = loadMitsubaSceneFromString(
        planeScene(projectorAt(2.0f, "<rgb name=\"irradiance\" value=\"1\"/>",
                               "<float name=\"fov\" value=\"60\"/>")),
        "projector.xml");
    ASSERT_EQ(scene.emitters.size(), 1u);
    const Emitter& projector = scene.emitters[0];
    EXPECT_EQ(projector.type, EmitterType::Projector);
    EXPECT_EQ(projector.radiance, Rgb(2.0f));
    EXPECT_NEAR(projector.projectorCot, 1.0f / std::tan(0.5f * 60.0f * 3.14159265f / 180.0f), 1e-5f);
    EXPECT_EQ(projector.projectorAspect, 1.0f);
    EXPECT_NEAR(projector.position.z, 2.0f, 1e-6f);
    auto error = [](const std::string& emitter) {
        try {
            loadMitsubaSceneFromString(planeScene(emitter), "projector.xml");
        } catch (const SceneError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_THAT(error("<emitter type=\"projector\"/>"), ::testing::HasSubstr("missing parameter 'irradiance'"));
    EXPECT_THAT(error("<emitter type=\"projector\"><rgb name=\"irradiance\" value=\"1\"/>"
                      "<float name=\"scale\" value=\"-1\"/></emitter>"),
                ::testing::HasSubstr("parameter 'scale': must be finite and >= 0"));
    EXPECT_THAT(error("<emitter type=\"projector\"><rgb name=\"irradiance\" value=\"1\"/>"
                      "<float name=\"fov\" value=\"190\"/></emitter>"),
                ::testing::HasSubstr("must be in (0, 180) degrees"));
}

}  // namespace
}  // namespace pg::test
