// CommandStream: timestamps (monotonic, in seconds, "not available" without a query pool),
// submits of empty recordings, reuse across submits, and the dispatch + fence latency.
#include <chrono>
#include <cstdio>

#include <gtest/gtest.h>

#include "host/vulkan/command_stream.h"
#include "host/vulkan/compute_pipeline.h"
#include "host/vulkan/descriptor_set.h"
#include "host/vulkan/vulkan_buffer.h"
#include "shaders/shared/test_layout.h"
#include "tests/vulkan/vulkan_test_support.h"

namespace pg::vk {
namespace {

using namespace test_layout;

class CommandStreamTest : public test::VulkanTest {
protected:
    ComputePipelineDescription fillDescription() {
        ComputePipelineDescription description;
        description.shader = "tests/fill_pattern.comp";
        description.bindings = {{TEST_FILL_OUTPUT_BINDING, DescriptorKind::StorageBuffer}};
        description.pushConstantSize = sizeof(FillPatternPush);
        return description;
    }
};

TEST_F(CommandStreamTest, TimestampsAreMonotonicSeconds) {
    if (context().timestampValidBits() == 0) GTEST_SKIP() << "the compute queue has no timestamps";
    ComputePipeline pipeline(context(), fillDescription());
    constexpr uint32_t kCount = 1 << 20;
    VulkanBuffer output(context(), kCount * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                        VulkanMemoryKind::DeviceLocal);
    DescriptorSet set(pipeline);
    set.bindBuffer(TEST_FILL_OUTPUT_BINDING, output);
    CommandStream stream(context(), 8);
    EXPECT_TRUE(stream.timestampsAvailable());
    stream.writeTimestamp("start");
    for (int i = 0; i < 3; ++i) {
        stream.dispatch(pipeline, set, FillPatternPush{kCount, 1, uint32_t(i)}, kCount / 64);
        stream.computeToComputeBarrier();
        stream.writeTimestamp("fill " + std::to_string(i));
    }
    stream.submitAndWait();
    const std::vector<TimestampResult>& times = stream.timestamps();
    ASSERT_EQ(times.size(), 4u);
    EXPECT_EQ(times[0].label, "start");
    EXPECT_EQ(times[3].label, "fill 2");
    ASSERT_TRUE(times[0].seconds.has_value());
    EXPECT_EQ(*times[0].seconds, 0.0);
    for (size_t i = 1; i < times.size(); ++i) {
        ASSERT_TRUE(times[i].seconds.has_value());
        EXPECT_GE(*times[i].seconds, *times[i - 1].seconds) << times[i].label;
    }
    const std::optional<double> total = stream.secondsBetween("start", "fill 2");
    ASSERT_TRUE(total.has_value());
    EXPECT_GT(*total, 0.0);
    EXPECT_LT(*total, 60.0);
    EXPECT_FALSE(stream.secondsBetween("start", "no such label").has_value());
    const std::string report = stream.formatTimestamps();
    EXPECT_NE(report.find("start: 0.000 ms"), std::string::npos) << report;
    EXPECT_NE(report.find("fill 2: "), std::string::npos) << report;
    std::printf("three 4 MiB fills:\n%s", report.c_str());

    // The stream records again from empty: new labels, new values.
    stream.writeTimestamp("again");
    stream.dispatch(pipeline, set, FillPatternPush{64, 1, 0}, 1);
    stream.writeTimestamp("again end");
    stream.submitAndWait();
    ASSERT_EQ(stream.timestamps().size(), 2u);
    EXPECT_EQ(stream.timestamps()[1].label, "again end");
    EXPECT_GE(*stream.timestamps()[1].seconds, 0.0);
}

TEST_F(CommandStreamTest, WithoutQueriesTimestampsAreNotAvailable) {
    ComputePipeline pipeline(context(), fillDescription());
    VulkanBuffer output(context(), 256, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VulkanMemoryKind::DeviceLocal);
    DescriptorSet set(pipeline);
    set.bindBuffer(TEST_FILL_OUTPUT_BINDING, output);
    CommandStream stream(context(), 0);  // the same path as a queue with timestampValidBits 0
    EXPECT_FALSE(stream.timestampsAvailable());
    stream.writeTimestamp("before");
    stream.dispatch(pipeline, set, FillPatternPush{64, 1, 0}, 1);
    stream.writeTimestamp("after");
    stream.submitAndWait();
    ASSERT_EQ(stream.timestamps().size(), 2u);
    EXPECT_FALSE(stream.timestamps()[0].seconds.has_value());
    EXPECT_FALSE(stream.secondsBetween("before", "after").has_value());
    EXPECT_EQ(stream.formatTimestamps(), "before: not available\nafter: not available\n");
}

TEST_F(CommandStreamTest, TooManyTimestampsAreRefused) {
    CommandStream stream(context(), 2);
    stream.writeTimestamp("a").writeTimestamp("b");
    try {
        stream.writeTimestamp("c");
        FAIL() << "a third timestamp was accepted";
    } catch (const std::runtime_error& error) {
        EXPECT_NE(std::string(error.what()).find("already holds 2 timestamps"), std::string::npos)
            << error.what();
    }
    stream.submitAndWait();
    EXPECT_EQ(stream.timestamps().size(), 2u);
}

TEST_F(CommandStreamTest, EmptySubmitReturnsAtOnce) {
    CommandStream stream(context(), 0);
    EXPECT_TRUE(stream.empty());
    stream.submitAndWait();
    stream.writeTimestamp("only a label");  // no query pool: nothing recorded
    EXPECT_TRUE(stream.empty());
    stream.submitAndWait();
    ASSERT_EQ(stream.timestamps().size(), 1u);
    EXPECT_FALSE(stream.timestamps()[0].seconds.has_value());
    EXPECT_NE(stream.commandBuffer(), VK_NULL_HANDLE);
}

TEST_F(CommandStreamTest, CopiesAndFillsCheckTheirRanges) {
    VulkanBuffer a(context(), 64, 0, VulkanMemoryKind::DeviceLocal);
    VulkanBuffer b(context(), 32, 0, VulkanMemoryKind::DeviceLocal);
    CommandStream stream(context(), 0);
    EXPECT_THROW(stream.copyBuffer(a, b, 64), std::out_of_range);
    EXPECT_THROW(stream.copyBuffer(a, b, 16, 56), std::out_of_range);
    EXPECT_THROW(stream.fillBuffer(a, 0, 2, 4), std::out_of_range);
    EXPECT_THROW(stream.fillBuffer(a, 0, 0, 68), std::out_of_range);
    stream.copyBuffer(a, b, 0);  // nothing to copy: nothing recorded
    EXPECT_TRUE(stream.empty());
    stream.fillBuffer(a, 0x01020304u).transferToComputeBarrier();
    stream.computeToTransferBarrier().copyBuffer(a, b, 16, 8, 4);
    stream.submitAndWait();
    const std::vector<uint32_t> got = b.downloadValues<uint32_t>(5);
    EXPECT_EQ(got[1], 0x01020304u);
    EXPECT_EQ(got[4], 0x01020304u);
}

TEST_F(CommandStreamTest, MeasuresDispatchAndFenceLatency) {
    ComputePipeline pipeline(context(), fillDescription());
    VulkanBuffer output(context(), 256, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VulkanMemoryKind::DeviceLocal);
    DescriptorSet set(pipeline);
    set.bindBuffer(TEST_FILL_OUTPUT_BINDING, output);
    CommandStream stream(context(), 0);
    // The first dispatch compiles the pipeline on lavapipe: measured separately.
    auto start = std::chrono::steady_clock::now();
    stream.dispatch(pipeline, set, FillPatternPush{64, 1, 0}, 1);
    stream.submitAndWait();
    const double first = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    constexpr int kRounds = 200;
    start = std::chrono::steady_clock::now();
    for (int i = 0; i < kRounds; ++i) {
        stream.dispatch(pipeline, set, FillPatternPush{64, 1, uint32_t(i)}, 1);
        stream.submitAndWait();
    }
    const double each =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / kRounds;
    EXPECT_EQ(output.downloadValues<uint32_t>(1)[0], uint32_t(kRounds - 1));
    std::printf("pipeline creation %.2f ms, first dispatch + submit + wait %.2f ms, then %.1f us "
                "per dispatch + submit + fence wait (validation on)\n",
                pipeline.creationSeconds() * 1e3, first * 1e3, each * 1e6);
}

}  // namespace
}  // namespace pg::vk

