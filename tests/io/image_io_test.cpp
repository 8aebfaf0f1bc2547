// Image readers and writers: EXR round trips with layers, PNG preview encoding, hand-written
// Radiance HDR files, and every bad-input case (missing, empty, unknown, truncated, oversized,
// NaN pixels, invalid writer arguments).
#include "scenes/io/image_io.h"

#include <gtest/gtest.h>

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "io_test_files.h"
#include "scenes/io/image_codecs.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

using io_test::TempDirTest;

Image makeGradient(int width, int height) {
    Image image;
    image.width = width;
    image.height = height;
    image.rgb.resize(3 * size_t(width) * size_t(height));
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < 3; ++c)
                image.rgb[3 * (size_t(y) * width + x) + c] =
                    0.01f * float(x) + 0.1f * float(y) + 0.3f * float(c) + 1e-7f * float(x * y);
    return image;
}

class ImageIoTest : public TempDirTest {};

// A minimal PNG: IHDR, one IDAT holding zlib(filter byte 0 + row) per row, IEND.
std::string makePng(int width, int height, int bitDepth, int colorType,
                    const std::vector<std::string>& rows) {
    auto chunk = [](const std::string& type, const std::string& data) {
        std::string out;
        io_test::appendBytes(out, uint32_t(data.size()), /*bigEndian=*/true);
        const std::string body = type + data;
        out += body;
        io_test::appendBytes(out, uint32_t(crc32(0, reinterpret_cast<const Bytef*>(body.data()),
                                                 uInt(body.size()))),
                             true);
        return out;
    };
    std::string header;
    io_test::appendBytes(header, uint32_t(width), true);
    io_test::appendBytes(header, uint32_t(height), true);
    header += std::string{char(bitDepth), char(colorType), 0, 0, 0};
    std::string raw;
    for (const std::string& row : rows) raw += '\0' + row;
    uLongf size = compressBound(uLong(raw.size()));
    std::string compressed(size, '\0');
    compress2(reinterpret_cast<Bytef*>(compressed.data()), &size,
              reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size()), 6);
    compressed.resize(size);
    return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", header) +
           chunk("IDAT", compressed) + chunk("IEND", "");
}

TEST_F(ImageIoTest, SixteenBitAndGreyAlphaPngs) {
    // 16-bit RGB, 2 x 1: (65535, 0, 32768), (13107, 65535, 0), big-endian samples.
    std::string row;
    for (uint16_t v : {65535, 0, 32768, 13107, 65535, 0}) io_test::appendBytes(row, v, true);
    const std::string deep = writeFile("deep.png", makePng(2, 1, 16, 2, {row}));
    const Image encoded = readImage(deep, /*linearizeSrgb=*/false);
    ASSERT_EQ(encoded.width, 2);
    EXPECT_FLOAT_EQ(encoded.rgb[2], 32768.0f / 65535.0f);  // full 16-bit precision
    EXPECT_FLOAT_EQ(encoded.rgb[3], 0.2f);
    const Image linear = readImage(deep);
    EXPECT_FLOAT_EQ(linear.rgb[3], srgbToLinear(0.2f));
    // Grey + alpha, 8-bit, 2 x 2: grey replicated to RGB, alpha ignored.
    const std::string greyAlpha = writeFile(
        "ga.png", makePng(2, 2, 8, 4, {std::string{char(255), 0, 51, char(128)},
                                       std::string{0, char(255), char(102), 7}}));
    const Image grey = readImage(greyAlpha, false);
    ASSERT_EQ(grey.height, 2);
    EXPECT_EQ(grey.at(0, 0), Rgb(1.0f));
    EXPECT_EQ(grey.at(1, 0), Rgb(0.2f));
    EXPECT_EQ(grey.at(0, 1), Rgb(0.0f));
    EXPECT_EQ(grey.at(1, 1), Rgb(0.4f));
}

