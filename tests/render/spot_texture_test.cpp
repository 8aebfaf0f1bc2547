// Mitsuba's spot `texture`: projected along the beam, multiplying the intensity, looked up at
// uv = 0.5 + 0.5 (x, y) / (z tan(cutoff)) in the light's frame (spot.cpp of Mitsuba 0.6 and 3),
// read from a Mitsuba scene with a lookat: the image's corners land where Mitsuba puts them, a
// constant texture scales the light, and the falloff still cuts it off.
#include <cmath>

#include <gtest/gtest.h>

#include "host/lights/light_set.h"
#include "scenes/mitsuba/mitsuba_loader.h"
#include "shaders/shared/light_math_shared.h"

namespace pg {
namespace {

TEST(SpotTexture, UvsSpanTheCutoffCone) {
    const float cutoff = 0.5f;
    const glm::vec2 axis = pg_shared::pgSpotTextureUv(glm::vec3(0, 0, 1), std::tan(cutoff));
    EXPECT_FLOAT_EQ(axis.x, 0.5f);
    EXPECT_FLOAT_EQ(axis.y, 0.5f);
    const glm::vec2 edge = pg_shared::pgSpotTextureUv(
        glm::vec3(std::sin(cutoff), 0.0f, std::cos(cutoff)) * 3.0f, std::tan(cutoff));  // any length
    EXPECT_NEAR(edge.x, 1.0f, 1e-6f);
    EXPECT_NEAR(edge.y, 0.5f, 1e-6f);
    const glm::vec2 below = pg_shared::pgSpotTextureUv(glm::vec3(0.0f, -std::sin(cutoff), std::cos(cutoff)),
                                                      std::tan(cutoff));
    EXPECT_NEAR(below.y, 0.0f, 1e-6f);
}

// A spot 3 above the origin looking down (lookat up +y: the light's +x is world -x, its +y world
// +y) with a 2 x 2 texture (rows top to bottom: red, green / blue, white). A floor point at world
// (+x, +y) is at the light's (-x, +y): u < 0.5, v > 0.5, the bottom-left texel, blue.
TEST(SpotTexture, CornersLandWhereMitsubaPutsThem) {
    const std::string xml = R"(<scene version="3.0.0">
  <emitter type="spot">
    <transform name="to_world"><lookat origin="0, 0, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
    <rgb name="intensity" value="9"/>
    <float name="cutoff_angle" value="40"/><float name="beam_width" value="39"/>
    <texture type="checkerboard" name="texture"/>
  </emitter>
</scene>)";
    Scene scene = loadMitsubaSceneFromString(xml, "spot.xml");
    ASSERT_EQ(scene.emitters.size(), 1u);
    ASSERT_NE(scene.emitters[0].texture, kNone);
    // Replace the checkerboard by the corner bitmap (nearest texels).
    Image corners;
    corners.width = corners.height = 2;
    corners.rgb = {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
    scene.images.push_back(corners);
    Texture& texture = scene.textures[size_t(scene.emitters[0].texture)];
    texture.type = TextureType::Bitmap;
    texture.image = 0;
    texture.filter = TextureFilter::Nearest;
    texture.uvTransform = glm::mat3(1.0f);
    const LightSet lights(scene, glm::vec3(0.0f), 3.0f);
    auto lightAt = [&](float x, float y) {
        LightSample sample;
        EXPECT_TRUE(lights.sample(glm::vec3(x, y, 0.0f), 0.5f, 0.5f, glm::vec2(0.5f), &sample));
        const float distanceSquared = x * x + y * y + 9.0f;
        return sample.value * distanceSquared / 9.0f;  // the texture's colour
    };
    const Rgb plusPlus = lightAt(1.0f, 1.0f), minusPlus = lightAt(-1.0f, 1.0f);
    const Rgb plusMinus = lightAt(1.0f, -1.0f), minusMinus = lightAt(-1.0f, -1.0f);
    EXPECT_NEAR(glm::length(plusPlus - Rgb(0, 0, 1)), 0.0f, 1e-4f);    // bottom left
    EXPECT_NEAR(glm::length(minusPlus - Rgb(1, 1, 1)), 0.0f, 1e-4f);   // bottom right
    EXPECT_NEAR(glm::length(plusMinus - Rgb(1, 0, 0)), 0.0f, 1e-4f);   // top left
    EXPECT_NEAR(glm::length(minusMinus - Rgb(0, 1, 0)), 0.0f, 1e-4f);  // top right
    // Outside the cutoff: nothing, whatever the texture.
    LightSample outside;
    EXPECT_TRUE(!lights.sample(glm::vec3(5.0f, 0.0f, 0.0f), 0.5f, 0.5f, glm::vec2(0.5f), &outside) ||
                outside.value == Rgb(0.0f));
}

TEST(SpotTexture, ConstantTextureScalesTheLight) {
    auto valueAt = [](const std::string& texture) {
        const Scene scene = loadMitsubaSceneFromString(
            "<scene version=\"3.0.0\"><emitter type=\"spot\"><transform name=\"to_world\">"
            "<lookat origin=\"0, 0, 3\" target=\"0, 0, 0\" up=\"0, 1, 0\"/></transform>" +
                texture + "</emitter></scene>",
            "spot.xml");
        const LightSet lights(scene, glm::vec3(0.0f), 3.0f);
        LightSample sample;
        EXPECT_TRUE(lights.sample(glm::vec3(0.3f, 0.2f, 0.0f), 0.5f, 0.5f, glm::vec2(0.5f), &sample));
        return sample.value;
    };
    const Rgb plain = valueAt(""), scaled = valueAt("<rgb name=\"texture\" value=\"0.4, 0.5, 2\"/>");
    ASSERT_GT(plain.x, 0.0f);
    EXPECT_FLOAT_EQ(scaled.x, 0.4f * plain.x);
    EXPECT_FLOAT_EQ(scaled.y, 0.5f * plain.y);
    EXPECT_FLOAT_EQ(scaled.z, 2.0f * plain.z);
}

}  // namespace
}  // namespace pg
