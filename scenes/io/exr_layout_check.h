// Internal to scenes/io: checks the structure of an OpenEXR file against the file's size before
// OpenEXR sees it. OpenEXR sizes its tables and buffers from what the headers claim (attribute
// sizes, data window, chunk count, tile size) and only later finds the data missing; a few
// hundred bytes could make it allocate hundreds of megabytes and spend seconds. This check
// walks the headers, the offset tables and every chunk header with bounds checks, so each
// allocation the real reader makes afterwards is bounded by the file's size (times the largest
// expansion the file's compression method can produce) or by kMaxExrChunkBufferBytes.
// Layout reference: the OpenEXR file layout document (magic, version flags, headers, offset
// tables, chunks).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace pg::image_detail {

// Largest buffer for one chunk (a block of scanlines or one tile, all channels, decoded) a file
// may ask for: 256 MiB holds 256 scanlines of a 16k-wide RGBA float image (DWAB's block), far
// above real files; OpenEXR allocates a few such buffers however small the chunk really is.
constexpr uint64_t kMaxExrChunkBufferBytes = uint64_t(1) << 28;

// Largest factor by which a chunk stored with OpenEXR compression method `compression`
// (the file's enum value, 0 = none ... 9 = DWAB) can expand when decoded; 0 for an unknown
// method. Derived from each codec's densest encoding (see exr_layout_check.cpp).
uint64_t maxExrExpansion(int compression);

// Checks the OpenEXR file held in `bytes` (`size` bytes; `path` is only used in messages):
// magic number, every header attribute (its claimed size must fit in the file, fixed-size types
// must have their size, variable ones must be consistent), data window (non-empty, at most
// kMaxImagePixels), channels, compression, tile description, the offset table (it must fit
// after the headers and each entry must point at a chunk inside the file), every chunk header
// (coordinates as expected, data inside the file, chunks not overlapping), the decoded size of
// each chunk (at most its stored size times maxExrExpansion) and the chunk buffer size (at most
// kMaxExrChunkBufferBytes). Deep-data files are rejected (the renderer reads flat images only).
// Throws SceneError naming the file, the offending attribute or chunk and the bad value.
void checkExrLayout(const std::string& path, const unsigned char* bytes, size_t size);

}  // namespace pg::image_detail
