// VulkanBuffer: every memory kind round-trips bytes at offsets, directly mapped (lavapipe's one
// memory type) and through staging copies (forceStagingTransfers, the discrete-GPU path);
// empty buffers; range errors; buffer views.
#include <numeric>

#include <gtest/gtest.h>

#include "host/vulkan/vulkan_buffer.h"
#include "host/vulkan/vulkan_buffer_view.h"
#include "tests/vulkan/vulkan_test_support.h"

namespace pg::vk {
namespace {

class VulkanBufferTest : public test::VulkanTest {};

constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;

std::vector<uint32_t> iota(size_t count, uint32_t first) {
    std::vector<uint32_t> values(count);
    std::iota(values.begin(), values.end(), first);
    return values;
}

// Writes a pattern at several offsets and reads it back, whole and in pieces.
void expectRoundTrip(VulkanContext& vulkan, VulkanMemoryKind kind, bool expectMapped) {
    SCOPED_TRACE(vulkanMemoryKindName(kind));
    VulkanBuffer buffer(vulkan, 4096, kStorage, kind);
    EXPECT_EQ(buffer.isMapped(), expectMapped);
    EXPECT_EQ(buffer.size(), 4096u);
    EXPECT_EQ(buffer.kind(), kind);
    buffer.fillZero();
    EXPECT_EQ(buffer.downloadValues<uint32_t>(1024), std::vector<uint32_t>(1024, 0));

    const std::vector<uint32_t> first = iota(100, 1);
    const std::vector<uint32_t> second = iota(7, 5000);
    buffer.uploadValues<uint32_t>(first, 0);
    buffer.uploadValues<uint32_t>(second, 1000);
    const std::vector<uint8_t> oddBytes = {0xde, 0xad, 0xbe};
    buffer.uploadValues<uint8_t>(oddBytes, 4093);  // the last three bytes, an odd offset

    EXPECT_EQ(buffer.downloadValues<uint32_t>(100), first);
    EXPECT_EQ(buffer.downloadValues<uint32_t>(7, 1000), second);
    EXPECT_EQ(buffer.downloadValues<uint32_t>(2, 1000 + 5 * 4), (std::vector<uint32_t>{5005, 5006}));
    EXPECT_EQ(buffer.downloadValues<uint8_t>(3, 4093), oddBytes);
    EXPECT_EQ(buffer.downloadValues<uint32_t>(1, 800), std::vector<uint32_t>{0});
    const std::vector<uint32_t> whole = buffer.downloadValues<uint32_t>(1024);
    EXPECT_EQ(whole[99], 100u);
    EXPECT_EQ(whole[250], 5000u);
    EXPECT_EQ(whole[100], 0u);
}

TEST_F(VulkanBufferTest, RoundTripsEveryMemoryKind) {
    VulkanContext& vulkan = context();
    const bool deviceLocalIsMappable = [&] {
        VulkanBuffer probe(vulkan, 16, kStorage, VulkanMemoryKind::DeviceLocal);
        return (vulkan.memoryProperties().memoryTypes[probe.memoryTypeIndex()].propertyFlags &
                VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) != 0;
    }();
    expectRoundTrip(vulkan, VulkanMemoryKind::DeviceLocal, deviceLocalIsMappable);
    expectRoundTrip(vulkan, VulkanMemoryKind::HostUpload, true);
    expectRoundTrip(vulkan, VulkanMemoryKind::HostReadback, true);
}

TEST_F(VulkanBufferTest, RoundTripsThroughStagingCopies) {
    VulkanContextOptions options = test::testContextOptions();
    options.forceStagingTransfers = true;
    std::unique_ptr<VulkanContext> staging = createContext(options);
    EXPECT_TRUE(staging->forceStagingTransfers());
    expectRoundTrip(*staging, VulkanMemoryKind::DeviceLocal, false);
    expectRoundTrip(*staging, VulkanMemoryKind::HostReadback, true);  // only DeviceLocal is forced
}

TEST_F(VulkanBufferTest, EmptyBuffersHaveLogicalSizeZero) {
    for (VulkanMemoryKind kind : {VulkanMemoryKind::DeviceLocal, VulkanMemoryKind::HostUpload,
                                  VulkanMemoryKind::HostReadback}) {
        VulkanBuffer empty(context(), 0, kStorage, kind);
        EXPECT_TRUE(empty.valid());
        EXPECT_NE(empty.handle(), VK_NULL_HANDLE);
        EXPECT_EQ(empty.size(), 0u);
        EXPECT_EQ(empty.allocatedSize(), VulkanBuffer::kMinimumAllocatedSize);
        EXPECT_NO_THROW(empty.upload({}, 0));
        EXPECT_NO_THROW(empty.download({}, 0));
        EXPECT_NO_THROW(empty.fillZero());
        EXPECT_TRUE(empty.downloadValues<uint32_t>(0).empty());
        const uint32_t one = 1;
        EXPECT_THROW(empty.upload(std::as_bytes(std::span(&one, 1))), std::out_of_range);
        EXPECT_THROW(empty.downloadValues<uint32_t>(1), std::out_of_range);
    }
}

TEST_F(VulkanBufferTest, SizesAreRoundedUpForFills) {
    VulkanBuffer buffer(context(), 18, kStorage, VulkanMemoryKind::DeviceLocal);
    EXPECT_EQ(buffer.size(), 18u);
    EXPECT_EQ(buffer.allocatedSize(), 20u);
    const std::vector<uint8_t> ones(18, 0xff);
    buffer.uploadValues<uint8_t>(ones);
    buffer.fillZero();
    EXPECT_EQ(buffer.downloadValues<uint8_t>(18), std::vector<uint8_t>(18, 0));
}

TEST_F(VulkanBufferTest, OutOfRangeAccessNamesTheRange) {
    VulkanBuffer buffer(context(), 64, kStorage, VulkanMemoryKind::HostUpload);
    const std::vector<uint32_t> values(4, 7);
    try {
        buffer.uploadValues<uint32_t>(values, 56);
        FAIL() << "an upload past the end was accepted";
    } catch (const std::out_of_range& error) {
        EXPECT_STREQ(error.what(),
                     "VulkanBuffer::upload of 16 bytes at offset 56 exceeds the buffer size 64");
    }
    EXPECT_THROW(buffer.downloadValues<uint32_t>(1, 65), std::out_of_range);
    EXPECT_THROW(buffer.downloadValues<uint32_t>(1, ~VkDeviceSize(0)), std::out_of_range);
    EXPECT_NO_THROW(buffer.uploadValues<uint32_t>(values, 48));
}

TEST_F(VulkanBufferTest, MovesOwnership) {
    VulkanBuffer first(context(), 32, kStorage, VulkanMemoryKind::HostReadback);
    const VkBuffer handle = first.handle();
    first.uploadValues<uint32_t>(iota(8, 10));
    VulkanBuffer second(std::move(first));
    EXPECT_FALSE(first.valid());
    EXPECT_EQ(second.handle(), handle);
    EXPECT_EQ(second.downloadValues<uint32_t>(8), iota(8, 10));
    VulkanBuffer third;
    EXPECT_FALSE(third.valid());
    third = std::move(second);
    EXPECT_EQ(third.handle(), handle);
    EXPECT_EQ(third.size(), 32u);
    EXPECT_THROW(second.fillZero(), std::logic_error);
}

TEST_F(VulkanBufferTest, BufferViewsCheckUsageFormatAndLimits) {
    VulkanContext& vulkan = context();
    VulkanBuffer texels(vulkan, 256, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
                        VulkanMemoryKind::DeviceLocal);
    VulkanBufferView whole(texels, VK_FORMAT_R32G32B32A32_SFLOAT);
    EXPECT_NE(whole.handle(), VK_NULL_HANDLE);
    EXPECT_EQ(whole.elementCount(), 16u);
    EXPECT_EQ(whole.range(), 256u);
    EXPECT_EQ(whole.format(), VK_FORMAT_R32G32B32A32_SFLOAT);
    EXPECT_EQ(&whole.buffer(), &texels);
    const VkDeviceSize alignment = vulkan.limits().minTexelBufferOffsetAlignment;
    if (alignment <= 128) {
        VulkanBufferView window(texels, VK_FORMAT_R32G32B32A32_UINT, 128, 64);
        EXPECT_EQ(window.elementCount(), 4u);
        EXPECT_EQ(window.offset(), 128u);
    }
    EXPECT_EQ(VulkanBufferView::formatSize(VK_FORMAT_R8_UINT), 1u);
    EXPECT_EQ(VulkanBufferView::formatSize(VK_FORMAT_R32_UINT), 4u);
    EXPECT_EQ(VulkanBufferView::formatSize(VK_FORMAT_R16G16B16A16_SFLOAT), 8u);
    EXPECT_EQ(VulkanBufferView::formatSize(VK_FORMAT_D32_SFLOAT), 0u);

    // A view of an empty buffer covers its 16 bytes of padding: one RGBA32 texel.
    VulkanBuffer empty(vulkan, 0, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, VulkanMemoryKind::DeviceLocal);
    EXPECT_EQ(VulkanBufferView(empty, VK_FORMAT_R32G32B32A32_SFLOAT).elementCount(), 1u);

    VulkanBuffer plain(vulkan, 256, kStorage, VulkanMemoryKind::DeviceLocal);
    auto messageOf = [](auto&& make) -> std::string {
        try {
            make();
        } catch (const std::runtime_error& error) {
            return error.what();
        }
        return "";
    };
    EXPECT_NE(messageOf([&] { VulkanBufferView v(plain, VK_FORMAT_R32_UINT); })
                  .find("without VK_BUFFER_USAGE_{UNIFORM,STORAGE}_TEXEL_BUFFER_BIT"),
              std::string::npos);
    EXPECT_NE(messageOf([&] { VulkanBufferView v(texels, VK_FORMAT_D32_SFLOAT); })
                  .find("not a texel buffer format"),
              std::string::npos);
    EXPECT_NE(messageOf([&] { VulkanBufferView v(texels, VK_FORMAT_R32G32B32A32_SFLOAT, 0, 24); })
                  .find("range 24 is not a positive multiple of the texel size 16"),
              std::string::npos);
    EXPECT_NE(messageOf([&] { VulkanBufferView v(texels, VK_FORMAT_R32_UINT, 0, 512); })
                  .find("range 512 exceeds the 256 bytes after offset"),
              std::string::npos);
    if (alignment > 1) {
        EXPECT_NE(messageOf([&] { VulkanBufferView v(texels, VK_FORMAT_R32_UINT, 1, 4); })
                      .find("minTexelBufferOffsetAlignment"),
                  std::string::npos);
    }
    const uint64_t maxElements = vulkan.limits().maxTexelBufferElements;
    if (maxElements <= (uint64_t(1) << 28)) {  // a buffer one 1-byte texel past the limit
        VulkanBuffer huge(vulkan, maxElements + 1, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
                          VulkanMemoryKind::DeviceLocal);
        EXPECT_NE(messageOf([&] { VulkanBufferView v(huge, VK_FORMAT_R8_UINT, 0, maxElements + 1); })
                      .find("exceed maxTexelBufferElements " + std::to_string(maxElements)),
                  std::string::npos);
    }
}

}  // namespace
}  // namespace pg::vk
