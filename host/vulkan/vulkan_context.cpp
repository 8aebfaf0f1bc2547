#include "host/vulkan/vulkan_context.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "host/vulkan/vulkan_instance.h"

namespace pg::vk {
namespace {

bool environmentRequestsValidation() {
    const char* value = std::getenv("PG_VULKAN_VALIDATION");
    return value && std::strcmp(value, "1") == 0;
}

std::vector<std::string> deviceExtensions(VkPhysicalDevice device) {
    uint32_t count = 0;
    PG_VK_CHECK(vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr));
    std::vector<VkExtensionProperties> properties(count);
    PG_VK_CHECK(vkEnumerateDeviceExtensionProperties(device, nullptr, &count, properties.data()));
    std::vector<std::string> names;
    for (uint32_t i = 0; i < count; ++i) names.emplace_back(properties[i].extensionName);
    return names;
}

// The queue family the compute path submits to: the first with VK_QUEUE_COMPUTE_BIT that has
// timestamps, else the first with VK_QUEUE_COMPUTE_BIT. (describeVulkanPhysicalDevice has
// already refused devices without one.)
uint32_t chooseComputeFamily(const std::vector<VkQueueFamilyProperties>& families) {
    std::optional<uint32_t> anyCompute;
    for (uint32_t i = 0; i < families.size(); ++i) {
        if (!(families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) || families[i].queueCount == 0)
            continue;
        if (families[i].timestampValidBits > 0) return i;
        if (!anyCompute) anyCompute = i;
    }
    return anyCompute.value();
}

}  // namespace

VulkanContext::VulkanContext(const VulkanContextOptions& options)
    : validationLog_(options.validationLog
                         ? options.validationLog
                         : std::make_shared<VulkanValidationLog>(options.printValidationMessages)),
      forceStagingTransfers_(options.forceStagingTransfers) {
    try {
        VulkanInstanceOptions instanceOptions;
        instanceOptions.validation = options.validation || environmentRequestsValidation();
        instanceOptions.synchronizationValidation = options.synchronizationValidation;
        instanceOptions.validationLog = validationLog_.get();
        instance_ = std::make_unique<VulkanInstance>(instanceOptions);

        const std::vector<VkPhysicalDevice> physicalDevices = instance_->physicalDevices();
        std::vector<VulkanDeviceInfo> infos;
        for (uint32_t i = 0; i < physicalDevices.size(); ++i)
            infos.push_back(describeVulkanPhysicalDevice(physicalDevices[i], i));
        const uint32_t index = selectVulkanDevice(infos, options.device);
        physicalDevice_ = physicalDevices[index];
        deviceInfo_ = infos[index];

        subgroup_.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES;
        VkPhysicalDeviceProperties2 properties2{};
        properties2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
        properties2.pNext = &subgroup_;
        vkGetPhysicalDeviceProperties2(physicalDevice_, &properties2);
        properties_ = properties2.properties;
        subgroup_.pNext = nullptr;
        vkGetPhysicalDeviceMemoryProperties(physicalDevice_, &memory_);

        createDevice();

        std::filesystem::path cacheFile;
        if (options.persistentPipelineCache) {
            const std::filesystem::path directory = options.pipelineCacheDirectory.empty()
                                                        ? VulkanPipelineCache::defaultDirectory()
                                                        : options.pipelineCacheDirectory;
            if (!directory.empty()) cacheFile = directory / VulkanPipelineCache::fileNameFor(properties_);
        }
        pipelineCache_ = std::make_unique<VulkanPipelineCache>(device_, properties_, cacheFile);
    } catch (...) {
        destroy();
        throw;
    }
}

