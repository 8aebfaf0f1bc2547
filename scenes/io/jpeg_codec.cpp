// JPEG decoding with libjpeg-turbo (Debian libjpeg62-turbo-dev). The structure of the file is
// checked first (validateJpegStructure); libjpeg's errors and its warnings about corrupt data
// (premature end, bad Huffman codes, extraneous bytes) become SceneErrors naming the file.
// stb_image's JPEG decoder (2022-09), used before, had undefined behaviour on corrupt
// entropy-coded data that no structural check can rule out (fuzz_image: a bit-buffer shift by
// 32 when a marker cuts a scan short), so it is no longer used for decoding.
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <new>
#include <string>
#include <vector>

#include <jpeglib.h>
#include <jerror.h>

#include "scenes/io/image_codecs.h"
#include "scenes/scene_error.h"

namespace pg::image_detail {
namespace {

// Walks the JPEG marker segments before the decoder sees the data and rejects, with a message
// naming the byte: a truncated file (no end-of-image marker; decoders pad missing data with
// zeros), stray bytes between segments, a Huffman table with more than 256 codes, a scan that
// selects a Huffman table no DHT segment defined, and a frame larger than its entropy-coded
// data can code. Every 8 x 8 block of a component at full resolution costs at least one bit
// of entropy-coded data (its DC code), so an image of up to kMaxImagePixels (larger ones are
// left to the caller's size check) must have at least width * height / 512 such bytes; a
// 300-byte file claiming 8000 x 8000 would otherwise be decoded in full (8 s). These checks
// were written against stb_image (2022-09), whose JPEG decoder overflowed its tables on the
// middle two; libjpeg-turbo rejects those itself, the messages here are clearer.
void validateJpegStructure(const std::string& path, const std::vector<unsigned char>& bytes) {
    const size_t size = bytes.size();
    auto fail = [&](const std::string& message, size_t offset) {
        throw SceneError(path + ": corrupt JPEG (" + message + " at byte " +
                         std::to_string(offset) + ")");
    };
    auto truncated = [&]() {
        throw SceneError(path + ": JPEG file is truncated (no end-of-image marker)");
    };
    size_t position = 2;  // after SOI (FF D8), checked by the caller's magic test
    uint64_t width = 0, height = 0, entropyCodedBytes = 0;
    bool progressive = false;
    bool dcTableDefined[4] = {false, false, false, false};
    bool acTableDefined[4] = {false, false, false, false};
    auto requireEnoughData = [&]() {
        if (width * height > kMaxImagePixels || width * height <= entropyCodedBytes * 512) return;
        throw SceneError(path + ": corrupt JPEG (a " + std::to_string(width) + " x " +
                         std::to_string(height) + " image needs at least " +
                         std::to_string((width * height + 511) / 512) +
                         " bytes of entropy-coded data, one bit per 8 x 8 block, but has " +
                         std::to_string(entropyCodedBytes) + ")");
    };
    while (true) {
        // Find the next marker (fill bytes FF FF ... are allowed before it).
        if (position >= size) truncated();
        if (bytes[position] != 0xFF) fail("expected a marker", position);
        while (position < size && bytes[position] == 0xFF) ++position;
        if (position >= size) truncated();
        const unsigned char marker = bytes[position++];
        if (marker == 0xD9) {  // EOI
            requireEnoughData();
            return;
        }
        if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;  // no length
        if (position + 2 > size) truncated();
        const size_t length = (size_t(bytes[position]) << 8) | bytes[position + 1];
        if (length < 2) fail("segment length below 2", position);
        if (position + length > size) truncated();
        const size_t segmentEnd = position + length;
        // Start of frame (C0..CF except DHT C4, JPG C8, DAC CC): precision, height, width.
        if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 &&
            marker != 0xCC && length >= 7) {
            const uint64_t frameHeight = (uint64_t(bytes[position + 3]) << 8) | bytes[position + 4];
            const uint64_t frameWidth = (uint64_t(bytes[position + 5]) << 8) | bytes[position + 6];
            if (frameWidth * frameHeight > width * height) {  // the largest frame, if several
                width = frameWidth;
                height = frameHeight;
            }
            progressive = marker == 0xC2;
        }
        if (marker == 0xC4) {  // DHT: one or more tables of 1 + 16 + n bytes
            size_t table = position + 2;
            while (table < segmentEnd) {
                if (table + 17 > segmentEnd) fail("Huffman table header overruns its segment", table);
                if ((bytes[table] >> 4) > 1 || (bytes[table] & 15) > 3)
                    fail("bad Huffman table class/id", table);
                bool* defined = (bytes[table] >> 4) == 0 ? dcTableDefined : acTableDefined;
                defined[bytes[table] & 15] = true;
                size_t codes = 0;
                for (int i = 1; i <= 16; ++i) codes += bytes[table + size_t(i)];
                if (codes > 256) fail("Huffman table with " + std::to_string(codes) + " codes", table);
                table += 17 + codes;
                if (table > segmentEnd) fail("Huffman table overruns its segment", table);
            }
        }
        if (marker == 0xDA) {
            // Scan header: component count, (id, DC << 4 | AC table) per component, Ss, Se,
            // Ah << 4 | Al. Sequential scans decode with both tables; progressive DC first
            // scans (Ss = 0, Ah = 0) with the DC table, AC scans (Ss > 0) with the AC table.
            const size_t components = length >= 3 ? bytes[position + 2] : 0;
            if (length < 6 + 2 * components)
                fail("scan header shorter than its components", position);
            const size_t spectral = position + 3 + 2 * components;
            const bool needsDc =
                !progressive || (bytes[spectral] == 0 && (bytes[spectral + 2] >> 4) == 0);
            const bool needsAc = !progressive || bytes[spectral] > 0;
            for (size_t c = 0; c < components; ++c) {
                const unsigned char tables = bytes[position + 4 + 2 * c];
                if ((tables >> 4) > 3 || (tables & 15) > 3)
                    fail("bad Huffman table selector", position + 4 + 2 * c);
                if (needsDc && !dcTableDefined[tables >> 4])
                    fail("scan uses undefined DC Huffman table " + std::to_string(tables >> 4),
                         position + 4 + 2 * c);
                if (needsAc && !acTableDefined[tables & 15])
                    fail("scan uses undefined AC Huffman table " + std::to_string(tables & 15),
                         position + 4 + 2 * c);
            }
        }
        position = segmentEnd;
        if (marker == 0xDA) {
            // Entropy-coded data: runs until a marker other than a stuffed FF 00 or a restart.
            while (true) {
                if (position + 1 >= size) truncated();
                if (bytes[position] == 0xFF && bytes[position + 1] != 0x00 &&
                    !(bytes[position + 1] >= 0xD0 && bytes[position + 1] <= 0xD7) &&
                    bytes[position + 1] != 0xFF)
                    break;
                ++position;
                ++entropyCodedBytes;
            }
        }
    }
}

// libjpeg reports errors through callbacks; error_exit must not return, so it jumps back to
// the decoding function, which owns no C++ objects across the jump.
struct JpegErrorHandler {
    jpeg_error_mgr manager;
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX];
};

