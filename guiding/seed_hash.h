// Counter-based random numbers for the field: every random decision (splatting offsets, per-region
// fitting seeds) is a pure function of (seed, counters), so results do not depend on the order in
// which threads process samples or regions.
#pragma once

#include <cstdint>

namespace guiding {

// SplitMix64 finaliser: a bijective 64-bit mixer with good avalanche behaviour.
// Parameter: value, any 64-bit integer. Returns: its mixed image.
constexpr uint64_t mixBits64(uint64_t value) {
    value += 0x9E3779B97F4A7C15ull;
    value = (value ^ (value >> 30)) * 0xBF58476D1CE4E5B9ull;
    value = (value ^ (value >> 27)) * 0x94D049BB133111EBull;
    return value ^ (value >> 31);
}

// Combines a seed with one counter into a new seed (order matters: combine(a, b) != combine(b, a)).
constexpr uint64_t combineSeed(uint64_t seed, uint64_t counter) {
    return mixBits64(seed ^ mixBits64(counter + 0x632BE59BD9B4E019ull));
}

// Maps the top 24 bits of a 64-bit value to a float in [0, 1) (exactly representable steps).
constexpr float unitFloatFromBits(uint64_t bits) {
    return static_cast<float>(bits >> 40) * (1.0f / 16777216.0f);
}

// The i-th of a stream of uniform floats in [0, 1) keyed by `seed`.
constexpr float uniformFloat(uint64_t seed, uint64_t index) {
    return unitFloatFromBits(combineSeed(seed, index));
}

}  // namespace guiding
