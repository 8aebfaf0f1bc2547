// Small spherical helpers shared by the guiding library: safe math, orthonormal frames and the
// spherical Fibonacci point set (Hannay and Nye 2004) used for EM initialisation (Sec. 5) and
// for quadrature in the tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>

namespace guiding {

// sqrt(max(0, x)): rounding can make a mathematically non-negative argument slightly negative.
// Inline (like the three helpers below): sampling calls them once per guided vertex.
inline float safeSqrt(float x) { return std::sqrt(std::max(0.0f, x)); }
inline double safeSqrt(double x) { return std::sqrt(std::max(0.0, x)); }

// acos(clamp(x, -1, 1)).
float safeAcos(float x);
double safeAcos(double x);

// v / |v| computed without overflow or underflow (v is first scaled by its largest component);
// returns `fallback` for a zero or non-finite v.
inline glm::vec3 safeNormalize(glm::vec3 v, glm::vec3 fallback = glm::vec3(0.0f, 0.0f, 1.0f)) {
    const float largest = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    if (!(largest > 0.0f) || !std::isfinite(largest)) return fallback;
    const glm::vec3 scaled = v / largest;  // components in [-1, 1], one of them +-1
    return scaled / std::sqrt(glm::dot(scaled, scaled));
}

// Orthonormal tangent frame around a unit vector (Duff et al. 2017, "Building an Orthonormal
// Basis, Revisited", branchless apart from copysign).
struct OrthonormalBasis {
    glm::vec3 tangent;
    glm::vec3 bitangent;
    glm::vec3 normal;
    // Local coordinates (x along tangent, y along bitangent, z along normal) to world.
    glm::vec3 toWorld(glm::vec3 local) const {
        return tangent * local.x + bitangent * local.y + normal * local.z;
    }
    // World vector to local coordinates.
    glm::vec3 toLocal(glm::vec3 world) const {
        return {glm::dot(world, tangent), glm::dot(world, bitangent), glm::dot(world, normal)};
    }
};

//   n: unit vector.  returns {t, b, n} with t, b, n orthonormal and right-handed (t x b = n).
inline OrthonormalBasis buildOrthonormalBasis(glm::vec3 n) {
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

// Point i of the n-point spherical Fibonacci set: z = 1 - (2i + 1)/n, phi = 2 pi frac(i / Phi)
// (golden ratio Phi), computed in double so that large n stay uniform.
//   i in [0, n), n >= 1.  returns a unit vector. The n points have (nearly) equal areas 4 pi/n.
glm::vec3 sphericalFibonacciPoint(uint32_t i, uint32_t n);

// Unit direction from a local frame's polar angles: (sin t cos p, sin t sin p, cos t).
inline glm::vec3 sphericalDirection(float sinTheta, float cosTheta, float phi) {
    return glm::vec3(sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta);
}

}  // namespace guiding
