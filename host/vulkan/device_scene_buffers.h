// The device copy of the flattened scene (device_scene.h): one readonly storage buffer per table
// of shaders/shared/scene_layout.h, at set 0, bindings 0-15, which shaders/include/
// scene_access.glsl declares; and the specialization constants that switch off what the scene
// does not use. Uploaded once; the scene does not change between frames.
//
//   DeviceSceneBuffers sceneBuffers(context, flattenScene(scene, width, height));
//   description.bindings += DeviceSceneBuffers::pipelineBindings();
//   description.specialization += sceneSpecializationConstants(sceneBuffers.features());
//   sceneBuffers.bind(set);
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "host/vulkan/compute_pipeline.h"
#include "shaders/shared/scene_layout.h"

namespace pg {
struct DeviceSceneData;
}

namespace pg::vk {

class DescriptorSet;
class VulkanBuffer;
class VulkanContext;

class DeviceSceneBuffers {
public:
    // The size of one uploaded table.
    struct TableSize {
        std::string name;  // "positions", "lights", ... (device_scene.h deviceSceneTables)
        uint32_t binding;  // PG_SCENE_*_BINDING
        size_t bytes;      // logical size (an empty table is bound to a 16-byte placeholder)
    };

    // Uploads every table of `data` into DeviceLocal memory. Throws std::runtime_error naming
    // the table, its bytes and maxStorageBufferRange when a table exceeds the device's limit.
    DeviceSceneBuffers(VulkanContext& context, const DeviceSceneData& data);
    ~DeviceSceneBuffers();
    DeviceSceneBuffers(const DeviceSceneBuffers&) = delete;
    DeviceSceneBuffers& operator=(const DeviceSceneBuffers&) = delete;

    // Points bindings 0-15 of `set` at the buffers. Throws std::runtime_error (DescriptorSet's)
    // when the set's pipeline lacks one of them or declares it of another kind.
    void bind(DescriptorSet& set) const;

    // The PG_SCENE_BINDING_COUNT bindings to add to a ComputePipelineDescription.
    static std::vector<PipelineBinding> pipelineBindings();

    // The buffer of binding `binding` (< PG_SCENE_BINDING_COUNT).
    const VulkanBuffer& buffer(uint32_t binding) const;
    // What the scene uses (a copy of the header's).
    const pg_shared::SceneFeatures& features() const { return features_; }
    // Per table, in binding order.
    const std::vector<TableSize>& tableSizes() const { return tableSizes_; }
    // Sum of the tables' logical bytes.
    size_t byteSize() const;
    // Wall-clock seconds the constructor spent creating and filling the buffers.
    double uploadSeconds() const { return uploadSeconds_; }
    // One line per table: "<binding> <name>: <bytes> bytes", then the total.
    std::string formatTableSizes() const;

private:
    std::vector<std::unique_ptr<VulkanBuffer>> buffers_;  // index = binding
    std::vector<TableSize> tableSizes_;
    pg_shared::SceneFeatures features_{};
    double uploadSeconds_ = 0.0;
};

// The specialization constants of scene_access.glsl for a scene that uses `features`
// (PG_SCENE_*_ID: material and light type masks, texture kinds, vertex attributes, envmap,
// filter type).
std::vector<SpecializationConstant> sceneSpecializationConstants(
    const pg_shared::SceneFeatures& features);

}  // namespace pg::vk