TEST(SrgbCurve, MatchesStandardAndInverts) {
    EXPECT_FLOAT_EQ(srgbToLinear(0.0f), 0.0f);
    EXPECT_FLOAT_EQ(srgbToLinear(1.0f), 1.0f);
    EXPECT_NEAR(srgbToLinear(0.5f), 0.2140411f, 1e-6f);  // ((0.5 + 0.055) / 1.055)^2.4
    EXPECT_NEAR(srgbToLinear(0.04f), 0.04f / 12.92f, 1e-9f);
    for (float v = 0.0f; v <= 1.0f; v += 0.03125f)
        EXPECT_NEAR(linearToSrgb(srgbToLinear(v)), v, 2e-6f);
}

TEST_F(ImageIoTest, ExrRoundTripIsExactIncludingLayers) {
    const Image image = makeGradient(7, 5);
    ExrLayer variance{"variance", 3, {}};
    ExrLayer depth{"depth", 1, {}};
    for (size_t i = 0; i < image.rgb.size(); ++i) variance.values.push_back(float(i) * 0.5f);
    for (size_t i = 0; i < 35; ++i) depth.values.push_back(-float(i));
    const std::string file = path("out.exr");
    writeExr(file, image, {variance, depth});

    const Image back = readImage(file);
    EXPECT_EQ(back.width, 7);
    EXPECT_EQ(back.height, 5);
    EXPECT_EQ(back.path, file);
    EXPECT_EQ(back.rgb, image.rgb);  // 32-bit float, lossless compression: bit exact

    int width = 0, height = 0;
    const std::vector<ExrLayer> layers = readExrLayers(file, &width, &height);
    EXPECT_EQ(width, 7);
    EXPECT_EQ(height, 5);
    ASSERT_EQ(layers.size(), 2u);  // sorted by name
    EXPECT_EQ(layers[0].name, "depth");
    EXPECT_EQ(layers[0].channels, 1);
    EXPECT_EQ(layers[0].values, depth.values);
    EXPECT_EQ(layers[1].name, "variance");
    EXPECT_EQ(layers[1].channels, 3);
    EXPECT_EQ(layers[1].values, variance.values);
}

TEST_F(ImageIoTest, ExrReaderDoesNotDependOnExtension) {
    const Image image = makeGradient(3, 2);
    const std::string file = path("really_an_exr.png");
    writeExr(file, image);
    EXPECT_EQ(readImage(file).rgb, image.rgb);
}

TEST_F(ImageIoTest, ExrWithNanPixelIsRejectedNamingThePixel) {
    Image image = makeGradient(4, 3);
    image.rgb[3 * (2 * 4 + 1) + 1] = std::numeric_limits<float>::quiet_NaN();  // (1, 2) G
    image.rgb[3 * (2 * 4 + 3) + 0] = std::numeric_limits<float>::infinity();
    const std::string file = path("nan.exr");
    writeExr(file, image);  // the writer keeps what the renderer produced
    EXPECT_SCENE_ERROR_CONTAINING(readImage(file), "nan.exr", "pixel (1, 2)", "channel G", "NaN",
                                  "2 non-finite");
}

TEST_F(ImageIoTest, TruncatedExrIsAnError) {
    const std::string good = path("good.exr");
    writeExr(good, makeGradient(16, 16));
    const std::string bytes = readFile(good);
    const std::string file = writeFile("cut.exr", bytes.substr(0, bytes.size() / 2));
    EXPECT_SCENE_ERROR_CONTAINING(readImage(file), "cut.exr");
    const std::string header = writeFile("header.exr", bytes.substr(0, 40));
    EXPECT_SCENE_ERROR_CONTAINING(readImage(header), "header.exr");
}

