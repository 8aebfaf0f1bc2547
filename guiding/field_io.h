// Save / load of a whole guiding field to a versioned binary file. Loading a saved field gives
// a field whose queries, exports and future updates are bit-identical to the original's.
//
// File layout (little-endian):
//   offset 0   8 bytes  magic "PGFIELD\x01"
//          8   uint32   format version (kFieldFileVersion)
//         12   uint32   reserved, 0
//         16   uint64   payload size in bytes
//         24   uint64   FNV-1a 64 checksum of the payload
//         32   payload: (version >= 2) uint32 byte count + that many bytes of provenance text,
//                       then configuration (version 3 adds the split significance at its end,
//                       4 the incremental EM steps, 5 the prune share),
//                       scene bounds, counters, kd-tree nodes, regions (cell, position
//                       statistics, fit state via serializeRegionState), kept and queued samples.
//                       Version 1 and 2 files are still read (their fields were trained without
//                       the significance test: it reads as 0).
// The provenance is text the caller attaches and gets back unchanged (the renderer stores the
// scene and settings the field was trained for, host/render_fingerprint.h); the library does
// not interpret it.
// A file that is not a field file, has another version, is truncated, has trailing bytes or a
// wrong checksum is rejected with FieldFileError naming the file and the problem.
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "guiding/field.h"

namespace guiding {

class FieldFileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

constexpr char kFieldFileMagic[9] = "PGFIELD\x01";
constexpr uint32_t kFieldFileVersion = 5;

// The complete file image of `field`.
std::vector<uint8_t> serializeField(const Field& field, const std::string& provenance = {});

// Rebuilds a field from a file image. `sourceName` names the data in error messages.
// Throws FieldFileError on any problem.
// `provenance` (optional) receives the provenance text (empty for version 1 files).
Field deserializeField(std::span<const uint8_t> bytes, const std::string& sourceName,
                       std::string* provenance = nullptr);

// Writes `field` to `path`. Throws FieldFileError if the file cannot be written.
void saveField(const Field& field, const std::string& path, const std::string& provenance = {});

// Reads a field from `path`. Throws FieldFileError (file named) on any problem.
// threadsOverride >= 0 replaces the saved thread count (it never changes results).
Field loadField(const std::string& path, int threadsOverride = -1,
                std::string* provenance = nullptr);

}  // namespace guiding
