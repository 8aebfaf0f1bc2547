// Counter-based random numbers for the path tracer (the functions themselves are written once
// for both backends in shaders/shared/sample_rng.h): every value is a pure function of
// (seed, pixel index, sample index, dimension), so a sample's random numbers do not depend on
// which thread renders it or in which order (bit-identical images whatever the thread count),
// and the Vulkan path draws the same numbers.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "shaders/shared/sample_rng.h"

namespace pg {

// pcg4d: a bijective mix of four 32-bit words. Pure.
inline glm::uvec4 pcg4d(glm::uvec4 v) { return pg_shared::pgPcg4d(v); }

// Maps the top 24 bits of a word to [0, 1) exactly (every result is representable).
inline float uintToUnitFloat(uint32_t bits) { return pg_shared::pgUintToUnitFloat(bits); }

// Folds a 64-bit seed into the 32-bit word pcg4d takes (both halves matter). Host only: the
// shaders receive the folded word.
inline uint32_t foldSeed(uint64_t seed) {
    uint64_t z = seed + 0x9E3779B97F4A7C15ull;  // splitmix64 finaliser
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return uint32_t(z) ^ uint32_t(z >> 32);
}

// The random numbers of one camera sample. Dimensions are addressed explicitly (the integrator
// assigns a fixed block of dimensions to each path vertex, sample_rng.h), so the same random
// number drives the same decision whatever strategy (NEE on/off, RR on/off) the integrator uses.
class SampleRng {
public:
    // `seed`: the render's seed; `pixelIndex`: y * width + x; `sampleIndex`: 0..spp-1.
    SampleRng(uint64_t seed, uint32_t pixelIndex, uint32_t sampleIndex)
        : state_(pg_shared::pgMakeSampleRng(foldSeed(seed), pixelIndex, sampleIndex)) {}

    // One uniform number in [0, 1) for `dimension`.
    float get1D(uint32_t dimension) const { return pg_shared::pgRandom1D(state_, dimension); }
    // Two independent uniform numbers in [0, 1)^2 for `dimension` (one hash, two words).
    glm::vec2 get2D(uint32_t dimension) const { return pg_shared::pgRandom2D(state_, dimension); }

private:
    pg_shared::SampleRngState state_;
};

}  // namespace pg
