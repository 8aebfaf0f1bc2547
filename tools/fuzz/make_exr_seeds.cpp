// Writes small OpenEXR seeds for fuzz_image with OpenEXR itself, one per layout the reader must
// accept: scanline files with every compression method (a gradient, and a constant image, which
// compresses the most), tiled files with one level, mipmaps and ripmaps in both rounding modes,
// luminance-chroma (subsampled channels) and a two-part file. tests/io/exr_layout_test.cpp
// reads them all back. Not part of the build (it needs OpenEXR's headers, which only the scenes
// library sees); make the seeds with
//   g++ -std=c++20 -I/usr/include/OpenEXR -I/usr/include/Imath tools/fuzz/make_exr_seeds.cpp \
//       -lOpenEXR -lImath -o /tmp/make_exr_seeds && /tmp/make_exr_seeds tools/fuzz/corpus/fuzz_image
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfMultiPartOutputFile.h>
#include <ImfOutputFile.h>
#include <ImfOutputPart.h>
#include <ImfPartType.h>
#include <ImfRgbaFile.h>
#include <ImfTiledOutputFile.h>

#include <cstdio>
#include <string>
#include <vector>

namespace {

// Half RGB pixels: a gradient, or a constant if `constant`.
std::vector<Imf::Rgba> pixels(int width, int height, bool constant) {
    std::vector<Imf::Rgba> result(size_t(width) * size_t(height));
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            Imf::Rgba& p = result[size_t(y) * size_t(width) + size_t(x)];
            p.r = constant ? 0.25f : float(x) / float(width);
            p.g = constant ? 0.5f : float(y) / float(height);
            p.b = constant ? 0.75f : float(x + y) / float(width + height);
            p.a = 1.0f;
        }
    return result;
}

Imf::FrameBuffer rgbFrameBuffer(std::vector<Imf::Rgba>& data, int width) {
    Imf::FrameBuffer frameBuffer;
    char* base = reinterpret_cast<char*>(data.data());
    const size_t xStride = sizeof(Imf::Rgba), yStride = xStride * size_t(width);
    frameBuffer.insert("R", Imf::Slice(Imf::HALF, base + offsetof(Imf::Rgba, r), xStride, yStride));
    frameBuffer.insert("G", Imf::Slice(Imf::HALF, base + offsetof(Imf::Rgba, g), xStride, yStride));
    frameBuffer.insert("B", Imf::Slice(Imf::HALF, base + offsetof(Imf::Rgba, b), xStride, yStride));
    return frameBuffer;
}

Imf::Header rgbHeader(int width, int height, Imf::Compression compression) {
    Imf::Header header(width, height);
    header.compression() = compression;
    for (const char* name : {"R", "G", "B"}) header.channels().insert(name, Imf::Channel(Imf::HALF));
    return header;
}

void writeScanline(const std::string& path, int width, int height, Imf::Compression compression,
                   bool constant) {
    std::vector<Imf::Rgba> data = pixels(width, height, constant);
    Imf::OutputFile file(path.c_str(), rgbHeader(width, height, compression));
    file.setFrameBuffer(rgbFrameBuffer(data, width));
    file.writePixels(height);
}

void writeTiled(const std::string& path, int width, int height, Imf::LevelMode levelMode,
                Imf::LevelRoundingMode rounding) {
    Imf::Header header = rgbHeader(width, height, Imf::ZIP_COMPRESSION);
    header.setTileDescription(Imf::TileDescription(4, 4, levelMode, rounding));
    Imf::TiledOutputFile file(path.c_str(), header);
    for (int ly = 0; ly < file.numYLevels(); ++ly) {
        for (int lx = 0; lx < file.numXLevels(); ++lx) {
            if (!file.isValidLevel(lx, ly)) continue;
            const int w = file.levelWidth(lx), h = file.levelHeight(ly);
            std::vector<Imf::Rgba> data = pixels(w, h, false);
            file.setFrameBuffer(rgbFrameBuffer(data, w));
            file.writeTiles(0, file.numXTiles(lx) - 1, 0, file.numYTiles(ly) - 1, lx, ly);
        }
    }
}

void writeLuminanceChroma(const std::string& path, int width, int height) {
    std::vector<Imf::Rgba> data = pixels(width, height, false);
    Imf::RgbaOutputFile file(path.c_str(), width, height, Imf::WRITE_YC, 1.0f,
                             Imath::V2f(0, 0), 1.0f, Imf::INCREASING_Y, Imf::PIZ_COMPRESSION);
    file.setFrameBuffer(data.data(), 1, size_t(width));
    file.writePixels(height);
}

void writeTwoParts(const std::string& path, int width, int height) {
    std::vector<Imf::Header> headers = {rgbHeader(width, height, Imf::ZIP_COMPRESSION),
                                        rgbHeader(width, height, Imf::RLE_COMPRESSION)};
    headers[0].setName("beauty");
    headers[0].setType(Imf::SCANLINEIMAGE);
    headers[1].setName("albedo");
    headers[1].setType(Imf::SCANLINEIMAGE);
    Imf::MultiPartOutputFile file(path.c_str(), headers.data(), int(headers.size()));
    for (int part = 0; part < 2; ++part) {
        std::vector<Imf::Rgba> data = pixels(width, height, part == 1);
        Imf::OutputPart out(file, part);
        out.setFrameBuffer(rgbFrameBuffer(data, width));
        out.writePixels(height);
    }
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_exr_seeds OUTPUT_DIRECTORY\n");
        return 2;
    }
    const std::string dir = std::string(argv[1]) + "/";
    const char* names[10] = {"none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a",
                             "dwaa", "dwab"};
    for (int c = 0; c < 10; ++c) {
        const auto compression = Imf::Compression(c);
        writeScanline(dir + "exr-scanline-" + names[c] + ".exr", 7, 40, compression, false);
        // Constant images, as large as keeps each seed within a few kilobytes.
        const bool blockLimited = c == 1 || c == 2 || c == 6 || c == 7;  // RLE, ZIPS, B44(A)
        if (c != 0)
            writeScanline(dir + "exr-constant-" + names[c] + ".exr", blockLimited ? 32 : 64,
                          blockLimited ? 48 : 300, compression, true);
    }
    writeTiled(dir + "exr-tiled-one-level.exr", 9, 6, Imf::ONE_LEVEL, Imf::ROUND_DOWN);
    writeTiled(dir + "exr-tiled-mipmap-down.exr", 9, 6, Imf::MIPMAP_LEVELS, Imf::ROUND_DOWN);
    writeTiled(dir + "exr-tiled-mipmap-up.exr", 9, 6, Imf::MIPMAP_LEVELS, Imf::ROUND_UP);
    writeTiled(dir + "exr-tiled-ripmap-down.exr", 9, 6, Imf::RIPMAP_LEVELS, Imf::ROUND_DOWN);
    writeTiled(dir + "exr-tiled-ripmap-up.exr", 9, 6, Imf::RIPMAP_LEVELS, Imf::ROUND_UP);
    writeLuminanceChroma(dir + "exr-luminance-chroma.exr", 10, 6);
    writeTwoParts(dir + "exr-two-parts.exr", 5, 3);
    return 0;
}
