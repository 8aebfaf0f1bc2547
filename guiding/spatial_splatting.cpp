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

glm::vec3 splatPosition(const glm::vec3& position, const glm::vec3& semiAxes, uint64_t seed,
                        uint64_t sampleKey) {
    if (semiAxes == glm::vec3(0.0f)) return position;
    const uint64_t sampleSeed = combineSeed(seed, sampleKey);
    const glm::vec3 unitOffset = uniformPointInUnitBall(
        uniformFloat(sampleSeed, 0), uniformFloat(sampleSeed, 1), uniformFloat(sampleSeed, 2));
    return position + semiAxes * unitOffset;
}

}  // namespace guiding
