// Small pure helpers shared by the BSDFs: constants, safe square roots, reflection and
// refraction in the local shading frame (z = shading normal), cosine-weighted hemisphere
// sampling. Written in the subset of C++ that ports line for line to GLSL (plain functions,
// no allocation, no virtual calls).
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

#include "scenes/scene.h"

namespace pg {

constexpr float kBsdfPi = 3.14159265358979323846f;
constexpr float kBsdfInvPi = 0.31830988618379067154f;

inline float sqr(float x) { return x * x; }

// sqrt that treats tiny negative arguments (rounding) as zero instead of returning NaN.
inline float safeSqrt(float x) { return std::sqrt(std::max(x, 0.0f)); }

// Arithmetic mean of the three channels (Mitsuba's `mean` for sampling weights).
inline float channelMean(Rgb c) { return (c.x + c.y + c.z) * (1.0f / 3.0f); }

// True when a and b lie strictly on the same side of the shading surface.
inline bool sameHemisphere(glm::vec3 a, glm::vec3 b) { return a.z * b.z > 0.0f; }

// Mirror reflection of w about the shading normal (0, 0, 1).
inline glm::vec3 reflectAboutShadingNormal(glm::vec3 w) { return glm::vec3(-w.x, -w.y, w.z); }

// Mirror reflection of wo about the unit normal wm: returns 2 (wo . wm) wm - wo.
inline glm::vec3 reflectAboutNormal(glm::vec3 wo, glm::vec3 wm) {
    return 2.0f * glm::dot(wo, wm) * wm - wo;
}

// Refraction of wo (pointing away from the surface) through an interface with unit normal n
// and relative IOR eta = eta_below / eta_above, where "above" is the side n points to.
// wo may lie on either side of n. On success writes the refracted direction (unit length,
// pointing away on the other side) to *wi and the relative IOR actually crossed,
// etap = eta_wi_side / eta_wo_side, to *etap, and returns true. Returns false on total
// internal reflection.
inline bool refractDirection(glm::vec3 wo, glm::vec3 n, float eta, float* etap, glm::vec3* wi) {
    float cosThetaI = glm::dot(n, wo);
    if (cosThetaI < 0.0f) {
        eta = 1.0f / eta;
        cosThetaI = -cosThetaI;
        n = -n;
    }
    const float sin2ThetaI = std::max(0.0f, 1.0f - cosThetaI * cosThetaI);
    const float sin2ThetaT = sin2ThetaI / (eta * eta);
    if (sin2ThetaT >= 1.0f) return false;
    const float cosThetaT = safeSqrt(1.0f - sin2ThetaT);
    *wi = -wo / eta + (cosThetaI / eta - cosThetaT) * n;
    *etap = eta;
    return true;
}

// Shirley-Chiu concentric map of u in [0,1)^2 onto the unit disk.
inline glm::vec2 sampleUniformDiskConcentric(glm::vec2 u) {
    const glm::vec2 offset = 2.0f * u - glm::vec2(1.0f);
    if (offset.x == 0.0f && offset.y == 0.0f) return glm::vec2(0.0f);
    float r, theta;
    if (std::abs(offset.x) > std::abs(offset.y)) {
        r = offset.x;
        theta = (kBsdfPi / 4.0f) * (offset.y / offset.x);
    } else {
        r = offset.y;
        theta = (kBsdfPi / 2.0f) - (kBsdfPi / 4.0f) * (offset.x / offset.y);
    }
    return r * glm::vec2(std::cos(theta), std::sin(theta));
}

// Cosine-weighted direction on the upper hemisphere (Malley's method); pdf = z / pi.
inline glm::vec3 sampleCosineHemisphere(glm::vec2 u) {
    const glm::vec2 d = sampleUniformDiskConcentric(u);
    const float z = safeSqrt(1.0f - d.x * d.x - d.y * d.y);
    return glm::vec3(d.x, d.y, z);
}

// Solid-angle pdf of sampleCosineHemisphere for a direction with cos(theta) = cosTheta.
inline float cosineHemispherePdf(float cosTheta) { return std::max(cosTheta, 0.0f) * kBsdfInvPi; }

// True when every component of v is finite.
inline bool isFiniteVector(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace pg
