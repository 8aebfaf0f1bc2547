// Every input the fuzzers found (tools/fuzz/regressions/<target>/) stays a clean SceneError:
// no crash, no other exception type. Under the sanitizer build these also prove the memory
// errors stay fixed. Inputs with a specific expected message are checked by name below.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "scenes/io/image_io.h"
#include "scenes/io/mesh_io.h"
#include "scenes/scene_error.h"

namespace {

namespace fs = std::filesystem;

// Reads the image at `path`, which must fail with a SceneError whose message names the file
// and contains `expected`.
void expectImageRejected(const std::string& path, const std::string& expected) {
    ASSERT_TRUE(fs::exists(path)) << path;
    const std::string fileName = fs::path(path).filename().string();
    try {
        pg::readImage(path);
        FAIL() << "expected a SceneError for " << path;
    } catch (const pg::SceneError& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find(fileName), std::string::npos) << message;
        EXPECT_NE(message.find(expected), std::string::npos) << message;
    }
}

// A committed fuzz_image regression input.
std::string imageRegression(const std::string& fileName) {
    return std::string(PG_SOURCE_DIR) + "/tools/fuzz/regressions/fuzz_image/" + fileName;
}

std::vector<fs::path> regressionInputs(const std::string& target) {
    std::vector<fs::path> inputs;
    fs::path dir = fs::path(PG_SOURCE_DIR) / "tools" / "fuzz" / "regressions" / target;
    if (!fs::is_directory(dir)) return inputs;
    for (const auto& entry : fs::directory_iterator(dir))
        if (entry.is_regular_file()) inputs.push_back(entry.path());
    std::sort(inputs.begin(), inputs.end());
    return inputs;
}

// Runs `read` on every regression input of `target`; each must throw SceneError or succeed.
void expectCleanOutcomes(const std::string& target,
                         const std::function<void(const std::string&)>& read) {
    for (const fs::path& input : regressionInputs(target)) {
        SCOPED_TRACE(input.string());
        try {
            read(input.string());
        } catch (const pg::SceneError& error) {
            EXPECT_NE(std::string(error.what()).find(input.filename().string()), std::string::npos)
                << "the message should name the file: " << error.what();
        } catch (const std::exception& error) {
            ADD_FAILURE() << "not a SceneError: " << error.what();
        }
    }
}

TEST(FuzzRegression, PlyInputsFailCleanly) {
    expectCleanOutcomes("fuzz_ply", [](const std::string& path) { pg::readPly(path); });
}

TEST(FuzzRegression, PlyHeaderEndingWithoutNewlineIsTruncated) {
    // Found by fuzz_ply: a header whose last line has no '\n' left the body offset one byte
    // past the end of the file (heap read overflow).
    const std::string path = std::string(PG_SOURCE_DIR) +
                             "/tools/fuzz/regressions/fuzz_ply/header-ends-without-newline.ply";
    ASSERT_TRUE(fs::exists(path));
    try {
        pg::readPly(path);
        FAIL() << "expected a SceneError";
    } catch (const pg::SceneError& error) {
        EXPECT_NE(std::string(error.what()).find("truncated"), std::string::npos) << error.what();
    }
}

TEST(FuzzRegression, PlyFaceIndexBeyondUint64IsOutOfRange) {
    // Found by fuzz_ply: an ASCII face index of about 5.6e34 was converted to uint64_t for the
    // out-of-range message (undefined behaviour); the message now prints it as a double.
    const std::string path = std::string(PG_SOURCE_DIR) +
                             "/tools/fuzz/regressions/fuzz_ply/face-index-beyond-uint64.ply";
    ASSERT_TRUE(fs::exists(path));
    try {
        pg::readPly(path);
        FAIL() << "expected a SceneError";
    } catch (const pg::SceneError& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("face-index-beyond-uint64.ply"), std::string::npos) << message;
        EXPECT_NE(message.find("out of range"), std::string::npos) << message;
        EXPECT_NE(message.find("e+34"), std::string::npos) << message;
    }
}

TEST(FuzzRegression, ObjInputsFailCleanly) {
    expectCleanOutcomes("fuzz_obj", [](const std::string& path) { pg::readObj(path); });
}

TEST(FuzzRegression, SerializedInputsFailCleanly) {
    expectCleanOutcomes("fuzz_serialized", [](const std::string& path) {
        // The fuzz target reads shape index from the first byte; the regression files are the
        // serialized bytes themselves, so try the first few shapes.
        for (int shape = 0; shape < 4; ++shape) pg::readSerialized(path, shape);
    });
}

