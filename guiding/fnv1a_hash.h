// FNV-1a, 64 bits: the checksum of field files (field_io.h) and the fingerprints of scenes,
// settings and fields the renderer stores with them (host/render_fingerprint.h). Not a
// cryptographic hash: it detects corruption and mix-ups, not tampering.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace guiding {

// Incremental: feed bytes in any number of pieces; the value is that of their concatenation.
class Fnv1a64 {
public:
    void add(const void* data, size_t size) {
        const auto* bytes = static_cast<const unsigned char*>(data);
        for (size_t i = 0; i < size; ++i) {
            hash_ ^= bytes[i];
            hash_ *= 0x100000001B3ull;
        }
    }
    uint64_t value() const { return hash_; }

private:
    uint64_t hash_ = 0xCBF29CE484222325ull;
};

inline uint64_t fnv1a64(std::span<const uint8_t> bytes) {
    Fnv1a64 hash;
    hash.add(bytes.data(), bytes.size());
    return hash.value();
}

}  // namespace guiding
