// The device copy of the scene's BVH (device_bvh.h): the node and triangle buffers that
// shaders/include/bvh_traversal.glsl reads at set 0, bindings 20-21
// (shaders/shared/bvh_layout.h), their RGBA32UI texel views, and binding them into a
// DescriptorSet. Uploaded once; the scene does not change between frames.
//
//   DeviceBvhBuffers bvhBuffers(context, buildDeviceBvh(scene));
//   description.bindings += DeviceBvhBuffers::pipelineBindings();
//   bvhBuffers.bind(set);
//
// Each array is one VkBuffer with storage and uniform texel usage, so the same buffers serve
// shaders that read texel buffers (the default) and shaders built with PG_BVH_STORAGE_BUFFERS.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "host/vulkan/compute_pipeline.h"

namespace pg {
struct DeviceBvh;
}

namespace pg::vk {

class DescriptorSet;
class VulkanBuffer;
class VulkanBufferView;
class VulkanContext;

// How a shader declares the BVH arrays (bvh_traversal.glsl: uniform texel buffers, or storage
// buffers with PG_BVH_STORAGE_BUFFERS).
enum class BvhBufferAccess { TexelBuffers, StorageBuffers };

// "texel buffers", "storage buffers".
const char* bvhBufferAccessName(BvhBufferAccess access);

class DeviceBvhBuffers {
public:
    // Uploads `bvh`. Throws std::runtime_error naming the array, its texel count and
    // maxTexelBufferElements (or maxStorageBufferRange) when it exceeds the device's limit.
    DeviceBvhBuffers(VulkanContext& context, const DeviceBvh& bvh);
    ~DeviceBvhBuffers();
    DeviceBvhBuffers(const DeviceBvhBuffers&) = delete;
    DeviceBvhBuffers& operator=(const DeviceBvhBuffers&) = delete;

    // Points bindings 20-21 of `set` at the buffers: texel views or whole buffers according to
    // the kinds its pipeline declares for them (pipelineBindings). Throws std::runtime_error
    // (DescriptorSet's) when a binding is missing or of another kind.
    void bind(DescriptorSet& set) const;

    // The two bindings to add to a ComputePipelineDescription.
    static std::vector<PipelineBinding> pipelineBindings(
        BvhBufferAccess access = BvhBufferAccess::TexelBuffers);

    // Bytes of device memory the buffers hold.
    size_t byteSize() const;

private:
    struct TexelArray;
    static std::unique_ptr<TexelArray> uploadTexels(VulkanContext& context,
                                                    const std::vector<glm::uvec4>& texels,
                                                    const char* name);

    std::unique_ptr<TexelArray> nodes_, triangles_;
};

}  // namespace pg::vk