TEST(FuzzRegression, JpegHuffmanTableOverflowIsCaughtBeforeStbReadsTheHeader) {
    // Found by fuzz_image: a DHT segment with more than 256 codes overflowed stb_image's tables
    // already in stbi_info_from_memory, which ran before the JPEG structure check. (stb skips
    // stray bytes between segments to reach that table; the structure check, now run first,
    // rejects the stray bytes themselves.)
    expectImageRejected(imageRegression("jpeg-huffman-table-overflow-in-header.jpg"),
                        "corrupt JPEG (expected a marker at byte 154)");
}

TEST(FuzzRegression, PngChunkLengthBeyondTheFileIsRejectedBeforeStb) {
    // Found by fuzz_image (timeout, 0.9 s and 170 MB under ASan): an 82-byte PNG whose IDAT
    // claims 1073741848 bytes; stb_image grew its buffer to the claim before reading.
    expectImageRejected(imageRegression("png-idat-length-beyond-file.png"),
                        "PNG chunk 'IDAT' at byte 33 claims 1073741848 bytes");
}

TEST(FuzzRegression, PngTallerThanItsPixelDataCanHoldIsRejectedBeforeStb) {
    // The same finding's other half: stb_image sizes its inflate buffer from the header, so a
    // small file claiming a tall image is rejected when its IDAT bytes cannot inflate to it.
    const std::string dir = (fs::temp_directory_path() / "pg_fuzz_regression_png").string();
    fs::create_directories(dir);
    const std::string good = dir + "/good.png", tall = dir + "/tall.png";
    pg::Image image;
    image.width = 32;
    image.height = 32;
    image.rgb.assign(3 * 32 * 32, 0.5f);
    pg::writePngPreview(good, image);
    std::ifstream in(good, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes.size(), 24u);
    const uint32_t height = uint32_t(1) << 22;  // 32 x 2^22 = 2^27 pixels, at the size limit
    for (int i = 0; i < 4; ++i) bytes[20 + i] = char((height >> (24 - 8 * i)) & 0xFF);
    std::ofstream(tall, std::ios::binary) << bytes;
    expectImageRejected(tall, "32 x 4194304 image needs 402653184 bytes");
    fs::remove_all(dir);
}

TEST(FuzzRegression, JpegClaimingMorePixelsThanItsDataCanCodeIsRejected) {
    // stb_image decodes the whole size a frame header claims from however little coded data
    // follows. Found by fuzz_image: a 1452-byte file claiming 61188 x 251 (0.85 s in Release,
    // timeout under ASan); and by hand while it ran: the 4 x 4 seed patched to 8000 x 8000 (8 s
    // in Release, 17 s / 1.2 GB under ASan). Each 8 x 8 block needs at least one coded bit.
    const std::pair<std::string, std::string> cases[] = {
        {"jpeg-frame-larger-than-its-data-found.jpg",
         "corrupt JPEG (a 61188 x 251 image needs at least 29997 bytes"},
        {"jpeg-frame-larger-than-its-data.jpg",
         "corrupt JPEG (a 8000 x 8000 image needs at least 125000 bytes"}};
    for (const auto& [name, expected] : cases) {
        SCOPED_TRACE(name);
        expectImageRejected(imageRegression(name), expected);
    }
}

TEST(FuzzRegression, JpegScanWithAnUndefinedHuffmanTableIsRejected) {
    // Found by fuzz_image: a scan selects AC table 2, which no DHT segment defines; stb_image
    // decoded with the empty table (UBSan: index 960 out of bounds in stbi__jpeg_huff_decode).
    expectImageRejected(imageRegression("jpeg-scan-uses-undefined-huffman-table.jpg"),
                        "corrupt JPEG (scan uses undefined AC Huffman table 2");
}

TEST(FuzzRegression, JpegScanCutShortByAMarkerIsCorruptData) {
    // Found by fuzz_image: a marker inside a scan ends the coded data early; stb_image's bit
    // reader then shifted by 32 (UBSan, stbi__grow_buffer_unsafe), undefined behaviour no
    // structural check can rule out. JPEG decoding moved to libjpeg-turbo, which reports it.
    expectImageRejected(imageRegression("jpeg-marker-cuts-scan-short.jpg"),
                        "cannot decode JPEG (Corrupt JPEG data: premature end of data "
                        "segment)");
}

TEST(FuzzRegression, ImageInputsFailCleanly) {
    expectCleanOutcomes("fuzz_image", [](const std::string& path) { pg::readImage(path); });
}

}  // namespace
