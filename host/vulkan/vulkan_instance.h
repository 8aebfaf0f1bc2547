// A headless Vulkan 1.2 instance (no surface extensions): the loader, optionally the Khronos
// validation layer with a debug-utils messenger, and the physical devices it sees.
#pragma once

#include <string>
#include <vector>

#include "host/vulkan/vulkan_check.h"
#include "host/vulkan/vulkan_validation_log.h"

namespace pg::vk {

inline constexpr const char* kValidationLayerName = "VK_LAYER_KHRONOS_validation";

struct VulkanInstanceOptions {
    // Enable VK_LAYER_KHRONOS_validation; its messages go to `validationLog`, which must then be
    // set and outlive the instance.
    bool validation = false;
    // With validation: also enable synchronization validation (missing barriers between
    // dispatches, copies and host access), when the layer offers VK_EXT_validation_features.
    bool synchronizationValidation = true;
    VulkanValidationLog* validationLog = nullptr;
};

class VulkanInstance {
public:
    // Throws VulkanUnavailable when the loader is missing, too old for Vulkan 1.2, or finds no
    // driver; std::runtime_error when validation is requested and the layer is not installed
    // (naming the Debian package vulkan-validationlayers) or instance creation fails otherwise.
    explicit VulkanInstance(const VulkanInstanceOptions& options);
    ~VulkanInstance();
    VulkanInstance(const VulkanInstance&) = delete;
    VulkanInstance& operator=(const VulkanInstance&) = delete;

    VkInstance handle() const { return instance_; }
    bool validationEnabled() const { return messenger_ != VK_NULL_HANDLE; }

    // The physical devices in vkEnumeratePhysicalDevices order (the order device indices refer
    // to). Throws VulkanUnavailable when there is none.
    std::vector<VkPhysicalDevice> physicalDevices() const;

private:
    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    PFN_vkDestroyDebugUtilsMessengerEXT destroyMessenger_ = nullptr;
};

// True when a Vulkan context can be attempted here: the loader opens, an instance can be
// created and it sees at least one physical device. Otherwise false with *why (if not null)
// saying what is missing (the loader library, a driver, a device) and what to install.
bool vulkanLoaderAvailable(std::string* why);

}  // namespace pg::vk
