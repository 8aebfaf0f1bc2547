#include "host/vulkan/compute_pipeline.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "host/vulkan/compiled_pipeline_cache.h"
#include "host/vulkan/shader_registry.h"
#include "host/vulkan/spirv_specialization.h"
#include "host/vulkan/vulkan_context.h"

namespace pg::vk {

const char* descriptorKindName(DescriptorKind kind) {
    switch (kind) {
        case DescriptorKind::StorageBuffer: return "storage buffer";
        case DescriptorKind::UniformBuffer: return "uniform buffer";
        case DescriptorKind::UniformTexelBuffer: return "uniform texel buffer";
        case DescriptorKind::StorageTexelBuffer: return "storage texel buffer";
    }
    return "unknown";
}

VkDescriptorType descriptorType(DescriptorKind kind) {
    switch (kind) {
        case DescriptorKind::StorageBuffer: return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        case DescriptorKind::UniformBuffer: return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
        case DescriptorKind::UniformTexelBuffer: return VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
        case DescriptorKind::StorageTexelBuffer: return VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER;
    }
    return VK_DESCRIPTOR_TYPE_MAX_ENUM;
}

ComputePipeline::ComputePipeline(VulkanContext& context, ComputePipelineDescription description)
    : context_(context), description_(std::move(description)) {
    const std::string what = "compute pipeline " + description_.shader;
    const std::span<const uint32_t> code = findEmbeddedShader(description_.shader);
    if (code.empty()) {
        std::string names;
        for (const EmbeddedShader& shader : embeddedShaders())
            names += (names.empty() ? "" : ", ") + std::string(shader.name);
        throw std::runtime_error("no embedded shader '" + description_.shader +
                                 "' (embedded: " + names + ")");
    }
    const uint32_t maxPush = context.limits().maxPushConstantsSize;
    if (description_.pushConstantSize % 4 != 0 || description_.pushConstantSize > maxPush)
        throw std::runtime_error(what + ": push-constant size " +
                                 std::to_string(description_.pushConstantSize) +
                                 " is not a multiple of 4 up to maxPushConstantsSize " +
                                 std::to_string(maxPush));
    if (description_.maxDescriptorSets == 0)
        throw std::runtime_error(what + ": maxDescriptorSets must be at least 1");

    std::vector<VkDescriptorSetLayoutBinding> bindings;
    std::map<VkDescriptorType, uint32_t> typeCounts;
    std::set<uint32_t> seenBindings;
    for (const PipelineBinding& binding : description_.bindings) {
        if (!seenBindings.insert(binding.binding).second)
            throw std::runtime_error(what + ": binding " + std::to_string(binding.binding) +
                                     " is described twice");
        VkDescriptorSetLayoutBinding layoutBinding{};
        layoutBinding.binding = binding.binding;
        layoutBinding.descriptorType = descriptorType(binding.kind);
        layoutBinding.descriptorCount = 1;
        layoutBinding.stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
        bindings.push_back(layoutBinding);
        typeCounts[layoutBinding.descriptorType] += description_.maxDescriptorSets;
    }
    std::set<uint32_t> seenIds;
    for (const SpecializationConstant& constant : description_.specialization) {
        if (!seenIds.insert(constant.id).second)
            throw std::runtime_error(what + ": specialization constant " +
                                     std::to_string(constant.id) + " is given twice");
    }

    const VkDevice device = context.device();
    bool reused = false;
    auto compile = [&]() {
        auto compiled = std::make_unique<CompiledPipeline>();
        compiled->device = device;
        VkDescriptorSetLayoutCreateInfo setInfo{};
        setInfo.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
        setInfo.bindingCount = static_cast<uint32_t>(bindings.size());
        setInfo.pBindings = bindings.data();
        PG_VK_CHECK(vkCreateDescriptorSetLayout(device, &setInfo, nullptr, &compiled->setLayout));

        VkPushConstantRange pushRange{VK_SHADER_STAGE_COMPUTE_BIT, 0, description_.pushConstantSize};
        VkPipelineLayoutCreateInfo layoutInfo{};
        layoutInfo.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
        layoutInfo.setLayoutCount = 1;
        layoutInfo.pSetLayouts = &compiled->setLayout;
        layoutInfo.pushConstantRangeCount = description_.pushConstantSize > 0 ? 1 : 0;
        layoutInfo.pPushConstantRanges = &pushRange;
        PG_VK_CHECK(vkCreatePipelineLayout(device, &layoutInfo, nullptr, &compiled->layout));

        VkShaderModule module = VK_NULL_HANDLE;
        VkShaderModuleCreateInfo moduleInfo{};
        moduleInfo.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
        // The constants are baked into the module (spirv_specialization.h), so the pipeline
        // gets no VkSpecializationInfo.
        const std::vector<uint32_t> specialized = specializeSpirv(code, description_.specialization);
        moduleInfo.codeSize = specialized.size() * sizeof(uint32_t);
        moduleInfo.pCode = specialized.data();
        PG_VK_CHECK(vkCreateShaderModule(device, &moduleInfo, nullptr, &module));

        VkComputePipelineCreateInfo pipelineInfo{};
        pipelineInfo.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
        pipelineInfo.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
        pipelineInfo.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
        pipelineInfo.stage.module = module;
        pipelineInfo.stage.pName = "main";
        pipelineInfo.layout = compiled->layout;
        const auto start = std::chrono::steady_clock::now();
        const VkResult result = vkCreateComputePipelines(
            device, context.pipelineCache().handle(), 1, &pipelineInfo, nullptr, &compiled->pipeline);
        compiled->creationSeconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        // A pipeline keeps what it needs of its module (the spec allows destroying it now).
        vkDestroyShaderModule(device, module, nullptr);
        if (result != VK_SUCCESS) {
            compiled->pipeline = VK_NULL_HANDLE;
            throw std::runtime_error("vkCreateComputePipelines for " + what + " failed with " +
                                     vkResultName(result));
        }
        return compiled;
    };
    compiled_ = context.compiledPipelines().findOrCompile(compiledPipelineKey(description_),
                                                          compile, &reused);
    creationSeconds_ = reused ? 0.0 : compiled_->creationSeconds;

    std::vector<VkDescriptorPoolSize> sizes;
    for (const auto& [type, count] : typeCounts) sizes.push_back({type, count});
    // A pool needs at least one size (poolSizeCount > 0), even for a shader without bindings.
    if (sizes.empty()) sizes.push_back({VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1});
    VkDescriptorPoolCreateInfo poolInfo{};
    poolInfo.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    poolInfo.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    poolInfo.maxSets = description_.maxDescriptorSets;
    poolInfo.poolSizeCount = static_cast<uint32_t>(sizes.size());
    poolInfo.pPoolSizes = sizes.data();
    PG_VK_CHECK(vkCreateDescriptorPool(device, &poolInfo, nullptr, &pool_));
}

std::string compiledPipelineKey(const ComputePipelineDescription& description) {
    // (maxDescriptorSets sizes the pool, which every ComputePipeline has of its own.)
    std::ostringstream key;
    key << description.shader << "|push " << description.pushConstantSize << "|bindings";
    for (const PipelineBinding& binding : description.bindings)
        key << ' ' << binding.binding << ':' << int(binding.kind);
    key << "|specialization";
    for (const SpecializationConstant& constant : description.specialization)
        key << ' ' << constant.id << '=' << constant.value;
    return key.str();
}

ComputePipeline::~ComputePipeline() {
    if (pool_ != VK_NULL_HANDLE) vkDestroyDescriptorPool(context_.device(), pool_, nullptr);
}

VkPipeline ComputePipeline::handle() const { return compiled_->pipeline; }
VkPipelineLayout ComputePipeline::layout() const { return compiled_->layout; }
VkDescriptorSetLayout ComputePipeline::setLayout() const { return compiled_->setLayout; }

std::optional<DescriptorKind> ComputePipeline::bindingKind(uint32_t binding) const {
    for (const PipelineBinding& b : description_.bindings)
        if (b.binding == binding) return b.kind;
    return std::nullopt;
}

}  // namespace pg::vk
