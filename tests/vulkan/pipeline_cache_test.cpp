// The persistent pipeline cache: where its file lives, that it is written at context
// destruction and loaded by the next context, and that corrupt or foreign files are ignored.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>

#include <gtest/gtest.h>

#include "host/vulkan/command_stream.h"
#include "host/vulkan/compute_pipeline.h"
#include "host/vulkan/descriptor_set.h"
#include "host/vulkan/vulkan_buffer.h"
#include "host/vulkan/vulkan_pipeline_cache.h"
#include "shaders/shared/test_layout.h"
#include "tests/vulkan/vulkan_test_support.h"

namespace pg::vk {
namespace {

using namespace test_layout;
using test::ScopedEnvironment;
namespace fs = std::filesystem;

// A fresh directory under the system temp directory, removed afterwards.
class TemporaryDirectory {
public:
    explicit TemporaryDirectory(const std::string& tag)
        : path_(fs::temp_directory_path() /
                ("pg-vulkan-" + tag + "-" + std::to_string(::getpid()))) {
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TemporaryDirectory() {
        std::error_code error;
        fs::remove_all(path_, error);
    }
    const fs::path& path() const { return path_; }

private:
    fs::path path_;
};

std::vector<std::byte> readBytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::byte> bytes(chars.size());
    std::memcpy(bytes.data(), chars.data(), chars.size());
    return bytes;
}

void writeBytes(const fs::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

// Creates the fill pipeline and runs it once (lavapipe compiles at the first dispatch); returns
// the seconds of both together.
double createAndRunFillPipeline(VulkanContext& vulkan) {
    const auto start = std::chrono::steady_clock::now();
    ComputePipelineDescription description;
    description.shader = "tests/add_arrays.comp";
    description.bindings = {{TEST_ADD_FIRST_BINDING, DescriptorKind::StorageBuffer},
                            {TEST_ADD_SECOND_BINDING, DescriptorKind::StorageBuffer},
                            {TEST_ADD_RESULT_BINDING, DescriptorKind::StorageBuffer}};
    description.pushConstantSize = sizeof(AddArraysPush);
    ComputePipeline pipeline(vulkan, description);
    VulkanBuffer buffer(vulkan, 64 * sizeof(TestElement), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                        VulkanMemoryKind::DeviceLocal);
    buffer.fillZero();
    DescriptorSet set(pipeline);
    set.bindBuffer(TEST_ADD_FIRST_BINDING, buffer)
        .bindBuffer(TEST_ADD_SECOND_BINDING, buffer)
        .bindBuffer(TEST_ADD_RESULT_BINDING, buffer);
    CommandStream stream(vulkan, 0);
    stream.dispatch(pipeline, set, AddArraysPush{0, 0.0f}, 1);
    stream.submitAndWait();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

class PipelineCacheTest : public test::VulkanTest {};

TEST_F(PipelineCacheTest, IsWrittenUnderXdgCacheHomeAndReused) {
    TemporaryDirectory cacheHome("xdg");
    ScopedEnvironment xdg("XDG_CACHE_HOME", cacheHome.path().c_str());
    VulkanContextOptions options = test::testContextOptions();
    options.pipelineCacheDirectory.clear();  // the default: $XDG_CACHE_HOME/pg-renderer
    const fs::path file = cacheHome.path() / "pg-renderer" /
                          VulkanPipelineCache::fileNameFor(context().properties());

    double cold = 0.0, warm = 0.0;
    {
        std::unique_ptr<VulkanContext> first = createContext(options);
        EXPECT_EQ(first->pipelineCache().file(), file);
        EXPECT_EQ(first->pipelineCache().loadedBytes(), 0u);
        EXPECT_NE(first->pipelineCache().loadStatus().find("cannot open"), std::string::npos)
            << first->pipelineCache().loadStatus();
        cold = createAndRunFillPipeline(*first);
    }
    ASSERT_TRUE(fs::exists(file));
    const std::vector<std::byte> saved = readBytes(file);
    std::string why;
    EXPECT_TRUE(VulkanPipelineCache::validateHeader(saved, context().properties(), &why)) << why;
    {
        std::unique_ptr<VulkanContext> second = createContext(options);
        EXPECT_EQ(second->pipelineCache().loadedBytes(), saved.size());
        EXPECT_TRUE(second->pipelineCache().loadStatus().empty());
        warm = createAndRunFillPipeline(*second);
        EXPECT_TRUE(second->pipelineCache().save(&why)) << why;
    }
    std::printf("pipeline creation + first dispatch: cold cache %.1f ms, warm cache %.1f ms "
                "(cache file %zu bytes, validation on)\n",
                cold * 1e3, warm * 1e3, saved.size());
}

TEST_F(PipelineCacheTest, CorruptOrForeignFilesAreIgnored) {
    TemporaryDirectory directory("corrupt");
    const fs::path file = directory.path() / "cache.bin";
    const VkPhysicalDeviceProperties& properties = context().properties();

    writeBytes(file, "not a pipeline cache at all, just some bytes of text");
    {
        VulkanPipelineCache cache(context().device(), properties, file);
        EXPECT_EQ(cache.loadedBytes(), 0u);
        EXPECT_NE(cache.loadStatus().find("pipeline cache header"), std::string::npos)
            << cache.loadStatus();
        EXPECT_NE(cache.handle(), VK_NULL_HANDLE);
    }  // saved on destruction: now a valid file
    std::string why;
    EXPECT_TRUE(VulkanPipelineCache::validateHeader(readBytes(file), properties, &why)) << why;

    writeBytes(file, "");  // empty
    EXPECT_EQ(VulkanPipelineCache(context().device(), properties, file).loadedBytes(), 0u);
    fs::remove(file);  // missing
    VulkanPipelineCache missing(context().device(), properties, file);
    EXPECT_EQ(missing.loadedBytes(), 0u);
    EXPECT_NE(missing.loadStatus().find("cannot open " + file.string()), std::string::npos);
}

TEST_F(PipelineCacheTest, InMemoryAndUnwritableCachesAreNotErrors) {
    VulkanPipelineCache memoryOnly(context().device(), context().properties(), {});
    EXPECT_EQ(memoryOnly.loadStatus(), "no cache file");
    std::string why;
    EXPECT_FALSE(memoryOnly.save(&why));
    EXPECT_EQ(why, "the pipeline cache has no file");

    TemporaryDirectory directory("unwritable");
    const fs::path blocker = directory.path() / "a-file";
    writeBytes(blocker, "x");  // a file where the cache directory should be
    VulkanPipelineCache unwritable(context().device(), context().properties(),
                                   blocker / "cache.bin");
    EXPECT_FALSE(unwritable.save(&why));
    EXPECT_NE(why.find("cannot create " + blocker.string()), std::string::npos) << why;
}

// A VkPipelineCacheHeaderVersionOne for `properties`, little-endian, plus `extra` bytes.
std::vector<std::byte> header(const VkPhysicalDeviceProperties& properties, size_t extra = 8) {
    std::vector<std::byte> data(32 + extra, std::byte{0x5a});
    auto put = [&](size_t offset, uint32_t value) {
        for (int i = 0; i < 4; ++i) data[offset + i] = std::byte((value >> (8 * i)) & 0xff);
    };
    put(0, 32);
    put(4, VK_PIPELINE_CACHE_HEADER_VERSION_ONE);
    put(8, properties.vendorID);
    put(12, properties.deviceID);
    std::memcpy(data.data() + 16, properties.pipelineCacheUUID, VK_UUID_SIZE);
    return data;
}

TEST(PipelineCacheHeader, ValidatesEveryFieldOfVersionOne) {
    VkPhysicalDeviceProperties properties{};
    properties.vendorID = 0x10de;
    properties.deviceID = 0x2204;
    for (uint32_t i = 0; i < VK_UUID_SIZE; ++i) properties.pipelineCacheUUID[i] = uint8_t(i * 7);
    std::string why;
    EXPECT_TRUE(VulkanPipelineCache::validateHeader(header(properties), properties, &why)) << why;
    EXPECT_TRUE(VulkanPipelineCache::validateHeader(header(properties, 0), properties, &why));

    auto rejects = [&](std::vector<std::byte> data, const std::string& expected) {
        std::string message;
        EXPECT_FALSE(VulkanPipelineCache::validateHeader(data, properties, &message));
        EXPECT_NE(message.find(expected), std::string::npos) << message;
    };
    std::vector<std::byte> data = header(properties);
    rejects(std::vector<std::byte>(data.begin(), data.begin() + 31), "31 bytes, fewer than the 32");
    data = header(properties);
    data[0] = std::byte{16};
    rejects(data, "headerSize 16 outside [32, 40]");
    data = header(properties);
    data[0] = std::byte{200};
    rejects(data, "headerSize 200 outside [32, 40]");
    data = header(properties);
    data[4] = std::byte{2};
    rejects(data, "headerVersion 2, expected 1");
    data = header(properties);
    data[8] = std::byte{0x02};
    rejects(data, "vendorID 0x00001002, the device has 0x000010de");
    data = header(properties);
    data[13] = std::byte{0x23};
    rejects(data, "deviceID 0x00002304, the device has 0x00002204");
    data = header(properties);
    data[31] = std::byte{0xff};
    rejects(data, "pipelineCacheUUID differs");
}

TEST(PipelineCacheLocation, FollowsXdgThenHome) {
    {
        ScopedEnvironment xdg("XDG_CACHE_HOME", "/tmp/pg-xdg");
        EXPECT_EQ(VulkanPipelineCache::defaultDirectory(), fs::path("/tmp/pg-xdg/pg-renderer"));
    }
    {
        ScopedEnvironment xdg("XDG_CACHE_HOME", "relative/is/ignored");
        ScopedEnvironment home("HOME", "/home/someone");
        EXPECT_EQ(VulkanPipelineCache::defaultDirectory(), fs::path("/home/someone/.cache/pg-renderer"));
    }
    {
        ScopedEnvironment xdg("XDG_CACHE_HOME", nullptr);
        ScopedEnvironment home("HOME", nullptr);
        EXPECT_TRUE(VulkanPipelineCache::defaultDirectory().empty());
    }
    VkPhysicalDeviceProperties properties{};
    for (uint32_t i = 0; i < VK_UUID_SIZE; ++i) properties.pipelineCacheUUID[i] = uint8_t(0xf0 + i);
    EXPECT_EQ(VulkanPipelineCache::fileNameFor(properties),
              "pipeline-cache-f0f1f2f3f4f5f6f7f8f9fafbfcfdfeff.bin");
}

}  // namespace
}  // namespace pg::vk
