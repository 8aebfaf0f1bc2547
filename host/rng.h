// Counter-based random numbers for the path tracer: every value is a pure function of
// (seed, pixel index, sample index, dimension), so a sample's random numbers do not depend on
// which thread renders it or in which order (bit-identical images whatever the thread count).
// The hash is Jarzynski & Olano's pcg4d ("Hash Functions for GPU Rendering", JCGT 2020): only
// 32-bit integer operations, so the Vulkan compute path can use the identical function.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

namespace pg {

// pcg4d: a bijective mix of four 32-bit words. Pure.
inline glm::uvec4 pcg4d(glm::uvec4 v) {
    v = v * 1664525u + 1013904223u;
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    v ^= v >> 16u;
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    return v;
}

// Maps the top 24 bits of a word to [0, 1) exactly (every result is representable).
inline float uintToUnitFloat(uint32_t bits) { return float(bits >> 8) * 0x1p-24f; }

// Folds a 64-bit seed into the 32-bit word pcg4d takes (both halves matter).
inline uint32_t foldSeed(uint64_t seed) {
    uint64_t z = seed + 0x9E3779B97F4A7C15ull;  // splitmix64 finaliser
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return uint32_t(z) ^ uint32_t(z >> 32);
}

// The random numbers of one camera sample. Dimensions are addressed explicitly (the integrator
// assigns a fixed block of dimensions to each path vertex), so the same random number drives
// the same decision whatever strategy (NEE on/off, RR on/off) the integrator uses.
class SampleRng {
public:
    // `seed`: the render's seed; `pixelIndex`: y * width + x; `sampleIndex`: 0..spp-1.
    SampleRng(uint64_t seed, uint32_t pixelIndex, uint32_t sampleIndex)
        : seedWord_(foldSeed(seed)), pixelIndex_(pixelIndex), sampleIndex_(sampleIndex) {}

    // One uniform number in [0, 1) for `dimension`.
    float get1D(uint32_t dimension) const { return uintToUnitFloat(hash(dimension).x); }
    // Two independent uniform numbers in [0, 1)^2 for `dimension` (one hash, two words).
    glm::vec2 get2D(uint32_t dimension) const {
        glm::uvec4 h = hash(dimension);
        return glm::vec2(uintToUnitFloat(h.x), uintToUnitFloat(h.y));
    }

private:
    glm::uvec4 hash(uint32_t dimension) const {
        return pcg4d(glm::uvec4(pixelIndex_, sampleIndex_, dimension, seedWord_));
    }
    uint32_t seedWord_;
    uint32_t pixelIndex_;
    uint32_t sampleIndex_;
};

}  // namespace pg