void onJpegError(j_common_ptr info) {
    auto* handler = reinterpret_cast<JpegErrorHandler*>(info->err);
    (*info->err->format_message)(info, handler->message);
    std::longjmp(handler->jump, 1);
}

// Level -1 is a warning: corrupt data libjpeg would paper over. Only warnings about metadata
// (JFIF version, Adobe transform, ICC profile) are let through; trace messages are dropped.
void onJpegMessage(j_common_ptr info, int level) {
    if (level >= 0) return;
    const int code = info->err->msg_code;
    if (code == JWRN_JFIF_MAJOR || code == JWRN_ADOBE_XFORM || code == JWRN_BOGUS_ICC) return;
    onJpegError(info);
}

enum class JpegOutcome { Decoded, LibjpegError, TooLarge, OutOfMemory };

// Decodes `bytes` to 8-bit RGB into `rgb8` (rows top to bottom). On LibjpegError the message
// is in handler.message. Sizes above kMaxImagePixels are refused before decompression starts.
JpegOutcome runLibjpeg(const std::vector<unsigned char>& bytes, JpegErrorHandler& handler,
                       std::vector<unsigned char>& rgb8, uint64_t* width, uint64_t* height) {
    jpeg_decompress_struct info;
    info.err = jpeg_std_error(&handler.manager);
    handler.manager.error_exit = onJpegError;
    handler.manager.emit_message = onJpegMessage;
    handler.message[0] = 0;
    if (setjmp(handler.jump)) {
        jpeg_destroy_decompress(&info);
        return JpegOutcome::LibjpegError;
    }
    jpeg_create_decompress(&info);
    jpeg_mem_src(&info, bytes.data(), static_cast<unsigned long>(bytes.size()));
    jpeg_read_header(&info, TRUE);
    *width = info.image_width;
    *height = info.image_height;
    if (*width == 0 || *height == 0 || *width * *height > kMaxImagePixels) {
        jpeg_destroy_decompress(&info);
        return JpegOutcome::TooLarge;
    }
    info.out_color_space = JCS_RGB;
    jpeg_start_decompress(&info);
    const size_t rowBytes = size_t(info.output_width) * 3;
    bool allocated = true;
    try {
        rgb8.assign(rowBytes * info.output_height, 0);
    } catch (const std::bad_alloc&) {
        allocated = false;
    }
    if (!allocated || info.output_components != 3 || info.output_width != *width ||
        info.output_height != *height) {
        jpeg_destroy_decompress(&info);
        return JpegOutcome::OutOfMemory;
    }
    while (info.output_scanline < info.output_height) {
        JSAMPROW row = rgb8.data() + rowBytes * info.output_scanline;
        jpeg_read_scanlines(&info, &row, 1);
    }
    jpeg_finish_decompress(&info);
    jpeg_destroy_decompress(&info);
    return JpegOutcome::Decoded;
}

}  // namespace

Image decodeJpeg(const std::string& path, const std::vector<unsigned char>& bytes,
                 bool linearizeSrgb) {
    validateJpegStructure(path, bytes);
    JpegErrorHandler handler;
    std::vector<unsigned char> rgb8;
    uint64_t width = 0, height = 0;
    switch (runLibjpeg(bytes, handler, rgb8, &width, &height)) {
        case JpegOutcome::LibjpegError:
            throw SceneError(path + ": cannot decode JPEG (" + handler.message + ")");
        case JpegOutcome::TooLarge:
            throw SceneError(path + ": JPEG header claims an image of " + std::to_string(width) +
                             " x " + std::to_string(height) + " pixels (limit " +
                             std::to_string(kMaxImagePixels) + " pixels)");
        case JpegOutcome::OutOfMemory:
            throw SceneError(path + ": cannot decode JPEG of " + std::to_string(width) + " x " +
                             std::to_string(height) + " pixels to RGB");
        case JpegOutcome::Decoded:
            break;
    }
    float table[256];
    for (int i = 0; i < 256; ++i) {
        const float v = float(i) / 255.0f;
        table[i] = linearizeSrgb ? srgbToLinear(v) : v;
    }
    Image image;
    image.path = path;
    image.width = int(width);
    image.height = int(height);
    image.rgb.resize(rgb8.size());
    for (size_t i = 0; i < rgb8.size(); ++i) image.rgb[i] = table[rgb8[i]];
    return image;
}

}  // namespace pg::image_detail
