// Smoke test: values[i] = i * multiplier + offset (shaders/shared/test_layout.h).
#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require

#include "shaders/shared/test_layout.h"

layout(local_size_x_id = TEST_WORKGROUP_SIZE_ID, local_size_x = TEST_DEFAULT_WORKGROUP_SIZE) in;

layout(set = 0, binding = TEST_FILL_OUTPUT_BINDING, scalar) writeonly buffer Output {
    uint values[];
};

layout(push_constant, scalar) uniform Push {
    FillPatternPush push;
};

void main() {
    const uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) return;
    values[i] = i * push.multiplier + push.offset;
}
