// Collects the messages of the Khronos validation layer (and of the loader) that a
// VK_EXT_debug_utils messenger delivers: every warning and error, thread-safe, optionally echoed
// to stderr. A log may outlive the context that fills it (VulkanContextOptions::validationLog),
// so that messages emitted while the device and instance are destroyed (objects never
// destroyed, for instance) can still be checked.
#pragma once

#include <mutex>
#include <string>
#include <vector>

#include "host/vulkan/vulkan_api.h"

namespace pg::vk {

class VulkanValidationLog {
public:
    // printToStderr: also write every message to stderr as it arrives.
    explicit VulkanValidationLog(bool printToStderr = false) : printToStderr_(printToStderr) {}

    // Records one message, formatted "[<severity> <types>] <message>".
    void add(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT types,
             const char* message);

    // A copy of every message recorded since construction or the last clear().
    std::vector<std::string> messages() const;
    void clear();

    // The messenger callback: `userData` must point to a VulkanValidationLog. Always returns
    // VK_FALSE (the spec reserves VK_TRUE for layer development).
    static VKAPI_ATTR VkBool32 VKAPI_CALL callback(
        VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT types,
        const VkDebugUtilsMessengerCallbackDataEXT* data, void* userData);

    // The messenger description: warnings and errors of the general, validation and performance
    // kinds, delivered to callback() with `this` as user data.
    VkDebugUtilsMessengerCreateInfoEXT messengerCreateInfo();

private:
    mutable std::mutex mutex_;
    std::vector<std::string> messages_;
    bool printToStderr_;
};

}  // namespace pg::vk
