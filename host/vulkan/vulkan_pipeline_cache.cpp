#include "host/vulkan/vulkan_pipeline_cache.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <vector>

#include "host/vulkan/vulkan_check.h"

namespace pg::vk {
namespace {

// VkPipelineCacheHeaderVersionOne: headerSize, headerVersion, vendorID, deviceID (uint32 each)
// and pipelineCacheUUID[VK_UUID_SIZE]. The spec writes every field least significant byte first
// regardless of the host's byte order.
constexpr size_t kHeaderVersionOneSize = 16 + VK_UUID_SIZE;

uint32_t readLittleEndian32(std::span<const std::byte> data, size_t offset) {
    uint32_t value = 0;
    for (int i = 3; i >= 0; --i) value = (value << 8) | std::to_integer<uint32_t>(data[offset + i]);
    return value;
}

std::string hex32(uint32_t value) {
    char text[16];
    std::snprintf(text, sizeof text, "0x%08x", value);
    return text;
}

std::vector<std::byte> readFile(const std::filesystem::path& path, std::string* why) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        *why = "cannot open " + path.string();
        return {};
    }
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) {
        *why = "cannot read " + path.string();
        return {};
    }
    std::vector<std::byte> data(bytes.size());
    if (!bytes.empty()) std::memcpy(data.data(), bytes.data(), bytes.size());
    return data;
}

}  // namespace

bool VulkanPipelineCache::validateHeader(std::span<const std::byte> data,
                                         const VkPhysicalDeviceProperties& properties,
                                         std::string* why) {
    auto fail = [&](std::string message) {
        if (why) *why = "pipeline cache header: " + std::move(message);
        return false;
    };
    if (data.size() < kHeaderVersionOneSize)
        return fail(std::to_string(data.size()) + " bytes, fewer than the " +
                    std::to_string(kHeaderVersionOneSize) + " of VkPipelineCacheHeaderVersionOne");
    const uint32_t headerSize = readLittleEndian32(data, 0);
    const uint32_t headerVersion = readLittleEndian32(data, 4);
    const uint32_t vendorId = readLittleEndian32(data, 8);
    const uint32_t deviceId = readLittleEndian32(data, 12);
    if (headerSize < kHeaderVersionOneSize || headerSize > data.size())
        return fail("headerSize " + std::to_string(headerSize) + " outside [" +
                    std::to_string(kHeaderVersionOneSize) + ", " + std::to_string(data.size()) + "]");
    if (headerVersion != VK_PIPELINE_CACHE_HEADER_VERSION_ONE)
        return fail("headerVersion " + std::to_string(headerVersion) + ", expected " +
                    std::to_string(VK_PIPELINE_CACHE_HEADER_VERSION_ONE));
    if (vendorId != properties.vendorID)
        return fail("vendorID " + hex32(vendorId) + ", the device has " + hex32(properties.vendorID));
    if (deviceId != properties.deviceID)
        return fail("deviceID " + hex32(deviceId) + ", the device has " + hex32(properties.deviceID));
    if (std::memcmp(data.data() + 16, properties.pipelineCacheUUID, VK_UUID_SIZE) != 0)
        return fail("pipelineCacheUUID differs from the device's");
    return true;
}

std::filesystem::path VulkanPipelineCache::defaultDirectory() {
    // XDG Base Directory Specification: a relative $XDG_CACHE_HOME is invalid and ignored.
    const char* xdg = std::getenv("XDG_CACHE_HOME");
    if (xdg && xdg[0] == '/') return std::filesystem::path(xdg) / "pg-renderer";
    const char* home = std::getenv("HOME");
    if (home && home[0] != '\0') return std::filesystem::path(home) / ".cache" / "pg-renderer";
    return {};
}

std::string VulkanPipelineCache::fileNameFor(const VkPhysicalDeviceProperties& properties) {
    std::string name = "pipeline-cache-";
    for (uint8_t byte : properties.pipelineCacheUUID) {
        char digits[3];
        std::snprintf(digits, sizeof digits, "%02x", byte);
        name += digits;
    }
    return name + ".bin";
}

VulkanPipelineCache::VulkanPipelineCache(VkDevice device,
                                         const VkPhysicalDeviceProperties& properties,
                                         std::filesystem::path file)
    : device_(device), file_(std::move(file)) {
    std::vector<std::byte> initialData;
    if (file_.empty()) {
        loadStatus_ = "no cache file";
    } else {
        std::string why;
        initialData = readFile(file_, &why);
        if (!why.empty()) {
            loadStatus_ = why;
        } else if (!validateHeader(initialData, properties, &why)) {
            loadStatus_ = why + " (" + file_.string() + " ignored)";
            initialData.clear();
        }
    }
    VkPipelineCacheCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO;
    info.initialDataSize = initialData.size();
    info.pInitialData = initialData.empty() ? nullptr : initialData.data();
    PG_VK_CHECK(vkCreatePipelineCache(device_, &info, nullptr, &cache_));
    loadedBytes_ = initialData.size();
}

VulkanPipelineCache::~VulkanPipelineCache() {
    save(nullptr);
    vkDestroyPipelineCache(device_, cache_, nullptr);
}

bool VulkanPipelineCache::save(std::string* why) const {
    auto fail = [&](std::string message) {
        if (why) *why = std::move(message);
        return false;
    };
    if (file_.empty()) return fail("the pipeline cache has no file");
    size_t size = 0;
    if (vkGetPipelineCacheData(device_, cache_, &size, nullptr) != VK_SUCCESS)
        return fail("vkGetPipelineCacheData failed");
    std::vector<char> data(size);
    // VK_INCOMPLETE would mean the cache grew between the two calls; write nothing then.
    if (vkGetPipelineCacheData(device_, cache_, &size, data.data()) != VK_SUCCESS)
        return fail("vkGetPipelineCacheData failed");
    std::error_code error;
    std::filesystem::create_directories(file_.parent_path(), error);
    if (error) return fail("cannot create " + file_.parent_path().string() + ": " + error.message());
    std::filesystem::path temporary = file_;
    temporary += ".tmp" + std::to_string(::getpid());
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        out.write(data.data(), static_cast<std::streamsize>(size));
        if (!out) {
            std::filesystem::remove(temporary, error);
            return fail("cannot write " + temporary.string());
        }
    }
    std::filesystem::rename(temporary, file_, error);
    if (error) {
        const std::string reason = error.message();
        std::filesystem::remove(temporary, error);
        return fail("cannot rename " + temporary.string() + " to " + file_.string() + ": " + reason);
    }
    return true;
}

}  // namespace pg::vk
