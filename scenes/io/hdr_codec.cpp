// Radiance RGBE (.hdr / .pic) decoding. Written here rather than taken from stb_image because
// stb fills a truncated file with zeros silently; this decoder reports truncation, bad
// run-length data and oversized headers with the file name, and never reads out of bounds.
// Format: text header ("#?RADIANCE" or "#?RGBE", FORMAT=32-bit_rle_rgbe, other lines ignored),
// an empty line, the resolution line "-Y H +X W" (or "+Y H +X W", bottom-up), then scanlines
// either flat (4 bytes per pixel) or "new" run-length encoded (2, 2, W >> 8, W & 255, then the
// four components one after another, each as runs and literal dumps).
#include <cmath>
#include <cstdio>
#include <cstring>

#include "scenes/io/image_codecs.h"
#include "scenes/scene_error.h"

namespace pg::image_detail {
namespace {

class ByteReader {
public:
    ByteReader(const std::string& path, const std::vector<unsigned char>& bytes)
        : path_(path), bytes_(bytes) {}
    size_t remaining() const { return bytes_.size() - position_; }
    unsigned char next(const char* what) {
        if (position_ >= bytes_.size())
            throw SceneError(path_ + ": Radiance HDR file is truncated (" + what + ")");
        return bytes_[position_++];
    }
    // One header line without its '\n'; throws if the header never ends.
    std::string line() {
        std::string text;
        while (true) {
            const unsigned char c = next("in the header");
            if (c == '\n') return text;
            text.push_back(char(c));
            if (text.size() > 4096) throw SceneError(path_ + ": Radiance HDR header line too long");
        }
    }

private:
    const std::string& path_;
    const std::vector<unsigned char>& bytes_;
    size_t position_ = 0;
};

// Bruce Walter's / Greg Ward's RGBE to float: mantissa * 2^(exponent - 136), 0 when e == 0.
void rgbeToFloat(const unsigned char* rgbe, float* rgb) {
    if (rgbe[3] == 0) {
        rgb[0] = rgb[1] = rgb[2] = 0.0f;
        return;
    }
    const float scale = std::ldexp(1.0f, int(rgbe[3]) - (128 + 8));
    for (int c = 0; c < 3; ++c) rgb[c] = float(rgbe[c]) * scale;
}

// Decodes one "new RLE" scanline of `width` pixels into `scanline` (4 * width bytes).
void readRleScanline(ByteReader& reader, const std::string& path, int width, int row,
                     unsigned char* scanline) {
    for (int component = 0; component < 4; ++component) {
        int x = 0;
        while (x < width) {
            int count = reader.next("in run-length data");
            if (count > 128) {
                count -= 128;
                if (count > width - x)
                    throw SceneError(path + ": Radiance HDR run overflows scanline " +
                                     std::to_string(row));
                const unsigned char value = reader.next("in run-length data");
                for (int i = 0; i < count; ++i) scanline[4 * (x++) + component] = value;
            } else {
                if (count == 0 || count > width - x)
                    throw SceneError(path + ": Radiance HDR has bad literal run (" +
                                     std::to_string(count) + ") in scanline " +
                                     std::to_string(row));
                for (int i = 0; i < count; ++i)
                    scanline[4 * (x++) + component] = reader.next("in run-length data");
            }
        }
    }
}

}  // namespace

Image decodeRadianceHdr(const std::string& path, const std::vector<unsigned char>& bytes) {
    ByteReader reader(path, bytes);
    const std::string magic = reader.line();
    if (magic.rfind("#?RADIANCE", 0) != 0 && magic.rfind("#?RGBE", 0) != 0)
        throw SceneError(path + ": not a Radiance HDR file (first line '" + magic.substr(0, 40) +
                         "')");
    // Header lines up to an empty line.
    while (true) {
        const std::string headerLine = reader.line();
        if (headerLine.empty()) break;
        if (headerLine.rfind("FORMAT=", 0) == 0 && headerLine != "FORMAT=32-bit_rle_rgbe")
            throw SceneError(path + ": unsupported Radiance HDR " + headerLine +
                             " (only 32-bit_rle_rgbe)");
    }
    const std::string resolution = reader.line();
    char ySign = 0, yAxis = 0, xSign = 0, xAxis = 0;
    long long height = 0, width = 0;
    char trailing = 0;
    if (std::sscanf(resolution.c_str(), " %c%c %lld %c%c %lld %c", &ySign, &yAxis, &height,
                    &xSign, &xAxis, &width, &trailing) != 6 ||
        yAxis != 'Y' || xAxis != 'X' || (ySign != '-' && ySign != '+') || xSign != '+')
        throw SceneError(path + ": unsupported Radiance HDR resolution line '" +
                         resolution.substr(0, 60) + "' (expected '-Y H +X W' or '+Y H +X W')");
    if (width <= 0 || height <= 0 || width > (1 << 24) || height > (1 << 24) ||
        uint64_t(width) * uint64_t(height) > kMaxImagePixels)
        throw SceneError(path + ": Radiance HDR header claims an image of " +
                         std::to_string(width) + " x " + std::to_string(height) +
                         " pixels (limit " + std::to_string(kMaxImagePixels) + " pixels)");
    // The smallest possible encoding of a scanline bounds what the file can hold, so a header
    // claiming more pixels than the data can carry fails before any allocation.
    const uint64_t minimumRleLine = 4 + 8 * ((uint64_t(width) + 126) / 127);
    const uint64_t minimumLine = std::min<uint64_t>(4 * uint64_t(width), minimumRleLine);
    if (minimumLine * uint64_t(height) > reader.remaining())
        throw SceneError(path + ": Radiance HDR file is truncated (" +
                         std::to_string(reader.remaining()) + " bytes of pixel data cannot hold " +
                         std::to_string(width) + " x " + std::to_string(height) + " pixels)");

    Image image;
    image.path = path;
    image.width = int(width);
    image.height = int(height);
    image.rgb.resize(3 * size_t(width) * size_t(height));
    std::vector<unsigned char> scanline(4 * size_t(width));
    for (int row = 0; row < image.height; ++row) {
        const bool rleAllowed = width >= 8 && width < 32768;
        unsigned char head[4];
        for (int i = 0; i < 4; ++i) head[i] = reader.next("in pixel data");
        if (rleAllowed && head[0] == 2 && head[1] == 2 && (head[2] & 0x80) == 0) {
            const int encodedWidth = (int(head[2]) << 8) | int(head[3]);
            if (encodedWidth != image.width)
                throw SceneError(path + ": Radiance HDR scanline " + std::to_string(row) +
                                 " has length " + std::to_string(encodedWidth) + ", expected " +
                                 std::to_string(image.width));
            readRleScanline(reader, path, image.width, row, scanline.data());
        } else {
            std::memcpy(scanline.data(), head, 4);
            for (size_t i = 4; i < scanline.size(); ++i) scanline[i] = reader.next("in pixel data");
        }
        // "-Y": the first scanline is the top row; "+Y": the bottom row.
        const int y = ySign == '-' ? row : image.height - 1 - row;
        float* out = &image.rgb[3 * size_t(y) * size_t(width)];
        for (int x = 0; x < image.width; ++x) rgbeToFloat(&scanline[4 * size_t(x)], out + 3 * x);
    }
    return image;
}

}  // namespace pg::image_detail
