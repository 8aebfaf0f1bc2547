// Scene consistency test (tests/vulkan/scene_light_consistency_test.cpp): light sampling from a
// reference point with given uniforms, pgSampleLight (shaders/shared/scene_test_layout.h).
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
    SceneLightSampleQuery queries[];
};
layout(set = 0, binding = SCENE_TEST_RESULTS_BINDING, scalar) writeonly buffer Results {
    SceneLightSampleResult results[];
};

void main() {
    const uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) return;
    const SceneLightSampleQuery q = queries[i];
    PgLightSample s;
    const bool sampled = pgSampleLight(q.reference, q.uSelect, q.uTriangle, q.uPoint, s);
    SceneLightSampleResult r;
    r.flags = (sampled ? SCENE_TEST_SAMPLED : 0u) | (s.isDelta ? SCENE_TEST_DELTA : 0u) |
              (s.isInfinite ? SCENE_TEST_INFINITE : 0u) |
              (s.lightHasSurface ? SCENE_TEST_HAS_SURFACE : 0u);
    r.lightIndex = s.lightIndex;
    r.triangle = s.triangle;
    r.pdf = s.pdf;
    r.value = s.value;
    r.wi = s.wi;
    r.pointOnLight = s.pointOnLight.point;
    r.pointError = s.pointOnLight.error;
    r.lightNormal = s.lightNormal;
    results[i] = r;
}
