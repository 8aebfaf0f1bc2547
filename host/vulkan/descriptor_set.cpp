#include "host/vulkan/descriptor_set.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "host/vulkan/compute_pipeline.h"
#include "host/vulkan/vulkan_buffer.h"
#include "host/vulkan/vulkan_buffer_view.h"
#include "host/vulkan/vulkan_context.h"

namespace pg::vk {

DescriptorSet::DescriptorSet(const ComputePipeline& pipeline) : pipeline_(pipeline) {
    const uint32_t maxSets = pipeline.description().maxDescriptorSets;
    if (pipeline.liveDescriptorSets_ >= maxSets)
        throw std::runtime_error("cannot allocate a descriptor set for " +
                                 pipeline.description().shader + ": its " +
                                 std::to_string(pipeline.liveDescriptorSets_) +
                                 " sets already reach maxDescriptorSets = " +
                                 std::to_string(maxSets) +
                                 " (raise ComputePipelineDescription::maxDescriptorSets)");
    const VkDescriptorSetLayout layout = pipeline.setLayout();
    VkDescriptorSetAllocateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    info.descriptorPool = pipeline.descriptorPool();
    info.descriptorSetCount = 1;
    info.pSetLayouts = &layout;
    const VkResult result = vkAllocateDescriptorSets(pipeline.context().device(), &info, &set_);
    if (result != VK_SUCCESS)
        throw std::runtime_error("vkAllocateDescriptorSets for " + pipeline.description().shader +
                                 " failed with " + vkResultName(result));
    ++pipeline.liveDescriptorSets_;
}

DescriptorSet::~DescriptorSet() {
    vkFreeDescriptorSets(pipeline_.context().device(), pipeline_.descriptorPool(), 1, &set_);
    --pipeline_.liveDescriptorSets_;
}

void DescriptorSet::checkWritable(uint32_t binding) const {
    const std::shared_ptr<uint64_t> serial = recordedBy_.lock();
    if (serial && *serial == recordedSerial_)
        throw std::runtime_error(
            "descriptor set of " + pipeline_.description().shader + ": binding " +
            std::to_string(binding) +
            " is rewritten while a command stream that binds the set is not submitted yet "
            "(updating it would invalidate that recording); submit first or use another set");
}

void DescriptorSet::markWritten(uint32_t binding) {
    if (std::find(written_.begin(), written_.end(), binding) == written_.end())
        written_.push_back(binding);
}

DescriptorSet& DescriptorSet::bindBuffer(uint32_t binding, const VulkanBuffer& buffer,
                                         VkDeviceSize offset, VkDeviceSize range) {
    checkWritable(binding);
    const std::string what = "descriptor set of " + pipeline_.description().shader +
                             ", binding " + std::to_string(binding);
    const std::optional<DescriptorKind> kind = pipeline_.bindingKind(binding);
    if (!kind)
        throw std::runtime_error(what + ": the pipeline has no such binding");
    if (*kind != DescriptorKind::StorageBuffer && *kind != DescriptorKind::UniformBuffer)
        throw std::runtime_error(what + " is a " + descriptorKindName(*kind) +
                                 ", not a buffer binding: use bindTexelBuffer");
    const bool storage = *kind == DescriptorKind::StorageBuffer;
    const VkPhysicalDeviceLimits& limits = pipeline_.context().limits();
    const VkBufferUsageFlags usage =
        storage ? VK_BUFFER_USAGE_STORAGE_BUFFER_BIT : VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT;
    if (!(buffer.usage() & usage))
        throw std::runtime_error(what + ": the buffer was created without " +
                                 (storage ? "VK_BUFFER_USAGE_STORAGE_BUFFER_BIT"
                                          : "VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT"));
    const VkDeviceSize alignment =
        storage ? limits.minStorageBufferOffsetAlignment : limits.minUniformBufferOffsetAlignment;
    if (offset % alignment != 0)
        throw std::runtime_error(what + ": offset " + std::to_string(offset) +
                                 " is not a multiple of the minimum offset alignment " +
                                 std::to_string(alignment));
    if (offset >= buffer.allocatedSize())
        throw std::runtime_error(what + ": offset " + std::to_string(offset) +
                                 " is beyond the buffer's " +
                                 std::to_string(buffer.allocatedSize()) + " bytes");
    const VkDeviceSize effectiveRange =
        range == VK_WHOLE_SIZE ? buffer.allocatedSize() - offset : range;
    if (effectiveRange == 0 || effectiveRange > buffer.allocatedSize() - offset)
        throw std::runtime_error(what + ": range " + std::to_string(effectiveRange) +
                                 " is empty or exceeds the buffer after offset " +
                                 std::to_string(offset));
    const VkDeviceSize maxRange = storage ? limits.maxStorageBufferRange : limits.maxUniformBufferRange;
    if (effectiveRange > maxRange)
        throw std::runtime_error(what + ": range " + std::to_string(effectiveRange) +
                                 " bytes exceeds " +
                                 (storage ? "maxStorageBufferRange " : "maxUniformBufferRange ") +
                                 std::to_string(maxRange) + ": split the buffer or bind a window");

    VkDescriptorBufferInfo bufferInfo{buffer.handle(), offset, effectiveRange};
    VkWriteDescriptorSet write{};
    write.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    write.dstSet = set_;
    write.dstBinding = binding;
    write.descriptorCount = 1;
    write.descriptorType = descriptorType(*kind);
    write.pBufferInfo = &bufferInfo;
    vkUpdateDescriptorSets(pipeline_.context().device(), 1, &write, 0, nullptr);
    markWritten(binding);
    return *this;
}

DescriptorSet& DescriptorSet::bindTexelBuffer(uint32_t binding, const VulkanBufferView& view) {
    checkWritable(binding);
    const std::string what = "descriptor set of " + pipeline_.description().shader +
                             ", binding " + std::to_string(binding);
    const std::optional<DescriptorKind> kind = pipeline_.bindingKind(binding);
    if (!kind)
        throw std::runtime_error(what + ": the pipeline has no such binding");
    if (*kind != DescriptorKind::UniformTexelBuffer && *kind != DescriptorKind::StorageTexelBuffer)
        throw std::runtime_error(what + " is a " + descriptorKindName(*kind) +
                                 ", not a texel buffer binding: use bindBuffer");
    const bool uniform = *kind == DescriptorKind::UniformTexelBuffer;
    const VkBufferUsageFlags usage = uniform ? VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT
                                             : VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT;
    if (!(view.buffer().usage() & usage))
        throw std::runtime_error(what + ": the view's buffer was created without " +
                                 (uniform ? "VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT"
                                          : "VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT"));
    const VkBufferView handle = view.handle();
    VkWriteDescriptorSet write{};
    write.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    write.dstSet = set_;
    write.dstBinding = binding;
    write.descriptorCount = 1;
    write.descriptorType = descriptorType(*kind);
    write.pTexelBufferView = &handle;
    vkUpdateDescriptorSets(pipeline_.context().device(), 1, &write, 0, nullptr);
    markWritten(binding);
    return *this;
}

bool DescriptorSet::complete() const { return unwrittenBindings().empty(); }

std::vector<uint32_t> DescriptorSet::unwrittenBindings() const {
    std::vector<uint32_t> missing;
    for (const PipelineBinding& binding : pipeline_.description().bindings)
        if (std::find(written_.begin(), written_.end(), binding.binding) == written_.end())
            missing.push_back(binding.binding);
    return missing;
}

void DescriptorSet::markRecorded(const std::shared_ptr<uint64_t>& recordingSerial) {
    recordedBy_ = recordingSerial;
    recordedSerial_ = *recordingSerial;
}

}  // namespace pg::vk
