// The descriptor set 0 of one ComputePipeline: which buffer or buffer view each binding sees.
// Bindings are written with vkUpdateDescriptorSets as they are set and may be rewritten between
// frames. A set must not be rewritten while a recording that binds it is not yet submitted
// (the spec invalidates such a command buffer): bind*() refuses that for the command stream
// that recorded the set last. Sets that differ within one frame are simply several
// DescriptorSet objects (up to the pipeline's maxDescriptorSets).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "host/vulkan/vulkan_api.h"

namespace pg::vk {

class ComputePipeline;
class VulkanBuffer;
class VulkanBufferView;

class DescriptorSet {
public:
    // Allocates a set from the pipeline's pool. Throws std::runtime_error when the pipeline's
    // maxDescriptorSets sets exist already. The pipeline must outlive the set.
    explicit DescriptorSet(const ComputePipeline& pipeline);
    // Frees the set to the pool (it must not be in a pending submission; CommandStream only
    // leaves completed ones).
    ~DescriptorSet();
    DescriptorSet(const DescriptorSet&) = delete;
    DescriptorSet& operator=(const DescriptorSet&) = delete;

    // Points a StorageBuffer or UniformBuffer binding at [offset, offset + range) of `buffer`.
    // VK_WHOLE_SIZE: to the end of the allocation (an empty buffer exposes its padding; pass
    // element counts to shaders in push constants). Throws std::runtime_error naming the binding
    // and values when the binding is not of a buffer kind, the buffer lacks the matching usage,
    // offset is not a multiple of min{Storage,Uniform}BufferOffsetAlignment, or the range is
    // empty, outside the buffer or above max{Storage,Uniform}BufferRange.
    DescriptorSet& bindBuffer(uint32_t binding, const VulkanBuffer& buffer,
                              VkDeviceSize offset = 0, VkDeviceSize range = VK_WHOLE_SIZE);
    // Points a UniformTexelBuffer or StorageTexelBuffer binding at `view`. Throws
    // std::runtime_error when the binding is not of a texel kind or the view's buffer lacks the
    // matching usage.
    DescriptorSet& bindTexelBuffer(uint32_t binding, const VulkanBufferView& view);

    // True when every binding of the pipeline's description has been written.
    bool complete() const;
    // The bindings not written yet, in description order.
    std::vector<uint32_t> unwrittenBindings() const;

    VkDescriptorSet handle() const { return set_; }
    const ComputePipeline& pipeline() const { return pipeline_; }

    // Called by CommandStream when it records a dispatch with this set: `recordingSerial` is the
    // stream's serial of the current recording (it changes when the recording is submitted).
    void markRecorded(const std::shared_ptr<uint64_t>& recordingSerial);

private:
    void checkWritable(uint32_t binding) const;
    void markWritten(uint32_t binding);

    const ComputePipeline& pipeline_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
    std::vector<uint32_t> written_;
    std::weak_ptr<uint64_t> recordedBy_;
    uint64_t recordedSerial_ = 0;
};

}  // namespace pg::vk
