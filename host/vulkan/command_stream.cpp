#include "host/vulkan/command_stream.h"

#include <cstdio>
#include <stdexcept>

#include "host/vulkan/compute_pipeline.h"
#include "host/vulkan/descriptor_set.h"
#include "host/vulkan/vulkan_buffer.h"
#include "host/vulkan/vulkan_context.h"

namespace pg::vk {

CommandStream::CommandStream(VulkanContext& context, uint32_t maxTimestamps)
    : context_(context),
      maxTimestamps_(maxTimestamps),
      recordingSerial_(std::make_shared<uint64_t>(1)) {
    const VkDevice device = context.device();
    try {
        VkCommandBufferAllocateInfo allocation{};
        allocation.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
        allocation.commandPool = context.commandPool();
        allocation.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        allocation.commandBufferCount = 1;
        PG_VK_CHECK(vkAllocateCommandBuffers(device, &allocation, &commandBuffer_));
        VkFenceCreateInfo fenceInfo{};
        fenceInfo.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
        PG_VK_CHECK(vkCreateFence(device, &fenceInfo, nullptr, &fence_));
        // vkCmdWriteTimestamp requires a queue family with timestampValidBits > 0.
        if (maxTimestamps > 0 && context.timestampValidBits() > 0) {
            VkQueryPoolCreateInfo queryInfo{};
            queryInfo.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
            queryInfo.queryType = VK_QUERY_TYPE_TIMESTAMP;
            queryInfo.queryCount = maxTimestamps;
            PG_VK_CHECK(vkCreateQueryPool(device, &queryInfo, nullptr, &queryPool_));
        }
        begin();
    } catch (...) {
        if (queryPool_ != VK_NULL_HANDLE) vkDestroyQueryPool(device, queryPool_, nullptr);
        if (fence_ != VK_NULL_HANDLE) vkDestroyFence(device, fence_, nullptr);
        if (commandBuffer_ != VK_NULL_HANDLE)
            vkFreeCommandBuffers(device, context.commandPool(), 1, &commandBuffer_);
        throw;
    }
}

CommandStream::~CommandStream() {
    // A pending submission must complete before its command buffer is freed.
    if (submitted_) vkWaitForFences(context_.device(), 1, &fence_, VK_TRUE, UINT64_MAX);
    const VkDevice device = context_.device();
    if (queryPool_ != VK_NULL_HANDLE) vkDestroyQueryPool(device, queryPool_, nullptr);
    vkDestroyFence(device, fence_, nullptr);
    vkFreeCommandBuffers(device, context_.commandPool(), 1, &commandBuffer_);
}

void CommandStream::begin() {
    VkCommandBufferBeginInfo info{};
    info.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    PG_VK_CHECK(vkBeginCommandBuffer(commandBuffer_, &info));
    // Queries must be reset before vkCmdWriteTimestamp writes them.
    if (queryPool_ != VK_NULL_HANDLE) vkCmdResetQueryPool(commandBuffer_, queryPool_, 0, maxTimestamps_);
    labels_.clear();
    commandCount_ = 0;
}

void CommandStream::bindForDispatch(const ComputePipeline& pipeline, DescriptorSet& set,
                                    std::span<const std::byte> pushConstants) {
    const std::string& shader = pipeline.description().shader;
    if (&set.pipeline() != &pipeline)
        throw std::runtime_error("dispatch of " + shader +
                                 " with a descriptor set of another pipeline (" +
                                 set.pipeline().description().shader + ")");
    if (!set.complete()) {
        std::string missing;
        for (uint32_t binding : set.unwrittenBindings())
            missing += (missing.empty() ? "" : ", ") + std::to_string(binding);
        throw std::runtime_error("dispatch of " + shader + ": bindings " + missing +
                                 " of its descriptor set were never written");
    }
    if (pushConstants.size() != pipeline.description().pushConstantSize)
        throw std::runtime_error("dispatch of " + shader + " with " +
                                 std::to_string(pushConstants.size()) +
                                 " bytes of push constants; the pipeline declares " +
                                 std::to_string(pipeline.description().pushConstantSize));
    vkCmdBindPipeline(commandBuffer_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.handle());
    const VkDescriptorSet handle = set.handle();
    vkCmdBindDescriptorSets(commandBuffer_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout(), 0,
                            1, &handle, 0, nullptr);
    if (!pushConstants.empty())
        vkCmdPushConstants(commandBuffer_, pipeline.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0,
                           static_cast<uint32_t>(pushConstants.size()), pushConstants.data());
    set.markRecorded(recordingSerial_);
}

CommandStream& CommandStream::dispatch(const ComputePipeline& pipeline, DescriptorSet& set,
                                       std::span<const std::byte> pushConstants,
                                       uint32_t groupsX, uint32_t groupsY, uint32_t groupsZ) {
    const uint32_t* maxCount = context_.limits().maxComputeWorkGroupCount;
    if (groupsX > maxCount[0] || groupsY > maxCount[1] || groupsZ > maxCount[2])
        throw std::runtime_error(
            "dispatch of " + pipeline.description().shader + " with " + std::to_string(groupsX) +
            " x " + std::to_string(groupsY) + " x " + std::to_string(groupsZ) +
            " workgroups exceeds maxComputeWorkGroupCount " + std::to_string(maxCount[0]) + " x " +
            std::to_string(maxCount[1]) + " x " + std::to_string(maxCount[2]));
    bindForDispatch(pipeline, set, pushConstants);
    vkCmdDispatch(commandBuffer_, groupsX, groupsY, groupsZ);
    ++commandCount_;
    return *this;
}

CommandStream& CommandStream::dispatchIndirect(const ComputePipeline& pipeline, DescriptorSet& set,
                                               std::span<const std::byte> pushConstants,
                                               const VulkanBuffer& arguments, VkDeviceSize offset) {
    const std::string what = "indirect dispatch of " + pipeline.description().shader;
    if (!(arguments.usage() & VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT))
        throw std::runtime_error(what + ": the argument buffer lacks VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT");
    if (offset % 4 != 0 || offset > arguments.size() ||
        arguments.size() - offset < sizeof(VkDispatchIndirectCommand))
        throw std::runtime_error(what + ": arguments at offset " + std::to_string(offset) +
                                 " (a multiple of 4 with 12 bytes after it) do not fit the " +
                                 std::to_string(arguments.size()) + "-byte buffer");
    bindForDispatch(pipeline, set, pushConstants);
    vkCmdDispatchIndirect(commandBuffer_, arguments.handle(), offset);
    ++commandCount_;
    return *this;
}

CommandStream& CommandStream::copyBuffer(const VulkanBuffer& source,
                                         const VulkanBuffer& destination, VkDeviceSize size,
                                         VkDeviceSize sourceOffset, VkDeviceSize destinationOffset) {
    auto fits = [](const VulkanBuffer& buffer, VkDeviceSize offset, VkDeviceSize bytes) {
        return offset <= buffer.size() && bytes <= buffer.size() - offset;
    };
    if (!fits(source, sourceOffset, size) || !fits(destination, destinationOffset, size))
        throw std::out_of_range("copyBuffer of " + std::to_string(size) + " bytes from offset " +
                                std::to_string(sourceOffset) + " of a " +
                                std::to_string(source.size()) + "-byte buffer to offset " +
                                std::to_string(destinationOffset) + " of a " +
                                std::to_string(destination.size()) + "-byte buffer");
    if (size == 0) return *this;  // VkBufferCopy::size must be greater than 0
    const VkBufferCopy region{sourceOffset, destinationOffset, size};
    vkCmdCopyBuffer(commandBuffer_, source.handle(), destination.handle(), 1, &region);
    ++commandCount_;
    return *this;
}

CommandStream& CommandStream::fillBuffer(const VulkanBuffer& buffer, uint32_t value,
                                         VkDeviceSize offset, VkDeviceSize size) {
    const VkDeviceSize end = size == VK_WHOLE_SIZE ? buffer.allocatedSize() : offset + size;
    if (offset % 4 != 0 || (size != VK_WHOLE_SIZE && size % 4 != 0) || offset > end ||
        end > buffer.allocatedSize())
        throw std::out_of_range("fillBuffer of [" + std::to_string(offset) + ", " +
                                std::to_string(end) + ") needs multiples of 4 within the " +
                                std::to_string(buffer.allocatedSize()) + " allocated bytes");
    if (end == offset) return *this;  // vkCmdFillBuffer size must be greater than 0
    vkCmdFillBuffer(commandBuffer_, buffer.handle(), offset, end - offset, value);
    ++commandCount_;
    return *this;
}

CommandStream& CommandStream::barrier(VkPipelineStageFlags sourceStages, VkAccessFlags sourceAccess,
                                      VkPipelineStageFlags destinationStages,
                                      VkAccessFlags destinationAccess) {
    VkMemoryBarrier memoryBarrier{};
    memoryBarrier.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    memoryBarrier.srcAccessMask = sourceAccess;
    memoryBarrier.dstAccessMask = destinationAccess;
    vkCmdPipelineBarrier(commandBuffer_, sourceStages, destinationStages, 0, 1, &memoryBarrier, 0,
                         nullptr, 0, nullptr);
    ++commandCount_;
    return *this;
}

CommandStream& CommandStream::computeToComputeBarrier() {
    return barrier(VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                   VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
}

CommandStream& CommandStream::computeToTransferBarrier() {
    return barrier(VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_TRANSFER_BIT,
                   VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT);
}

CommandStream& CommandStream::transferToComputeBarrier() {
    return barrier(VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                   VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
}

CommandStream& CommandStream::computeToIndirectBarrier() {
    return barrier(VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT, VK_ACCESS_INDIRECT_COMMAND_READ_BIT);
}

CommandStream& CommandStream::computeToHostBarrier() {
    return barrier(VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
}

CommandStream& CommandStream::transferToHostBarrier() {
    return barrier(VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
}

CommandStream& CommandStream::writeTimestamp(std::string label) {
    if (maxTimestamps_ > 0 && labels_.size() >= maxTimestamps_)
        throw std::runtime_error("writeTimestamp('" + label + "'): the stream already holds " +
                                 std::to_string(maxTimestamps_) +
                                 " timestamps (its maxTimestamps)");
    if (queryPool_ != VK_NULL_HANDLE) {
        vkCmdWriteTimestamp(commandBuffer_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queryPool_,
                            static_cast<uint32_t>(labels_.size()));
        ++commandCount_;
    }
    labels_.push_back(std::move(label));
    return *this;
}

void CommandStream::submitAndWait() {
    submit();
    wait();
}

void CommandStream::submit() {
    if (submitted_) throw std::logic_error("CommandStream::submit: the last submission was not waited for");
    if (commandCount_ == 0) {
        results_.clear();
        for (std::string& label : labels_) results_.push_back({std::move(label), std::nullopt});
        labels_.clear();
        return;
    }
    // The closing barrier: every device write is available to the host and visible to every
    // later command, in this queue's later submissions too (a barrier's second scope is all
    // later commands in submission order). A fence alone does not make device writes visible to
    // the host (spec, "Host Write Ordering Guarantees" and the note under vkWaitForFences).
    barrier(VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_ACCESS_MEMORY_WRITE_BIT,
            VK_PIPELINE_STAGE_ALL_COMMANDS_BIT | VK_PIPELINE_STAGE_HOST_BIT,
            VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT | VK_ACCESS_HOST_READ_BIT |
                VK_ACCESS_HOST_WRITE_BIT);
    PG_VK_CHECK(vkEndCommandBuffer(commandBuffer_));
    context_.submit(commandBuffer_, fence_);
    submitted_ = true;
}

void CommandStream::wait() {
    if (!submitted_) return;
    PG_VK_CHECK(vkWaitForFences(context_.device(), 1, &fence_, VK_TRUE, UINT64_MAX));
    PG_VK_CHECK(vkResetFences(context_.device(), 1, &fence_));
    submitted_ = false;
    // Sets bound by the submission may be rewritten from now on (not while it is pending: the
    // spec forbids updating a descriptor set a pending command buffer uses).
    ++*recordingSerial_;

    results_.clear();
    std::vector<uint64_t> ticks(labels_.size());
    if (queryPool_ != VK_NULL_HANDLE && !labels_.empty())
        PG_VK_CHECK(vkGetQueryPoolResults(
            context_.device(), queryPool_, 0, static_cast<uint32_t>(labels_.size()),
            ticks.size() * sizeof(uint64_t), ticks.data(), sizeof(uint64_t),
            VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    const uint32_t validBits = context_.timestampValidBits();
    const uint64_t mask = validBits >= 64 ? ~uint64_t(0) : (uint64_t(1) << validBits) - 1;
    for (size_t i = 0; i < labels_.size(); ++i) {
        std::optional<double> seconds;
        if (queryPool_ != VK_NULL_HANDLE) {
            // Differences modulo 2^validBits survive one wrap of the counter.
            const uint64_t elapsedTicks = ((ticks[i] & mask) - (ticks[0] & mask)) & mask;
            seconds = static_cast<double>(elapsedTicks) * context_.timestampPeriod() * 1e-9;
        }
        results_.push_back({std::move(labels_[i]), seconds});
    }
    PG_VK_CHECK(vkResetCommandBuffer(commandBuffer_, 0));
    begin();
}

std::optional<double> CommandStream::secondsBetween(std::string_view from,
                                                    std::string_view to) const {
    const TimestampResult* start = nullptr;
    const TimestampResult* end = nullptr;
    for (const TimestampResult& result : results_) {
        if (result.label == from && !start) start = &result;
        if (result.label == to && !end) end = &result;
    }
    if (!start || !end || !start->seconds || !end->seconds) return std::nullopt;
    return *end->seconds - *start->seconds;
}

std::string CommandStream::formatTimestamps() const {
    std::string text;
    for (const TimestampResult& result : results_) {
        text += result.label + ": ";
        if (result.seconds) {
            char value[32];
            std::snprintf(value, sizeof value, "%.3f ms", *result.seconds * 1e3);
            text += value;
        } else {
            text += "not available";
        }
        text += "\n";
    }
    return text;
}

}  // namespace pg::vk
