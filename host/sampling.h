// Small pure sampling routines shared by the lights, the camera and the film: each maps uniform
// numbers in [0, 1) to a point and has a matching density (tested by numerical integration).
// Those the shaders need too are written once in shaders/shared/sampling_shared.h.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

#include "shaders/shared/sampling_shared.h"

namespace pg {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 0.31830988618379067154f;
constexpr float kInv4Pi = 0.07957747154594766788f;

inline float safeSqrt(float x) { return std::sqrt(std::max(x, 0.0f)); }
inline float safeAcos(float x) { return std::acos(std::clamp(x, -1.0f, 1.0f)); }

// Linear-RGB luminance (Rec. 709 weights): the scalar "power" of an RGB value.
inline float luminance(const glm::vec3& rgb) { return pg_shared::pgLuminance(rgb); }
inline float maxComponent(const glm::vec3& v) { return std::max(v.x, std::max(v.y, v.z)); }

// Uniform direction on the unit sphere; density kInv4Pi.
inline glm::vec3 sampleUniformSphere(glm::vec2 u) { return pg_shared::pgSampleUniformSphere(u); }

// Uniform barycentrics (b1, b2) on a triangle (density 1 / area on the triangle).
inline glm::vec2 sampleUniformTriangle(glm::vec2 u) { return pg_shared::pgSampleUniformTriangle(u); }

// Power heuristic with beta = 2 (Veach 1997) for the strategy with density pdfA.
inline float powerHeuristic(float pdfA, float pdfB) { return pg_shared::pgPowerHeuristic(pdfA, pdfB); }

}  // namespace pg
