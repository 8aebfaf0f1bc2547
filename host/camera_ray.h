// Primary rays of the perspective pinhole camera (scenes/scene.h Camera: Mitsuba convention,
// camera space looks along +z, +y up, +x towards the image's LEFT). The ray arithmetic is
// shaders/shared/camera_shared.h's, on the SceneCamera record this class fills; the shaders read
// the same record (host/vulkan/device_scene.h copies camera()).
#pragma once

#include <glm/glm.hpp>

#include "scenes/scene.h"
#include "shaders/shared/camera_shared.h"

namespace pg {

struct Ray {
    glm::vec3 origin{0.0f};
    glm::vec3 direction{0, 0, 1};  // unit
    float tMin = 0.0f;
    float tMax = 0.0f;
};

class CameraRayGenerator {
public:
    // `width`, `height`: film size in pixels (> 0).
    CameraRayGenerator(const Camera& camera, int width, int height);
    // The ray through film position `filmPosition` (pixels; (0, 0) is the top-left corner of
    // the image, (width, height) the bottom-right). tMin is the near clip plane's distance.
    Ray generate(glm::vec2 filmPosition) const;
    // The camera as the shaders see it: origin, the columns of the camera-to-world rotation,
    // the half-angle tangents (from Camera::fieldOfView), near clip and film size.
    const pg_shared::SceneCamera& camera() const { return camera_; }

private:
    pg_shared::SceneCamera camera_{};
};

}  // namespace pg
