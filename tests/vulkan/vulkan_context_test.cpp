// VulkanContext on the machine's device (lavapipe here and in CI), with validation on: what it
// reports, which features it enables, and how it fails where Vulkan is missing.
#include <chrono>
#include <cstdio>

#include <gtest/gtest.h>

#include "host/vulkan/vulkan_api.h"
#include "host/vulkan/vulkan_check.h"
#include "tests/vulkan/vulkan_test_support.h"

namespace pg::vk {
namespace {

using test::ScopedEnvironment;
using test::VulkanTest;

class VulkanContextTest : public VulkanTest {};

TEST_F(VulkanContextTest, CreatesWithValidationAndReportsTheDevice) {
    VulkanContext& vulkan = context();
    EXPECT_TRUE(vulkan.validationEnabled());
    EXPECT_NE(vulkan.instance(), VK_NULL_HANDLE);
    EXPECT_NE(vulkan.device(), VK_NULL_HANDLE);
    EXPECT_NE(vulkan.computeQueue(), VK_NULL_HANDLE);
    EXPECT_NE(vulkan.commandPool(), VK_NULL_HANDLE);
    EXPECT_FALSE(vulkan.deviceName().empty());
    EXPECT_EQ(vulkan.deviceName(), vulkan.properties().deviceName);
    EXPECT_TRUE(vulkan.deviceInfo().suitable());
    EXPECT_GE(vulkan.properties().apiVersion, VK_API_VERSION_1_2);
    EXPECT_EQ(vulkan.isSoftwareRasterizer(),
              vulkan.properties().deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU);
    // Limits the renderer relies on: the spec's guaranteed minimums.
    EXPECT_GE(vulkan.limits().maxStorageBufferRange, 1u << 27);
    EXPECT_GE(vulkan.limits().maxComputeWorkGroupInvocations, 128u);
    EXPECT_GE(vulkan.limits().maxPushConstantsSize, 128u);
    EXPECT_GT(vulkan.timestampPeriod(), 0.0f);
    EXPECT_GT(vulkan.subgroupProperties().subgroupSize, 0u);
    EXPECT_TRUE(vulkan.subgroupProperties().supportedStages & VK_SHADER_STAGE_COMPUTE_BIT);
    std::printf("device: %s (%s), maxStorageBufferRange %u, maxComputeWorkGroupInvocations %u, "
                "subgroup size %u, timestampValidBits %u, timestampPeriod %g ns\n",
                vulkan.deviceName().c_str(), vulkanDeviceTypeName(vulkan.properties().deviceType).c_str(),
                vulkan.limits().maxStorageBufferRange,
                vulkan.limits().maxComputeWorkGroupInvocations,
                vulkan.subgroupProperties().subgroupSize, vulkan.timestampValidBits(),
                vulkan.timestampPeriod());
}

TEST_F(VulkanContextTest, RecordsTheEnabledFeatures) {
    const VulkanFeatures& features = context().features();
    EXPECT_TRUE(features.scalarBlockLayout);  // required
    std::printf("features: int64 %d float64 %d int8 %d 8-bit storage %d timeline %d "
                "hostQueryReset %d bufferDeviceAddress %d float32 atomics %d / add %d\n",
                features.shaderInt64, features.shaderFloat64, features.shaderInt8,
                features.storageBuffer8BitAccess, features.timelineSemaphore,
                features.hostQueryReset, features.bufferDeviceAddress,
                features.shaderBufferFloat32Atomics, features.shaderBufferFloat32AtomicAdd);
    if (context().isSoftwareRasterizer()) {
        // Lavapipe (Mesa 22.3) has all of them; a regression in enabling them shows here.
        EXPECT_TRUE(features.shaderInt64);
        EXPECT_TRUE(features.shaderBufferFloat32AtomicAdd);
        EXPECT_TRUE(features.hostQueryReset);
    }
}

TEST_F(VulkanContextTest, FindsMemoryTypes) {
    VulkanContext& vulkan = context();
    const uint32_t allTypes = (1u << vulkan.memoryProperties().memoryTypeCount) - 1;
    // The spec guarantees a host-visible coherent type and a device-local type.
    const std::optional<uint32_t> hostVisible = vulkan.findMemoryType(
        allTypes, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    ASSERT_TRUE(hostVisible.has_value());
    EXPECT_TRUE(vulkan.memoryProperties().memoryTypes[*hostVisible].propertyFlags &
                VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT);
    ASSERT_TRUE(vulkan.findMemoryType(allTypes, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT).has_value());
    // No type allowed: nothing found, whatever the flags.
    EXPECT_FALSE(vulkan.findMemoryType(0, 0).has_value());
    // A preference that no type has falls back to the first type with the required flags.
    const std::optional<uint32_t> fallback = vulkan.findMemoryType(
        allTypes, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT, VK_MEMORY_PROPERTY_PROTECTED_BIT);
    ASSERT_TRUE(fallback.has_value());
    EXPECT_EQ(*fallback, *vulkan.findMemoryType(allTypes, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT));
    EXPECT_TRUE(vulkan.bufferFormatFeatures(VK_FORMAT_R32G32B32A32_SFLOAT) &
                VK_FORMAT_FEATURE_UNIFORM_TEXEL_BUFFER_BIT);  // required by the spec
}

TEST_F(VulkanContextTest, EnvironmentVariableTurnsValidationOn) {
    ScopedEnvironment validation("PG_VULKAN_VALIDATION", "1");
    VulkanContextOptions options = test::testContextOptions();
    options.validation = false;
    std::unique_ptr<VulkanContext> ownContext = createContext(options);
    EXPECT_TRUE(ownContext->validationEnabled());
}

TEST_F(VulkanContextTest, WithoutValidationNothingIsRecorded) {
    ScopedEnvironment validation("PG_VULKAN_VALIDATION", "0");
    VulkanContextOptions options = test::testContextOptions();
    options.validation = false;
    const auto start = std::chrono::steady_clock::now();
    std::unique_ptr<VulkanContext> ownContext = createContext(options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_FALSE(ownContext->validationEnabled());
    std::printf("context creation without validation: %.1f ms\n", seconds * 1e3);
}

TEST_F(VulkanContextTest, MeasuresContextCreationWithValidation) {
    const auto start = std::chrono::steady_clock::now();
    std::unique_ptr<VulkanContext> ownContext = createContext();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_TRUE(ownContext->validationEnabled());
    std::printf("context creation with validation: %.1f ms\n", seconds * 1e3);
}

TEST(VulkanCheck, NamesTheCallTheResultAndTheLocation) {
    EXPECT_EQ(vkResultName(VK_SUCCESS), "VK_SUCCESS");
    EXPECT_EQ(vkResultName(VK_ERROR_DEVICE_LOST), "VK_ERROR_DEVICE_LOST");
    EXPECT_EQ(vkResultName(VK_ERROR_OUT_OF_DEVICE_MEMORY), "VK_ERROR_OUT_OF_DEVICE_MEMORY");
    EXPECT_EQ(vkResultName(static_cast<VkResult>(-12345)), "VkResult(-12345)");
    auto failing = [] { return VK_ERROR_OUT_OF_HOST_MEMORY; };
    try {
        PG_VK_CHECK(failing());
        FAIL() << "PG_VK_CHECK did not throw";
    } catch (const std::runtime_error& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("failing()"), std::string::npos) << message;
        EXPECT_NE(message.find("VK_ERROR_OUT_OF_HOST_MEMORY"), std::string::npos) << message;
        EXPECT_NE(message.find("vulkan_context_test.cpp:"), std::string::npos) << message;
    }
    EXPECT_NO_THROW(PG_VK_CHECK(VK_SUCCESS));
}

TEST(VulkanLoader, ChecksLoaderLibraries) {
    std::string why;
    EXPECT_FALSE(checkVulkanLoaderLibrary("libvulkan-that-does-not-exist.so.1", &why));
    EXPECT_NE(why.find("libvulkan-that-does-not-exist.so.1"), std::string::npos) << why;
    EXPECT_NE(why.find("libvulkan1"), std::string::npos) << why;
    // A library that opens but is no Vulkan loader: the first missing entry point is named.
    why.clear();
    EXPECT_FALSE(checkVulkanLoaderLibrary("libz.so.1", &why));
    EXPECT_NE(why.find("does not export vkGetInstanceProcAddr"), std::string::npos) << why;
    if (!vulkanLoaderAvailable(nullptr)) GTEST_SKIP() << "no Vulkan loader here";
    EXPECT_TRUE(checkVulkanLoaderLibrary(defaultVulkanLoaderName(), &why)) << why;
    EXPECT_TRUE(loadVulkanLoader(&why)) << why;
}

TEST(VulkanLoader, MissingDriverIsVulkanUnavailable) {
    std::string why;
    if (!vulkanLoaderAvailable(&why)) {
        if (test::vulkanRequired()) FAIL() << why;
        GTEST_SKIP() << why;
    }
    // The loader reads its driver list from these variables at every instance creation.
    ScopedEnvironment icd("VK_ICD_FILENAMES", "/nonexistent/pg_no_driver.json");
    ScopedEnvironment drivers("VK_DRIVER_FILES", "/nonexistent/pg_no_driver.json");
    EXPECT_FALSE(vulkanLoaderAvailable(&why));
    EXPECT_NE(why.find("mesa-vulkan-drivers"), std::string::npos) << why;
    try {
        VulkanContextOptions options;
        options.persistentPipelineCache = false;
        VulkanContext context(options);
        FAIL() << "a context was created without a driver";
    } catch (const VulkanUnavailable& error) {
        EXPECT_NE(std::string(error.what()).find("driver"), std::string::npos) << error.what();
    }
    EXPECT_THROW(listVulkanDevices(), VulkanUnavailable);
}

TEST(VulkanLoader, MissingValidationLayerIsAClearError) {
    if (!vulkanLoaderAvailable(nullptr)) GTEST_SKIP() << "no Vulkan loader here";
    // The loader finds explicit layers only through these paths.
    ScopedEnvironment layers("VK_LAYER_PATH", "/nonexistent/pg_no_layers");
    ScopedEnvironment addLayers("VK_ADD_LAYER_PATH", nullptr);
    ScopedEnvironment dataDirs("XDG_DATA_DIRS", "/nonexistent/pg_no_layers");
    ScopedEnvironment dataHome("XDG_DATA_HOME", "/nonexistent/pg_no_layers");
    ScopedEnvironment configDirs("XDG_CONFIG_DIRS", "/nonexistent/pg_no_layers");
    VulkanContextOptions options;
    options.validation = true;
    options.persistentPipelineCache = false;
    try {
        VulkanContext context(options);
        FAIL() << "a validated context was created without the validation layer";
    } catch (const VulkanUnavailable& error) {
        FAIL() << "a missing layer is not a missing Vulkan: " << error.what();
    } catch (const std::runtime_error& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("VK_LAYER_KHRONOS_validation"), std::string::npos) << message;
        EXPECT_NE(message.find("vulkan-validationlayers"), std::string::npos) << message;
    }
}

}  // namespace
}  // namespace pg::vk