TEST_F(ImageIoTest, ExrWriterRejectsInvalidArguments) {
    const Image image = makeGradient(2, 2);
    EXPECT_SCENE_ERROR_CONTAINING(writeExr(path("a.exr"), Image{}), "a.exr", "empty");
    Image shortImage = image;
    shortImage.rgb.pop_back();
    EXPECT_SCENE_ERROR_CONTAINING(writeExr(path("b.exr"), shortImage), "b.exr", "11 floats");
    EXPECT_SCENE_ERROR_CONTAINING(writeExr(path("c.exr"), image, {{"n", 2, std::vector<float>(8)}}),
                                  "c.exr", "'n'", "2 channels");
    EXPECT_SCENE_ERROR_CONTAINING(writeExr(path("d.exr"), image, {{"n", 3, std::vector<float>(5)}}),
                                  "d.exr", "5 values", "expected 12");
    EXPECT_SCENE_ERROR_CONTAINING(
        writeExr(path("e.exr"), image,
                 {{"n", 1, std::vector<float>(4)}, {"n", 1, std::vector<float>(4)}}),
        "e.exr", "given twice");
    EXPECT_SCENE_ERROR_CONTAINING(writeExr(path("f.exr"), image, {{"a.b", 1, std::vector<float>(4)}}),
                                  "f.exr", "'.'");
    EXPECT_SCENE_ERROR_CONTAINING(writeExr(path("no_such_dir/g.exr"), image), "g.exr",
                                  "cannot write");
}

TEST_F(ImageIoTest, PngPreviewAppliesExposureClampAndSrgb) {
    Image image;
    image.width = 4;
    image.height = 1;
    image.rgb = {0.0f, 0.25f, 1.0f,   0.5f, 2.0f, -1.0f,
                 0.1f, 0.2f, 0.3f,    std::numeric_limits<float>::quiet_NaN(), 0.05f, 0.8f};
    const std::string file = path("preview.png");
    writePngPreview(file, image, 1.0f);  // x2

    const Image encoded = readImage(file, /*linearizeSrgb=*/false);
    ASSERT_EQ(encoded.width, 4);
    ASSERT_EQ(encoded.height, 1);
    for (size_t i = 0; i < image.rgb.size(); ++i) {
        float linear = std::isnan(image.rgb[i]) ? 0.0f : std::clamp(2.0f * image.rgb[i], 0.0f, 1.0f);
        float expected = std::round(linearToSrgb(linear) * 255.0f) / 255.0f;
        EXPECT_FLOAT_EQ(encoded.rgb[i], expected) << "value " << i;
    }
    // Linearised reading gives back the (clamped, exposed) linear values within 8-bit steps.
    const Image linear = readImage(file, /*linearizeSrgb=*/true);
    EXPECT_NEAR(linear.rgb[1], 0.5f, 0.01f);
    EXPECT_NEAR(linear.rgb[6], 0.2f, 0.005f);
    EXPECT_FLOAT_EQ(linear.rgb[4], 1.0f);
    EXPECT_FLOAT_EQ(linear.rgb[5], 0.0f);
}

TEST_F(ImageIoTest, PngPreviewRejectsBadInput) {
    Image image = makeGradient(2, 2);
    EXPECT_SCENE_ERROR_CONTAINING(writePngPreview(path("x.png"), Image{}), "x.png", "empty");
    EXPECT_SCENE_ERROR_CONTAINING(writePngPreview(path("nodir/y.png"), image), "y.png");
    EXPECT_SCENE_ERROR_CONTAINING(
        writePngPreview(path("z.png"), image, std::numeric_limits<float>::infinity()), "z.png",
        "exposure");
}

// Flat (non-RLE) Radiance RGBE file; stb reads widths below 8 without run-length encoding.
std::string radianceFile(int width, int height, const std::vector<unsigned char>& rgbe) {
    std::string file = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y " + std::to_string(height) +
                       " +X " + std::to_string(width) + "\n";
    file.append(rgbe.begin(), rgbe.end());
    return file;
}

