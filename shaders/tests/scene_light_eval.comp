// Scene consistency test (tests/vulkan/scene_light_consistency_test.cpp): radiance and density
// of area and environment lights, pgAreaRadiance, pgAreaPdf, pgEnvironmentRadiance,
// pgEnvironmentPdf (shaders/shared/scene_test_layout.h).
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
    SceneLightEvalQuery queries[];
};
layout(set = 0, binding = SCENE_TEST_RESULTS_BINDING, scalar) writeonly buffer Results {
    SceneLightEvalResult results[];
};

void main() {
    const uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) return;
    const SceneLightEvalQuery q = queries[i];
    SceneLightEvalResult r;
    r.areaRadiance = vec3(0.0f);
    r.areaPdf = 0.0f;
    r.environmentRadiance = vec3(0.0f);
    r.environmentPdf = 0.0f;
    if (q.areaLight != PG_SCENE_NONE) {
        const SurfaceInteraction hit =
            pgSurfaceAtBarycentrics(q.globalTriangle, q.barycentrics.x, q.barycentrics.y);
        r.areaRadiance = pgAreaRadiance(q.areaLight, hit, normalize(q.reference - hit.position.point));
        r.areaPdf = pgAreaPdf(q.areaLight, q.reference, hit);
    }
    if (q.environmentLight != PG_SCENE_NONE) {
        r.environmentRadiance = pgEnvironmentRadiance(q.environmentLight, q.direction);
        r.environmentPdf = pgEnvironmentPdf(q.environmentLight, q.direction);
    }
    results[i] = r;
}
