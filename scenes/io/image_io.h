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
Image readImage(const std::string& path, bool linearizeSrgb = true);

// An extra named layer in an EXR file, e.g. "variance" (channels variance.R/G/B), "albedo",
// "normal". `channels` is 1 or 3; `values` holds channels * width * height floats.
struct ExrLayer {
    std::string name;
    int channels = 3;
    std::vector<float> values;
};

// Writes RGB float (32-bit) EXR with the main image as R, G, B and each layer as
// <name>.R/G/B (or <name>.Y for one channel). Throws SceneError on I/O failure.
void writeExr(const std::string& path, const Image& rgb, const std::vector<ExrLayer>& layers = {});

// Writes an 8-bit sRGB PNG preview: exposure 2^exposureStops, clamp, sRGB curve.
void writePngPreview(const std::string& path, const Image& rgb, float exposureStops = 0.0f);

}  // namespace pg
