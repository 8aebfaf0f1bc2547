#include "guiding/spatial_splatting.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "guiding/seed_hash.h"

namespace guiding {

glm::vec3 splattingSemiAxes(const PositionBounds& sampleBounds, float relativeSize) {
    return sampleBounds.extent() * std::max(relativeSize, 0.0f);
}

glm::vec3 uniformPointInUnitBall(float u0, float u1, float u2) {
    // Uniform direction (z = cos theta uniform in [-1, 1]) times radius cbrt(u) (volume-uniform).
    const float z = 1.0f - 2.0f * u0;
    const float ringRadius = std::sqrt(std::max(0.0f, 1.0f - z * z));
    const float phi = 2.0f * std::numbers::pi_v<float> * u1;
    const float radius = std::min(std::cbrt(u2), 1.0f);
    return radius * glm::vec3(ringRadius * std::cos(phi), ringRadius * std::sin(phi), z);
}

namespace {

// The candidate of a rejection try: three coordinates from the 63 low bits of `bits` (21 bits
// each, the cell centres of a 2^21 grid over [-1, 1], exact in float and symmetric about 0).
glm::vec3 cubePointFromBits(uint64_t bits) {
    constexpr uint64_t kCoordinateMask = (uint64_t(1) << 21) - 1;
    constexpr float kInverseCellsPerUnit = 1.0f / 1048576.0f;  // 2^-20
    auto coordinate = [&](int shift) {
        const auto cell = static_cast<float>((bits >> shift) & kCoordinateMask);
        return (cell + 0.5f) * kInverseCellsPerUnit - 1.0f;
    };
    return glm::vec3(coordinate(0), coordinate(21), coordinate(42));
}

}  // namespace

glm::vec3 uniformPointInUnitBall(uint64_t seed) {
    // Rejection from the cube [-1, 1]^3, each try accepted with probability pi / 6; try t takes
    // its bits from SplitMix64's t-th output after `seed`. The accept test is a coin flip that
    // no branch predictor learns, so the first kBranchFreeTries tries are all formed and the
    // first accepted one chosen without a branch (all fail with probability 0.11); later tries
    // run in a loop. After kMaxTries failures (probability 1e-20) the inverse-CDF
    // construction takes over.
    constexpr int kBranchFreeTries = 3;
    constexpr int kMaxTries = 64;
    constexpr uint64_t kIncrement = 0x9E3779B97F4A7C15ull;
    auto candidate = [&](int attempt) {
        return cubePointFromBits(mixBits64(seed + static_cast<uint64_t>(attempt) * kIncrement));
    };
    glm::vec3 chosen(0.0f);
    bool accepted = false;
    for (int attempt = kBranchFreeTries - 1; attempt >= 0; --attempt) {  // the lowest wins
        const glm::vec3 point = candidate(attempt);
        const bool inside = glm::dot(point, point) < 1.0f;
        chosen = inside ? point : chosen;
        accepted = accepted || inside;
    }
    if (accepted) return chosen;
    for (int attempt = kBranchFreeTries; attempt < kMaxTries; ++attempt) {
        const glm::vec3 point = candidate(attempt);
        if (glm::dot(point, point) < 1.0f) return point;
    }
    return uniformPointInUnitBall(uniformFloat(seed, 0), uniformFloat(seed, 1),
                                  uniformFloat(seed, 2));
}

glm::vec3 splatPosition(const glm::vec3& position, const glm::vec3& semiAxes, uint64_t seed,
                        uint64_t sampleKey) {
    if (semiAxes == glm::vec3(0.0f)) return position;
    return position + semiAxes * uniformPointInUnitBall(combineSeed(seed, sampleKey));
}

}  // namespace guiding
