// Small deterministic random stream for the fitting code (merge-check points, tests): a
// SplitMix64 sequence. Each fit creates its own from the seed it is given, so no state is
// shared between threads.
#pragma once

#include <cstdint>

namespace guiding {

class FitRandom {
public:
    explicit FitRandom(uint64_t seed) : state_(seed) {}

    // Next 64 random bits (SplitMix64).
    uint64_t nextBits() {
        uint64_t value = (state_ += 0x9E3779B97F4A7C15ull);
        value = (value ^ (value >> 30)) * 0xBF58476D1CE4E5B9ull;
        value = (value ^ (value >> 27)) * 0x94D049BB133111EBull;
        return value ^ (value >> 31);
    }
    // Uniform in [0, 1) with 24 random bits (exactly representable, never 1).
    float nextFloat() { return static_cast<float>(nextBits() >> 40) * (1.0f / 16777216.0f); }
    // Uniform in [0, 1) with 53 random bits.
    double nextDouble() { return static_cast<double>(nextBits() >> 11) * (1.0 / 9007199254740992.0); }

private:
    uint64_t state_;
};

}  // namespace guiding