void VulkanContext::createDevice() {
    uint32_t familyCount = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physicalDevice_, &familyCount, nullptr);
    std::vector<VkQueueFamilyProperties> families(familyCount);
    vkGetPhysicalDeviceQueueFamilyProperties(physicalDevice_, &familyCount, families.data());
    queueFamily_ = chooseComputeFamily(families);
    timestampValidBits_ = families[queueFamily_].timestampValidBits;

    // What the device has ...
    const std::vector<std::string> extensions = deviceExtensions(physicalDevice_);
    auto hasExtension = [&](const char* name) {
        return std::find(extensions.begin(), extensions.end(), name) != extensions.end();
    };
    const bool hasAtomicFloat = hasExtension(VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);
    VkPhysicalDeviceShaderAtomicFloatFeaturesEXT atomicFloat{};
    atomicFloat.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT;
    VkPhysicalDeviceVulkan12Features available12{};
    available12.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES;
    available12.pNext = hasAtomicFloat ? &atomicFloat : nullptr;
    VkPhysicalDeviceFeatures2 available{};
    available.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
    available.pNext = &available12;
    vkGetPhysicalDeviceFeatures2(physicalDevice_, &available);

    // ... and what of it we enable: exactly the features we record.
    features_.shaderInt64 = available.features.shaderInt64;
    features_.shaderFloat64 = available.features.shaderFloat64;
    features_.scalarBlockLayout = available12.scalarBlockLayout;
    features_.storageBuffer8BitAccess = available12.storageBuffer8BitAccess;
    features_.shaderInt8 = available12.shaderInt8;
    features_.timelineSemaphore = available12.timelineSemaphore;
    features_.hostQueryReset = available12.hostQueryReset;
    features_.bufferDeviceAddress = available12.bufferDeviceAddress;
    features_.shaderBufferFloat32Atomics = atomicFloat.shaderBufferFloat32Atomics;
    features_.shaderBufferFloat32AtomicAdd = atomicFloat.shaderBufferFloat32AtomicAdd;
    if (!features_.scalarBlockLayout)  // describeVulkanPhysicalDevice refuses such devices
        throw VulkanUnavailable("Vulkan device " + deviceInfo_.name + " lacks scalarBlockLayout");

    VkPhysicalDeviceShaderAtomicFloatFeaturesEXT enableAtomicFloat{};
    enableAtomicFloat.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT;
    enableAtomicFloat.shaderBufferFloat32Atomics = features_.shaderBufferFloat32Atomics;
    enableAtomicFloat.shaderBufferFloat32AtomicAdd = features_.shaderBufferFloat32AtomicAdd;
    VkPhysicalDeviceVulkan12Features enable12{};
    enable12.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES;
    enable12.pNext = hasAtomicFloat ? &enableAtomicFloat : nullptr;
    enable12.scalarBlockLayout = VK_TRUE;
    enable12.storageBuffer8BitAccess = features_.storageBuffer8BitAccess;
    enable12.shaderInt8 = features_.shaderInt8;
    enable12.timelineSemaphore = features_.timelineSemaphore;
    enable12.hostQueryReset = features_.hostQueryReset;
    enable12.bufferDeviceAddress = features_.bufferDeviceAddress;
    VkPhysicalDeviceFeatures2 enable{};
    enable.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
    enable.pNext = &enable12;
    enable.features.shaderInt64 = features_.shaderInt64;
    enable.features.shaderFloat64 = features_.shaderFloat64;

    std::vector<const char*> enabledExtensions;
    if (hasAtomicFloat) enabledExtensions.push_back(VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);
    // The spec requires enabling VK_KHR_portability_subset wherever the device offers it.
    if (hasExtension("VK_KHR_portability_subset"))
        enabledExtensions.push_back("VK_KHR_portability_subset");

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queueInfo{};
    queueInfo.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
    queueInfo.queueFamilyIndex = queueFamily_;
    queueInfo.queueCount = 1;
    queueInfo.pQueuePriorities = &priority;
    VkDeviceCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
    info.pNext = &enable;  // features go in pNext; pEnabledFeatures must then be null
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queueInfo;
    info.enabledExtensionCount = static_cast<uint32_t>(enabledExtensions.size());
    info.ppEnabledExtensionNames = enabledExtensions.data();
    PG_VK_CHECK(vkCreateDevice(physicalDevice_, &info, nullptr, &device_));
    vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);

    VkCommandPoolCreateInfo poolInfo{};
    poolInfo.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    poolInfo.queueFamilyIndex = queueFamily_;
    PG_VK_CHECK(vkCreateCommandPool(device_, &poolInfo, nullptr, &commandPool_));
}

void VulkanContext::destroy() {
    if (device_ != VK_NULL_HANDLE) vkDeviceWaitIdle(device_);
    // (Pipelines still held elsewhere would outlive the device: ComputePipelines must not
    // outlive their context.)
    compiledPipelines_->clear();
    pipelineCache_.reset();
    if (commandPool_ != VK_NULL_HANDLE) vkDestroyCommandPool(device_, commandPool_, nullptr);
    commandPool_ = VK_NULL_HANDLE;
    if (device_ != VK_NULL_HANDLE) vkDestroyDevice(device_, nullptr);
    device_ = VK_NULL_HANDLE;
    instance_.reset();
}

VulkanContext::~VulkanContext() { destroy(); }

VkInstance VulkanContext::instance() const { return instance_->handle(); }

bool VulkanContext::validationEnabled() const { return instance_->validationEnabled(); }

bool VulkanContext::isSoftwareRasterizer() const {
    return properties_.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU;
}

std::optional<uint32_t> VulkanContext::findMemoryType(uint32_t typeBits,
                                                      VkMemoryPropertyFlags required,
                                                      VkMemoryPropertyFlags preferred) const {
    std::optional<uint32_t> fallback;
    for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
        if (!(typeBits & (1u << i))) continue;
        const VkMemoryPropertyFlags flags = memory_.memoryTypes[i].propertyFlags;
        if ((flags & required) != required) continue;
        if ((flags & preferred) == preferred) return i;
        if (!fallback) fallback = i;
    }
    return fallback;
}

VkFormatFeatureFlags VulkanContext::bufferFormatFeatures(VkFormat format) const {
    VkFormatProperties properties{};
    vkGetPhysicalDeviceFormatProperties(physicalDevice_, format, &properties);
    return properties.bufferFeatures;
}

void VulkanContext::submit(VkCommandBuffer commandBuffer, VkFence fence) {
    VkSubmitInfo info{};
    info.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    info.commandBufferCount = 1;
    info.pCommandBuffers = &commandBuffer;
    std::lock_guard<std::mutex> lock(queueMutex_);
    PG_VK_CHECK(vkQueueSubmit(queue_, 1, &info, fence));
}

void VulkanContext::waitIdle() const { PG_VK_CHECK(vkDeviceWaitIdle(device_)); }

}  // namespace pg::vk
