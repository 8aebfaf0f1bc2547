// OpenEXR layout check (scenes/io/exr_layout_check.h): every layout OpenEXR itself writes (the
// fuzz_image seeds made by tools/fuzz/make_exr_seeds.cpp: all compression methods, tiles with
// mipmaps and ripmaps, subsampled chroma, two parts) passes and reads back; files whose headers
// claim more than the file holds are rejected by the check, before OpenEXR allocates for the
// claim, with a message naming the file and the bad value.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include "io/io_test_files.h"
#include "scenes/io/exr_layout_check.h"
#include "scenes/io/image_io.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

using io_test::TempDirTest;

std::string seedPath(const std::string& name) {
    return std::string(PG_SOURCE_DIR) + "/tools/fuzz/corpus/fuzz_image/" + name;
}

std::string readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void checkLayout(const std::string& path, const std::string& bytes) {
    image_detail::checkExrLayout(path, reinterpret_cast<const unsigned char*>(bytes.data()),
                                 bytes.size());
}

// Byte positions in a single-part file: where each attribute's value starts and where the
// header (and so the offset table) ends.
struct ExrPositions {
    std::map<std::string, size_t> valueOffset;
    size_t headerEnd = 0;
};

ExrPositions locate(const std::string& bytes) {
    ExrPositions positions;
    size_t p = 8;
    while (bytes.at(p) != 0) {
        const std::string name(bytes.c_str() + p);
        p += name.size() + 1;
        p += std::strlen(bytes.c_str() + p) + 1;  // type name
        int32_t size = 0;
        std::memcpy(&size, bytes.data() + p, 4);
        positions.valueOffset[name] = p + 4;
        p += 4 + size_t(size);
    }
    positions.headerEnd = p + 1;
    return positions;
}

template <typename T>
void poke(std::string& bytes, size_t offset, T value) {
    ASSERT_LE(offset + sizeof(T), bytes.size());
    std::memcpy(&bytes[offset], &value, sizeof(T));
}

template <typename T>
T peek(const std::string& bytes, size_t offset) {
    T value;
    std::memcpy(&value, bytes.data() + offset, sizeof(T));
    return value;
}

struct SeedCase {
    const char* name;
    int width, height;
    bool constant;    // all pixels (0.25, 0.5, 0.75); otherwise r = x / width
    float tolerance;  // lossy methods
};

TEST(ExrLayoutTest, EveryLayoutOpenExrWritesIsAcceptedAndReadsBack) {
    const SeedCase cases[] = {
        {"exr-scanline-none.exr", 7, 40, false, 1e-3f},
        {"exr-scanline-rle.exr", 7, 40, false, 1e-3f},
        {"exr-scanline-zips.exr", 7, 40, false, 1e-3f},
        {"exr-scanline-zip.exr", 7, 40, false, 1e-3f},
        {"exr-scanline-piz.exr", 7, 40, false, 1e-3f},
        {"exr-scanline-pxr24.exr", 7, 40, false, 1e-3f},
        {"exr-scanline-b44.exr", 7, 40, false, 0.05f},
        {"exr-scanline-b44a.exr", 7, 40, false, 0.05f},
        {"exr-scanline-dwaa.exr", 7, 40, false, 0.05f},
        {"exr-scanline-dwab.exr", 7, 40, false, 0.05f},
        // Constant images compress the most: they probe the expansion bounds.
        {"exr-constant-rle.exr", 32, 48, true, 1e-3f},
        {"exr-constant-zips.exr", 32, 48, true, 1e-3f},
        {"exr-constant-zip.exr", 64, 300, true, 1e-3f},
        {"exr-constant-piz.exr", 64, 300, true, 1e-3f},
        {"exr-constant-pxr24.exr", 64, 300, true, 1e-3f},
        {"exr-constant-b44.exr", 32, 48, true, 1e-3f},
        {"exr-constant-b44a.exr", 32, 48, true, 1e-3f},
        {"exr-constant-dwaa.exr", 64, 300, true, 0.01f},
        {"exr-constant-dwab.exr", 64, 300, true, 0.01f},
        {"exr-tiled-one-level.exr", 9, 6, false, 1e-3f},
        {"exr-tiled-mipmap-down.exr", 9, 6, false, 1e-3f},
        {"exr-tiled-mipmap-up.exr", 9, 6, false, 1e-3f},
        {"exr-tiled-ripmap-down.exr", 9, 6, false, 1e-3f},
        {"exr-tiled-ripmap-up.exr", 9, 6, false, 1e-3f},
        {"exr-two-parts.exr", 5, 3, false, 1e-3f},
    };
    for (const SeedCase& c : cases) {
        SCOPED_TRACE(c.name);
        const std::string path = seedPath(c.name);
        const std::string bytes = readBytes(path);
        ASSERT_FALSE(bytes.empty());
        EXPECT_NO_THROW(checkLayout(path, bytes));
        const Image image = readImage(path);
        ASSERT_EQ(image.width, c.width);
        ASSERT_EQ(image.height, c.height);
        for (int y = 0; y < image.height; ++y) {
            for (int x = 0; x < image.width; ++x) {
                const float* rgb = &image.rgb[3 * (size_t(y) * size_t(image.width) + size_t(x))];
                const float expectedR = c.constant ? 0.25f : float(x) / float(c.width);
                ASSERT_NEAR(rgb[0], expectedR, c.tolerance) << "pixel " << x << ", " << y;
                if (c.constant) {
                    ASSERT_NEAR(rgb[1], 0.5f, c.tolerance);
                    ASSERT_NEAR(rgb[2], 0.75f, c.tolerance);
                }
            }
        }
    }
}

