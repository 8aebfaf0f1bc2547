#include "host/vulkan/device_scene_buffers.h"

#include <chrono>
#include <span>
#include <stdexcept>

#include "host/vulkan/descriptor_set.h"
#include "host/vulkan/device_scene.h"
#include "host/vulkan/vulkan_buffer.h"
#include "host/vulkan/vulkan_context.h"
#include "shaders/shared/bsdf_params.h"

namespace pg::vk {

DeviceSceneBuffers::DeviceSceneBuffers(VulkanContext& context, const DeviceSceneData& data)
    : features_(data.features()) {
    const auto start = std::chrono::steady_clock::now();
    const VkDeviceSize maxRange = context.limits().maxStorageBufferRange;
    buffers_.resize(PG_SCENE_BINDING_COUNT);
    for (const DeviceSceneTable& table : deviceSceneTables(data)) {
        if (table.bytes > maxRange) {
            throw std::runtime_error("device scene table '" + std::string(table.name) + "' (binding " +
                                     std::to_string(table.binding) + "): " +
                                     std::to_string(table.bytes) +
                                     " bytes exceed the device's maxStorageBufferRange (" +
                                     std::to_string(maxRange) + ")");
        }
        auto buffer = std::make_unique<VulkanBuffer>(
            context, VkDeviceSize(table.bytes),
            table.binding == PG_SCENE_HEADER_BINDING ? VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT
                                                     : VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
            VulkanMemoryKind::DeviceLocal);
        if (table.bytes > 0) {
            buffer->upload(std::span(static_cast<const std::byte*>(table.data), table.bytes));
        }
        buffers_[table.binding] = std::move(buffer);
        tableSizes_.push_back(TableSize{table.name, table.binding, table.bytes});
    }
    uploadSeconds_ =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

DeviceSceneBuffers::~DeviceSceneBuffers() = default;

void DeviceSceneBuffers::bind(DescriptorSet& set) const {
    for (uint32_t binding = 0; binding < PG_SCENE_BINDING_COUNT; ++binding) {
        set.bindBuffer(binding, *buffers_[binding]);
    }
}

std::vector<PipelineBinding> DeviceSceneBuffers::pipelineBindings() {
    std::vector<PipelineBinding> bindings;
    // (The header is a uniform buffer: it leaves the storage buffers, at most 32 per stage on
    // lavapipe and on many GPUs, to the tables.)
    for (uint32_t binding = 0; binding < PG_SCENE_BINDING_COUNT; ++binding) {
        bindings.push_back({binding, binding == PG_SCENE_HEADER_BINDING
                                         ? DescriptorKind::UniformBuffer
                                         : DescriptorKind::StorageBuffer});
    }
    return bindings;
}

const VulkanBuffer& DeviceSceneBuffers::buffer(uint32_t binding) const {
    if (binding >= buffers_.size()) {
        throw std::out_of_range("DeviceSceneBuffers: no scene binding " + std::to_string(binding));
    }
    return *buffers_[binding];
}

size_t DeviceSceneBuffers::byteSize() const {
    size_t total = 0;
    for (const TableSize& table : tableSizes_) total += table.bytes;
    return total;
}

std::string DeviceSceneBuffers::formatTableSizes() const {
    std::string text;
    for (const TableSize& table : tableSizes_) {
        text += std::to_string(table.binding) + " " + table.name + ": " +
                std::to_string(table.bytes) + " bytes\n";
    }
    return text + "total: " + std::to_string(byteSize()) + " bytes\n";
}

std::vector<SpecializationConstant> sceneSpecializationConstants(
    const pg_shared::SceneFeatures& features) {
    auto flag = [&](uint32_t bit) { return (features.flags & bit) != 0u ? 1u : 0u; };
    return {
        {PG_SCENE_MATERIAL_TYPES_ID, features.materialTypes},
        {PG_SCENE_LIGHT_TYPES_ID, features.lightTypes},
        {PG_SCENE_HAS_BITMAP_TEXTURES_ID, flag(PG_SCENE_FEATURE_BITMAP_TEXTURES)},
        {PG_SCENE_HAS_CHECKERBOARD_TEXTURES_ID, flag(PG_SCENE_FEATURE_CHECKERBOARD_TEXTURES)},
        {PG_SCENE_HAS_SHADING_NORMALS_ID, flag(PG_SCENE_FEATURE_SHADING_NORMALS)},
        {PG_SCENE_HAS_UVS_ID, flag(PG_SCENE_FEATURE_UVS)},
        {PG_SCENE_HAS_ENVMAP_ID, flag(PG_SCENE_FEATURE_ENVMAP)},
        {PG_SCENE_FILTER_TYPE_ID, features.filterType},
        {PG_SCENE_HAS_SPHERE_LIGHTS_ID, flag(PG_SCENE_FEATURE_SPHERE_LIGHTS)},
        {PG_SCENE_HAS_NORMAL_MAPS_ID, flag(PG_SCENE_FEATURE_NORMAL_MAPS)},
        {PG_SCENE_HAS_BUMP_MAPS_ID, flag(PG_SCENE_FEATURE_BUMP_MAPS)},
        {PG_SCENE_HAS_ANISOTROPIC_MATERIALS_ID, flag(PG_SCENE_FEATURE_ANISOTROPIC)},
        {PG_SCENE_HAS_OPACITY_MASKS_ID, flag(PG_SCENE_FEATURE_OPACITY_MASKS)},
        {PG_SCENE_HAS_COATINGS_ID, flag(PG_SCENE_FEATURE_COATINGS)},
        {PG_SCENE_HAS_MESH_ATTRIBUTES_ID, flag(PG_SCENE_FEATURE_MESH_ATTRIBUTES)},
        {PG_SCENE_MICROFACET_DISTRIBUTIONS_ID,
         (flag(PG_SCENE_FEATURE_GGX) << PG_MICROFACET_GGX) |
             (flag(PG_SCENE_FEATURE_BECKMANN) << PG_MICROFACET_BECKMANN)},
    };
}

}  // namespace pg::vk