TEST_F(ImageIoTest, RadianceHdrDecodesRgbeLinearly) {
    // RGBE: value = mantissa * 2^(exponent - 136) (stb's convention, Ward's format).
    const std::string file = writeFile(
        "sky.hdr", radianceFile(2, 1, {128, 64, 32, 129, /**/ 200, 100, 0, 140}));
    const Image image = readImage(file);  // linearizeSrgb must not touch HDR data
    ASSERT_EQ(image.width, 2);
    ASSERT_EQ(image.height, 1);
    EXPECT_FLOAT_EQ(image.rgb[0], 1.0f);
    EXPECT_FLOAT_EQ(image.rgb[1], 0.5f);
    EXPECT_FLOAT_EQ(image.rgb[2], 0.25f);
    EXPECT_FLOAT_EQ(image.rgb[3], 200.0f * 16.0f);
    EXPECT_FLOAT_EQ(image.rgb[4], 100.0f * 16.0f);
    EXPECT_FLOAT_EQ(image.rgb[5], 0.0f);
}

TEST_F(ImageIoTest, TruncatedHdrIsAnError) {
    const std::string file =
        writeFile("cut.hdr", radianceFile(4, 4, std::vector<unsigned char>(4 * 7, 128)));
    EXPECT_SCENE_ERROR_CONTAINING(readImage(file), "cut.hdr", "Radiance HDR");
}

TEST_F(ImageIoTest, MissingEmptyAndUnknownFilesAreErrors) {
    EXPECT_SCENE_ERROR_CONTAINING(readImage(path("absent.png")), "absent.png", "cannot open");
    EXPECT_SCENE_ERROR_CONTAINING(readImage(writeFile("empty.png", std::string())), "empty.png",
                                  "empty");
    EXPECT_SCENE_ERROR_CONTAINING(readImage(writeFile("text.jpg", std::string("hello world"))),
                                  "text.jpg", "unknown magic");
    EXPECT_SCENE_ERROR_CONTAINING(readExrLayers(writeFile("n.exr", std::string("hello"))), "n.exr",
                                  "not an OpenEXR");
}

TEST_F(ImageIoTest, TruncatedAndCorruptPngAreErrors) {
    const std::string good = path("good.png");
    writePngPreview(good, makeGradient(32, 32));
    const std::string bytes = readFile(good);
    EXPECT_SCENE_ERROR_CONTAINING(readImage(writeFile("cut.png", bytes.substr(0, bytes.size() / 2))),
                                  "cut.png", "PNG");
    EXPECT_SCENE_ERROR_CONTAINING(readImage(writeFile("sig.png", bytes.substr(0, 12))), "sig.png",
                                  "PNG");
    // IHDR width/height (big endian at bytes 16..23) patched to 12000 x 12000 (144 M pixels,
    // above the 2^27 limit): rejected from the header, before any allocation.
    std::string huge = bytes;
    for (int offset : {16, 20}) {
        huge[offset + 0] = 0;
        huge[offset + 1] = 0;
        huge[offset + 2] = char(12000 >> 8);
        huge[offset + 3] = char(12000 & 255);
    }
    EXPECT_SCENE_ERROR_CONTAINING(readImage(writeFile("huge.png", huge)), "huge.png",
                                  "12000 x 12000");
}

