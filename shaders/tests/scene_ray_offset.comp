// Scene consistency test (tests/vulkan/scene_consistency_test.cpp): robust ray origins and shadow
// segments (shaders/shared/ray_offset_shared.h) and the shading frame (shading_frame.h), which
// must give the CPU's bits (shaders/shared/scene_test_layout.h).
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
    SceneRayOffsetQuery queries[];
};
layout(set = 0, binding = SCENE_TEST_RESULTS_BINDING, scalar) writeonly buffer Results {
    SceneRayOffsetResult results[];
};

void main() {
    const uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) return;
    const SceneRayOffsetQuery q = queries[i];
    PointWithError from;
    from.point = q.point;
    from.error = q.error;
    PointWithError to;
    to.point = q.otherPoint;
    to.error = q.otherError;
    SceneRayOffsetResult r;
    r.origin = pgOffsetRayOrigin(from, q.normal, q.direction);
    const ShadowSegment segment = pgSpawnShadowSegment(from, q.normal, to, q.otherNormal);
    r.segmentOrigin = segment.origin;
    r.segmentDirection = segment.direction;
    r.segmentTMax = segment.tMax;
    const ShadowSegment toPoint = pgSpawnShadowSegmentToPoint(from, q.normal, q.otherPoint);
    r.pointSegmentOrigin = toPoint.origin;
    r.pointSegmentDirection = toPoint.direction;
    const ShadingFrame frame = pgShadingFrameFromNormal(q.normal);
    r.frameS = frame.s;
    r.frameT = frame.t;
    r.local = pgShadingFrameToLocal(frame, q.direction);
    results[i] = r;
}
