// What the renderer needs of a Vulkan physical device, and which one a --device string names.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "host/vulkan/vulkan_api.h"

namespace pg::vk {

struct VulkanDeviceInfo {
    uint32_t index = 0;  // position in vkEnumeratePhysicalDevices order
    std::string name;    // VkPhysicalDeviceProperties::deviceName
    VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
    uint32_t apiVersion = 0;
    uint32_t driverVersion = 0;
    uint32_t vendorId = 0;
    uint32_t deviceId = 0;
    // Empty when the renderer can use the device; otherwise every requirement it misses
    // (Vulkan 1.2, a queue family with VK_QUEUE_COMPUTE_BIT, Vulkan 1.2 scalarBlockLayout).
    std::string unsuitableReason;

    bool suitable() const { return unsuitableReason.empty(); }
};

// "discrete GPU", "integrated GPU", "virtual GPU", "CPU", "other".
std::string vulkanDeviceTypeName(VkPhysicalDeviceType type);

// Reads the properties, queue families and features of `device` (an instance-level query).
VulkanDeviceInfo describeVulkanPhysicalDevice(VkPhysicalDevice device, uint32_t index);

// One line per device: "  <index>: <name> (<type>, Vulkan <x.y.z>)[ - unsuitable: <reason>]".
std::string formatVulkanDeviceList(std::span<const VulkanDeviceInfo> devices);

// The index of the device that `request` names:
//   "" or "auto": the first suitable discrete GPU, else integrated, else virtual, else CPU, else
//                 other (ties go to the lower index); VulkanUnavailable when none is suitable;
//   a decimal number: the device at that index (std::runtime_error when out of range or the
//                 device is unsuitable);
//   anything else: the first device whose name contains `request`, ignoring ASCII case
//                 (std::runtime_error when none matches or the match is unsuitable).
// Every error message lists all devices with their indices.
uint32_t selectVulkanDevice(std::span<const VulkanDeviceInfo> devices, std::string_view request);

// Every physical device the loader sees, in index order (creates a short-lived instance without
// validation). Throws VulkanUnavailable when the loader, a driver or any device is missing.
std::vector<VulkanDeviceInfo> listVulkanDevices();

}  // namespace pg::vk
