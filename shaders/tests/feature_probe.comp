// Smoke test of two optional features the renderer enables when present: float atomics
// (VK_EXT_shader_atomic_float, for splatting) and 64-bit integers (shaderInt64).
#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_EXT_shader_atomic_float : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require

#include "shaders/shared/test_layout.h"

layout(local_size_x_id = TEST_WORKGROUP_SIZE_ID, local_size_x = TEST_DEFAULT_WORKGROUP_SIZE) in;

layout(set = 0, binding = TEST_PROBE_VALUES_BINDING, scalar) readonly buffer Values {
    float values[];
};
layout(set = 0, binding = TEST_PROBE_RESULT_BINDING, scalar) buffer Result {
    FeatureProbeResult result;
};

layout(push_constant, scalar) uniform Push {
    FeatureProbePush push;
};

void main() {
    const uint i = gl_GlobalInvocationID.x;
    if (i == 0) {
        const uint64_t product = uint64_t(push.factor) * uint64_t(push.factor);
        result.productLow = uint(product & 0xffffffffUL);
        result.productHigh = uint(product >> 32);
    }
    if (i >= push.count) return;
    atomicAdd(result.sum, values[i]);
}
