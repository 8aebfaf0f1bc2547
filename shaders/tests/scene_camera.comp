// Scene consistency test (tests/vulkan/scene_consistency_test.cpp): camera rays and filter
// offsets, pgGenerateCameraRay and pgSampleFilterOffset (shaders/shared/scene_test_layout.h).
#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require

#include "shaders/include/scene_access.glsl"
#include "shaders/shared/scene_test_layout.h"

layout(local_size_x = SCENE_TEST_WORKGROUP_SIZE) in;
layout(push_constant, scalar) uniform Push {
    SceneTestPush push;
};
layout(set = 0, binding = SCENE_TEST_QUERIES_BINDING, scalar) readonly buffer Queries {
    SceneCameraQuery queries[];
};
layout(set = 0, binding = SCENE_TEST_RESULTS_BINDING, scalar) writeonly buffer Results {
    SceneCameraResult results[];
};

void main() {
    const uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) return;
    const SceneCameraQuery q = queries[i];
    const CameraRay ray = pgGenerateCameraRay(q.filmPosition);
    SceneCameraResult r;
    r.origin = ray.origin;
    r.direction = ray.direction;
    r.tMin = ray.tMin;
    r.filterOffset = pgSampleFilterOffset(q.u);
    results[i] = r;
}
