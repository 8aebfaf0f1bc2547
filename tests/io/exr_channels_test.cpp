// OpenEXR inputs that writeExr never produces, written byte by byte here (single-part
// scanline file, no compression): data windows not starting at (0, 0), luminance-only files,
// channel sets the reader must refuse. Plus the real EXR/PNG images of the shared scenes.
#include <gtest/gtest.h>

#include <cmath>

#include "io_test_files.h"
#include "scenes/io/image_io.h"
#include "scenes/io/mesh_io.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

using io_test::appendBytes;

struct ExrChannel {
    std::string name;                  // channels must be given in alphabetical order
    std::vector<float> values;         // width * height, rows top to bottom
};

void appendAttribute(std::string& out, const std::string& name, const std::string& type,
                     const std::string& value) {
    out += name + '\0' + type + '\0';
    appendBytes(out, int32_t(value.size()));
    out += value;
}

std::string box(int32_t xMin, int32_t yMin, int32_t xMax, int32_t yMax) {
    std::string value;
    for (int32_t v : {xMin, yMin, xMax, yMax}) appendBytes(value, v);
    return value;
}

// An uncompressed scanline EXR with FLOAT channels and data window (x0, y0) + size.
std::string rawExr(int x0, int y0, int width, int height, const std::vector<ExrChannel>& channels) {
    std::string file;
    appendBytes(file, uint32_t(20000630));  // magic 0x762F3101
    appendBytes(file, uint32_t(2));         // version 2, single-part scanline
    std::string channelList;
    for (const ExrChannel& channel : channels) {
        channelList += channel.name + '\0';
        appendBytes(channelList, int32_t(2));  // FLOAT
        channelList += std::string(4, '\0');   // pLinear + reserved
        appendBytes(channelList, int32_t(1));
        appendBytes(channelList, int32_t(1));
    }
    channelList += '\0';
    appendAttribute(file, "channels", "chlist", channelList);
    appendAttribute(file, "compression", "compression", std::string(1, '\0'));
    appendAttribute(file, "dataWindow", "box2i", box(x0, y0, x0 + width - 1, y0 + height - 1));
    appendAttribute(file, "displayWindow", "box2i", box(x0, y0, x0 + width - 1, y0 + height - 1));
    appendAttribute(file, "lineOrder", "lineOrder", std::string(1, '\0'));
    std::string one;
    appendBytes(one, 1.0f);
    appendAttribute(file, "pixelAspectRatio", "float", one);
    appendAttribute(file, "screenWindowCenter", "v2f", std::string(8, '\0'));
    appendAttribute(file, "screenWindowWidth", "float", one);
    file += '\0';
    const size_t lineBytes = channels.size() * size_t(width) * 4;
    const size_t tableEnd = file.size() + 8 * size_t(height);
    for (int y = 0; y < height; ++y) appendBytes(file, uint64_t(tableEnd + size_t(y) * (8 + lineBytes)));
    for (int y = 0; y < height; ++y) {
        appendBytes(file, int32_t(y0 + y));
        appendBytes(file, int32_t(lineBytes));
        for (const ExrChannel& channel : channels)
            for (int x = 0; x < width; ++x) appendBytes(file, channel.values[size_t(y) * width + x]);
    }
    return file;
}

class ExrChannelsTest : public io_test::TempDirTest {};

TEST_F(ExrChannelsTest, OffsetDataWindowWithRgbChannels) {
    const std::vector<float> r = {1, 2, 3, 4, 5, 6}, g = {0.5f, 0, 0, 0, 0, 0.25f},
                             b = {-1, -2, -3, -4, -5, -6};
    const std::string file =
        writeFile("offset.exr", rawExr(10, -20, 3, 2, {{"B", b}, {"G", g}, {"R", r}}));
    const Image image = readImage(file);
    ASSERT_EQ(image.width, 3);
    ASSERT_EQ(image.height, 2);
    EXPECT_EQ(image.at(0, 0), Rgb(1, 0.5f, -1));
    EXPECT_EQ(image.at(2, 0), Rgb(3, 0, -3));
    EXPECT_EQ(image.at(2, 1), Rgb(6, 0.25f, -6));
}