namespace pg::vk {
namespace {

class CommandStreamAsyncTest : public test::VulkanTest {};

// submit() returns before the work is done, wait() completes it: the same results and
// timestamps as submitAndWait(), a second submit() before wait() is refused, a set recorded in
// the pending submission cannot be rewritten until wait(), and a stream destroyed with a
// pending submission waits for it.
TEST_F(CommandStreamAsyncTest, SubmitThenWaitGivesTheSameResultsAsSubmitAndWait) {
    ComputePipelineDescription description;
    description.shader = "tests/fill_pattern.comp";
    description.bindings = {{TEST_FILL_OUTPUT_BINDING, DescriptorKind::StorageBuffer}};
    description.pushConstantSize = sizeof(test_layout::FillPatternPush);
    ComputePipeline pipeline(context(), description);
    VulkanBuffer output(context(), 256 * sizeof(uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                        VulkanMemoryKind::HostReadback);
    VulkanBuffer other(context(), 256 * sizeof(uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                       VulkanMemoryKind::HostReadback);
    DescriptorSet set(pipeline);
    set.bindBuffer(TEST_FILL_OUTPUT_BINDING, output);
    CommandStream stream(context(), 4);
    const test_layout::FillPatternPush push{256u, 3u, 7u};
    stream.writeTimestamp("start");
    stream.dispatch(pipeline, set, push, 256 / TEST_DEFAULT_WORKGROUP_SIZE);
    stream.writeTimestamp("end");
    stream.submit();
    EXPECT_TRUE(stream.submitted());
    EXPECT_THROW(stream.submit(), std::logic_error);
    EXPECT_THROW(set.bindBuffer(TEST_FILL_OUTPUT_BINDING, other), std::runtime_error);
    stream.wait();
    EXPECT_FALSE(stream.submitted());
    const std::vector<uint32_t> values = output.downloadValues<uint32_t>(256);
    for (uint32_t i = 0; i < 256; ++i) EXPECT_EQ(values[i], i * 3u + 7u);
    EXPECT_EQ(stream.timestamps().size(), 2u);
    EXPECT_NO_THROW(set.bindBuffer(TEST_FILL_OUTPUT_BINDING, other));
    stream.wait();  // nothing pending: returns at once

    {
        CommandStream pending(context(), 0);
        pending.dispatch(pipeline, set, push, 256 / TEST_DEFAULT_WORKGROUP_SIZE);
        pending.submit();
    }  // destroyed while pending: waits (validation would report freeing a pending buffer)
    EXPECT_EQ(other.downloadValues<uint32_t>(256)[255], 255u * 3u + 7u);
}

}  // namespace
}  // namespace pg::vk
