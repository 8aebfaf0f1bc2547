// The Vulkan device the compute path runs on: a headless Vulkan 1.2 instance (optionally with
// the Khronos validation layer), one physical device chosen by a --device string, a logical
// device with the features the renderer uses, its compute queue, a command pool and a
// persistent pipeline cache.
//
// Threading: one thread records and submits at a time (the command pool is externally
// synchronized); submit() and the validation log are safe from any thread.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "host/vulkan/compiled_pipeline_cache.h"
#include "host/vulkan/vulkan_check.h"
#include "host/vulkan/vulkan_device_selection.h"
#include "host/vulkan/vulkan_pipeline_cache.h"
#include "host/vulkan/vulkan_validation_log.h"

namespace pg::vk {

class VulkanInstance;

struct VulkanContextOptions {
    // "" or "auto", a device index, or a case-insensitive substring of the device name
    // (selectVulkanDevice() in vulkan_device_selection.h).
    std::string device;
    // Enable VK_LAYER_KHRONOS_validation; also enabled when the environment variable
    // PG_VULKAN_VALIDATION is "1".
    bool validation = false;
    // With validation: also synchronization validation (hazards between commands).
    bool synchronizationValidation = true;
    // Echo every validation message to stderr as it arrives (they are always recorded).
    bool printValidationMessages = false;
    // Where validation messages go; a log shared with the caller outlives the context and so
    // also holds the messages emitted while it is destroyed. Null: the context makes its own.
    std::shared_ptr<VulkanValidationLog> validationLog;
    // Load the pipeline cache from and save it to
    // <pipelineCacheDirectory or VulkanPipelineCache::defaultDirectory()>/pipeline-cache-<uuid>.bin.
    bool persistentPipelineCache = true;
    std::filesystem::path pipelineCacheDirectory;
    // Treat device-local memory as not host-visible even where it is (lavapipe, integrated
    // GPUs), so that DeviceLocal buffers go through staging copies as on a discrete GPU. For
    // tests of that path.
    bool forceStagingTransfers = false;
};

// The optional features, as enabled on the device (true only where the device has them).
struct VulkanFeatures {
    bool shaderInt64 = false;
    bool shaderFloat64 = false;
    bool scalarBlockLayout = false;  // required: always true on a context
    bool storageBuffer8BitAccess = false;
    bool shaderInt8 = false;
    bool timelineSemaphore = false;
    bool hostQueryReset = false;
    bool bufferDeviceAddress = false;
    // VK_EXT_shader_atomic_float (the extension is enabled when the device has it)
    bool shaderBufferFloat32Atomics = false;
    bool shaderBufferFloat32AtomicAdd = false;
};

class VulkanContext {
public:
    // Throws VulkanUnavailable when the loader, a driver or a suitable device is missing (and
    // "auto" was asked for); std::runtime_error for a device string that names no usable device
    // (the message lists all devices), a missing validation layer, or a failing Vulkan call.
    explicit VulkanContext(const VulkanContextOptions& options = {});
    // Waits for the device to be idle, saves the pipeline cache, destroys everything.
    ~VulkanContext();
    VulkanContext(const VulkanContext&) = delete;
    VulkanContext& operator=(const VulkanContext&) = delete;

    VkInstance instance() const;
    VkPhysicalDevice physicalDevice() const { return physicalDevice_; }
    VkDevice device() const { return device_; }
    const VulkanDeviceInfo& deviceInfo() const { return deviceInfo_; }
    const std::string& deviceName() const { return deviceInfo_.name; }
    const VkPhysicalDeviceProperties& properties() const { return properties_; }
    const VkPhysicalDeviceLimits& limits() const { return properties_.limits; }
    const VkPhysicalDeviceSubgroupProperties& subgroupProperties() const { return subgroup_; }
    const VkPhysicalDeviceMemoryProperties& memoryProperties() const { return memory_; }
    const VulkanFeatures& features() const { return features_; }
    // deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU (lavapipe, SwiftShader).
    bool isSoftwareRasterizer() const;

    // The first memory type allowed by `typeBits` (VkMemoryRequirements::memoryTypeBits) that
    // has all of `required` and all of `preferred`; else the first that has `required`; else
    // nullopt. The spec orders memory types so that a type whose flags are a subset of another's
    // comes first, so "first match" picks the least specialised type (plain DEVICE_LOCAL before
    // DEVICE_LOCAL | HOST_VISIBLE on a discrete GPU).
    std::optional<uint32_t> findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required,
                                           VkMemoryPropertyFlags preferred = 0) const;
    // VkFormatProperties::bufferFeatures of `format` on this device.
    VkFormatFeatureFlags bufferFormatFeatures(VkFormat format) const;

    VkQueue computeQueue() const { return queue_; }
    uint32_t computeQueueFamily() const { return queueFamily_; }
    // Valid bits of timestamps on the compute queue; 0: the queue has no timestamps.
    uint32_t timestampValidBits() const { return timestampValidBits_; }
    // Nanoseconds per timestamp tick (VkPhysicalDeviceLimits::timestampPeriod).
    float timestampPeriod() const { return properties_.limits.timestampPeriod; }
    // Resettable command buffers (VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT).
    VkCommandPool commandPool() const { return commandPool_; }
    // vkQueueSubmit of one command buffer, serialised by a mutex (queues are externally
    // synchronized objects).
    void submit(VkCommandBuffer commandBuffer, VkFence fence);
    void waitIdle() const;

    VulkanPipelineCache& pipelineCache() { return *pipelineCache_; }
    // Compiled pipelines shared by the ComputePipelines made with this context.
    CompiledPipelineCache& compiledPipelines() { return *compiledPipelines_; }
    bool forceStagingTransfers() const { return forceStagingTransfers_; }

    bool validationEnabled() const;
    // Every validation-layer and loader warning or error since creation or the last clear.
    std::vector<std::string> validationMessages() const { return validationLog_->messages(); }
    void clearValidationMessages() { validationLog_->clear(); }
    const std::shared_ptr<VulkanValidationLog>& validationLog() const { return validationLog_; }

private:
    void createDevice();
    void destroy();

    std::shared_ptr<VulkanValidationLog> validationLog_;
    std::unique_ptr<VulkanInstance> instance_;
    VkPhysicalDevice physicalDevice_ = VK_NULL_HANDLE;
    VulkanDeviceInfo deviceInfo_;
    VkPhysicalDeviceProperties properties_{};
    VkPhysicalDeviceSubgroupProperties subgroup_{};
    VkPhysicalDeviceMemoryProperties memory_{};
    VulkanFeatures features_;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    uint32_t queueFamily_ = 0;
    uint32_t timestampValidBits_ = 0;
    VkCommandPool commandPool_ = VK_NULL_HANDLE;
    std::unique_ptr<VulkanPipelineCache> pipelineCache_;
    std::unique_ptr<CompiledPipelineCache> compiledPipelines_ =
        std::make_unique<CompiledPipelineCache>();
    std::mutex queueMutex_;
    bool forceStagingTransfers_ = false;
};

}  // namespace pg::vk
