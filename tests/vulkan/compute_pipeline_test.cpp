// Compute pipelines from embedded SPIR-V: exact results of the test shaders (push constants,
// specialization constants, scalar-layout structs, texel and uniform buffers, float atomics and
// int64), several dispatches in one submit, indirect dispatch, rebinding sets between frames,
// and the errors of wrong use.
#include <bit>
#include <functional>
#include <numeric>

#include <gtest/gtest.h>

#include "host/vulkan/command_stream.h"
#include "host/vulkan/compute_pipeline.h"
#include "host/vulkan/descriptor_set.h"
#include "host/vulkan/vulkan_buffer.h"
#include "host/vulkan/vulkan_buffer_view.h"
#include "shaders/shared/test_layout.h"
#include "tests/vulkan/vulkan_test_support.h"

namespace pg::vk {
namespace {

using namespace test_layout;

class ComputePipelineTest : public test::VulkanTest {};

constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;

ComputePipelineDescription fillDescription(uint32_t workgroupSize = TEST_DEFAULT_WORKGROUP_SIZE) {
    ComputePipelineDescription description;
    description.shader = "tests/fill_pattern.comp";
    description.bindings = {{TEST_FILL_OUTPUT_BINDING, DescriptorKind::StorageBuffer}};
    description.pushConstantSize = sizeof(FillPatternPush);
    description.specialization = {{TEST_WORKGROUP_SIZE_ID, workgroupSize}};
    return description;
}

std::vector<uint32_t> expectedPattern(uint32_t count, uint32_t multiplier, uint32_t offset) {
    std::vector<uint32_t> values(count);
    for (uint32_t i = 0; i < count; ++i) values[i] = i * multiplier + offset;
    return values;
}

uint32_t groupsFor(uint32_t count, uint32_t workgroupSize) {
    return (count + workgroupSize - 1) / workgroupSize;
}

TEST_F(ComputePipelineTest, FillPatternIsExactForSeveralWorkgroupSizes) {
    for (uint32_t workgroupSize : {1u, 32u, 64u, 256u}) {
        SCOPED_TRACE(workgroupSize);
        ComputePipeline pipeline(context(), fillDescription(workgroupSize));
        constexpr uint32_t kCount = 1000;  // not a multiple of any workgroup size but 1
        VulkanBuffer output(context(), kCount * 4, kStorage, VulkanMemoryKind::DeviceLocal);
        output.fillZero();
        DescriptorSet set(pipeline);
        set.bindBuffer(TEST_FILL_OUTPUT_BINDING, output);
        CommandStream stream(context());
        stream.dispatch(pipeline, set, FillPatternPush{kCount, 3, 17}, groupsFor(kCount, workgroupSize));
        stream.submitAndWait();
        EXPECT_EQ(output.downloadValues<uint32_t>(kCount), expectedPattern(kCount, 3, 17));
    }
}

TEST_F(ComputePipelineTest, AddArraysHonoursScalarLayoutAndSpecialization) {
    constexpr uint32_t kCount = 333;
    std::vector<TestElement> first(kCount), second(kCount), expected(kCount);
    for (uint32_t i = 0; i < kCount; ++i) {
        // Small integers and halves: every result is exact in float, fused or not.
        first[i] = {0.5f * i, glm::vec3(i, -1.0f * i, 2.0f), i};
        second[i] = {1.0f, glm::vec3(0.5f, 1.5f, -0.25f * i), 1000u + i};
    }
    const float scale = 4.0f, bias = 0.25f;
    for (uint32_t i = 0; i < kCount; ++i)
        expected[i] = {first[i].weight * scale + second[i].weight + bias,
                       first[i].position * scale + second[i].position, first[i].id + second[i].id};

    ComputePipelineDescription description;
    description.shader = "tests/add_arrays.comp";
    description.bindings = {{TEST_ADD_FIRST_BINDING, DescriptorKind::StorageBuffer},
                            {TEST_ADD_SECOND_BINDING, DescriptorKind::StorageBuffer},
                            {TEST_ADD_RESULT_BINDING, DescriptorKind::StorageBuffer}};
    description.pushConstantSize = sizeof(AddArraysPush);
    description.specialization = {{TEST_WORKGROUP_SIZE_ID, 128},
                                  {TEST_ADD_SCALE_ID, std::bit_cast<uint32_t>(scale)}};
    ComputePipeline pipeline(context(), description);
    VulkanBuffer a(context(), kCount * sizeof(TestElement), kStorage, VulkanMemoryKind::HostUpload);
    VulkanBuffer b(context(), kCount * sizeof(TestElement), kStorage, VulkanMemoryKind::DeviceLocal);
    VulkanBuffer result(context(), kCount * sizeof(TestElement), kStorage, VulkanMemoryKind::HostReadback);
    a.uploadValues<TestElement>(first);
    b.uploadValues<TestElement>(second);
    DescriptorSet set(pipeline);
    set.bindBuffer(TEST_ADD_FIRST_BINDING, a)
        .bindBuffer(TEST_ADD_SECOND_BINDING, b)
        .bindBuffer(TEST_ADD_RESULT_BINDING, result);
    CommandStream stream(context());
    stream.dispatch(pipeline, set, AddArraysPush{kCount, bias}, groupsFor(kCount, 128));
    stream.computeToHostBarrier();
    stream.submitAndWait();
    const std::vector<TestElement> got = result.downloadValues<TestElement>(kCount);
    for (uint32_t i = 0; i < kCount; ++i) {
        ASSERT_EQ(got[i].weight, expected[i].weight) << i;
        ASSERT_EQ(got[i].position, expected[i].position) << i;
        ASSERT_EQ(got[i].id, expected[i].id) << i;
    }
}

TEST_F(ComputePipelineTest, TexelAndUniformBuffers) {
    constexpr uint32_t kCount = 100;
    std::vector<glm::vec4> texels(kCount);
    for (uint32_t i = 0; i < kCount; ++i) texels[i] = glm::vec4(i, 2.0f * i, 1.0f, 0.0f);
    const TexelUniforms uniforms{glm::vec4(1.0f, 10.0f, 100.0f, 5.0f), kCount, 7};

    ComputePipelineDescription description;
    description.shader = "tests/texel_buffers.comp";
    description.bindings = {{TEST_TEXEL_INPUT_BINDING, DescriptorKind::UniformTexelBuffer},
                            {TEST_TEXEL_UNIFORM_BINDING, DescriptorKind::UniformBuffer},
                            {TEST_TEXEL_OUTPUT_BINDING, DescriptorKind::StorageTexelBuffer}};
    ComputePipeline pipeline(context(), description);
    VulkanBuffer input(context(), kCount * sizeof(glm::vec4), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
                       VulkanMemoryKind::DeviceLocal);
    VulkanBuffer uniformBuffer(context(), sizeof(TexelUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                               VulkanMemoryKind::HostUpload);
    VulkanBuffer output(context(), kCount * 4, VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT,
                        VulkanMemoryKind::DeviceLocal);
    input.uploadValues<glm::vec4>(texels);
    uniformBuffer.uploadValues<TexelUniforms>(std::span(&uniforms, 1));
    VulkanBufferView inputView(input, VK_FORMAT_R32G32B32A32_SFLOAT);
    VulkanBufferView outputView(output, VK_FORMAT_R32_UINT);
    DescriptorSet set(pipeline);
    set.bindTexelBuffer(TEST_TEXEL_INPUT_BINDING, inputView)
        .bindBuffer(TEST_TEXEL_UNIFORM_BINDING, uniformBuffer)
        .bindTexelBuffer(TEST_TEXEL_OUTPUT_BINDING, outputView);
    CommandStream stream(context());
    stream.dispatch(pipeline, set, std::span<const std::byte>(), groupsFor(kCount, 64));
    stream.submitAndWait();
    const std::vector<uint32_t> got = output.downloadValues<uint32_t>(kCount);
    for (uint32_t i = 0; i < kCount; ++i) ASSERT_EQ(got[i], i + 20 * i + 100 + 7) << i;
}

TEST_F(ComputePipelineTest, FloatAtomicsAndInt64) {
    const VulkanFeatures& features = context().features();
    if (!features.shaderBufferFloat32AtomicAdd || !features.shaderInt64)
        GTEST_SKIP() << "the device lacks float atomics or int64";
    constexpr uint32_t kCount = 4096;
    ComputePipelineDescription description;
    description.shader = "tests/feature_probe.comp";
    description.bindings = {{TEST_PROBE_VALUES_BINDING, DescriptorKind::StorageBuffer},
                            {TEST_PROBE_RESULT_BINDING, DescriptorKind::StorageBuffer}};
    description.pushConstantSize = sizeof(FeatureProbePush);
    ComputePipeline pipeline(context(), description);
    VulkanBuffer values(context(), kCount * 4, kStorage, VulkanMemoryKind::DeviceLocal);
    VulkanBuffer result(context(), sizeof(FeatureProbeResult), kStorage, VulkanMemoryKind::HostReadback);
    values.uploadValues<float>(std::vector<float>(kCount, 0.25f));  // every partial sum is exact
    result.fillZero();
    DescriptorSet set(pipeline);
    set.bindBuffer(TEST_PROBE_VALUES_BINDING, values).bindBuffer(TEST_PROBE_RESULT_BINDING, result);
    CommandStream stream(context());
    stream.dispatch(pipeline, set, FeatureProbePush{kCount, 3000000000u}, groupsFor(kCount, 64));
    stream.submitAndWait();
    const FeatureProbeResult got = result.downloadValues<FeatureProbeResult>(1)[0];
    EXPECT_EQ(got.sum, 1024.0f);
    const uint64_t product = uint64_t(3000000000u) * 3000000000u;
    EXPECT_EQ(got.productLow, uint32_t(product));
    EXPECT_EQ(got.productHigh, uint32_t(product >> 32));
}

TEST_F(ComputePipelineTest, OneSubmitRunsDependentDispatchesAndCopies) {
    // fill -> copy -> fill over a window -> copy back: barriers order the four commands.
    ComputePipeline pipeline(context(), fillDescription());
    constexpr uint32_t kCount = 512;
    VulkanBuffer first(context(), kCount * 4, kStorage, VulkanMemoryKind::DeviceLocal);
    VulkanBuffer second(context(), kCount * 4, kStorage, VulkanMemoryKind::DeviceLocal);
    VulkanBuffer readback(context(), kCount * 4, 0, VulkanMemoryKind::HostReadback);
    DescriptorSet setFirst(pipeline), setSecond(pipeline);
    setFirst.bindBuffer(TEST_FILL_OUTPUT_BINDING, first);
    setSecond.bindBuffer(TEST_FILL_OUTPUT_BINDING, second, 256);  // elements 64.. of `second`
    CommandStream stream(context());
    stream.dispatch(pipeline, setFirst, FillPatternPush{kCount, 1, 0}, groupsFor(kCount, 64))
        .computeToTransferBarrier()
        .copyBuffer(first, second, kCount * 4)
        .transferToComputeBarrier()
        .dispatch(pipeline, setSecond, FillPatternPush{16, 0, 9999}, 1)
        .computeToTransferBarrier()
        .copyBuffer(second, readback, kCount * 4)
        .transferToHostBarrier()
        .fillBuffer(first, 0xabababab, 16, 32);
    EXPECT_FALSE(stream.empty());
    stream.submitAndWait();
    EXPECT_TRUE(stream.empty());
    std::vector<uint32_t> expected = expectedPattern(kCount, 1, 0);
    for (uint32_t i = 64; i < 80; ++i) expected[i] = 9999;
    EXPECT_EQ(readback.downloadValues<uint32_t>(kCount), expected);
    const std::vector<uint32_t> filled = first.downloadValues<uint32_t>(16);
    for (uint32_t i = 0; i < 16; ++i)
        EXPECT_EQ(filled[i], i >= 4 && i < 12 ? 0xababababu : i) << i;
}

TEST_F(ComputePipelineTest, IndirectDispatchReadsArgumentsWrittenByTheDevice) {
    ComputePipeline pipeline(context(), fillDescription());
    VulkanBuffer arguments(context(), sizeof(VkDispatchIndirectCommand) + 4,
                           VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT, VulkanMemoryKind::DeviceLocal);
    VulkanBuffer output(context(), 1024 * 4, kStorage, VulkanMemoryKind::DeviceLocal);
    output.fillZero();
    const VkDispatchIndirectCommand groups{3, 1, 1};
    arguments.uploadValues<VkDispatchIndirectCommand>(std::span(&groups, 1), 4);
    DescriptorSet set(pipeline);
    set.bindBuffer(TEST_FILL_OUTPUT_BINDING, output);
    const FillPatternPush push{1024, 2, 1};
    CommandStream stream(context());
    stream.dispatchIndirect(pipeline, set, std::as_bytes(std::span(&push, 1)), arguments, 4);
    stream.submitAndWait();
    std::vector<uint32_t> expected = expectedPattern(1024, 2, 1);
    std::fill(expected.begin() + 3 * 64, expected.end(), 0u);  // only 3 groups of 64 ran
    EXPECT_EQ(output.downloadValues<uint32_t>(1024), expected);
    EXPECT_THROW(stream.dispatchIndirect(pipeline, set, std::as_bytes(std::span(&push, 1)), output),
                 std::runtime_error);  // no INDIRECT usage
    EXPECT_THROW(stream.dispatchIndirect(pipeline, set, std::as_bytes(std::span(&push, 1)),
                                         arguments, 8),
                 std::runtime_error);  // 12 bytes do not fit after offset 8 of 16
}

TEST_F(ComputePipelineTest, SetsAreRebindableBetweenFramesButNotWhileRecorded) {
    ComputePipeline pipeline(context(), fillDescription());
    VulkanBuffer frameA(context(), 256, kStorage, VulkanMemoryKind::DeviceLocal);
    VulkanBuffer frameB(context(), 256, kStorage, VulkanMemoryKind::DeviceLocal);
    DescriptorSet set(pipeline);
    CommandStream stream(context());
    set.bindBuffer(TEST_FILL_OUTPUT_BINDING, frameA);
    stream.dispatch(pipeline, set, FillPatternPush{64, 1, 100}, 1);
    // Rewriting now would invalidate the recording (Vulkan spec, descriptor set updates).
    EXPECT_THROW(set.bindBuffer(TEST_FILL_OUTPUT_BINDING, frameB), std::runtime_error);
    stream.submitAndWait();
    set.bindBuffer(TEST_FILL_OUTPUT_BINDING, frameB);  // the next frame
    stream.dispatch(pipeline, set, FillPatternPush{64, 1, 200}, 1);
    stream.submitAndWait();
    EXPECT_EQ(frameA.downloadValues<uint32_t>(64), expectedPattern(64, 1, 100));
    EXPECT_EQ(frameB.downloadValues<uint32_t>(64), expectedPattern(64, 1, 200));
}

std::string messageOf(const std::function<void()>& action) {
    try {
        action();
    } catch (const std::exception& error) {
        return error.what();
    }
    return "(no exception)";
}

TEST_F(ComputePipelineTest, WrongUseFailsWithAMessage) {
    ComputePipelineDescription unknown = fillDescription();
    unknown.shader = "tests/no_such_shader.comp";
    const std::string missing = messageOf([&] { ComputePipeline p(context(), unknown); });
    EXPECT_NE(missing.find("no embedded shader 'tests/no_such_shader.comp'"), std::string::npos) << missing;
    EXPECT_NE(missing.find("tests/fill_pattern.comp"), std::string::npos) << missing;

    ComputePipelineDescription badPush = fillDescription();
    badPush.pushConstantSize = 10;
    EXPECT_NE(messageOf([&] { ComputePipeline p(context(), badPush); }).find("push-constant size 10"),
              std::string::npos);
    ComputePipelineDescription twice = fillDescription();
    twice.bindings.push_back({TEST_FILL_OUTPUT_BINDING, DescriptorKind::UniformBuffer});
    EXPECT_NE(messageOf([&] { ComputePipeline p(context(), twice); }).find("binding 0 is described twice"),
              std::string::npos);

    ComputePipelineDescription small = fillDescription();
    small.maxDescriptorSets = 1;
    ComputePipeline pipeline(context(), small);
    EXPECT_EQ(pipeline.bindingKind(TEST_FILL_OUTPUT_BINDING), DescriptorKind::StorageBuffer);
    EXPECT_FALSE(pipeline.bindingKind(5).has_value());
    EXPECT_GE(pipeline.creationSeconds(), 0.0);
    DescriptorSet set(pipeline);
    EXPECT_NE(messageOf([&] { DescriptorSet another(pipeline); }).find("maxDescriptorSets = 1"),
              std::string::npos);

    CommandStream stream(context());
    EXPECT_FALSE(set.complete());
    EXPECT_EQ(set.unwrittenBindings(), std::vector<uint32_t>{0});
    EXPECT_NE(messageOf([&] { stream.dispatch(pipeline, set, FillPatternPush{}, 1); })
                  .find("bindings 0 of its descriptor set were never written"),
              std::string::npos);
    VulkanBuffer uniformOnly(context(), 64, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, VulkanMemoryKind::HostUpload);
    EXPECT_NE(messageOf([&] { set.bindBuffer(TEST_FILL_OUTPUT_BINDING, uniformOnly); })
                  .find("without VK_BUFFER_USAGE_STORAGE_BUFFER_BIT"),
              std::string::npos);
    VulkanBuffer output(context(), 64, kStorage, VulkanMemoryKind::DeviceLocal);
    EXPECT_NE(messageOf([&] { set.bindBuffer(3, output); }).find("binding 3: the pipeline has no such binding"),
              std::string::npos);
    EXPECT_NE(messageOf([&] { set.bindBuffer(TEST_FILL_OUTPUT_BINDING, output, 1); })
                  .find("not a multiple of the minimum offset alignment"),
              std::string::npos);
    EXPECT_NE(messageOf([&] { set.bindBuffer(TEST_FILL_OUTPUT_BINDING, output, 0, 128); })
                  .find("range 128 is empty or exceeds the buffer"),
              std::string::npos);
    set.bindBuffer(TEST_FILL_OUTPUT_BINDING, output);
    EXPECT_TRUE(set.complete());
    EXPECT_NE(messageOf([&] { stream.dispatch(pipeline, set, std::span<const std::byte>(), 1); })
                  .find("with 0 bytes of push constants; the pipeline declares 12"),
              std::string::npos);
    const uint32_t tooMany = context().limits().maxComputeWorkGroupCount[0];
    if (tooMany < UINT32_MAX) {
        EXPECT_NE(messageOf([&] { stream.dispatch(pipeline, set, FillPatternPush{}, tooMany + 1); })
                      .find("exceeds maxComputeWorkGroupCount"),
                  std::string::npos);
    }
    ComputePipeline other(context(), fillDescription());
    EXPECT_NE(messageOf([&] { stream.dispatch(other, set, FillPatternPush{}, 1); })
                  .find("with a descriptor set of another pipeline"),
              std::string::npos);
    EXPECT_TRUE(stream.empty());  // nothing of the refused commands was recorded
}

TEST_F(ComputePipelineTest, EmptyBuffersCanBeBound) {
    ComputePipeline pipeline(context(), fillDescription());
    VulkanBuffer empty(context(), 0, kStorage, VulkanMemoryKind::DeviceLocal);
    DescriptorSet set(pipeline);
    set.bindBuffer(TEST_FILL_OUTPUT_BINDING, empty);  // the 16 bytes of padding
    CommandStream stream(context());
    stream.dispatch(pipeline, set, FillPatternPush{0, 1, 1}, 1);  // count 0: writes nothing
    stream.dispatch(pipeline, set, FillPatternPush{0, 1, 1}, 0);  // no workgroups at all
    stream.submitAndWait();
    EXPECT_TRUE(empty.downloadValues<uint32_t>(0).empty());
}

}  // namespace
}  // namespace pg::vk
