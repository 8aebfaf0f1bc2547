// The Vulkan C API as this renderer calls it: <vulkan/vulkan.h> without prototypes, plus one
// function pointer per entry point, resolved at run time from the Vulkan loader
// (libvulkan.so.1, opened with dlopen by loadVulkanLoader()).
//
// Why not link libvulkan: a program linked against it does not start at all where the loader is
// missing, so `render --backend cpu` (and every test program) would need Vulkan installed.
// Opened at run time, a missing loader is an ordinary VulkanUnavailable error and the CPU
// backend keeps working.
//
// The pointers live in namespace pg::vk and carry the C names, so code inside pg::vk reads as
// plain Vulkan C (`vkCreateBuffer(device, &info, nullptr, &buffer)`). They are the loader's
// exported trampolines, valid for every instance and device (the Linux loader exports every core
// 1.0-1.2 command); extension commands are fetched per instance with vkGetInstanceProcAddr.
// Nothing links libvulkan, so a stray call to a global prototype (code outside pg::vk that
// included <vulkan/vulkan.h> itself) fails to link.
#pragma once

#ifndef VK_NO_PROTOTYPES
#define VK_NO_PROTOTYPES
#endif
#include <vulkan/vulkan.h>

#include <string>

// Every core entry point the renderer uses. Add a command here before calling it.
#define PG_VULKAN_CORE_FUNCTIONS(X)          \
    X(vkGetInstanceProcAddr)                 \
    X(vkEnumerateInstanceVersion)            \
    X(vkEnumerateInstanceLayerProperties)    \
    X(vkEnumerateInstanceExtensionProperties) \
    X(vkCreateInstance)                      \
    X(vkDestroyInstance)                     \
    X(vkEnumeratePhysicalDevices)            \
    X(vkGetPhysicalDeviceProperties)         \
    X(vkGetPhysicalDeviceProperties2)        \
    X(vkGetPhysicalDeviceFeatures2)          \
    X(vkGetPhysicalDeviceQueueFamilyProperties) \
    X(vkGetPhysicalDeviceMemoryProperties)   \
    X(vkGetPhysicalDeviceFormatProperties)   \
    X(vkEnumerateDeviceExtensionProperties)  \
    X(vkCreateDevice)                        \
    X(vkDestroyDevice)                       \
    X(vkGetDeviceQueue)                      \
    X(vkDeviceWaitIdle)                      \
    X(vkQueueSubmit)                         \
    X(vkCreateCommandPool)                   \
    X(vkDestroyCommandPool)                  \
    X(vkAllocateCommandBuffers)              \
    X(vkFreeCommandBuffers)                  \
    X(vkBeginCommandBuffer)                  \
    X(vkEndCommandBuffer)                    \
    X(vkResetCommandBuffer)                  \
    X(vkCreateFence)                         \
    X(vkDestroyFence)                        \
    X(vkWaitForFences)                       \
    X(vkResetFences)                         \
    X(vkCreateBuffer)                        \
    X(vkDestroyBuffer)                       \
    X(vkGetBufferMemoryRequirements)         \
    X(vkAllocateMemory)                      \
    X(vkFreeMemory)                          \
    X(vkBindBufferMemory)                    \
    X(vkMapMemory)                           \
    X(vkUnmapMemory)                         \
    X(vkFlushMappedMemoryRanges)             \
    X(vkInvalidateMappedMemoryRanges)        \
    X(vkCreateBufferView)                    \
    X(vkDestroyBufferView)                   \
    X(vkCreateShaderModule)                  \
    X(vkDestroyShaderModule)                 \
    X(vkCreateDescriptorSetLayout)           \
    X(vkDestroyDescriptorSetLayout)          \
    X(vkCreatePipelineLayout)                \
    X(vkDestroyPipelineLayout)               \
    X(vkCreateComputePipelines)              \
    X(vkDestroyPipeline)                     \
    X(vkCreatePipelineCache)                 \
    X(vkDestroyPipelineCache)                \
    X(vkGetPipelineCacheData)                \
    X(vkCreateDescriptorPool)                \
    X(vkDestroyDescriptorPool)               \
    X(vkAllocateDescriptorSets)              \
    X(vkFreeDescriptorSets)                  \
    X(vkUpdateDescriptorSets)                \
    X(vkCmdBindPipeline)                     \
    X(vkCmdBindDescriptorSets)               \
    X(vkCmdPushConstants)                    \
    X(vkCmdDispatch)                         \
    X(vkCmdDispatchIndirect)                 \
    X(vkCmdCopyBuffer)                       \
    X(vkCmdFillBuffer)                       \
    X(vkCmdPipelineBarrier)                  \
    X(vkCreateQueryPool)                     \
    X(vkDestroyQueryPool)                    \
    X(vkCmdResetQueryPool)                   \
    X(vkCmdWriteTimestamp)                   \
    X(vkGetQueryPoolResults)

namespace pg::vk {

#define PG_VULKAN_DECLARE_FUNCTION(name) extern PFN_##name name;
PG_VULKAN_CORE_FUNCTIONS(PG_VULKAN_DECLARE_FUNCTION)
#undef PG_VULKAN_DECLARE_FUNCTION

// The loader's file name on this platform ("libvulkan.so.1").
const char* defaultVulkanLoaderName();

// Opens the Vulkan loader once per process and resolves every entry point above. Returns true
// when they are usable (also on every later call); otherwise false with *why (if not null)
// naming the library or the missing entry point and the Debian package to install. A failed
// attempt is retried on the next call. Thread-safe. The library is never closed (LeakSanitizer
// and debuggers need its symbols until exit).
bool loadVulkanLoader(std::string* why);

// Checks that `fileName` can be opened as a Vulkan loader exporting every entry point above,
// without installing anything (for diagnostics and tests). False with *why naming the file and
// the cause otherwise.
bool checkVulkanLoaderLibrary(const std::string& fileName, std::string* why);

}  // namespace pg::vk
