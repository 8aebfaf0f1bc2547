#include "guiding/sphere_utils.h"

#include <algorithm>
#include <cmath>

namespace guiding {

float safeAcos(float x) { return std::acos(std::clamp(x, -1.0f, 1.0f)); }
double safeAcos(double x) { return std::acos(std::clamp(x, -1.0, 1.0)); }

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

}  // namespace guiding
