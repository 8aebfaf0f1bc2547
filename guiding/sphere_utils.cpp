#include "guiding/sphere_utils.h"

#include <algorithm>
#include <cmath>

namespace guiding {

float safeSqrt(float x) { return std::sqrt(std::max(0.0f, x)); }
double safeSqrt(double x) { return std::sqrt(std::max(0.0, x)); }

float safeAcos(float x) { return std::acos(std::clamp(x, -1.0f, 1.0f)); }
double safeAcos(double x) { return std::acos(std::clamp(x, -1.0, 1.0)); }

glm::vec3 safeNormalize(glm::vec3 v, glm::vec3 fallback) {
    const float largest = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    if (!(largest > 0.0f) || !std::isfinite(largest)) return fallback;
    const glm::vec3 scaled = v / largest;  // components in [-1, 1], one of them +-1
    return scaled / std::sqrt(glm::dot(scaled, scaled));
}

OrthonormalBasis buildOrthonormalBasis(glm::vec3 n) {
    // Duff et al. 2017, Listing 3: sign without a branch on n.z, no singularity at n.z = -1.
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    OrthonormalBasis basis;
    basis.tangent = glm::vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
    basis.bitangent = glm::vec3(b, sign + n.y * n.y * a, -n.y);
    basis.normal = n;
    return basis;
}

glm::vec3 sphericalFibonacciPoint(uint32_t i, uint32_t n) {
    constexpr double kInverseGoldenRatio = 0.61803398874989484820;  // 1 / Phi = Phi - 1
    constexpr double kTwoPi = 6.28318530717958647692;
    const double count = std::max<double>(1.0, n);
    const double z = 1.0 - (2.0 * double(i) + 1.0) / count;
    const double sinTheta = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double turns = double(i) * kInverseGoldenRatio;
    const double phi = kTwoPi * (turns - std::floor(turns));
    return glm::vec3(float(sinTheta * std::cos(phi)), float(sinTheta * std::sin(phi)), float(z));
}

glm::vec3 sphericalDirection(float sinTheta, float cosTheta, float phi) {
    return glm::vec3(sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta);
}

}  // namespace guiding
