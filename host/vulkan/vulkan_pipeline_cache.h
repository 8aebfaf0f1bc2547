// A VkPipelineCache that persists across runs: loaded from and saved to one file per device,
// <directory>/pipeline-cache-<pipelineCacheUUID>.bin. A missing, unreadable or corrupt file is
// not an error (the cache starts empty); neither is a file that cannot be written.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>

#include "host/vulkan/vulkan_api.h"

namespace pg::vk {

class VulkanPipelineCache {
public:
    // `file` empty: an in-memory cache that is never loaded or saved.
    VulkanPipelineCache(VkDevice device, const VkPhysicalDeviceProperties& properties,
                        std::filesystem::path file);
    // Saves (ignoring failures), then destroys the cache.
    ~VulkanPipelineCache();
    VulkanPipelineCache(const VulkanPipelineCache&) = delete;
    VulkanPipelineCache& operator=(const VulkanPipelineCache&) = delete;

    VkPipelineCache handle() const { return cache_; }
    const std::filesystem::path& file() const { return file_; }
    // Bytes of initial data taken from the file; 0 when the cache started empty.
    size_t loadedBytes() const { return loadedBytes_; }
    // Why the file was not used ("no cache file", "cannot read ...", "header ..."); empty when
    // it was loaded.
    const std::string& loadStatus() const { return loadStatus_; }

    // Writes the cache's current data to file() through a temporary file and a rename (so that
    // concurrent processes never see half a file). Returns false with *why when there is no
    // file or writing fails.
    bool save(std::string* why) const;

    // True when `data` starts with a VkPipelineCacheHeaderVersionOne that matches `properties`
    // (vendorID, deviceID, pipelineCacheUUID); otherwise false with *why naming the field.
    static bool validateHeader(std::span<const std::byte> data,
                               const VkPhysicalDeviceProperties& properties, std::string* why);
    // $XDG_CACHE_HOME/pg-renderer when XDG_CACHE_HOME is set and absolute, else
    // $HOME/.cache/pg-renderer, else empty (no persistent cache).
    static std::filesystem::path defaultDirectory();
    // "pipeline-cache-<32 hex digits of pipelineCacheUUID>.bin".
    static std::string fileNameFor(const VkPhysicalDeviceProperties& properties);

private:
    VkDevice device_;
    VkPipelineCache cache_ = VK_NULL_HANDLE;
    std::filesystem::path file_;
    size_t loadedBytes_ = 0;
    std::string loadStatus_;
};

}  // namespace pg::vk
