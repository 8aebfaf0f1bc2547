// A compute pipeline built from an embedded SPIR-V shader (shader_registry.h), with the layout
// of its descriptor set 0, a push-constant range and specialization constants, created through
// the context's pipeline cache. Pipelines with equal descriptions (maxDescriptorSets aside)
// share one compiled VkPipeline and its layouts within a context (compiled_pipeline_cache.h);
// each pipeline owns the descriptor pool its DescriptorSets come from (descriptor_set.h).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "host/vulkan/vulkan_api.h"

namespace pg::vk {

class VulkanContext;
struct CompiledPipeline;

enum class DescriptorKind {
    StorageBuffer,       // layout(std430 / scalar) buffer
    UniformBuffer,       // layout(std140 / scalar) uniform block
    UniformTexelBuffer,  // samplerBuffer / usamplerBuffer (texelFetch)
    StorageTexelBuffer,  // imageBuffer / uimageBuffer with a format qualifier
};

const char* descriptorKindName(DescriptorKind kind);
VkDescriptorType descriptorType(DescriptorKind kind);

struct PipelineBinding {
    uint32_t binding;  // layout(set = 0, binding = ...)
    DescriptorKind kind;
};

struct SpecializationConstant {
    uint32_t id;     // layout(constant_id = ...) or local_size_x_id = ...
    uint32_t value;  // the 32-bit value (std::bit_cast a float; 0 / 1 for a bool)
};

struct ComputePipelineDescription {
    // Path relative to shaders/ of an embedded shader, e.g. "tests/add_arrays.comp".
    std::string shader;
    // Every binding of set 0 the shader declares (each binding index once).
    std::vector<PipelineBinding> bindings;
    // Bytes of the push-constant block: a multiple of 4, at most maxPushConstantsSize (the spec
    // guarantees 128); 0: no push constants.
    uint32_t pushConstantSize = 0;
    std::vector<SpecializationConstant> specialization;
    // How many DescriptorSets may exist at once for this pipeline (its pool's maxSets).
    uint32_t maxDescriptorSets = 4;
};

class ComputePipeline {
public:
    // Throws std::runtime_error when the shader is not embedded (listing the embedded ones),
    // a binding index repeats, the push-constant size is invalid, a specialization id repeats,
    // or a Vulkan call fails.
    ComputePipeline(VulkanContext& context, ComputePipelineDescription description);
    ~ComputePipeline();
    ComputePipeline(const ComputePipeline&) = delete;
    ComputePipeline& operator=(const ComputePipeline&) = delete;

    VkPipeline handle() const;
    VkPipelineLayout layout() const;
    VkDescriptorSetLayout setLayout() const;
    VkDescriptorPool descriptorPool() const { return pool_; }
    const ComputePipelineDescription& description() const { return description_; }
    VulkanContext& context() const { return context_; }
    // The kind of set-0 binding `binding`; nullopt when the description has no such binding.
    std::optional<DescriptorKind> bindingKind(uint32_t binding) const;
    // Wall-clock seconds vkCreateComputePipelines took (drivers compile here or at first use:
    // lavapipe compiles at the first dispatch); 0 when the context had compiled this
    // description already.
    double creationSeconds() const { return creationSeconds_; }

private:
    friend class DescriptorSet;  // counts the sets allocated from pool_ in liveDescriptorSets_

    VulkanContext& context_;
    ComputePipelineDescription description_;
    std::shared_ptr<const CompiledPipeline> compiled_;
    VkDescriptorPool pool_ = VK_NULL_HANDLE;
    double creationSeconds_ = 0.0;
    // Drivers need not fail an allocation beyond maxSets (lavapipe does not), so the limit is
    // enforced here.
    mutable uint32_t liveDescriptorSets_ = 0;
};

// What identifies a description's compiled pipeline: the shader, the push-constant size, the
// bindings and the specialization constants, in order (maxDescriptorSets does not count).
std::string compiledPipelineKey(const ComputePipelineDescription& description);

}  // namespace pg::vk
