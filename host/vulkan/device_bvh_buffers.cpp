#include "host/vulkan/device_bvh_buffers.h"

#include <stdexcept>
#include <string>

#include <glm/glm.hpp>

#include "host/vulkan/descriptor_set.h"
#include "host/vulkan/device_bvh.h"
#include "host/vulkan/vulkan_buffer.h"
#include "host/vulkan/vulkan_buffer_view.h"
#include "host/vulkan/vulkan_context.h"
#include "shaders/shared/bvh_layout.h"

namespace pg::vk {

struct DeviceBvhBuffers::TexelArray {
    std::unique_ptr<VulkanBuffer> buffer;
    std::unique_ptr<VulkanBufferView> view;
};

const char* bvhBufferAccessName(BvhBufferAccess access) {
    return access == BvhBufferAccess::TexelBuffers ? "texel buffers" : "storage buffers";
}

DeviceBvhBuffers::DeviceBvhBuffers(VulkanContext& context, const DeviceBvh& bvh)
    : nodes_(uploadTexels(context, bvh.nodeTexels, "BVH nodes")),
      triangles_(uploadTexels(context, bvh.triangleTexels, "BVH triangles")) {}

DeviceBvhBuffers::~DeviceBvhBuffers() = default;

void DeviceBvhBuffers::bind(DescriptorSet& set) const {
    const std::pair<uint32_t, const TexelArray*> arrays[] = {
        {PG_BVH_NODE_BINDING, nodes_.get()}, {PG_BVH_TRIANGLE_BINDING, triangles_.get()}};
    for (const auto& [binding, array] : arrays) {
        if (set.pipeline().bindingKind(binding) == DescriptorKind::StorageBuffer) {
            set.bindBuffer(binding, *array->buffer);
        } else {
            set.bindTexelBuffer(binding, *array->view);
        }
    }
}

std::vector<PipelineBinding> DeviceBvhBuffers::pipelineBindings(BvhBufferAccess access) {
    const DescriptorKind kind = access == BvhBufferAccess::TexelBuffers
                                    ? DescriptorKind::UniformTexelBuffer
                                    : DescriptorKind::StorageBuffer;
    return {{PG_BVH_NODE_BINDING, kind}, {PG_BVH_TRIANGLE_BINDING, kind}};
}

size_t DeviceBvhBuffers::byteSize() const {
    return size_t(nodes_->buffer->allocatedSize() + triangles_->buffer->allocatedSize());
}

std::unique_ptr<DeviceBvhBuffers::TexelArray> DeviceBvhBuffers::uploadTexels(
    VulkanContext& context, const std::vector<glm::uvec4>& texels, const char* name) {
    const VkDeviceSize bytes = VkDeviceSize(texels.size()) * sizeof(glm::uvec4);
    if (texels.size() > context.limits().maxTexelBufferElements) {
        throw std::runtime_error(std::string(name) + ": " + std::to_string(texels.size()) +
                                 " texels exceed the device's maxTexelBufferElements (" +
                                 std::to_string(context.limits().maxTexelBufferElements) + ")");
    }
    if (bytes > context.limits().maxStorageBufferRange) {
        throw std::runtime_error(std::string(name) + ": " + std::to_string(bytes) +
                                 " bytes exceed the device's maxStorageBufferRange (" +
                                 std::to_string(context.limits().maxStorageBufferRange) + ")");
    }
    auto array = std::make_unique<DeviceBvhBuffers::TexelArray>();
    array->buffer = std::make_unique<VulkanBuffer>(
        context, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
        VulkanMemoryKind::DeviceLocal);
    array->buffer->uploadValues(std::span<const glm::uvec4>(texels));
    array->view = std::make_unique<VulkanBufferView>(*array->buffer, VK_FORMAT_R32G32B32A32_UINT);
    return array;
}

}  // namespace pg::vk
