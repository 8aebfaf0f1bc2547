// Smoke test of the texel-buffer and uniform-buffer descriptor kinds: reads RGBA32F texels
// through a uniform texel buffer, weights them with a uniform block and writes R32UI values
// through a storage texel buffer (shaders/shared/test_layout.h).
#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require

#include "shaders/shared/test_layout.h"

layout(local_size_x_id = TEST_WORKGROUP_SIZE_ID, local_size_x = TEST_DEFAULT_WORKGROUP_SIZE) in;

layout(set = 0, binding = TEST_TEXEL_INPUT_BINDING) uniform samplerBuffer texels;
layout(set = 0, binding = TEST_TEXEL_UNIFORM_BINDING, scalar) uniform Uniforms {
    TexelUniforms uniforms;
};
layout(set = 0, binding = TEST_TEXEL_OUTPUT_BINDING, r32ui) uniform writeonly uimageBuffer packed;

void main() {
    const int i = int(gl_GlobalInvocationID.x);
    if (i >= int(uniforms.count)) return;
    const float weighted = dot(texelFetch(texels, i), uniforms.dotWeights);
    imageStore(packed, i, uvec4(uint(weighted) + uniforms.offset));
}
