#include "host/vulkan/vulkan_validation_log.h"

#include <cstdio>

namespace pg::vk {

void VulkanValidationLog::add(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                              VkDebugUtilsMessageTypeFlagsEXT types, const char* message) {
    std::string text = "[";
    text += (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) ? "error" : "warning";
    if (types & VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT) text += " validation";
    if (types & VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT) text += " performance";
    if (types & VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT) text += " general";
    text += "] ";
    text += message ? message : "(no message)";
    std::lock_guard<std::mutex> lock(mutex_);
    if (printToStderr_) std::fprintf(stderr, "vulkan: %s\n", text.c_str());
    messages_.push_back(std::move(text));
}

std::vector<std::string> VulkanValidationLog::messages() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
}

void VulkanValidationLog::clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    messages_.clear();
}

VKAPI_ATTR VkBool32 VKAPI_CALL VulkanValidationLog::callback(
    VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT types,
    const VkDebugUtilsMessengerCallbackDataEXT* data, void* userData) {
    static_cast<VulkanValidationLog*>(userData)->add(severity, types,
                                                     data ? data->pMessage : nullptr);
    return VK_FALSE;
}

VkDebugUtilsMessengerCreateInfoEXT VulkanValidationLog::messengerCreateInfo() {
    VkDebugUtilsMessengerCreateInfoEXT info{};
    info.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
    info.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    info.pfnUserCallback = &VulkanValidationLog::callback;
    info.pUserData = this;
    return info;
}

}  // namespace pg::vk
