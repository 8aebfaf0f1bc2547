#include "host/camera_ray.h"

#include <cmath>
#include <limits>

#include "shaders/shared/scene_layout.h"

namespace pg {

CameraRayGenerator::CameraRayGenerator(const Camera& camera, int width, int height) {
    const glm::mat3 cameraToWorldLinear(camera.cameraToWorld);
    camera_.origin = glm::vec3(camera.cameraToWorld * glm::vec4(0, 0, 0, 1));
    camera_.cameraToWorldX = cameraToWorldLinear[0];
    camera_.cameraToWorldY = cameraToWorldLinear[1];
    camera_.cameraToWorldZ = cameraToWorldLinear[2];
    camera_.nearClip = camera.nearClip;
    camera_.farClip = camera.farClip;
    camera_.filmWidth = float(width);
    camera_.filmHeight = float(height);
    camera_.projection = uint32_t(camera.projection);
    if (camera.projection == CameraProjection::Orthographic) {
        // Mitsuba: camera-space x in [-1, 1], y in [-1 / aspect, 1 / aspect].
        camera_.tanHalfFovX = 1.0f;
        camera_.tanHalfFovY = float(height) / float(width);
        return;
    }
    float fovX = 0.0f, fovY = 0.0f;
    camera.fieldOfView(width, height, &fovX, &fovY);
    camera_.tanHalfFovX = std::tan(0.5f * fovX);
    camera_.tanHalfFovY = std::tan(0.5f * fovY);
}

Ray CameraRayGenerator::generate(glm::vec2 filmPosition) const {
    const pg_shared::CameraRay shared = pg_shared::pgCameraRayThrough(camera_, filmPosition);
    Ray ray;
    ray.origin = shared.origin;
    ray.direction = shared.direction;
    ray.tMin = shared.tMin;
    ray.tMax = shared.tMax;
    return ray;
}

}  // namespace pg
