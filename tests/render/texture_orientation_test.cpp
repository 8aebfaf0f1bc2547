// Where textures land, as in Mitsuba 0.6 and 3: a bitmap's v = 0 is its top row (OBJ files are
// flipped when read), the built-in shapes carry Mitsuba's uv layouts (every cube face as its
// cube.cpp tables give it), and a rectangle seen from its front shows the image upside down,
// which is what Mitsuba renders.
#include <gtest/gtest.h>

#include "render_test_scenes.h"
#include "scenes/builtin_shapes.h"

namespace pg::test {
namespace {

// A 2 x 2 image, rows top to bottom: red, green / blue, white.
Image cornerImage() {
    Image image;
    image.width = 2;
    image.height = 2;
    image.rgb = {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
    image.path = "corners";
    return image;
}

TextureId addCornerTexture(Scene& scene) {
    scene.images.push_back(cornerImage());
    Texture texture;
    texture.type = TextureType::Bitmap;
    texture.image = int32_t(scene.images.size() - 1);
    texture.filter = TextureFilter::Nearest;
    return scene.addTexture(texture);
}

TEST(TextureOrientation, BitmapRowZeroIsVZero) {
    Scene scene;
    const TextureId corners = addCornerTexture(scene);
    EXPECT_EQ(evalTexture(scene, corners, {0.25f, 0.25f}), Rgb(1, 0, 0));  // top left
    EXPECT_EQ(evalTexture(scene, corners, {0.75f, 0.25f}), Rgb(0, 1, 0));  // top right
    EXPECT_EQ(evalTexture(scene, corners, {0.25f, 0.75f}), Rgb(0, 0, 1));  // bottom left
    EXPECT_EQ(evalTexture(scene, corners, {0.75f, 0.75f}), Rgb(1, 1, 1));
}

// The albedo layer of an orthographic camera looking down -z (up +y, so the film's left is -x)
// at a textured rectangle: its corners (-1, -1) at uv (0, 0), (1, 1) at (1, 1) put the image's
// top row along y = -1, at the bottom of the picture.
TEST(TextureOrientation, RectangleShowsTheImageAsMitsubaDoes) {
    Scene scene;
    Material material;
    material.type = MaterialType::Diffuse;
    material.reflectance = addCornerTexture(scene);
    Mesh rectangle = makeRectangleMesh();
    rectangle.material = scene.addMaterial(material);
    scene.addMesh(rectangle);
    addSky(scene, Rgb(1.0f));
    scene.camera = orthographicCameraLookingDown(2.0f);
    useBoxFilter(scene, 4);
    RenderOptions options;
    options.computeAlbedo = true;
    const RenderResult result = renderWith(scene, 1, 1, 1, options);
    ASSERT_EQ(result.albedo.size(), 4u * 4u * 3u);
    auto pixel = [&](int x, int y) {
        const float* p = &result.albedo[size_t(3 * (y * 4 + x))];
        return Rgb(p[0], p[1], p[2]);
    };
    EXPECT_EQ(pixel(0, 0), Rgb(0, 0, 1));  // picture's top left: image's bottom left
    EXPECT_EQ(pixel(3, 0), Rgb(1, 1, 1));
    EXPECT_EQ(pixel(0, 3), Rgb(1, 0, 0));  // picture's bottom left: image's top left
    EXPECT_EQ(pixel(3, 3), Rgb(0, 1, 0));
}

// Mitsuba's cube.cpp: each face's four corners (object space) and their uvs.
TEST(TextureOrientation, CubeFacesCarryMitsubasUvs) {
    struct Corner {
        glm::vec3 position, normal;
        glm::vec2 uv;
    };
    const Corner table[] = {
        {{1, -1, -1}, {0, -1, 0}, {0, 1}}, {{1, -1, 1}, {0, -1, 0}, {1, 1}},
        {{-1, -1, 1}, {0, -1, 0}, {1, 0}}, {{-1, -1, -1}, {0, -1, 0}, {0, 0}},
        {{1, 1, -1}, {0, 1, 0}, {0, 1}},   {{-1, 1, -1}, {0, 1, 0}, {1, 1}},
        {{-1, 1, 1}, {0, 1, 0}, {1, 0}},   {{1, 1, 1}, {0, 1, 0}, {0, 0}},
        {{1, -1, -1}, {1, 0, 0}, {0, 1}},  {{1, 1, -1}, {1, 0, 0}, {1, 1}},
        {{1, 1, 1}, {1, 0, 0}, {1, 0}},    {{1, -1, 1}, {1, 0, 0}, {0, 0}},
        {{1, -1, 1}, {0, 0, 1}, {0, 1}},   {{1, 1, 1}, {0, 0, 1}, {1, 1}},
        {{-1, 1, 1}, {0, 0, 1}, {1, 0}},   {{-1, -1, 1}, {0, 0, 1}, {0, 0}},
        {{-1, -1, 1}, {-1, 0, 0}, {0, 1}}, {{-1, 1, 1}, {-1, 0, 0}, {1, 1}},
        {{-1, 1, -1}, {-1, 0, 0}, {1, 0}}, {{-1, -1, -1}, {-1, 0, 0}, {0, 0}},
        {{1, 1, -1}, {0, 0, -1}, {0, 1}},  {{1, -1, -1}, {0, 0, -1}, {1, 1}},
        {{-1, -1, -1}, {0, 0, -1}, {1, 0}}, {{-1, 1, -1}, {0, 0, -1}, {0, 0}},
    };
    const Mesh cube = makeCubeMesh();
    for (const Corner& corner : table) {
        bool found = false;
        for (size_t i = 0; i < cube.positions.size(); ++i) {
            if (cube.positions[i] != corner.position || cube.normals[i] != corner.normal) continue;
            found = true;
            EXPECT_EQ(cube.uvs[i], corner.uv)
                << "corner (" << corner.position.x << ", " << corner.position.y << ", "
                << corner.position.z << ") of face (" << corner.normal.x << ", " << corner.normal.y
                << ", " << corner.normal.z << ")";
        }
        EXPECT_TRUE(found);
    }
}

// Sphere: u = phi / 2 pi with phi = atan2(y, x), v = theta / pi from +z; disk: (r, phi / 2 pi);
// cylinder: (phi / 2 pi, z).
TEST(TextureOrientation, CurvedShapesCarryMitsubasUvs) {
    const Mesh sphere = makeSphereMesh(4, 8);
    for (size_t i = 0; i < sphere.positions.size(); ++i) {
        const glm::vec3 p = sphere.positions[i];
        EXPECT_NEAR(sphere.uvs[i].y, std::acos(std::clamp(p.z, -1.0f, 1.0f)) / 3.14159265f, 1e-5f);
        if (std::hypot(p.x, p.y) < 1e-3f || sphere.uvs[i].x >= 1.0f) continue;  // poles, seam
        float phi = std::atan2(p.y, p.x);
        if (phi < 0.0f) phi += 2.0f * 3.14159265f;
        EXPECT_NEAR(sphere.uvs[i].x, phi / (2.0f * 3.14159265f), 1e-5f) << "vertex " << i;
    }
    const Mesh disk = makeDiskMesh(8);
    for (size_t i = 0; i < disk.positions.size(); ++i) {
        EXPECT_NEAR(disk.uvs[i].x, glm::length(disk.positions[i]), 1e-6f);
    }
    EXPECT_NEAR(disk.uvs[1].y, 0.0f, 1e-6f);  // the first rim vertex, phi = 0
    const Mesh cylinder = makeCylinderMesh(8);
    for (size_t i = 0; i < cylinder.positions.size(); ++i) {
        EXPECT_EQ(cylinder.uvs[i].y, cylinder.positions[i].z);
    }
    EXPECT_NEAR(cylinder.uvs[4].x, 0.25f, 1e-6f);  // phi = pi / 2, at (0, 1, z)
    EXPECT_NEAR(cylinder.positions[4].y, 1.0f, 1e-6f);
}

}  // namespace
}  // namespace pg::test
