// Records one command buffer of compute work (dispatches, copies, fills, barriers, timestamps)
// and submits it with one vkQueueSubmit and a fence: a frame of several dispatches is one
// submit. After submitAndWait() the stream records again from empty.
//
// Synchronisation: commands inside one stream are ordered only by the barriers the caller
// records (computeToComputeBarrier() between a dispatch that writes a buffer and one that reads
// it, ...). Every submit ends with a full memory barrier (all device writes -> every later
// command and the host), so after submitAndWait() the results are visible to the host and to
// the next stream without further barriers.
//
// The stream does not own what it records: pipelines, descriptor sets and buffers must stay
// alive until submitAndWait() returns (or the stream is destroyed without submitting).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "host/vulkan/vulkan_api.h"

namespace pg::vk {

class VulkanContext;
class VulkanBuffer;
class ComputePipeline;
class DescriptorSet;

struct TimestampResult {
    std::string label;
    // Seconds since the stream's first timestamp; nullopt when the queue has no timestamps
    // (timestampValidBits == 0) or the stream was made with maxTimestamps == 0.
    std::optional<double> seconds;
};

class CommandStream {
public:
    // maxTimestamps: how many writeTimestamp() calls one recording may hold (0: none are
    // measured; their labels still appear in timestamps(), as not available).
    explicit CommandStream(VulkanContext& context, uint32_t maxTimestamps = 32);
    ~CommandStream();
    CommandStream(const CommandStream&) = delete;
    CommandStream& operator=(const CommandStream&) = delete;

    // Binds the pipeline and `set`, pushes `pushConstants` (exactly the pipeline's
    // pushConstantSize bytes) and dispatches groupsX * groupsY * groupsZ workgroups. Throws
    // std::runtime_error when the set belongs to another pipeline or has unwritten bindings,
    // the push-constant size differs, or a group count exceeds maxComputeWorkGroupCount.
    CommandStream& dispatch(const ComputePipeline& pipeline, DescriptorSet& set,
                            std::span<const std::byte> pushConstants, uint32_t groupsX,
                            uint32_t groupsY = 1, uint32_t groupsZ = 1);
    template <class PushConstants>
    CommandStream& dispatch(const ComputePipeline& pipeline, DescriptorSet& set,
                            const PushConstants& pushConstants, uint32_t groupsX,
                            uint32_t groupsY = 1, uint32_t groupsZ = 1) {
        static_assert(std::is_trivially_copyable_v<PushConstants>);
        return dispatch(pipeline, set, std::as_bytes(std::span(&pushConstants, 1)), groupsX,
                        groupsY, groupsZ);
    }
    // Like dispatch(), with the group counts read by the device from `arguments` at `offset`
    // (a VkDispatchIndirectCommand: three uint32). `arguments` needs
    // VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT; offset must be a multiple of 4.
    CommandStream& dispatchIndirect(const ComputePipeline& pipeline, DescriptorSet& set,
                                    std::span<const std::byte> pushConstants,
                                    const VulkanBuffer& arguments, VkDeviceSize offset = 0);

    // Copies `size` bytes (within both logical sizes; 0 records nothing).
    CommandStream& copyBuffer(const VulkanBuffer& source, const VulkanBuffer& destination,
                              VkDeviceSize size, VkDeviceSize sourceOffset = 0,
                              VkDeviceSize destinationOffset = 0);
    // Writes the 32-bit `value` repeatedly over [offset, offset + size); offset and size must be
    // multiples of 4. VK_WHOLE_SIZE: to the end of the allocation.
    CommandStream& fillBuffer(const VulkanBuffer& buffer, uint32_t value, VkDeviceSize offset = 0,
                              VkDeviceSize size = VK_WHOLE_SIZE);

    // A global memory barrier (vkCmdPipelineBarrier with one VkMemoryBarrier).
    CommandStream& barrier(VkPipelineStageFlags sourceStages, VkAccessFlags sourceAccess,
                           VkPipelineStageFlags destinationStages, VkAccessFlags destinationAccess);
    // Shader writes -> shader reads and writes of later dispatches.
    CommandStream& computeToComputeBarrier();
    // Shader writes -> later copies and fills (and their reads).
    CommandStream& computeToTransferBarrier();
    // Copies and fills -> later dispatches.
    CommandStream& transferToComputeBarrier();
    // Shader writes -> vkCmdDispatchIndirect reading its arguments.
    CommandStream& computeToIndirectBarrier();
    // Shader writes -> host reads after the submit (mapped HostReadback or DeviceLocal memory).
    CommandStream& computeToHostBarrier();
    // Copies and fills -> host reads after the submit.
    CommandStream& transferToHostBarrier();

    // Records a timestamp after all earlier commands (VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT).
    // Throws std::runtime_error when maxTimestamps are already recorded (maxTimestamps > 0).
    CommandStream& writeTimestamp(std::string label);

    // Ends the recording, submits it, waits for the fence and reads the timestamps; then
    // begins a new, empty recording. Nothing recorded: returns at once.
    void submitAndWait();
    // The two halves of submitAndWait, for work that overlaps the device: submit() ends the
    // recording and submits it; wait() waits for it, reads the timestamps and begins a new
    // recording (nothing submitted: returns at once). Between the two nothing may be recorded,
    // and what the submission uses must stay unchanged: no upload()/download() of its buffers,
    // no rewrite of its descriptor sets (DescriptorSet refuses one until wait() returns).
    // submit() twice without wait() throws std::logic_error. The destructor waits for a
    // pending submission.
    void submit();
    void wait();
    // A submission is pending (submit() without wait()).
    bool submitted() const { return submitted_; }
    // Nothing recorded since construction or the last submitAndWait().
    bool empty() const { return commandCount_ == 0; }

    // True when writeTimestamp() measures (maxTimestamps > 0 and the queue has valid bits).
    bool timestampsAvailable() const { return queryPool_ != VK_NULL_HANDLE; }
    // The timestamps of the last submitAndWait(), in recording order.
    const std::vector<TimestampResult>& timestamps() const { return results_; }
    // seconds(to) - seconds(from) of the last submit; nullopt when either label is missing or
    // not available.
    std::optional<double> secondsBetween(std::string_view from, std::string_view to) const;
    // One line per timestamp: "<label>: <ms> ms" or "<label>: not available".
    std::string formatTimestamps() const;

    // The command buffer being recorded, for commands this class has no method for.
    VkCommandBuffer commandBuffer() const { return commandBuffer_; }

private:
    void begin();
    void bindForDispatch(const ComputePipeline& pipeline, DescriptorSet& set,
                         std::span<const std::byte> pushConstants);

    VulkanContext& context_;
    VkCommandBuffer commandBuffer_ = VK_NULL_HANDLE;
    VkFence fence_ = VK_NULL_HANDLE;
    VkQueryPool queryPool_ = VK_NULL_HANDLE;
    uint32_t maxTimestamps_;
    std::vector<std::string> labels_;
    std::vector<TimestampResult> results_;
    size_t commandCount_ = 0;
    bool submitted_ = false;
    // Changes at every submit; descriptor sets remember the value they were recorded with so
    // that rewriting a set still bound in this recording is refused.
    std::shared_ptr<uint64_t> recordingSerial_;
};

}  // namespace pg::vk