TEST(ExrLayoutTest, SharedSceneExrFilesPass) {
    int count = 0;
    const std::filesystem::path scenes = std::filesystem::path(PG_SHARED_DIR) / "scenes";
    for (const auto& entry : std::filesystem::recursive_directory_iterator(scenes)) {
        if (entry.path().extension() != ".exr") continue;
        SCOPED_TRACE(entry.path().string());
        const std::string bytes = readBytes(entry.path().string());
        EXPECT_NO_THROW(checkLayout(entry.path().string(), bytes));
        EXPECT_NO_THROW(readImage(entry.path().string()));
        ++count;
    }
    EXPECT_GT(count, 0) << "no .exr files under " << scenes;
}

TEST(ExrLayoutTest, SubsampledLuminanceChromaIsAccepted) {
    const std::string path = seedPath("exr-luminance-chroma.exr");
    const std::string bytes = readBytes(path);
    EXPECT_NO_THROW(checkLayout(path, bytes));
    const Image image = readImage(path);
    EXPECT_EQ(image.width, 10);
    EXPECT_EQ(image.height, 6);
}

TEST(ExrLayoutTest, FuzzFindingAttributeSizeBeyondFileIsRejectedByTheCheck) {
    // fuzz_image found this 499-byte file: an attribute claims 1145587981 bytes. OpenEXR took
    // 1.7 s and 177 MB to reject it; the layout check rejects it from the size alone.
    const std::string path =
        std::string(PG_SOURCE_DIR) + "/tools/fuzz/regressions/fuzz_image/attribute-size-beyond-file.exr";
    EXPECT_SCENE_ERROR_CONTAINING(readImage(path), "attribute-size-beyond-file.exr",
                                  "claims 1145587981 bytes", "follow in the file");
}

class ExrLayoutCorruptionTest : public TempDirTest {
protected:
    void SetUp() override {
        TempDirTest::SetUp();
        // 7 x 40 half RGB without compression: 40 one-line chunks of 8 + 42 bytes.
        bytes_ = readFile(seedPath("exr-scanline-none.exr"));
        ASSERT_FALSE(bytes_.empty());
        positions_ = locate(bytes_);
    }
    size_t dataWindow() const { return positions_.valueOffset.at("dataWindow"); }
    size_t offsetEntry(int chunk) const { return positions_.headerEnd + 8 * size_t(chunk); }
    size_t chunkStart(int chunk) const {
        return size_t(peek<uint64_t>(bytes_, offsetEntry(chunk)));
    }
    std::string write() const { return writeFile("bad.exr", bytes_); }

    std::string bytes_;
    ExrPositions positions_;
};

TEST_F(ExrLayoutCorruptionTest, AttributeSizeBeyondTheFile) {
    poke<int32_t>(bytes_, positions_.valueOffset.at("channels") - 4, INT32_MAX);
    EXPECT_SCENE_ERROR_CONTAINING(readImage(write()), "bad.exr", "attribute 'channels'",
                                  "claims 2147483647 bytes");
}

