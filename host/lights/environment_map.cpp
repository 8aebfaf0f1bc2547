#include "host/lights/environment_map.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "host/sampling.h"
#include "shaders/shared/light_math_shared.h"
#include "shaders/shared/texture_shared.h"

namespace pg {

glm::vec2 envmapDirectionToUv(const glm::vec3& d) { return pg_shared::pgEnvmapDirectionToUv(d); }

glm::vec3 envmapUvToDirection(glm::vec2 uv) { return pg_shared::pgEnvmapUvToDirection(uv); }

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
    return pg_shared::pgEnvironmentImageLookup(image_->rgb.data(), 0, image_->width, image_->height,
                                               scale_, uv);
}

glm::vec3 EnvironmentMap::toLocal(const glm::vec3& direction) const {
    return pg_shared::pgRotateDirection(worldToLocal_[0], worldToLocal_[1], worldToLocal_[2], direction);
}

Rgb EnvironmentMap::radiance(const glm::vec3& direction) const {
    const glm::vec3 local = toLocal(direction);
    return lookup(envmapDirectionToUv(local));
}

float EnvironmentMap::pdf(const glm::vec3& direction) const {
    const glm::vec3 local = toLocal(direction);
    // Jacobian of (u, v) -> direction: d omega = 2 pi^2 sin(theta) du dv.
    return pg_shared::pgEnvmapSolidAnglePdf(distribution_.pdf(envmapDirectionToUv(local)), local.y);
}

Rgb EnvironmentMap::sample(glm::vec2 u, glm::vec3* direction, float* pdf) const {
    float uvDensity = 0.0f;
    const glm::vec2 uv = distribution_.sample(u, &uvDensity);
    const glm::vec3 local = envmapUvToDirection(uv);
    const float sinTheta = std::sin(kPi * uv.y);
    *direction = pg_shared::pgRotateDirection(localToWorld_[0], localToWorld_[1], localToWorld_[2], local);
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
