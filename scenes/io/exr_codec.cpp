// OpenEXR 3 reading (any channel set: R/G/B, Y, luminance-chroma, named layers) and writing
// (32-bit float R, G, B plus layers). Every OpenEXR exception becomes a SceneError with the path.
// Files are read from memory, after checkExrLayout has validated every size their headers claim
// against the bytes actually there, so OpenEXR never allocates for data the file cannot hold.
#include <algorithm>
#include <cstring>
#include <map>
#include <mutex>
#include <set>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <Iex.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfRgbaFile.h>

#include "scenes/io/exr_layout_check.h"
#include "scenes/io/image_codecs.h"
#include "scenes/scene_error.h"

namespace pg::image_detail {
namespace {

// OpenEXR sizes some tables (line offsets, tiles) from the header before reading pixels; its
// own sanity check rejects absurd headers once a maximum is set. 2^16 per axis, together
// with checkedSize's pixel limit, keeps allocations bounded for any header.
void limitHeaderSizes() {
    static std::once_flag once;
    std::call_once(once, [] {
        Imf::Header::setMaxImageSize(1 << 16, 1 << 16);
        Imf::Header::setMaxTileSize(1 << 16, 1 << 16);
    });
}

// OpenEXR input from the file's bytes already in memory (the bytes checkExrLayout validated).
class MemoryInputStream : public Imf::IStream {
  public:
    MemoryInputStream(const std::string& path, const std::vector<unsigned char>& bytes)
        : Imf::IStream(path.c_str()), bytes_(bytes) {}

    bool read(char c[], int n) override {
        if (n < 0 || position_ > bytes_.size() || uint64_t(n) > bytes_.size() - position_)
            throw Iex::InputExc("unexpected end of file");
        if (n > 0) std::memcpy(c, bytes_.data() + position_, size_t(n));
        position_ += uint64_t(n);
        return position_ < bytes_.size();
    }
    uint64_t tellg() override { return position_; }
    void seekg(uint64_t position) override { position_ = position; }

