// Primary rays of the perspective pinhole camera and of the orthographic camera, written once
// for both backends (host/
// camera_ray.cpp CameraRayGenerator fills a SceneCamera and calls pgCameraRayThrough; the
// shaders read the same record from the scene header). Mitsuba's convention (scenes/scene.h
// Camera): camera space looks along +z, +y is up, +x points to the image's LEFT.
#ifndef PG_SHADERS_SHARED_CAMERA_SHARED_H
#define PG_SHADERS_SHARED_CAMERA_SHARED_H

#include "shaders/shared/common_subset.h"
#include "shaders/shared/precise_math.h"
#include "shaders/shared/scene_layout.h"

PG_SHARED_BEGIN

struct CameraRay {
    vec3 origin;
    vec3 direction;  // unit
    float tMin;      // distance of the near clip plane along the ray
    float tMax;      // distance of the far clip plane along the ray (+inf without one)
};

// The ray through film position `filmPosition` in pixels ((0, 0): top-left corner of the image,
// (width, height): bottom-right).
PG_FN CameraRay pgCameraRayThrough(SceneCamera camera, vec2 filmPosition) {
    // Normalised device coordinates: x in [-1, 1] left to right, y in [-1, 1] top to bottom.
    const float ndcX = 2.0f * filmPosition.x / camera.filmWidth - 1.0f;
    const float ndcY = 2.0f * filmPosition.y / camera.filmHeight - 1.0f;
    if (camera.projection == PG_CAMERA_ORTHOGRAPHIC) {
        // Mitsuba's orthographic camera: parallel rays along camera +z from the near plane, the
        // film spanning the half extents in camera space (to_world scales it), maxt = far - near.
        const vec3 cameraPoint =
            vec3(-ndcX * camera.tanHalfFovX, -ndcY * camera.tanHalfFovY, camera.nearClip);
        PG_PRECISE vec3 origin = camera.origin + camera.cameraToWorldX * cameraPoint.x +
                                 camera.cameraToWorldY * cameraPoint.y +
                                 camera.cameraToWorldZ * cameraPoint.z;
        CameraRay parallel;
        parallel.origin = origin;
        parallel.direction = pgNormalize3(camera.cameraToWorldZ);
        parallel.tMin = 0.0f;
        parallel.tMax = camera.farClip - camera.nearClip;
        return parallel;
    }
    // Camera +x is the image's left, camera +y is up.
    const vec3 cameraDirection =
        pgNormalize3(vec3(-ndcX * camera.tanHalfFovX, -ndcY * camera.tanHalfFovY, 1.0f));
    PG_PRECISE vec3 worldDirection = camera.cameraToWorldX * cameraDirection.x +
                                     camera.cameraToWorldY * cameraDirection.y +
                                     camera.cameraToWorldZ * cameraDirection.z;
    const float worldLength = pgLength3(worldDirection);
    CameraRay ray;
    ray.origin = camera.origin;
    ray.direction = worldDirection / worldLength;
    // The near clip plane is at camera-space z = nearClip.
    PG_PRECISE float tMin = camera.nearClip / cameraDirection.z * worldLength;
    ray.tMin = tMin;
    // The far clip plane at camera-space z = farClip (Mitsuba's maxt = far_clip / d.z).
    PG_PRECISE float tMax = camera.farClip / cameraDirection.z * worldLength;
    ray.tMax = tMax;
    return ray;
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_CAMERA_SHARED_H
