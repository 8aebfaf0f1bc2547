#include "host/vulkan/vulkan_device_selection.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "host/vulkan/vulkan_instance.h"

namespace pg::vk {
namespace {

// Lower is preferred by "auto".
int typeRank(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
        default: return 4;
    }
}

std::string lowerAscii(std::string_view text) {
    std::string result(text);
    for (char& c : result) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return result;
}

bool isDecimal(std::string_view text) {
    return !text.empty() && text.size() <= 9 &&
           std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::string versionString(uint32_t version) {
    return std::to_string(VK_API_VERSION_MAJOR(version)) + "." +
           std::to_string(VK_API_VERSION_MINOR(version)) + "." +
           std::to_string(VK_API_VERSION_PATCH(version));
}

uint32_t requireSuitable(std::span<const VulkanDeviceInfo> devices, uint32_t index,
                         std::string_view request) {
    const VulkanDeviceInfo& device = devices[index];
    if (!device.suitable())
        throw std::runtime_error("Vulkan device '" + std::string(request) + "' selects device " +
                                 std::to_string(index) + " (" + device.name +
                                 "), which the renderer cannot use: " + device.unsuitableReason +
                                 "; devices:\n" + formatVulkanDeviceList(devices));
    return index;
}

}  // namespace

std::string vulkanDeviceTypeName(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
        default: return "other";
    }
}

VulkanDeviceInfo describeVulkanPhysicalDevice(VkPhysicalDevice device, uint32_t index) {
    VkPhysicalDeviceProperties properties{};
    vkGetPhysicalDeviceProperties(device, &properties);
    VulkanDeviceInfo info;
    info.index = index;
    info.name = properties.deviceName;
    info.type = properties.deviceType;
    info.apiVersion = properties.apiVersion;
    info.driverVersion = properties.driverVersion;
    info.vendorId = properties.vendorID;
    info.deviceId = properties.deviceID;

    std::vector<std::string> missing;
    if (properties.apiVersion < VK_API_VERSION_1_2) {
        missing.push_back("Vulkan 1.2 (the device offers " + versionString(properties.apiVersion) +
                          ")");
    } else {
        // VkPhysicalDeviceVulkan12Features may only be chained for a 1.2 device.
        VkPhysicalDeviceVulkan12Features features12{};
        features12.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES;
        VkPhysicalDeviceFeatures2 features{};
        features.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
        features.pNext = &features12;
        vkGetPhysicalDeviceFeatures2(device, &features);
        if (!features12.scalarBlockLayout) missing.push_back("the scalarBlockLayout feature");
    }
    uint32_t familyCount = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(device, &familyCount, nullptr);
    std::vector<VkQueueFamilyProperties> families(familyCount);
    vkGetPhysicalDeviceQueueFamilyProperties(device, &familyCount, families.data());
    if (std::none_of(families.begin(), families.end(), [](const VkQueueFamilyProperties& f) {
            return (f.queueFlags & VK_QUEUE_COMPUTE_BIT) && f.queueCount > 0;
        }))
        missing.push_back("a queue family with VK_QUEUE_COMPUTE_BIT");
    for (size_t i = 0; i < missing.size(); ++i)
        info.unsuitableReason += (i ? ", " : "no ") + missing[i];
    return info;
}

std::string formatVulkanDeviceList(std::span<const VulkanDeviceInfo> devices) {
    std::string text;
    for (const VulkanDeviceInfo& device : devices) {
        text += "  " + std::to_string(device.index) + ": " + device.name + " (" +
                vulkanDeviceTypeName(device.type) + ", Vulkan " + versionString(device.apiVersion) +
                ")";
        if (!device.suitable()) text += " - unsuitable: " + device.unsuitableReason;
        text += "\n";
    }
    if (devices.empty()) text = "  (none)\n";
    return text;
}

uint32_t selectVulkanDevice(std::span<const VulkanDeviceInfo> devices, std::string_view request) {
    if (request.empty() || lowerAscii(request) == "auto") {
        const VulkanDeviceInfo* best = nullptr;
        for (const VulkanDeviceInfo& device : devices)
            if (device.suitable() && (!best || typeRank(device.type) < typeRank(best->type)))
                best = &device;  // strict '<': the lower index wins a tie
        if (!best)
            throw VulkanUnavailable("no Vulkan device meets the renderer's requirements; devices:\n" +
                                    formatVulkanDeviceList(devices));
        return static_cast<uint32_t>(best - devices.data());
    }
    if (isDecimal(request)) {
        const unsigned long index = std::stoul(std::string(request));
        if (index >= devices.size())
            throw std::runtime_error("Vulkan device index " + std::string(request) +
                                     " is out of range: there are " +
                                     std::to_string(devices.size()) + " devices:\n" +
                                     formatVulkanDeviceList(devices));
        return requireSuitable(devices, static_cast<uint32_t>(index), request);
    }
    const std::string needle = lowerAscii(request);
    for (size_t i = 0; i < devices.size(); ++i)
        if (lowerAscii(devices[i].name).find(needle) != std::string::npos)
            return requireSuitable(devices, static_cast<uint32_t>(i), request);
    throw std::runtime_error("no Vulkan device name contains '" + std::string(request) +
                             "' (ignoring case); devices:\n" + formatVulkanDeviceList(devices));
}

std::vector<VulkanDeviceInfo> listVulkanDevices() {
    VulkanInstance instance(VulkanInstanceOptions{});
    const std::vector<VkPhysicalDevice> physicalDevices = instance.physicalDevices();
    std::vector<VulkanDeviceInfo> devices;
    for (size_t i = 0; i < physicalDevices.size(); ++i)
        devices.push_back(describeVulkanPhysicalDevice(physicalDevices[i], static_cast<uint32_t>(i)));
    return devices;
}

}  // namespace pg::vk
