#include "host/vulkan/vulkan_instance.h"

#include <algorithm>
#include <cstring>

namespace pg::vk {
namespace {

bool hasLayer(const char* name) {
    uint32_t count = 0;
    PG_VK_CHECK(vkEnumerateInstanceLayerProperties(&count, nullptr));
    std::vector<VkLayerProperties> layers(count);
    PG_VK_CHECK(vkEnumerateInstanceLayerProperties(&count, layers.data()));
    return std::any_of(layers.begin(), layers.end(), [&](const VkLayerProperties& layer) {
        return std::strcmp(layer.layerName, name) == 0;
    });
}

// Extensions of the implementation and implicit layers (layer == nullptr) or of one layer.
bool hasInstanceExtension(const char* layer, const char* name) {
    uint32_t count = 0;
    PG_VK_CHECK(vkEnumerateInstanceExtensionProperties(layer, &count, nullptr));
    std::vector<VkExtensionProperties> extensions(count);
    PG_VK_CHECK(vkEnumerateInstanceExtensionProperties(layer, &count, extensions.data()));
    return std::any_of(extensions.begin(), extensions.end(), [&](const VkExtensionProperties& e) {
        return std::strcmp(e.extensionName, name) == 0;
    });
}

std::string versionString(uint32_t version) {
    return std::to_string(VK_API_VERSION_MAJOR(version)) + "." +
           std::to_string(VK_API_VERSION_MINOR(version)) + "." +
           std::to_string(VK_API_VERSION_PATCH(version));
}

constexpr const char* kInstallDriverHint =
    "install the Debian package mesa-vulkan-drivers (lavapipe, a CPU implementation) or the "
    "GPU vendor's Vulkan driver";

}  // namespace

VulkanInstance::VulkanInstance(const VulkanInstanceOptions& options) {
    std::string why;
    if (!loadVulkanLoader(&why)) throw VulkanUnavailable(why);

    uint32_t loaderVersion = VK_API_VERSION_1_0;
    PG_VK_CHECK(vkEnumerateInstanceVersion(&loaderVersion));
    if (loaderVersion < VK_API_VERSION_1_2)
        throw VulkanUnavailable("the Vulkan loader supports only Vulkan " +
                                versionString(loaderVersion) +
                                "; the renderer needs 1.2 (upgrade the package libvulkan1)");

    std::vector<const char*> layers;
    std::vector<const char*> extensions;
    VkValidationFeaturesEXT validationFeatures{};
    const VkValidationFeatureEnableEXT syncValidation =
        VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
    VkDebugUtilsMessengerCreateInfoEXT messengerInfo{};
    const void* next = nullptr;
    if (options.validation) {
        if (!options.validationLog)
            throw std::runtime_error("VulkanInstance: validation requested without a log");
        if (!hasLayer(kValidationLayerName))
            throw std::runtime_error(
                std::string("Vulkan validation was requested (VulkanContextOptions::validation or "
                            "PG_VULKAN_VALIDATION=1) but the layer ") +
                kValidationLayerName +
                " is not installed: install the Debian package vulkan-validationlayers");
        layers.push_back(kValidationLayerName);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        // Chained into vkCreateInstance, the messenger also reports what happens during
        // vkCreateInstance and vkDestroyInstance (VK_EXT_debug_utils).
        messengerInfo = options.validationLog->messengerCreateInfo();
        next = &messengerInfo;
        if (options.synchronizationValidation &&
            hasInstanceExtension(kValidationLayerName, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME)) {
            extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
            validationFeatures.sType = VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT;
            validationFeatures.pNext = next;
            validationFeatures.enabledValidationFeatureCount = 1;
            validationFeatures.pEnabledValidationFeatures = &syncValidation;
            next = &validationFeatures;
        }
    }
    VkInstanceCreateFlags flags = 0;
    // Portability implementations (MoltenVK) are only enumerated when asked for.
    if (hasInstanceExtension(nullptr, VK_KHR_PORTABILITY_ENUMERATION_EXTENSION_NAME)) {
        extensions.push_back(VK_KHR_PORTABILITY_ENUMERATION_EXTENSION_NAME);
        flags |= VK_INSTANCE_CREATE_ENUMERATE_PORTABILITY_BIT_KHR;
    }

    VkApplicationInfo application{};
    application.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
    application.pApplicationName = "pg-renderer";
    application.pEngineName = "pg-renderer";
    application.apiVersion = VK_API_VERSION_1_2;
    VkInstanceCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
    info.pNext = next;
    info.flags = flags;
    info.pApplicationInfo = &application;
    info.enabledLayerCount = static_cast<uint32_t>(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    const VkResult result = vkCreateInstance(&info, nullptr, &instance_);
    if (result == VK_ERROR_INCOMPATIBLE_DRIVER)
        throw VulkanUnavailable(std::string("no Vulkan driver (ICD) was found "
                                            "(vkCreateInstance: VK_ERROR_INCOMPATIBLE_DRIVER): ") +
                                kInstallDriverHint);
    if (result != VK_SUCCESS) throwVulkanError("vkCreateInstance", result, __FILE__, __LINE__);

    if (options.validation) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
        destroyMessenger_ = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        VkResult messengerResult = VK_ERROR_EXTENSION_NOT_PRESENT;
        if (create && destroyMessenger_)
            messengerResult = create(instance_, &messengerInfo, nullptr, &messenger_);
        if (messengerResult != VK_SUCCESS) {
            vkDestroyInstance(instance_, nullptr);
            throwVulkanError("vkCreateDebugUtilsMessengerEXT", messengerResult, __FILE__, __LINE__);
        }
    }
}

VulkanInstance::~VulkanInstance() {
    if (messenger_ != VK_NULL_HANDLE) destroyMessenger_(instance_, messenger_, nullptr);
    vkDestroyInstance(instance_, nullptr);
}

std::vector<VkPhysicalDevice> VulkanInstance::physicalDevices() const {
    uint32_t count = 0;
    PG_VK_CHECK(vkEnumeratePhysicalDevices(instance_, &count, nullptr));
    std::vector<VkPhysicalDevice> devices(count);
    PG_VK_CHECK(vkEnumeratePhysicalDevices(instance_, &count, devices.data()));
    devices.resize(count);
    if (devices.empty())
        throw VulkanUnavailable(std::string("the Vulkan loader found no physical device: ") +
                                kInstallDriverHint);
    return devices;
}

bool vulkanLoaderAvailable(std::string* why) {
    try {
        VulkanInstance instance(VulkanInstanceOptions{});
        instance.physicalDevices();
        return true;
    } catch (const std::exception& error) {  // VulkanUnavailable, or a failing vkCreateInstance
        if (why) *why = error.what();
        return false;
    }
}

}  // namespace pg::vk
