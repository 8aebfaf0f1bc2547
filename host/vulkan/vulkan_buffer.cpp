#include "host/vulkan/vulkan_buffer.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "host/vulkan/command_stream.h"
#include "host/vulkan/vulkan_context.h"

namespace pg::vk {
namespace {

VkDeviceSize roundUp(VkDeviceSize value, VkDeviceSize multiple) {
    return (value + multiple - 1) / multiple * multiple;
}

// Memory type preferences per kind, tried in order: {required, preferred}.
struct MemoryChoice {
    VkMemoryPropertyFlags required;
    VkMemoryPropertyFlags preferred;
};

std::vector<MemoryChoice> memoryChoices(VulkanMemoryKind kind) {
    constexpr VkMemoryPropertyFlags visible = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
    constexpr VkMemoryPropertyFlags coherent = VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    constexpr VkMemoryPropertyFlags cached = VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
    switch (kind) {
        case VulkanMemoryKind::DeviceLocal:
            // Any type at all as the last resort: some implementations have no DEVICE_LOCAL
            // type among those a given buffer allows.
            return {{VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0}, {0, 0}};
        case VulkanMemoryKind::HostUpload:
            return {{visible, coherent}};
        case VulkanMemoryKind::HostReadback:
            return {{visible, cached | coherent}, {visible, cached}, {visible, 0}};
    }
    return {};
}

}  // namespace

const char* vulkanMemoryKindName(VulkanMemoryKind kind) {
    switch (kind) {
        case VulkanMemoryKind::DeviceLocal: return "DeviceLocal";
        case VulkanMemoryKind::HostUpload: return "HostUpload";
        case VulkanMemoryKind::HostReadback: return "HostReadback";
    }
    return "unknown";
}

VulkanBuffer::VulkanBuffer(VulkanContext& context, VkDeviceSize size, VkBufferUsageFlags usage,
                           VulkanMemoryKind kind)
    : context_(&context),
      size_(size),
      allocatedSize_(std::max(kMinimumAllocatedSize, roundUp(size, 4))),
      usage_(usage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT),
      kind_(kind) {
    const VkDevice device = context.device();
    const std::string what = std::string(vulkanMemoryKindName(kind)) + " buffer of " +
                             std::to_string(size) + " bytes";
    VkBufferCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
    info.size = allocatedSize_;
    info.usage = usage_;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VkResult result = vkCreateBuffer(device, &info, nullptr, &buffer_);
    if (result != VK_SUCCESS)
        throw std::runtime_error("vkCreateBuffer for a " + what + " failed with " +
                                 vkResultName(result));
    try {
        VkMemoryRequirements requirements{};
        vkGetBufferMemoryRequirements(device, buffer_, &requirements);
        std::optional<uint32_t> type;
        for (const MemoryChoice& choice : memoryChoices(kind)) {
            type = context.findMemoryType(requirements.memoryTypeBits, choice.required,
                                          choice.preferred);
            if (type) break;
        }
        if (!type)
            throw std::runtime_error("no Vulkan memory type fits a " + what +
                                     " (memoryTypeBits " +
                                     std::to_string(requirements.memoryTypeBits) + ")");
        memoryType_ = *type;
        memorySize_ = requirements.size;
        const VkMemoryPropertyFlags flags =
            context.memoryProperties().memoryTypes[memoryType_].propertyFlags;
        coherent_ = flags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;

        VkMemoryAllocateInfo allocation{};
        allocation.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
        allocation.allocationSize = requirements.size;
        allocation.memoryTypeIndex = memoryType_;
        result = vkAllocateMemory(device, &allocation, nullptr, &memory_);
        if (result != VK_SUCCESS)
            throw std::runtime_error("vkAllocateMemory of " + std::to_string(requirements.size) +
                                     " bytes (memory type " + std::to_string(memoryType_) +
                                     ") for a " + what + " failed with " + vkResultName(result));
        PG_VK_CHECK(vkBindBufferMemory(device, buffer_, memory_, 0));
        const bool hostVisible = flags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
        const bool map = hostVisible && !(kind == VulkanMemoryKind::DeviceLocal &&
                                          context.forceStagingTransfers());
        if (map) {
            void* pointer = nullptr;
            PG_VK_CHECK(vkMapMemory(device, memory_, 0, VK_WHOLE_SIZE, 0, &pointer));
            mapped_ = static_cast<std::byte*>(pointer);
        }
    } catch (...) {
        release();
        throw;
    }
}

VulkanBuffer::~VulkanBuffer() { release(); }

void VulkanBuffer::release() {
    if (!context_) return;
    const VkDevice device = context_->device();
    if (mapped_) vkUnmapMemory(device, memory_);
    if (buffer_ != VK_NULL_HANDLE) vkDestroyBuffer(device, buffer_, nullptr);
    if (memory_ != VK_NULL_HANDLE) vkFreeMemory(device, memory_, nullptr);
    mapped_ = nullptr;
    buffer_ = VK_NULL_HANDLE;
    memory_ = VK_NULL_HANDLE;
}

VulkanBuffer::VulkanBuffer(VulkanBuffer&& other) noexcept { *this = std::move(other); }

VulkanBuffer& VulkanBuffer::operator=(VulkanBuffer&& other) noexcept {
    if (this == &other) return *this;
    release();
    context_ = std::exchange(other.context_, nullptr);
    buffer_ = std::exchange(other.buffer_, VK_NULL_HANDLE);
    memory_ = std::exchange(other.memory_, VK_NULL_HANDLE);
    size_ = std::exchange(other.size_, 0);
    allocatedSize_ = std::exchange(other.allocatedSize_, 0);
    memorySize_ = std::exchange(other.memorySize_, 0);
    usage_ = std::exchange(other.usage_, 0);
    kind_ = other.kind_;
    memoryType_ = other.memoryType_;
    coherent_ = other.coherent_;
    mapped_ = std::exchange(other.mapped_, nullptr);
    return *this;
}

void VulkanBuffer::checkRange(const char* operation, VkDeviceSize offset, size_t bytes) const {
    if (!valid())
        throw std::logic_error(std::string("VulkanBuffer::") + operation + " on an empty buffer");
    if (offset > size_ || bytes > size_ - offset)
        throw std::out_of_range(std::string("VulkanBuffer::") + operation + " of " +
                                std::to_string(bytes) + " bytes at offset " +
                                std::to_string(offset) + " exceeds the buffer size " +
                                std::to_string(size_));
}

void VulkanBuffer::syncMappedRange(VkDeviceSize offset, VkDeviceSize bytes, bool flush) const {
    if (coherent_ || bytes == 0) return;
    // VkMappedMemoryRange: offset a multiple of nonCoherentAtomSize; size a multiple of it or
    // reaching the end of the allocation.
    const VkDeviceSize atom = context_->limits().nonCoherentAtomSize;
    VkMappedMemoryRange range{};
    range.sType = VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE;
    range.memory = memory_;
    range.offset = offset / atom * atom;
    const VkDeviceSize end = std::min(roundUp(offset + bytes, atom), memorySize_);
    range.size = end - range.offset;
    if (flush)
        PG_VK_CHECK(vkFlushMappedMemoryRanges(context_->device(), 1, &range));
    else
        PG_VK_CHECK(vkInvalidateMappedMemoryRanges(context_->device(), 1, &range));
}

void VulkanBuffer::upload(std::span<const std::byte> bytes, VkDeviceSize offset) {
    checkRange("upload", offset, bytes.size());
    if (bytes.empty()) return;
    if (mapped_) {
        std::memcpy(mapped_ + offset, bytes.data(), bytes.size());
        syncMappedRange(offset, bytes.size(), true);
        return;
    }
    VulkanBuffer staging(*context_, bytes.size(), 0, VulkanMemoryKind::HostUpload);
    staging.upload(bytes, 0);
    CommandStream stream(*context_, 0);
    stream.copyBuffer(staging, *this, bytes.size(), 0, offset);
    stream.submitAndWait();
}

void VulkanBuffer::download(std::span<std::byte> bytes, VkDeviceSize offset) const {
    checkRange("download", offset, bytes.size());
    if (bytes.empty()) return;
    if (mapped_) {
        syncMappedRange(offset, bytes.size(), false);
        std::memcpy(bytes.data(), mapped_ + offset, bytes.size());
        return;
    }
    VulkanBuffer staging(*context_, bytes.size(), 0, VulkanMemoryKind::HostReadback);
    CommandStream stream(*context_, 0);
    stream.copyBuffer(*this, staging, bytes.size(), offset, 0);
    stream.submitAndWait();
    staging.download(bytes, 0);
}

void VulkanBuffer::fillZero() {
    checkRange("fillZero", 0, 0);
    if (mapped_) {
        std::memset(mapped_, 0, allocatedSize_);
        syncMappedRange(0, allocatedSize_, true);
        return;
    }
    CommandStream stream(*context_, 0);
    stream.fillBuffer(*this, 0);
    stream.submitAndWait();
}

}  // namespace pg::vk
