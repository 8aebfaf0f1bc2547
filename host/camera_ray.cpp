#include "host/camera_ray.h"

#include <cmath>
#include <limits>

namespace pg {

CameraRayGenerator::CameraRayGenerator(const Camera& camera, int width, int height)
    : cameraToWorldLinear_(glm::mat3(camera.cameraToWorld)),
      origin_(glm::vec3(camera.cameraToWorld * glm::vec4(0, 0, 0, 1))),
      nearClip_(camera.nearClip),
      width_(float(width)),
      height_(float(height)) {
    float fovX = 0.0f, fovY = 0.0f;
    camera.fieldOfView(width, height, &fovX, &fovY);
    tanHalfX_ = std::tan(0.5f * fovX);
    tanHalfY_ = std::tan(0.5f * fovY);
}

Ray CameraRayGenerator::generate(glm::vec2 filmPosition) const {
    // Normalised device coordinates: x in [-1, 1] left to right, y in [-1, 1] top to bottom.
    const float ndcX = 2.0f * filmPosition.x / width_ - 1.0f;
    const float ndcY = 2.0f * filmPosition.y / height_ - 1.0f;
    // Camera +x is the image's left, camera +y is up.
    const glm::vec3 cameraDirection =
        glm::normalize(glm::vec3(-ndcX * tanHalfX_, -ndcY * tanHalfY_, 1.0f));
    const glm::vec3 worldDirection = cameraToWorldLinear_ * cameraDirection;
    const float worldLength = glm::length(worldDirection);
    Ray ray;
    ray.origin = origin_;
    ray.direction = worldDirection / worldLength;
    // The near clip plane is at camera-space z = nearClip.
    ray.tMin = nearClip_ / cameraDirection.z * worldLength;
    ray.tMax = std::numeric_limits<float>::infinity();
    return ray;
}

}  // namespace pg
