// Internal to scenes/io: reading a whole file into memory with a size limit, and bounds-checked
// little/big-endian decoding of binary data. Every failure names the file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "scenes/scene_error.h"

namespace pg::io_detail {

// Reads the whole file. `what` names the kind of file in messages ("image", "mesh").
// Throws SceneError if it cannot be opened or read, is empty, or exceeds `maxBytes`.
std::vector<unsigned char> readFileBytes(const std::string& path, const char* what,
                                         uint64_t maxBytes);

// Decodes a trivially copyable value stored little- or big-endian at `data`.
template <typename T>
T decodeScalar(const unsigned char* data, bool bigEndian) {
    unsigned char raw[sizeof(T)];
    if (bigEndian)
        for (size_t i = 0; i < sizeof(T); ++i) raw[i] = data[sizeof(T) - 1 - i];
    else
        std::memcpy(raw, data, sizeof(T));
    T value;
    std::memcpy(&value, raw, sizeof(T));
    return value;
}

}  // namespace pg::io_detail
