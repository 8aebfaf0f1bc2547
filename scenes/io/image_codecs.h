// Internal to scenes/io: the format-specific halves of image_io.cpp. stb (PNG, JPEG) lives in
// stb_codec.cpp, Radiance HDR in hdr_codec.cpp, OpenEXR in exr_codec.cpp; image_io.cpp reads
// the file, sniffs the magic bytes, dispatches here and checks the result. Not for use outside
// scenes/io.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "scenes/io/image_io.h"
#include "scenes/scene.h"

namespace pg::image_detail {

// Largest image (in pixels) any reader accepts: 2^27 pixels is a 16k x 8k texture, 1.5 GiB as
// float RGB. Headers claiming more are rejected before anything is allocated.
constexpr uint64_t kMaxImagePixels = uint64_t(1) << 27;

enum class ImageFileFormat { Png, Jpeg, RadianceHdr, OpenExr, Unknown };

// Identifies the format from the first bytes of the file (`size` may be small or zero).
ImageFileFormat detectImageFormat(const unsigned char* bytes, size_t size);

// Human-readable name of a format, for messages ("PNG", "OpenEXR", ...).
const char* formatName(ImageFileFormat format);

// Decodes a JPEG held in memory with libjpeg-turbo (jpeg_codec.cpp) to RGB (grey is
// replicated); 8-bit values are divided by 255 and, if `linearizeSrgb`, passed through the
// inverse sRGB curve. `path` is only used in messages. Throws SceneError if the marker
// structure is broken (truncated, stray bytes, corrupt or missing Huffman tables, a frame
// larger than its coded data can hold), libjpeg reports an error or corrupt data, or the
// header claims more than kMaxImagePixels.
Image decodeJpeg(const std::string& path, const std::vector<unsigned char>& bytes,
                 bool linearizeSrgb);

// Decodes a PNG held in memory with stb_image. Returns RGB (grey is replicated, alpha
// dropped). 8/16-bit data is divided by 255/65535 and, if `linearizeSrgb`, passed through the
// inverse sRGB curve. `path` is only used in messages; `format` must be Png. Throws
// SceneError on any decoding failure, a broken chunk structure (a chunk beyond the end of the
// file, no IEND, less IDAT data than the image needs) or an oversized header.
Image decodeWithStb(const std::string& path, const std::vector<unsigned char>& bytes,
                    ImageFileFormat format, bool linearizeSrgb);

// Writes 8-bit RGB as baseline JPEG with the given quality (1..100). Not part of the public
// API (the renderer writes EXR and PNG); the io tests use it to make JPEG inputs.
void encodeJpegWithStb(const std::string& path, int width, int height,
                       const std::vector<unsigned char>& rgb8, int quality);

// Decodes a Radiance RGBE file held in memory (hdr_codec.cpp); values are returned linear, as
// stored. Throws SceneError on truncation, bad run-length data, unsupported orientation or
// oversized headers.
Image decodeRadianceHdr(const std::string& path, const std::vector<unsigned char>& bytes);

// Writes 8-bit RGB (`rgb8` holds 3 * width * height bytes, rows top to bottom) as PNG.
// Throws SceneError if the file cannot be written.
void encodePngWithStb(const std::string& path, int width, int height,
                      const std::vector<unsigned char>& rgb8);

// Reads the main image of an OpenEXR file held in memory (`bytes`, the whole file; `path` is
// only used in messages): channels R, G, B if present, otherwise luminance (Y, or Y/RY/BY
// luminance-chroma) converted to RGB. Throws SceneError if the file is unreadable, fails the
// layout check of exr_layout_check.h, has no usable channels or is larger than kMaxImagePixels.
Image readExrMainImage(const std::string& path, const std::vector<unsigned char>& bytes);

// Reads every layer "<name>.R/G/B" (3 channels) or "<name>.Y" (1 channel) of an OpenEXR file
// held in memory (see readExrLayers in image_io.h and readExrMainImage above).
std::vector<ExrLayer> readExrNamedLayers(const std::string& path,
                                         const std::vector<unsigned char>& bytes, int* width,
                                         int* height);

// Writes RGB float EXR plus layers (see writeExr in image_io.h); inputs already validated.
void writeExrFile(const std::string& path, const Image& rgb, const std::vector<ExrLayer>& layers);

}  // namespace pg::image_detail