TEST_F(ImageIoTest, JpegDecodesAndTruncationIsDetected) {
    const int width = 16, height = 16;
    std::vector<unsigned char> rgb8;
    for (int i = 0; i < width * height; ++i) rgb8.insert(rgb8.end(), {200, 100, 50});
    const std::string file = path("flat.jpg");
    image_detail::encodeJpegWithStb(file, width, height, rgb8, 95);
    const Image encoded = readImage(file, /*linearizeSrgb=*/false);
    ASSERT_EQ(encoded.width, width);
    ASSERT_EQ(encoded.height, height);
    EXPECT_NEAR(encoded.rgb[0], 200.0f / 255.0f, 3.0f / 255.0f);
    EXPECT_NEAR(encoded.rgb[1], 100.0f / 255.0f, 3.0f / 255.0f);
    EXPECT_NEAR(encoded.rgb[2], 50.0f / 255.0f, 3.0f / 255.0f);
    const Image linear = readImage(file);
    EXPECT_NEAR(linear.rgb[0], srgbToLinear(200.0f / 255.0f), 0.01f);

    const std::string bytes = readFile(file);
    EXPECT_SCENE_ERROR_CONTAINING(readImage(writeFile("cut.jpg", bytes.substr(0, bytes.size() - 10))),
                                  "cut.jpg", "truncated");
    // A Huffman table claiming 16 x 255 codes (stb_image would write past its tables).
    std::string badTable = bytes;
    const size_t dht = badTable.find("\xFF\xC4");
    ASSERT_NE(dht, std::string::npos);
    for (size_t i = dht + 5; i < dht + 21; ++i) badTable[i] = char(255);
    EXPECT_SCENE_ERROR_CONTAINING(readImage(writeFile("dht.jpg", badTable)), "dht.jpg",
                                  "corrupt JPEG", "Huffman table");
}

TEST_F(ImageIoTest, RadianceHdrHeaderErrors) {
    EXPECT_SCENE_ERROR_CONTAINING(
        readImage(writeFile("orient.hdr", std::string("#?RADIANCE\n\n+X 2 -Y 2\n") +
                                              std::string(16, char(100)))),
        "orient.hdr", "resolution line");
    EXPECT_SCENE_ERROR_CONTAINING(
        readImage(writeFile("huge.hdr", std::string("#?RADIANCE\n\n-Y 100000 +X 100000\n") +
                                            std::string(64, char(100)))),
        "huge.hdr", "100000 x 100000");
    EXPECT_SCENE_ERROR_CONTAINING(
        readImage(writeFile("format.hdr", std::string("#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n"))),
        "format.hdr", "32-bit_rle_xyze");
    EXPECT_SCENE_ERROR_CONTAINING(readImage(writeFile("nohead.hdr", std::string("#?RADIANCE\n"))),
                                  "nohead.hdr", "truncated");
}

TEST_F(ImageIoTest, RadianceHdrRunLengthScanlines) {
    // Width 8: "new" RLE. Per component: a run of 8 (136 = 128 + 8), or literals.
    std::string file = "#?RGBE\n\n+Y 2 +X 8\n";
    for (int row = 0; row < 2; ++row) {
        file += std::string{2, 2, 0, 8};
        file += std::string{char(136), char(128)};                       // R: 8 x 128
        file += std::string{8, 1, 2, 3, 4, 5, 6, 7, 8};                   // G: literals
        file += std::string{char(132), 0, 4, 16, 16, 16, 16};             // B: run 4 + literals
        file += std::string{char(136), char(129 + row)};                  // E
    }
    const Image image = readImage(writeFile("rle.hdr", file));
    ASSERT_EQ(image.width, 8);
    ASSERT_EQ(image.height, 2);
    // "+Y": the first scanline (exponent 129, scale 2^-7) is the bottom row.
    EXPECT_FLOAT_EQ(image.at(0, 1).r, 1.0f);
    EXPECT_FLOAT_EQ(image.at(3, 1).g, 4.0f / 128.0f);
    EXPECT_FLOAT_EQ(image.at(2, 1).b, 0.0f);
    EXPECT_FLOAT_EQ(image.at(5, 1).b, 16.0f / 128.0f);
    EXPECT_FLOAT_EQ(image.at(0, 0).r, 2.0f);
    EXPECT_FLOAT_EQ(image.at(7, 0).g, 16.0f / 128.0f);
    // A run longer than the scanline is corrupt.
    std::string bad = file;
    bad[bad.find(char(136))] = char(140);
    EXPECT_SCENE_ERROR_CONTAINING(readImage(writeFile("badrun.hdr", bad)), "badrun.hdr",
                                  "run overflows");
}

}  // namespace
}  // namespace pg