TEST_F(ExrChannelsTest, LuminanceOnlyBecomesGrey) {
    const std::string file =
        writeFile("grey.exr", rawExr(5, 7, 2, 2, {{"Y", {0.5f, 2.0f, 0.0f, 8.0f}}}));
    const Image image = readImage(file);
    ASSERT_EQ(image.width, 2);
    ASSERT_EQ(image.height, 2);
    EXPECT_EQ(image.at(0, 0), Rgb(0.5f));
    EXPECT_EQ(image.at(1, 0), Rgb(2.0f));
    EXPECT_EQ(image.at(1, 1), Rgb(8.0f));
}

TEST_F(ExrChannelsTest, UnusableChannelSetsAreErrors) {
    EXPECT_SCENE_ERROR_CONTAINING(
        readImage(writeFile("depth.exr", rawExr(0, 0, 2, 1, {{"Z", {1, 2}}}))), "depth.exr",
        "neither R, G, B nor Y", "channels: Z");
    EXPECT_SCENE_ERROR_CONTAINING(
        readImage(writeFile("red.exr", rawExr(0, 0, 2, 1, {{"R", {1, 2}}}))), "red.exr",
        "only some of the R, G, B");
    // A layer-only file (no main image) still gives its layers to readExrLayers.
    const std::string layered = writeFile(
        "layered.exr", rawExr(0, 0, 2, 1, {{"albedo.B", {1, 2}}, {"albedo.G", {3, 4}},
                                           {"albedo.R", {5, 6}}, {"depth.Z", {7, 8}}}));
    const std::vector<ExrLayer> layers = readExrLayers(layered);
    ASSERT_EQ(layers.size(), 1u);  // depth.Z is neither RGB nor Y: skipped
    EXPECT_EQ(layers[0].name, "albedo");
    EXPECT_EQ(layers[0].values, (std::vector<float>{5, 3, 1, 6, 4, 2}));
}

TEST(SharedSceneImages, RealImagesReadFinite) {
    struct Expected {
        const char* file;
        int width, height;
    };
    const Expected images[] = {{"/scenes/matpreview/envmap.exr", 512, 256},
                               {"/scenes/cornell-box/TungstenRender.exr", 1024, 1024},
                               {"/scenes/veach-mis/TungstenRender.exr", 1280, 720},
                               {"/scenes/torus/TungstenRender.png", 1024, 768}};
    for (const Expected& expected : images) {
        const Image image = readImage(std::string(PG_SHARED_DIR) + expected.file);
        EXPECT_EQ(image.width, expected.width) << expected.file;
        EXPECT_EQ(image.height, expected.height) << expected.file;
        double sum = 0;
        for (float v : image.rgb) sum += v;  // readImage guarantees finiteness
        EXPECT_GT(sum, 0.0) << expected.file;
    }
}

TEST(SharedSceneMeshes, CornellBoxObjFilesLoad) {
    const char* names[] = {"back", "ceiling", "floor", "greenwall", "largebox",
                           "luminaire", "redwall", "smallbox"};
    for (const char* name : names) {
        const std::string file =
            std::string(PG_SHARED_DIR) + "/scenes/cbox-mitsuba3/meshes/cbox_" + name + ".obj";
        const MeshReadResult result = readObj(file);
        EXPECT_GE(result.mesh.triangles.size(), 2u) << file;
        EXPECT_EQ(result.droppedDegenerateTriangles, 0u) << file;
    }
    const MeshReadResult box =
        readObj(std::string(PG_SHARED_DIR) + "/scenes/cbox-mitsuba3/meshes/cbox_smallbox.obj");
    EXPECT_EQ(box.mesh.triangles.size(), 12u);  // "Faces: 12" in the file's own comment
    EXPECT_EQ(box.mesh.normals.size(), box.mesh.positions.size());
}

}  // namespace
}  // namespace pg
