// Robustness: every reader, fed truncated and randomly corrupted versions of a valid file
// (fixed seed), either succeeds or throws SceneError; never another exception, a crash or a
// hang. The valid inputs are produced by the writers and by hand-made encodings.
#include <gtest/gtest.h>

#include <zlib.h>

#include <cstdlib>
#include <functional>
#include <random>

#include "io_test_files.h"
#include "scenes/io/image_codecs.h"
#include "scenes/io/image_io.h"
#include "scenes/io/mesh_io.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

using io_test::appendBytes;

class CorruptInputTest : public io_test::TempDirTest {
protected:
    // Runs `reader` on truncations and corruptions of `valid`; counts SceneErrors.
    void exercise(const std::string& name, const std::string& valid,
                  const std::function<void(const std::string&)>& reader) {
        ASSERT_NO_THROW(reader(writeFile(name, valid))) << name << " (the valid original)";
        std::mt19937 random(20200707);
        std::vector<std::string> variants;
        const size_t step = std::max<size_t>(1, valid.size() / 40);
        for (size_t length = 0; length < valid.size(); length += step)
            variants.push_back(valid.substr(0, length));
        for (size_t cut = 1; cut <= std::min<size_t>(8, valid.size()); ++cut)
            variants.push_back(valid.substr(0, valid.size() - cut));
        // PG_IO_FUZZ_TRIALS raises the number of corruptions for runs under sanitizers.
        const char* trialsText = std::getenv("PG_IO_FUZZ_TRIALS");
        const int trials = trialsText ? std::max(1, std::atoi(trialsText)) : 60;
        for (int trial = 0; trial < trials; ++trial) {
            std::string corrupted = valid;
            const int flips = 1 + int(random() % 4);
            for (int f = 0; f < flips; ++f)
                corrupted[random() % corrupted.size()] = char(random() & 0xFF);
            variants.push_back(corrupted);
        }
        size_t errors = 0;
        for (size_t v = 0; v < variants.size(); ++v) {
            const std::string file = writeFile(name, variants[v]);
            try {
                reader(file);
            } catch (const SceneError& error) {
                ++errors;
                EXPECT_NE(std::string(error.what()).find(name), std::string::npos)
                    << "message does not name the file: " << error.what();
            } catch (const std::exception& error) {
                ADD_FAILURE() << name << " variant " << v << ": non-SceneError exception "
                              << error.what();
            }
        }
        // Truncations alone guarantee a good share of failures; they must be reported.
        EXPECT_GE(errors, variants.size() / 3) << name;
    }
};

TEST_F(CorruptInputTest, Ply) {
    std::string binary =
        "ply\nformat binary_little_endian 1.0\nelement vertex 4\n"
        "property float x\nproperty float y\nproperty float z\nproperty float nx\n"
        "property float ny\nproperty float nz\nelement face 2\n"
        "property list uchar int vertex_indices\nend_header\n";
    const float vertices[4][6] = {{0, 0, 0, 0, 0, 1}, {1, 0, 0, 0, 0, 1}, {1, 1, 0, 0, 0, 1},
                                  {0, 1, 0, 0, 0, 1}};
    for (const auto& vertex : vertices)
        for (float v : vertex) appendBytes(binary, v);
    for (int f = 0; f < 2; ++f) {
        appendBytes(binary, uint8_t(3));
        for (int32_t i : {0, 1 + f, 2 + f}) appendBytes(binary, i);
    }
    exercise("fuzz.ply", binary, [](const std::string& f) { readPly(f); });
    const std::string ascii =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    exercise("fuzz_ascii.ply", ascii, [](const std::string& f) { readPly(f); });
}

TEST_F(CorruptInputTest, Obj) {
    const std::string obj =
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n"
        "f 1/1/1 2/2/1 3/3/1 4/1/1\nf -4/-3/-1 -2/-1/-1 -1/-2/-1\n";
    exercise("fuzz.obj", obj, [](const std::string& f) { readObj(f); });
}

TEST_F(CorruptInputTest, Serialized) {
    std::string payload;
    appendBytes(payload, uint32_t(0x1001));
    payload += std::string("shape") + '\0';
    appendBytes(payload, uint64_t(4));
    appendBytes(payload, uint64_t(2));
    for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 1.f, 1.f, 0.f, 0.f, 1.f, 0.f}) appendBytes(payload, v);
    for (int n = 0; n < 4; ++n)
        for (float v : {0.f, 0.f, 1.f}) appendBytes(payload, v);
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) appendBytes(payload, i);
    uLongf size = compressBound(uLong(payload.size()));
    std::string compressed(size, '\0');
    ASSERT_EQ(compress2(reinterpret_cast<Bytef*>(compressed.data()), &size,
                        reinterpret_cast<const Bytef*>(payload.data()), uLong(payload.size()), 6),
              Z_OK);
    compressed.resize(size);
    std::string file;
    appendBytes(file, uint16_t(0x041C));
    appendBytes(file, uint16_t(4));
    file += compressed;
    appendBytes(file, uint64_t(0));
    appendBytes(file, uint32_t(1));
    exercise("fuzz.serialized", file, [](const std::string& f) { readSerialized(f, 0); });
}

Image gradient(int width, int height) {
    Image image;
    image.width = width;
    image.height = height;
    for (int i = 0; i < 3 * width * height; ++i) image.rgb.push_back(float(i % 97) / 97.0f);
    return image;
}

TEST_F(CorruptInputTest, Exr) {
    const std::string original = path("original.exr");
    writeExr(original, gradient(16, 8), {{"variance", 1, std::vector<float>(16 * 8, 0.5f)}});
    exercise("fuzz.exr", readFile(original), [](const std::string& f) {
        readImage(f);
        readExrLayers(f);
    });
}

TEST_F(CorruptInputTest, PngJpegHdr) {
    const std::string png = path("original.png");
    writePngPreview(png, gradient(16, 16));
    exercise("fuzz.png", readFile(png), [](const std::string& f) { readImage(f); });

    std::vector<unsigned char> rgb8(3 * 16 * 16);
    for (size_t i = 0; i < rgb8.size(); ++i) rgb8[i] = (unsigned char)(i * 7);
    const std::string jpeg = path("original.jpg");
    image_detail::encodeJpegWithStb(jpeg, 16, 16, rgb8, 90);
    exercise("fuzz.jpg", readFile(jpeg), [](const std::string& f) { readImage(f); });

    std::string hdr = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 8\n";
    for (int row = 0; row < 2; ++row) {
        hdr += std::string{2, 2, 0, 8};
        for (int component = 0; component < 4; ++component)
            hdr += std::string{char(136), char(component == 3 ? 130 : 100 + row)};
    }
    exercise("fuzz.hdr", hdr, [](const std::string& f) { readImage(f); });
}

}  // namespace
}  // namespace pg
