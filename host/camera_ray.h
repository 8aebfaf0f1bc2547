// Primary rays of the perspective pinhole camera (scenes/scene.h Camera: Mitsuba convention,
// camera space looks along +z, +y up, +x towards the image's LEFT).
#pragma once

#include <glm/glm.hpp>

#include "scenes/scene.h"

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

private:
    glm::mat3 cameraToWorldLinear_;
    glm::vec3 origin_;
    float tanHalfX_, tanHalfY_;
    float nearClip_;
    float width_, height_;
};

}  // namespace pg