  private:
    const std::vector<unsigned char>& bytes_;
    uint64_t position_ = 0;
};

// Checks the data window and returns width and height; throws on empty or oversized images.
void checkedSize(const std::string& path, const Imath::Box2i& dataWindow, int* width, int* height) {
    const int64_t w = int64_t(dataWindow.max.x) - int64_t(dataWindow.min.x) + 1;
    const int64_t h = int64_t(dataWindow.max.y) - int64_t(dataWindow.min.y) + 1;
    if (w <= 0 || h <= 0 || uint64_t(w) * uint64_t(h) > kMaxImagePixels)
        throw SceneError(path + ": OpenEXR data window is " + std::to_string(w) + " x " +
                         std::to_string(h) + " pixels (must be non-empty and at most " +
                         std::to_string(kMaxImagePixels) + " pixels)");
    *width = int(w);
    *height = int(h);
}

// Adds a FLOAT slice reading/writing `channelCount`-interleaved floats, component `component`.
void addFloatSlice(Imf::FrameBuffer& frameBuffer, const std::string& channelName, float* base,
                   const Imath::Box2i& dataWindow, int channelCount, int component) {
    const size_t xStride = sizeof(float) * size_t(channelCount);
    const size_t yStride = xStride * size_t(dataWindow.max.x - dataWindow.min.x + 1);
    frameBuffer.insert(channelName, Imf::Slice::Make(Imf::FLOAT, base + component, dataWindow,
                                                     xStride, yStride));
}

std::string channelListText(const Imf::ChannelList& channels) {
    std::string text;
    for (auto it = channels.begin(); it != channels.end(); ++it) {
        if (!text.empty()) text += ", ";
        text += it.name();
    }
    return text.empty() ? std::string("none") : text;
}

Image readLuminanceChroma(const std::string& path, const std::vector<unsigned char>& bytes) {
    MemoryInputStream stream(path, bytes);
    Imf::RgbaInputFile file(stream);
    const Imath::Box2i dataWindow = file.dataWindow();
    Image image;
    checkedSize(path, dataWindow, &image.width, &image.height);
    std::vector<Imf::Rgba> pixels(size_t(image.width) * size_t(image.height));
    Imf::Rgba* base = pixels.data() - dataWindow.min.x - int64_t(dataWindow.min.y) * image.width;
    file.setFrameBuffer(base, 1, size_t(image.width));
    file.readPixels(dataWindow.min.y, dataWindow.max.y);
    image.rgb.resize(3 * pixels.size());
    for (size_t i = 0; i < pixels.size(); ++i) {
        image.rgb[3 * i + 0] = float(pixels[i].r);
        image.rgb[3 * i + 1] = float(pixels[i].g);
        image.rgb[3 * i + 2] = float(pixels[i].b);
    }
    return image;
}

Image readRgbChannels(const std::string& path, const std::vector<unsigned char>& bytes) {
    MemoryInputStream stream(path, bytes);
    Imf::InputFile file(stream);
    const Imf::Header& header = file.header();
    const Imath::Box2i dataWindow = header.dataWindow();
    const Imf::ChannelList& channels = header.channels();
    const bool hasR = channels.findChannel("R"), hasG = channels.findChannel("G"),
               hasB = channels.findChannel("B");
    if (!hasR && !hasG && !hasB) {
        if (channels.findChannel("Y")) return readLuminanceChroma(path, bytes);
        throw SceneError(path + ": OpenEXR file has neither R, G, B nor Y channels (channels: " +
                         channelListText(channels) + ")");
    }
    if (!(hasR && hasG && hasB))
        throw SceneError(path + ": OpenEXR file has only some of the R, G, B channels (channels: " +
                         channelListText(channels) + ")");
    for (const char* name : {"R", "G", "B"}) {
        const Imf::Channel* channel = channels.findChannel(name);
        if (channel->xSampling != 1 || channel->ySampling != 1)
            throw SceneError(path + ": OpenEXR channel " + name + " is subsampled (unsupported)");
    }
    Image image;
    checkedSize(path, dataWindow, &image.width, &image.height);
    image.rgb.assign(3 * size_t(image.width) * size_t(image.height), 0.0f);
    Imf::FrameBuffer frameBuffer;
    addFloatSlice(frameBuffer, "R", image.rgb.data(), dataWindow, 3, 0);
    addFloatSlice(frameBuffer, "G", image.rgb.data(), dataWindow, 3, 1);
    addFloatSlice(frameBuffer, "B", image.rgb.data(), dataWindow, 3, 2);
    file.setFrameBuffer(frameBuffer);
    file.readPixels(dataWindow.min.y, dataWindow.max.y);
    return image;
}

}  // namespace

Image readExrMainImage(const std::string& path, const std::vector<unsigned char>& bytes) {
    limitHeaderSizes();
    checkExrLayout(path, bytes.data(), bytes.size());
    try {
        Image image = readRgbChannels(path, bytes);
        image.path = path;
        return image;
    } catch (const SceneError&) {
        throw;
    } catch (const std::exception& e) {
        throw SceneError(path + ": cannot read OpenEXR file (" + e.what() + ")");
    }
}

std::vector<ExrLayer> readExrNamedLayers(const std::string& path,
                                         const std::vector<unsigned char>& bytes, int* width,
                                         int* height) {
    limitHeaderSizes();
    checkExrLayout(path, bytes.data(), bytes.size());
    try {
        MemoryInputStream stream(path, bytes);
        Imf::InputFile file(stream);
        const Imf::Header& header = file.header();
        const Imath::Box2i dataWindow = header.dataWindow();
        int w = 0, h = 0;
        checkedSize(path, dataWindow, &w, &h);
        if (width) *width = w;
        if (height) *height = h;
        // Group channels "<layer>.<suffix>" by layer name.
        std::map<std::string, std::set<std::string>> suffixesByLayer;
        for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
            const std::string name = it.name();
            const size_t dot = name.rfind('.');
            if (dot == std::string::npos || dot == 0) continue;
            if (it.channel().xSampling != 1 || it.channel().ySampling != 1) continue;
            suffixesByLayer[name.substr(0, dot)].insert(name.substr(dot + 1));
        }
        std::vector<ExrLayer> layers;
        for (const auto& [layerName, suffixes] : suffixesByLayer) {
            ExrLayer layer;
            layer.name = layerName;
            std::vector<std::string> components;
            if (suffixes.count("R") && suffixes.count("G") && suffixes.count("B")) {
                components = {"R", "G", "B"};
            } else if (suffixes.count("Y")) {
                components = {"Y"};
            } else {
                continue;
            }
            layer.channels = int(components.size());
            layer.values.assign(size_t(layer.channels) * size_t(w) * size_t(h), 0.0f);
            layers.push_back(std::move(layer));
            ExrLayer& stored = layers.back();
            Imf::FrameBuffer frameBuffer;
            for (size_t c = 0; c < components.size(); ++c)
                addFloatSlice(frameBuffer, layerName + "." + components[c], stored.values.data(),
                              dataWindow, stored.channels, int(c));
            file.setFrameBuffer(frameBuffer);
            file.readPixels(dataWindow.min.y, dataWindow.max.y);
        }
        return layers;
    } catch (const SceneError&) {
        throw;
    } catch (const std::exception& e) {
        throw SceneError(path + ": cannot read OpenEXR file (" + e.what() + ")");
    }
}

void writeExrFile(const std::string& path, const Image& rgb, const std::vector<ExrLayer>& layers) {
    try {
        Imf::Header header(rgb.width, rgb.height);
        header.compression() = Imf::ZIP_COMPRESSION;
        const Imath::Box2i dataWindow = header.dataWindow();
        Imf::FrameBuffer frameBuffer;
        // OpenEXR's slices take non-const pointers even for writing; nothing is modified.
        float* main = const_cast<float*>(rgb.rgb.data());
        const char* rgbNames[3] = {"R", "G", "B"};
        for (int c = 0; c < 3; ++c) {
            header.channels().insert(rgbNames[c], Imf::Channel(Imf::FLOAT));
            addFloatSlice(frameBuffer, rgbNames[c], main, dataWindow, 3, c);
        }
        for (const ExrLayer& layer : layers) {
            float* values = const_cast<float*>(layer.values.data());
            for (int c = 0; c < layer.channels; ++c) {
                const std::string name =
                    layer.name + "." + (layer.channels == 1 ? std::string("Y") : rgbNames[c]);
                header.channels().insert(name, Imf::Channel(Imf::FLOAT));
                addFloatSlice(frameBuffer, name, values, dataWindow, layer.channels, c);
            }
        }
        Imf::OutputFile file(path.c_str(), header);
        file.setFrameBuffer(frameBuffer);
        file.writePixels(rgb.height);
    } catch (const std::exception& e) {
        throw SceneError(path + ": cannot write OpenEXR file (" + e.what() + ")");
    }
}

}  // namespace pg::image_detail
