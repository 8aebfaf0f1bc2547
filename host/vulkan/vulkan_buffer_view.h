// A VkBufferView: a typed window on a buffer for uniform texel buffers (samplerBuffer /
// texelFetch in GLSL) and storage texel buffers (imageBuffer / imageLoad, imageStore).
#pragma once

#include <cstdint>

#include "host/vulkan/vulkan_api.h"

namespace pg::vk {

class VulkanBuffer;

class VulkanBufferView {
public:
    // A view of `buffer` in `format` over [offset, offset + range). VK_WHOLE_SIZE: up to the
    // end of the allocation, rounded down to whole texels (a view of an empty buffer covers its
    // VulkanBuffer::kMinimumAllocatedSize bytes of padding: one RGBA32 texel). Throws
    // std::runtime_error naming the values when the buffer has neither texel usage, the format
    // is not one formatSize() knows or the device does not support it for the buffer's texel
    // usages, offset is not a multiple of minTexelBufferOffsetAlignment, range is not a whole
    // number of texels or exceeds the buffer, or the texel count exceeds maxTexelBufferElements.
    VulkanBufferView(const VulkanBuffer& buffer, VkFormat format, VkDeviceSize offset = 0,
                     VkDeviceSize range = VK_WHOLE_SIZE);
    ~VulkanBufferView();
    VulkanBufferView(const VulkanBufferView&) = delete;
    VulkanBufferView& operator=(const VulkanBufferView&) = delete;

    VkBufferView handle() const { return view_; }
    const VulkanBuffer& buffer() const { return buffer_; }
    VkFormat format() const { return format_; }
    VkDeviceSize offset() const { return offset_; }
    VkDeviceSize range() const { return range_; }
    VkDeviceSize elementCount() const { return elementCount_; }

    // Bytes per texel of the formats texel buffers here use (R8 and R8G8B8A8 in UNORM/UINT;
    // R32, R32G32, R32G32B32A32 in SFLOAT/UINT/SINT; R16G16B16A16_SFLOAT); 0 for any other.
    static uint32_t formatSize(VkFormat format);

private:
    const VulkanBuffer& buffer_;
    VkBufferView view_ = VK_NULL_HANDLE;
    VkFormat format_;
    VkDeviceSize offset_;
    VkDeviceSize range_ = 0;
    VkDeviceSize elementCount_ = 0;
};

}  // namespace pg::vk
