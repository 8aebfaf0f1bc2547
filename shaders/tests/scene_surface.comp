// Scene consistency test (tests/vulkan/scene_consistency_test.cpp): surface interactions at
// given (global triangle, b1, b2), pgSurfaceAtBarycentrics (shaders/shared/scene_test_layout.h).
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
    SceneSurfaceQuery queries[];
};
layout(set = 0, binding = SCENE_TEST_RESULTS_BINDING, scalar) writeonly buffer Results {
    SceneSurfaceResult results[];
};

void main() {
    const uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) return;
    const SceneSurfaceQuery q = queries[i];
    const SurfaceInteraction si = pgSurfaceAtBarycentrics(q.globalTriangle, q.b1, q.b2);
    SceneSurfaceResult r;
    r.point = si.position.point;
    r.error = si.position.error;
    r.geometricNormal = si.geometricNormal;
    r.shadingNormal = si.shadingNormal;
    r.uv = si.uv;
    r.meshIndex = si.meshIndex;
    r.triangleIndex = si.triangleIndex;
    results[i] = r;
}
