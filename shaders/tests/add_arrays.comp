// Smoke test: result[i] = first[i] * scale + second[i] on scalar-layout structs with a vec3 at
// byte offset 4 (shaders/shared/test_layout.h); scale is a specialization constant.
#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require

#include "shaders/shared/test_layout.h"

layout(local_size_x_id = TEST_WORKGROUP_SIZE_ID, local_size_x = TEST_DEFAULT_WORKGROUP_SIZE) in;
layout(constant_id = TEST_ADD_SCALE_ID) const float scale = 1.0;

layout(set = 0, binding = TEST_ADD_FIRST_BINDING, scalar) readonly buffer First {
    TestElement first[];
};
layout(set = 0, binding = TEST_ADD_SECOND_BINDING, scalar) readonly buffer Second {
    TestElement second[];
};
layout(set = 0, binding = TEST_ADD_RESULT_BINDING, scalar) writeonly buffer Result {
    TestElement result[];
};

layout(push_constant, scalar) uniform Push {
    AddArraysPush push;
};

void main() {
    const uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) return;
    TestElement a = first[i];
    TestElement b = second[i];
    TestElement sum;
    sum.weight = a.weight * scale + b.weight + push.bias;
    sum.position = a.position * scale + b.position;
    sum.id = a.id + b.id;
    result[i] = sum;
}
