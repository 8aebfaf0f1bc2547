// Layouts of the Vulkan smoke-test shaders (shaders/tests/*.comp, tests/vulkan/): bindings,
// specialization constant ids, push constants and the element structs, written in the common
// subset of C++ and GLSL like guiding_layout.h. The buffers use `layout(scalar)`
// (GL_EXT_scalar_block_layout): members are aligned to their component size only, so a vec3
// after a float starts at byte 4, exactly where glm::vec3 lands in the C++ struct (std430 would
// put it at 16). The static_asserts below pin the C++ side.
#ifndef PG_SHADERS_SHARED_TEST_LAYOUT_H
#define PG_SHADERS_SHARED_TEST_LAYOUT_H

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

namespace test_layout {
using uint = uint32_t;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
#endif

// Specialization constant ids.
#define TEST_WORKGROUP_SIZE_ID 0  // local_size_x of every test shader
#define TEST_ADD_SCALE_ID 1       // add_arrays.comp: factor on the first input
#define TEST_DEFAULT_WORKGROUP_SIZE 64

// fill_pattern.comp: values[i] = i * multiplier + offset for i < count.
#define TEST_FILL_OUTPUT_BINDING 0
struct FillPatternPush {
    uint count;
    uint multiplier;
    uint offset;
};

// add_arrays.comp: result[i] = first[i] * scale + second[i] (+ bias on the weight), i < count.
#define TEST_ADD_FIRST_BINDING 0
#define TEST_ADD_SECOND_BINDING 1
#define TEST_ADD_RESULT_BINDING 2
struct TestElement {
    float weight;
    vec3 position;  // scalar layout: offset 4 (std430 would say 16)
    uint id;
};
struct AddArraysPush {
    uint count;
    float bias;
};

// texel_buffers.comp: packed[i] = uint(dot(texelFetch(texels, i), uniforms.dotWeights))
// + uniforms.offset, written through a storage texel buffer, i < uniforms.count.
#define TEST_TEXEL_INPUT_BINDING 0    // uniform texel buffer, R32G32B32A32_SFLOAT
#define TEST_TEXEL_UNIFORM_BINDING 1  // uniform buffer: TexelUniforms
#define TEST_TEXEL_OUTPUT_BINDING 2   // storage texel buffer, R32_UINT
struct TexelUniforms {
    vec4 dotWeights;
    uint count;
    uint offset;
};

// feature_probe.comp: atomicAdd on a float (VK_EXT_shader_atomic_float) and 64-bit integer
// arithmetic (shaderInt64): sum += values[i]; product64 = uint64(factor) * uint64(factor).
#define TEST_PROBE_VALUES_BINDING 0
#define TEST_PROBE_RESULT_BINDING 1
struct FeatureProbeResult {
    float sum;
    uint productLow;   // low 32 bits of the 64-bit product
    uint productHigh;  // high 32 bits
};
struct FeatureProbePush {
    uint count;
    uint factor;
};

#ifdef __cplusplus
static_assert(sizeof(FillPatternPush) == 12);
static_assert(offsetof(FillPatternPush, offset) == 8);
static_assert(sizeof(TestElement) == 20);
static_assert(offsetof(TestElement, weight) == 0);
static_assert(offsetof(TestElement, position) == 4);
static_assert(offsetof(TestElement, id) == 16);
static_assert(sizeof(AddArraysPush) == 8);
static_assert(offsetof(AddArraysPush, bias) == 4);
static_assert(sizeof(TexelUniforms) == 24);
static_assert(offsetof(TexelUniforms, count) == 16);
static_assert(offsetof(TexelUniforms, offset) == 20);
static_assert(sizeof(FeatureProbeResult) == 12);
static_assert(offsetof(FeatureProbeResult, productHigh) == 8);
static_assert(sizeof(FeatureProbePush) == 8);
}  // namespace test_layout
#endif

#endif  // PG_SHADERS_SHARED_TEST_LAYOUT_H
