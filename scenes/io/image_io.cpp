// Public entry points of image I/O: reads the file, identifies the format by its magic bytes,
// dispatches to stb_codec.cpp / exr_codec.cpp and enforces the policies of image_io.h
// (finite pixels only, clear messages, bounded sizes).
#include "scenes/io/image_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

#include "scenes/io/file_bytes.h"
#include "scenes/io/image_codecs.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

using image_detail::ImageFileFormat;

// Largest image file read into memory (1 GiB): far above any real texture.
constexpr uint64_t kMaxImageFileBytes = uint64_t(1) << 30;

std::vector<unsigned char> readWholeFile(const std::string& path) {
    return io_detail::readFileBytes(path, "image", kMaxImageFileBytes);
}

// Throws naming the first non-finite value, if any.
void requireFinitePixels(const Image& image) {
    size_t badCount = 0, firstBad = 0;
    for (size_t i = 0; i < image.rgb.size(); ++i) {
        if (!std::isfinite(image.rgb[i])) {
            if (badCount == 0) firstBad = i;
            ++badCount;
        }
    }
    if (badCount == 0) return;
    const size_t pixel = firstBad / 3;
    const int x = int(pixel % size_t(image.width)), y = int(pixel / size_t(image.width));
    const float value = image.rgb[firstBad];
    static const char* kChannelNames[3] = {"R", "G", "B"};
    throw SceneError(image.path + ": pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                     ") channel " + kChannelNames[firstBad % 3] + " is " +
                     (std::isnan(value) ? "NaN" : (value > 0 ? "+Inf" : "-Inf")) + " (" +
                     std::to_string(badCount) + " non-finite values in the image)");
}

void requireValidImage(const std::string& path, const Image& rgb) {
    if (rgb.width <= 0 || rgb.height <= 0)
        throw SceneError(path + ": cannot write an empty image (" + std::to_string(rgb.width) +
                         " x " + std::to_string(rgb.height) + ")");
    if (uint64_t(rgb.width) * uint64_t(rgb.height) > image_detail::kMaxImagePixels)
        throw SceneError(path + ": image of " + std::to_string(rgb.width) + " x " +
                         std::to_string(rgb.height) + " pixels is too large");
    const size_t expected = 3 * size_t(rgb.width) * size_t(rgb.height);
    if (rgb.rgb.size() != expected)
        throw SceneError(path + ": image holds " + std::to_string(rgb.rgb.size()) +
                         " floats, expected 3 * " + std::to_string(rgb.width) + " * " +
                         std::to_string(rgb.height) + " = " + std::to_string(expected));
}

}  // namespace

namespace image_detail {

ImageFileFormat detectImageFormat(const unsigned char* bytes, size_t size) {
    static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    static const unsigned char kExr[4] = {0x76, 0x2F, 0x31, 0x01};
    if (size >= 8 && std::memcmp(bytes, kPng, 8) == 0) return ImageFileFormat::Png;
    if (size >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF)
        return ImageFileFormat::Jpeg;
    if (size >= 4 && std::memcmp(bytes, kExr, 4) == 0) return ImageFileFormat::OpenExr;
    // Radiance files start with "#?RADIANCE" or "#?RGBE".
    if (size >= 2 && bytes[0] == '#' && bytes[1] == '?') return ImageFileFormat::RadianceHdr;
    return ImageFileFormat::Unknown;
}

const char* formatName(ImageFileFormat format) {
    switch (format) {
        case ImageFileFormat::Png: return "PNG";
        case ImageFileFormat::Jpeg: return "JPEG";
        case ImageFileFormat::RadianceHdr: return "Radiance HDR";
        case ImageFileFormat::OpenExr: return "OpenEXR";
        default: return "unknown";
    }
}

}  // namespace image_detail

float srgbToLinear(float encoded) {
    if (encoded <= 0.04045f) return encoded / 12.92f;
    return std::pow((encoded + 0.055f) / 1.055f, 2.4f);
}

float linearToSrgb(float linear) {
    if (linear <= 0.0031308f) return 12.92f * linear;
    return 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

Image readImage(const std::string& path, bool linearizeSrgb) {
    const std::vector<unsigned char> bytes = readWholeFile(path);
    const ImageFileFormat format = image_detail::detectImageFormat(bytes.data(), bytes.size());
    Image image;
    switch (format) {
        case ImageFileFormat::Png:
            image = image_detail::decodeWithStb(path, bytes, format, linearizeSrgb);
            break;
        case ImageFileFormat::Jpeg:
            image = image_detail::decodeJpeg(path, bytes, linearizeSrgb);
            break;
        case ImageFileFormat::RadianceHdr:
            image = image_detail::decodeRadianceHdr(path, bytes);
            break;
        case ImageFileFormat::OpenExr:
            image = image_detail::readExrMainImage(path, bytes);
            break;
        default:
            throw SceneError(path + ": not a PNG, JPEG, Radiance HDR or OpenEXR file (unknown "
                             "magic bytes)");
    }
    image.path = path;
    requireFinitePixels(image);
    return image;
}

void writeExr(const std::string& path, const Image& rgb, const std::vector<ExrLayer>& layers) {
    requireValidImage(path, rgb);
    std::set<std::string> names;
    const size_t pixelCount = size_t(rgb.width) * size_t(rgb.height);
    for (const ExrLayer& layer : layers) {
        if (layer.name.empty()) throw SceneError(path + ": EXR layer with an empty name");
        if (layer.name.find('.') != std::string::npos)
            throw SceneError(path + ": EXR layer name '" + layer.name + "' must not contain '.'");
        if (!names.insert(layer.name).second)
            throw SceneError(path + ": EXR layer '" + layer.name + "' given twice");
        if (layer.channels != 1 && layer.channels != 3)
            throw SceneError(path + ": EXR layer '" + layer.name + "' has " +
                             std::to_string(layer.channels) + " channels (must be 1 or 3)");
        if (layer.values.size() != size_t(layer.channels) * pixelCount)
            throw SceneError(path + ": EXR layer '" + layer.name + "' holds " +
                             std::to_string(layer.values.size()) + " values, expected " +
                             std::to_string(size_t(layer.channels) * pixelCount));
    }
    image_detail::writeExrFile(path, rgb, layers);
}

std::vector<ExrLayer> readExrLayers(const std::string& path, int* width, int* height) {
    const std::vector<unsigned char> bytes = readWholeFile(path);
    if (image_detail::detectImageFormat(bytes.data(), bytes.size()) != ImageFileFormat::OpenExr)
        throw SceneError(path + ": not an OpenEXR file (bad magic bytes)");
    return image_detail::readExrNamedLayers(path, bytes, width, height);
}

void writePngPreview(const std::string& path, const Image& rgb, float exposureStops) {
    requireValidImage(path, rgb);
    if (!std::isfinite(exposureStops))
        throw SceneError(path + ": PNG preview exposure must be finite");
    const float scale = std::exp2(exposureStops);
    std::vector<unsigned char> rgb8(rgb.rgb.size());
    for (size_t i = 0; i < rgb.rgb.size(); ++i) {
        float v = rgb.rgb[i] * scale;
        if (std::isnan(v)) v = 0.0f;
        v = std::clamp(v, 0.0f, 1.0f);
        rgb8[i] = (unsigned char)(std::lround(linearToSrgb(v) * 255.0f));
    }
    image_detail::encodePngWithStb(path, rgb.width, rgb.height, rgb8);
}

}  // namespace pg
