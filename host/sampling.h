// Small pure sampling routines shared by the lights, the camera and the film: each maps uniform
// numbers in [0, 1) to a point and has a matching density (tested by numerical integration).
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

namespace pg {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 0.31830988618379067154f;
constexpr float kInv4Pi = 0.07957747154594766788f;

inline float safeSqrt(float x) { return std::sqrt(std::max(x, 0.0f)); }
inline float safeAcos(float x) { return std::acos(std::clamp(x, -1.0f, 1.0f)); }

// Linear-RGB luminance (Rec. 709 weights): the scalar "power" of an RGB value.
inline float luminance(const glm::vec3& rgb) {
    return 0.2126f * rgb.x + 0.7152f * rgb.y + 0.0722f * rgb.z;
}
inline float maxComponent(const glm::vec3& v) { return std::max(v.x, std::max(v.y, v.z)); }

// Uniform direction on the unit sphere; density kInv4Pi.
inline glm::vec3 sampleUniformSphere(glm::vec2 u) {
    const float z = 1.0f - 2.0f * u.x;
    const float r = safeSqrt(1.0f - z * z);
    const float phi = 2.0f * kPi * u.y;
    return glm::vec3(r * std::cos(phi), r * std::sin(phi), z);
}

// Uniform barycentrics (b1, b2) on a triangle (density 1 / area on the triangle).
inline glm::vec2 sampleUniformTriangle(glm::vec2 u) {
    const float su0 = std::sqrt(u.x);
    return glm::vec2(1.0f - su0, u.y * su0);
}

// Power heuristic with beta = 2 (Veach 1997) for the strategy with density pdfA.
inline float powerHeuristic(float pdfA, float pdfB) {
    if (std::isinf(pdfA)) return 1.0f;
    const float a = pdfA * pdfA, b = pdfB * pdfB;
    return a + b > 0.0f ? a / (a + b) : 0.0f;
}

}  // namespace pg
