// An environment light from a lat-long image (Mitsuba's `envmap`), importance sampled with a
// piecewise-constant density over the image proportional to luminance * sin(theta).
// Local space (Mitsuba 0.6 and 3, envmap.cpp): +y is up; a local direction d maps to the image at
//   u = atan2(d.x, -d.z) / (2 pi) wrapped to [0, 1),  v = acos(d.y) / pi   (v = 0 is the top row),
// i.e. the image's left edge looks along -z and its centre column along +z; Emitter::toWorld
// maps local directions to world (a rotation). Pixel (x, y) is centred at ((x+.5)/w, (y+.5)/h).
#pragma once

#include <glm/glm.hpp>

#include "host/lights/piecewise_constant.h"
#include "scenes/scene.h"

namespace pg {

// Pure conversions between local directions and image coordinates in [0, 1)^2 (shaders/shared/
// light_math_shared.h, which the shaders use too; so are the lookup and the pdf's Jacobian).
glm::vec2 envmapDirectionToUv(const glm::vec3& localDirection);
glm::vec3 envmapUvToDirection(glm::vec2 uv);

class EnvironmentMap {
public:
    // `image` must outlive this object (it lives in the Scene). `scale` multiplies radiance.
    // Throws std::runtime_error if the image is empty or has non-finite pixels.
    EnvironmentMap(const Image& image, float scale, const glm::mat4& toWorld);

    // Radiance arriving from world direction `direction` (unit), bilinearly interpolated.
    Rgb radiance(const glm::vec3& direction) const;
    // Solid-angle density with which sample() produces `direction` (unit, world).
    float pdf(const glm::vec3& direction) const;
    // A world direction with density `*pdf` (0 when the sample fell on a pole). Returns its
    // radiance.
    Rgb sample(glm::vec2 u, glm::vec3* direction, float* pdf) const;
    // Radiance averaged over the sphere of directions (for the light's power).
    Rgb averageRadiance() const { return averageRadiance_; }

    // What the Vulkan path uploads (host/vulkan/device_scene.h).
    const Image& image() const { return *image_; }
    float scale() const { return scale_; }
    const glm::mat3& localToWorld() const { return localToWorld_; }
    const glm::mat3& worldToLocal() const { return worldToLocal_; }
    const PiecewiseConstant2D& distribution() const { return distribution_; }

private:
    Rgb lookup(glm::vec2 uv) const;
    // World direction -> unit local direction (shaders/shared/light_math_shared.h).
    glm::vec3 toLocal(const glm::vec3& direction) const;
    const Image* image_;
    float scale_;
    glm::mat3 localToWorld_;
    glm::mat3 worldToLocal_;
    PiecewiseConstant2D distribution_;
    Rgb averageRadiance_{0.0f};
};

}  // namespace pg
