#include "host/lights/environment_map.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "host/sampling.h"

namespace pg {

glm::vec2 envmapDirectionToUv(const glm::vec3& d) {
    float u = std::atan2(d.x, -d.z) * (0.5f * kInvPi);
    float v = safeAcos(d.y) * kInvPi;
    u = u - std::floor(u);
    return glm::vec2(std::min(u, 0x1.fffffep-1f), std::min(v, 0x1.fffffep-1f));
}

glm::vec3 envmapUvToDirection(glm::vec2 uv) {
    const float theta = kPi * uv.y;
    const float phi = 2.0f * kPi * uv.x;  // = atan2(d.x, -d.z) (mod 2 pi)
    const float sinTheta = std::sin(theta);
    return glm::vec3(sinTheta * std::sin(phi), std::cos(theta), -sinTheta * std::cos(phi));
}

EnvironmentMap::EnvironmentMap(const Image& image, float scale, const glm::mat4& toWorld)
    : image_(&image), scale_(scale) {
    if (image.width <= 0 || image.height <= 0 ||
        image.rgb.size() != 3 * size_t(image.width) * size_t(image.height)) {
        throw std::runtime_error("envmap '" + image.path + "': empty or inconsistent image (" +
                                 std::to_string(image.width) + " x " +
                                 std::to_string(image.height) + ")");
    }
    localToWorld_ = glm::mat3(toWorld);
    worldToLocal_ = glm::inverse(localToWorld_);
    const int width = image.width, height = image.height;
    std::vector<float> weights(size_t(width) * size_t(height));
    double weightedSum[3] = {0.0, 0.0, 0.0};
    for (int y = 0; y < height; ++y) {
        // Each pixel row spans theta in [pi y / h, pi (y + 1) / h); sin at its centre.
        const float sinTheta = std::sin(kPi * (float(y) + 0.5f) / float(height));
        for (int x = 0; x < width; ++x) {
            const Rgb value = image.at(x, y);
            if (!std::isfinite(value.x) || !std::isfinite(value.y) || !std::isfinite(value.z)) {
                throw std::runtime_error("envmap '" + image.path + "': non-finite pixel at (" +
                                         std::to_string(x) + ", " + std::to_string(y) + ")");
            }
            const float weight = std::max(luminance(value * scale), 0.0f) * sinTheta;
            weights[size_t(y) * size_t(width) + size_t(x)] = weight;
            for (int c = 0; c < 3; ++c) weightedSum[c] += double(value[c]) * double(sinTheta);
        }
    }
    distribution_ = PiecewiseConstant2D(weights, width, height);
    // Mean over the sphere: sum L sin(theta) dtheta dphi / (4 pi), dtheta dphi = 2 pi^2 / (w h).
    const double pixelSolidAngleFactor = 2.0 * double(kPi) * double(kPi) / (double(width) * height);
    for (int c = 0; c < 3; ++c) {
        averageRadiance_[c] = float(weightedSum[c] * pixelSolidAngleFactor * scale / (4.0 * kPi));
    }
}

Rgb EnvironmentMap::lookup(glm::vec2 uv) const {
    // Bilinear between pixel centres; u wraps around, v clamps at the poles.
    const int width = image_->width, height = image_->height;
    const float fx = uv.x * float(width) - 0.5f;
    const float fy = uv.y * float(height) - 0.5f;
    const float x0f = std::floor(fx), y0f = std::floor(fy);
    const float tx = fx - x0f, ty = fy - y0f;
    const int x0 = int(x0f), y0 = int(y0f);
    const int xa = ((x0 % width) + width) % width;
    const int xb = (((x0 + 1) % width) + width) % width;
    const int ya = std::clamp(y0, 0, height - 1);
    const int yb = std::clamp(y0 + 1, 0, height - 1);
    const Rgb top = (1.0f - tx) * image_->at(xa, ya) + tx * image_->at(xb, ya);
    const Rgb bottom = (1.0f - tx) * image_->at(xa, yb) + tx * image_->at(xb, yb);
    return ((1.0f - ty) * top + ty * bottom) * scale_;
}

Rgb EnvironmentMap::radiance(const glm::vec3& direction) const {
    const glm::vec3 local = glm::normalize(worldToLocal_ * direction);
    return lookup(envmapDirectionToUv(local));
}

float EnvironmentMap::pdf(const glm::vec3& direction) const {
    const glm::vec3 local = glm::normalize(worldToLocal_ * direction);
    const glm::vec2 uv = envmapDirectionToUv(local);
    const float sinTheta = safeSqrt(1.0f - local.y * local.y);
    if (sinTheta <= 0.0f) return 0.0f;
    // Jacobian of (u, v) -> direction: d omega = 2 pi^2 sin(theta) du dv.
    return distribution_.pdf(uv) / (2.0f * kPi * kPi * sinTheta);
}

Rgb EnvironmentMap::sample(glm::vec2 u, glm::vec3* direction, float* pdf) const {
    float uvDensity = 0.0f;
    const glm::vec2 uv = distribution_.sample(u, &uvDensity);
    const glm::vec3 local = envmapUvToDirection(uv);
    const float sinTheta = std::sin(kPi * uv.y);
    *direction = glm::normalize(localToWorld_ * local);
    if (sinTheta <= 0.0f || uvDensity <= 0.0f) {
        *pdf = 0.0f;
        return Rgb(0.0f);
    }
    // The density of the direction as pdf() computes it (not from uv): at bin boundaries the
    // round trip through toWorld can cross into the neighbouring bin, and NEE and BSDF-sampled
    // hits must see the same density for MIS to be consistent.
    *pdf = this->pdf(*direction);
    return lookup(uv);
}

}  // namespace pg
