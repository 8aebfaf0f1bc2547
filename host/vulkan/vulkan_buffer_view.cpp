#include "host/vulkan/vulkan_buffer_view.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "host/vulkan/vulkan_buffer.h"
#include "host/vulkan/vulkan_context.h"

namespace pg::vk {

uint32_t VulkanBufferView::formatSize(VkFormat format) {
    switch (format) {
        case VK_FORMAT_R8_UNORM:
        case VK_FORMAT_R8_UINT: return 1;
        case VK_FORMAT_R32_SFLOAT:
        case VK_FORMAT_R32_UINT:
        case VK_FORMAT_R32_SINT:
        case VK_FORMAT_R8G8B8A8_UNORM:
        case VK_FORMAT_R8G8B8A8_UINT: return 4;
        case VK_FORMAT_R32G32_SFLOAT:
        case VK_FORMAT_R32G32_UINT:
        case VK_FORMAT_R32G32_SINT:
        case VK_FORMAT_R16G16B16A16_SFLOAT: return 8;
        case VK_FORMAT_R32G32B32A32_SFLOAT:
        case VK_FORMAT_R32G32B32A32_UINT:
        case VK_FORMAT_R32G32B32A32_SINT: return 16;
        default: return 0;
    }
}

VulkanBufferView::VulkanBufferView(const VulkanBuffer& buffer, VkFormat format,
                                   VkDeviceSize offset, VkDeviceSize range)
    : buffer_(buffer), format_(format), offset_(offset) {
    VulkanContext& context = buffer.context();
    const std::string what = "buffer view (format " + std::to_string(format) + ", offset " +
                             std::to_string(offset) + ")";
    const VkBufferUsageFlags texelUsages =
        VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT;
    if (!(buffer.usage() & texelUsages))
        throw std::runtime_error(what + ": the buffer was created without "
                                        "VK_BUFFER_USAGE_{UNIFORM,STORAGE}_TEXEL_BUFFER_BIT");
    const uint32_t texelBytes = formatSize(format);
    if (texelBytes == 0)
        throw std::runtime_error(what + ": the format is not a texel buffer format of this renderer");
    VkFormatFeatureFlags needed = 0;
    if (buffer.usage() & VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT)
        needed |= VK_FORMAT_FEATURE_UNIFORM_TEXEL_BUFFER_BIT;
    if (buffer.usage() & VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT)
        needed |= VK_FORMAT_FEATURE_STORAGE_TEXEL_BUFFER_BIT;
    if ((context.bufferFormatFeatures(format) & needed) != needed)
        throw std::runtime_error(what + ": the device does not support the format for the "
                                        "buffer's texel usages");
    const VkDeviceSize alignment = context.limits().minTexelBufferOffsetAlignment;
    if (offset % alignment != 0)
        throw std::runtime_error(what + ": offset is not a multiple of minTexelBufferOffsetAlignment " +
                                 std::to_string(alignment));
    if (offset >= buffer.allocatedSize())
        throw std::runtime_error(what + ": offset is beyond the buffer's " +
                                 std::to_string(buffer.allocatedSize()) + " bytes");
    if (range == VK_WHOLE_SIZE) {
        range_ = (buffer.allocatedSize() - offset) / texelBytes * texelBytes;
    } else {
        range_ = range;
        const VkDeviceSize limit = std::max(buffer.size(), offset) - offset;
        if (range_ > limit)
            throw std::runtime_error(what + ": range " + std::to_string(range) + " exceeds the " +
                                     std::to_string(limit) + " bytes after offset");
    }
    if (range_ == 0 || range_ % texelBytes != 0)
        throw std::runtime_error(what + ": range " + std::to_string(range_) +
                                 " is not a positive multiple of the texel size " +
                                 std::to_string(texelBytes));
    elementCount_ = range_ / texelBytes;
    const uint32_t maxElements = context.limits().maxTexelBufferElements;
    if (elementCount_ > maxElements)
        throw std::runtime_error(what + ": " + std::to_string(elementCount_) +
                                 " texels exceed maxTexelBufferElements " +
                                 std::to_string(maxElements));
    VkBufferViewCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO;
    info.buffer = buffer.handle();
    info.format = format;
    info.offset = offset;
    info.range = range_;
    PG_VK_CHECK(vkCreateBufferView(context.device(), &info, nullptr, &view_));
}

VulkanBufferView::~VulkanBufferView() {
    vkDestroyBufferView(buffer_.context().device(), view_, nullptr);
}

}  // namespace pg::vk
