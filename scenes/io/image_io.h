// Reading and writing images: PNG/JPEG/HDR (stb) and OpenEXR (OpenEXR 3). Readers return
// linear RGB (sRGB-encoded 8-bit formats are linearised); every failure throws SceneError with
// the path and the reason, and non-finite pixels are reported, never silently kept.
#pragma once

#include <string>
#include <vector>

#include "scenes/scene.h"

namespace pg {

// Reads PNG, JPEG, HDR (Radiance) or EXR, chosen by content (magic bytes), not extension.
// `linearizeSrgb`: for 8-bit formats, undo the sRGB curve (true for colour textures).
// Grey images are replicated to RGB and alpha is dropped. 16-bit PNGs are read at full
// precision (divided by 65535, then linearised like 8-bit ones). EXR: channels R, G, B, or
// Y (luminance, also luminance-chroma) when there is no R/G/B; data windows not starting at
// (0, 0) are handled. Returns Image with `path` set.
// Throws SceneError "<path>: <reason>" when the file is missing, empty, truncated, corrupt,
// of an unknown format, larger than 2^27 pixels, or contains a NaN/Inf value (the message
// names the first such pixel and channel and how many there are; NaN/Inf is never kept).
Image readImage(const std::string& path, bool linearizeSrgb = true);

// An extra named layer in an EXR file, e.g. "variance" (channels variance.R/G/B), "albedo",
// "normal". `channels` is 1 or 3; `values` holds channels * width * height floats,
// interleaved per pixel in the same order as Image::rgb (rows top to bottom).
struct ExrLayer {
    std::string name;
    int channels = 3;
    std::vector<float> values;
};

// Writes RGB float (32-bit) EXR with the main image as R, G, B and each layer as
// <name>.R/G/B (or <name>.Y for one channel). ZIP (lossless) compression; non-finite values
// are written as they are (it is the renderer's output). Throws SceneError on I/O failure or
// invalid input (empty image, rgb size != 3 * width * height, a layer with 0/2/4+ channels,
// a wrong value count, an empty, duplicate or dotted layer name).
void writeExr(const std::string& path, const Image& rgb, const std::vector<ExrLayer>& layers = {});

// Reads the extra layers of an EXR file written by writeExr (or any file whose channels are
// named "<layer>.R/G/B" or "<layer>.Y"), sorted by name. Channels of other shapes (e.g. a
// lone "<layer>.Z") are skipped. `width`/`height` (optional) receive the image size.
// Throws SceneError on an unreadable file. Non-finite values are kept (this is for tests and
// tools that inspect render outputs, not for textures).
std::vector<ExrLayer> readExrLayers(const std::string& path, int* width = nullptr,
                                    int* height = nullptr);

// Writes an 8-bit sRGB PNG preview: exposure 2^exposureStops, clamp, sRGB curve.
// NaN pixels become 0 (black). Throws SceneError on invalid input or I/O failure.
void writePngPreview(const std::string& path, const Image& rgb, float exposureStops = 0.0f);

// The sRGB transfer function (IEC 61966-2-1) and its inverse, for values in [0, 1].
float srgbToLinear(float encoded);
float linearToSrgb(float linear);

}  // namespace pg