TEST_F(ExrLayoutCorruptionTest, FixedSizeAttributeWithAnotherSize) {
    // dataWindow (box2i) must be 16 bytes; OpenEXR would read 16 and lose its place.
    poke<int32_t>(bytes_, dataWindow() - 4, 12);
    EXPECT_SCENE_ERROR_CONTAINING(readImage(write()), "bad.exr", "'dataWindow'", "has size 12",
                                  "must be 16");
}

TEST_F(ExrLayoutCorruptionTest, WiderDataWindowThanTheChunksHold) {
    poke<int32_t>(bytes_, dataWindow() + 8, 99999);  // max.x
    EXPECT_SCENE_ERROR_CONTAINING(readImage(write()), "bad.exr", "scanlines 0..0",
                                  "decodes to 600000 bytes", "42 stored bytes");
}

TEST_F(ExrLayoutCorruptionTest, TallerDataWindowThanTheOffsetTableHolds) {
    poke<int32_t>(bytes_, dataWindow() + 12, 99999);  // max.y: 100000 chunks
    EXPECT_SCENE_ERROR_CONTAINING(readImage(write()), "bad.exr", "needs more chunks than the");
}

TEST_F(ExrLayoutCorruptionTest, HugeDataWindow) {
    poke<int32_t>(bytes_, dataWindow() + 8, 2000000000);
    poke<int32_t>(bytes_, dataWindow() + 12, 2000000000);
    EXPECT_SCENE_ERROR_CONTAINING(readImage(write()), "bad.exr", "data window is 2000000001 x");
}

TEST_F(ExrLayoutCorruptionTest, OffsetOutsideTheFile) {
    poke<uint64_t>(bytes_, offsetEntry(5), uint64_t(bytes_.size()) + 100);
    EXPECT_SCENE_ERROR_CONTAINING(readImage(write()), "bad.exr", "scanlines 5..5",
                                  "at byte " + std::to_string(bytes_.size() + 100));
}

TEST_F(ExrLayoutCorruptionTest, ChunkDataBeyondTheFile) {
    poke<int32_t>(bytes_, chunkStart(0) + 4, 1000000);
    EXPECT_SCENE_ERROR_CONTAINING(readImage(write()), "bad.exr", "claims 1000000 bytes of data");
}

TEST_F(ExrLayoutCorruptionTest, TwoTableEntriesForOneChunk) {
    poke<uint64_t>(bytes_, offsetEntry(1), uint64_t(chunkStart(0)));
    EXPECT_SCENE_ERROR_CONTAINING(readImage(write()), "bad.exr", "has coordinate 0 (expected 1)");
}

TEST_F(ExrLayoutCorruptionTest, OverlappingChunks) {
    // Chunk 0 claims its own 42 bytes plus all of chunk 1.
    poke<int32_t>(bytes_, chunkStart(0) + 4, 42 + 50);
    EXPECT_SCENE_ERROR_CONTAINING(readImage(write()), "bad.exr", "overlap");
}

TEST_F(ExrLayoutCorruptionTest, EveryTruncationIsRejected) {
    const std::string full = bytes_;
    for (size_t length = 0; length < full.size(); length += 7) {
        SCOPED_TRACE(length);
        EXPECT_THROW(checkLayout("cut.exr", full.substr(0, length)), SceneError);
    }
}

TEST_F(ExrLayoutCorruptionTest, HugeTiles) {
    std::string tiled = readFile(seedPath("exr-tiled-one-level.exr"));
    const size_t tiles = locate(tiled).valueOffset.at("tiles");
    poke<uint32_t>(tiled, tiles, 1u << 20);
    poke<uint32_t>(tiled, tiles + 4, 1u << 20);
    EXPECT_SCENE_ERROR_CONTAINING(readImage(writeFile("tiles.exr", tiled)), "tiles.exr",
                                  "tiles of 1048576 x 1048576 pixels exceed the limit");
}

TEST(ExrLayoutTest, ExpansionBoundsCoverEveryMethod) {
    // 0 = none ... 9 = DWAB; lossless stored data cannot shrink below its size.
    EXPECT_EQ(image_detail::maxExrExpansion(0), 1u);
    for (int method = 1; method <= 9; ++method) EXPECT_GT(image_detail::maxExrExpansion(method), 1u);
    EXPECT_EQ(image_detail::maxExrExpansion(10), 0u);
    EXPECT_EQ(image_detail::maxExrExpansion(-1), 0u);
}

}  // namespace
}  // namespace pg
