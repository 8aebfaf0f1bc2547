// A VkBuffer with its own memory allocation (the renderer has a few large buffers, far below
// maxMemoryAllocationCount, so there is no sub-allocator).
//
// Memory kinds:
//   DeviceLocal   memory the shaders read fastest. Where that memory is also host-visible
//                 (lavapipe, integrated GPUs, resizable BAR) it is mapped and upload()/download()
//                 are memcpy; otherwise (a discrete GPU) they go through a temporary staging
//                 buffer and a copy on the compute queue.
//   HostUpload    host-visible (coherent preferred) memory the host writes and the device reads.
//   HostReadback  host-visible memory the device writes and the host reads (cached preferred).
// Non-coherent memory is flushed after host writes and invalidated before host reads.
//
// upload(), download() and fillZero() are synchronous: they return when the data has arrived.
// They must not run while a submitted command stream uses the buffer: between two
// submitAndWait() calls is always safe; between CommandStream::submit() and wait() only buffers
// the submission does not use may be touched.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "host/vulkan/vulkan_api.h"

namespace pg::vk {

class VulkanContext;

enum class VulkanMemoryKind { DeviceLocal, HostUpload, HostReadback };

// "DeviceLocal", "HostUpload", "HostReadback".
const char* vulkanMemoryKindName(VulkanMemoryKind kind);

class VulkanBuffer {
public:
    // The smallest VkBuffer this class creates: a buffer of logical size 0 gets this many bytes.
    static constexpr VkDeviceSize kMinimumAllocatedSize = 16;

    VulkanBuffer() = default;  // no buffer; valid() is false
    // `size` bytes (0 allowed: VkBufferCreateInfo::size must be greater than 0, so an empty
    // buffer is backed by kMinimumAllocatedSize bytes and still reports size() == 0). `usage`
    // is any combination of VK_BUFFER_USAGE_{STORAGE,UNIFORM,UNIFORM_TEXEL,STORAGE_TEXEL,
    // INDIRECT}_BUFFER_BIT; TRANSFER_SRC and TRANSFER_DST are always added (staging, fills,
    // copies). The allocated size is rounded up to a multiple of 4 so that vkCmdFillBuffer, whose
    // size must be a multiple of 4, covers every byte. Throws std::runtime_error naming the size
    // and kind when no memory type fits or the allocation fails.
    VulkanBuffer(VulkanContext& context, VkDeviceSize size, VkBufferUsageFlags usage,
                 VulkanMemoryKind kind);
    ~VulkanBuffer();
    VulkanBuffer(VulkanBuffer&& other) noexcept;
    VulkanBuffer& operator=(VulkanBuffer&& other) noexcept;
    VulkanBuffer(const VulkanBuffer&) = delete;
    VulkanBuffer& operator=(const VulkanBuffer&) = delete;

    bool valid() const { return buffer_ != VK_NULL_HANDLE; }
    VkBuffer handle() const { return buffer_; }
    // The logical size asked for (0 for an empty buffer).
    VkDeviceSize size() const { return size_; }
    // The size of the VkBuffer: max(kMinimumAllocatedSize, size() rounded up to 4).
    VkDeviceSize allocatedSize() const { return allocatedSize_; }
    VkBufferUsageFlags usage() const { return usage_; }
    VulkanMemoryKind kind() const { return kind_; }
    uint32_t memoryTypeIndex() const { return memoryType_; }
    // True when host access is a memcpy on persistently mapped memory (no staging copy).
    bool isMapped() const { return mapped_ != nullptr; }

    // Copies `bytes` to [offset, offset + bytes.size()). Throws std::out_of_range naming the
    // range and size() when it does not fit.
    void upload(std::span<const std::byte> bytes, VkDeviceSize offset = 0);
    // Copies [offset, offset + bytes.size()) into `bytes`. Throws std::out_of_range likewise.
    void download(std::span<std::byte> bytes, VkDeviceSize offset = 0) const;
    // Sets every allocated byte to 0.
    void fillZero();

    template <class T>
    void uploadValues(std::span<const T> values, VkDeviceSize offset = 0) {
        static_assert(std::is_trivially_copyable_v<T>);
        upload(std::as_bytes(values), offset);
    }
    template <class T>
    std::vector<T> downloadValues(size_t count, VkDeviceSize offset = 0) const {
        static_assert(std::is_trivially_copyable_v<T>);
        std::vector<T> values(count);
        download(std::as_writable_bytes(std::span<T>(values)), offset);
        return values;
    }

    VulkanContext& context() const { return *context_; }

private:
    void checkRange(const char* operation, VkDeviceSize offset, size_t bytes) const;
    // Flush (host writes) or invalidate (host reads) [offset, offset + bytes) when the memory is
    // not coherent, widened to nonCoherentAtomSize as the spec requires.
    void syncMappedRange(VkDeviceSize offset, VkDeviceSize bytes, bool flush) const;
    void release();

    VulkanContext* context_ = nullptr;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkDeviceSize size_ = 0;
    VkDeviceSize allocatedSize_ = 0;
    VkDeviceSize memorySize_ = 0;  // VkMemoryRequirements::size (the mapped range)
    VkBufferUsageFlags usage_ = 0;
    VulkanMemoryKind kind_ = VulkanMemoryKind::DeviceLocal;
    uint32_t memoryType_ = 0;
    bool coherent_ = false;
    std::byte* mapped_ = nullptr;
};

}  // namespace pg::vk
