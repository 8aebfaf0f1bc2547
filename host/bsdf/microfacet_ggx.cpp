#include "host/bsdf/microfacet_ggx.h"

#include <algorithm>
#include <cmath>

#include "host/bsdf/bsdf_math.h"

namespace pg {
namespace {

// sqrt(z^2 + alpha^2 tan^2(theta) z^2) = sqrt(z^2 + (ax x)^2 + (ay y)^2): the length of w in
// the "stretched" configuration. Lambda = (stretchedLength / |z| - 1) / 2.
float stretchedLength(glm::vec3 w, GgxRoughness roughness) {
    return std::sqrt(sqr(w.z) + sqr(roughness.alphaX * w.x) + sqr(roughness.alphaY * w.y));
}

}  // namespace

float ggxDistribution(glm::vec3 wm, GgxRoughness roughness) {
    if (wm.z <= 0.0f) return 0.0f;
    const float ax = roughness.alphaX, ay = roughness.alphaY;
    const float s = sqr(wm.x / ax) + sqr(wm.y / ay) + sqr(wm.z);
    return 1.0f / (kBsdfPi * ax * ay * s * s);
}

float ggxLambda(glm::vec3 w, GgxRoughness roughness) {
    const float absZ = std::abs(w.z);
    const float length = stretchedLength(w, roughness);
    if (absZ == 0.0f) return 1e30f;
    return 0.5f * (length / absZ - 1.0f);
}

float ggxMasking(glm::vec3 w, GgxRoughness roughness) {
    // 1 / (1 + Lambda) = 2 |z| / (|z| + stretchedLength): no division by |z|.
    const float absZ = std::abs(w.z);
    const float denominator = absZ + stretchedLength(w, roughness);
    if (!(denominator > 0.0f)) return 0.0f;
    return 2.0f * absZ / denominator;
}

float ggxMaskingShadowing(glm::vec3 wo, glm::vec3 wi, GgxRoughness roughness) {
    // 1 / (1 + Lambda_o + Lambda_i) multiplied through by 2 |zo| |zi|:
    //   G2 = 2 |zo| |zi| / (L_o |zi| + L_i |zo|), L = stretchedLength.
    const float absZo = std::abs(wo.z), absZi = std::abs(wi.z);
    const float denominator =
        stretchedLength(wo, roughness) * absZi + stretchedLength(wi, roughness) * absZo;
    if (!(denominator > 0.0f)) return 0.0f;
    return std::min(1.0f, 2.0f * absZo * absZi / denominator);
}

glm::vec3 ggxSampleVisibleNormal(glm::vec3 w, glm::vec2 u, GgxRoughness roughness) {
    const float ax = roughness.alphaX, ay = roughness.alphaY;
    // Stretch the view direction to the configuration with unit roughness (hemisphere).
    glm::vec3 wh = glm::vec3(ax * w.x, ay * w.y, w.z);
    if (wh.z < 0.0f) wh = -wh;
    const float whLength = glm::length(wh);
    if (!(whLength > 0.0f)) return glm::vec3(0.0f, 0.0f, 1.0f);
    wh /= whLength;
    // Orthonormal basis around wh (T1 horizontal).
    const float lengthSquaredXY = wh.x * wh.x + wh.y * wh.y;
    const glm::vec3 t1 = lengthSquaredXY > 0.0f
                             ? glm::vec3(-wh.y, wh.x, 0.0f) / std::sqrt(lengthSquaredXY)
                             : glm::vec3(1.0f, 0.0f, 0.0f);
    const glm::vec3 t2 = glm::cross(wh, t1);
    // Uniform point on the disk, warped onto the visible half of the projected hemisphere.
    const float r = std::sqrt(u.x);
    const float phi = 2.0f * kBsdfPi * u.y;
    const float p1 = r * std::cos(phi);
    float p2 = r * std::sin(phi);
    const float s = 0.5f * (1.0f + wh.z);
    p2 = (1.0f - s) * safeSqrt(1.0f - p1 * p1) + s * p2;
    // Reproject onto the hemisphere and unstretch.
    const glm::vec3 nh = p1 * t1 + p2 * t2 + safeSqrt(1.0f - p1 * p1 - p2 * p2) * wh;
    glm::vec3 wm = glm::vec3(ax * nh.x, ay * nh.y, std::max(0.0f, nh.z));
    const float wmLength = glm::length(wm);
    if (!(wmLength > 0.0f)) return glm::vec3(0.0f, 0.0f, 1.0f);
    return wm / wmLength;
}

float ggxVisibleNormalPdf(glm::vec3 w, glm::vec3 wm, GgxRoughness roughness) {
    const float cosine = w.z < 0.0f ? -glm::dot(w, wm) : glm::dot(w, wm);
    if (cosine <= 0.0f) return 0.0f;
    // G1(w) / |w.z| = 2 / (|w.z| + stretchedLength(w)), finite at grazing angles.
    const float denominator = std::abs(w.z) + stretchedLength(w, roughness);
    if (!(denominator > 0.0f)) return 0.0f;
    return 2.0f * cosine * ggxDistribution(wm, roughness) / denominator;
}

}  // namespace pg
