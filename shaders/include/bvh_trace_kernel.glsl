// Body of the BVH trace test shaders (shaders/tests/bvh_trace*.comp): one ray per invocation,
// closest hit or occlusion per ray (BvhTraceRay.flags), the result written to the same index
// (shaders/shared/bvh_layout.h). The consistency test compares it with Embree; the benchmark
// times it for the traversal's raw throughput. The including shader sets #version and, for the
// storage-buffer variant, PG_BVH_STORAGE_BUFFERS.
#ifndef PG_SHADERS_INCLUDE_BVH_TRACE_KERNEL_GLSL
#define PG_SHADERS_INCLUDE_BVH_TRACE_KERNEL_GLSL

#extension GL_EXT_scalar_block_layout : require

#include "shaders/include/bvh_traversal.glsl"
#include "shaders/shared/bvh_layout.h"

layout(local_size_x_id = PG_BVH_TRACE_WORKGROUP_SIZE_ID,
       local_size_x = PG_BVH_TRACE_DEFAULT_WORKGROUP_SIZE) in;

layout(set = 0, binding = PG_BVH_TRACE_RAYS_BINDING, scalar) readonly buffer BvhTraceRays {
    BvhTraceRay rays[];
};
layout(set = 0, binding = PG_BVH_TRACE_HITS_BINDING, scalar) writeonly buffer BvhTraceHits {
    PgHit hits[];
};
layout(push_constant, scalar) uniform BvhTracePushBlock { BvhTracePush push; };

void main() {
    if (gl_GlobalInvocationID.x >= push.rayCount) return;
    const uint index = push.firstRay + gl_GlobalInvocationID.x;
    const BvhTraceRay ray = rays[index];
    // One traversal for both kinds (pgTrace), as a path tracer mixing them per lane would.
    const bool occlusion = (ray.flags & PG_BVH_TRACE_OCCLUSION) != 0u;
    PgHit hit;
    const bool found = pgTrace(ray.origin, ray.direction, ray.tMin, ray.tMax, occlusion, hit);
    if (occlusion) hit = PgHit(0.0f, 0.0f, 0.0f, found ? 0u : PG_BVH_NO_TRIANGLE);
    hits[index] = hit;
}

#endif  // PG_SHADERS_INCLUDE_BVH_TRACE_KERNEL_GLSL
