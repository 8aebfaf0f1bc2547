// Error checking around every Vulkan call: PG_VK_CHECK(vkCreateBuffer(...)) throws a
// std::runtime_error naming the call, the VkResult and the source location when the call does
// not return VK_SUCCESS. Results that are not errors but not VK_SUCCESS either (VK_TIMEOUT,
// VK_INCOMPLETE, VK_NOT_READY) throw too: call sites that expect them test the result by hand.
#pragma once

#include <stdexcept>
#include <string>

#include "host/vulkan/vulkan_api.h"

namespace pg::vk {

// The enumerant's name ("VK_ERROR_OUT_OF_DEVICE_MEMORY"), or "VkResult(<number>)" for a value
// this build does not know.
std::string vkResultName(VkResult result);

// Throws std::runtime_error("<call> failed with <VkResult name> at <file>:<line>").
[[noreturn]] void throwVulkanError(const char* call, VkResult result, const char* file, int line);

// The Vulkan path cannot run on this machine: the loader (libvulkan) is missing, no driver (ICD)
// is installed, or no device meets the renderer's requirements. `render --backend auto` catches
// exactly this type to fall back to the CPU; every other error (a bad --device string, an
// invalid shader, a failed allocation) is a plain std::runtime_error.
class VulkanUnavailable : public std::runtime_error {
public:
    explicit VulkanUnavailable(const std::string& message) : std::runtime_error(message) {}
};

// The scene or film does not fit the device's limits (a buffer binding beyond
// maxStorageBufferRange). `render --backend auto` falls back to the CPU for it too, with a
// notice; with --backend vulkan it is an error that says what to change.
class VulkanDeviceTooSmall : public std::runtime_error {
public:
    explicit VulkanDeviceTooSmall(const std::string& message) : std::runtime_error(message) {}
};

// The scene needs what the Vulkan path does not render (`what`, naming what the scene has):
// `render --backend auto` renders it on the CPU path with a notice; with --backend vulkan it is
// an error.
class VulkanUnsupportedScene : public std::runtime_error {
public:
    explicit VulkanUnsupportedScene(const std::string& what)
        : std::runtime_error("the Vulkan path does not render " + what + " (use --backend cpu)") {}
};

}  // namespace pg::vk

#define PG_VK_CHECK(call)                                                     \
    do {                                                                      \
        const VkResult pgVkCheckResult = (call);                              \
        if (pgVkCheckResult != VK_SUCCESS)                                    \
            ::pg::vk::throwVulkanError(#call, pgVkCheckResult, __FILE__, __LINE__); \
    } while (false)
