// Which physical device a --device string selects: the rule on made-up device lists, and on the
// machine's real devices (lavapipe: "llvmpipe (LLVM ...)").
#include <gtest/gtest.h>

#include "host/vulkan/vulkan_device_selection.h"
#include "tests/vulkan/vulkan_test_support.h"

namespace pg::vk {
namespace {

VulkanDeviceInfo device(uint32_t index, std::string name, VkPhysicalDeviceType type,
                        std::string unsuitableReason = "") {
    VulkanDeviceInfo info;
    info.index = index;
    info.name = std::move(name);
    info.type = type;
    info.apiVersion = VK_API_VERSION_1_3;
    info.unsuitableReason = std::move(unsuitableReason);
    return info;
}

std::string errorOf(const std::vector<VulkanDeviceInfo>& devices, std::string_view request) {
    try {
        selectVulkanDevice(devices, request);
    } catch (const std::runtime_error& error) {
        return error.what();
    }
    return "";
}

const std::vector<VulkanDeviceInfo> kMixed = {
    device(0, "llvmpipe (LLVM 15.0.6, 256 bits)", VK_PHYSICAL_DEVICE_TYPE_CPU),
    device(1, "Intel(R) UHD Graphics 630", VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU),
    device(2, "NVIDIA GeForce RTX 3080", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU),
    device(3, "NVIDIA GeForce RTX 3090", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU),
};

TEST(DeviceSelection, AutoPrefersDiscreteThenIntegratedThenVirtualThenCpu) {
    EXPECT_EQ(selectVulkanDevice(kMixed, ""), 2u);  // first of two discrete GPUs: lower index
    EXPECT_EQ(selectVulkanDevice(kMixed, "auto"), 2u);
    EXPECT_EQ(selectVulkanDevice(kMixed, "AUTO"), 2u);
    const std::vector<VulkanDeviceInfo> noDiscrete = {
        device(0, "llvmpipe", VK_PHYSICAL_DEVICE_TYPE_CPU),
        device(1, "virtio", VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU),
        device(2, "Intel", VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU)};
    EXPECT_EQ(selectVulkanDevice(noDiscrete, ""), 2u);
    const std::vector<VulkanDeviceInfo> virtualAndCpu = {
        device(0, "llvmpipe", VK_PHYSICAL_DEVICE_TYPE_CPU),
        device(1, "virtio", VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU)};
    EXPECT_EQ(selectVulkanDevice(virtualAndCpu, ""), 1u);
    const std::vector<VulkanDeviceInfo> cpuOnly = {device(0, "llvmpipe", VK_PHYSICAL_DEVICE_TYPE_CPU)};
    EXPECT_EQ(selectVulkanDevice(cpuOnly, "auto"), 0u);
}

TEST(DeviceSelection, AutoSkipsUnsuitableDevices) {
    const std::vector<VulkanDeviceInfo> devices = {
        device(0, "old GPU", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, "no Vulkan 1.2"),
        device(1, "llvmpipe", VK_PHYSICAL_DEVICE_TYPE_CPU)};
    EXPECT_EQ(selectVulkanDevice(devices, ""), 1u);
    const std::vector<VulkanDeviceInfo> none = {
        device(0, "old GPU", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, "no Vulkan 1.2")};
    EXPECT_THROW(selectVulkanDevice(none, ""), VulkanUnavailable);
    EXPECT_THROW(selectVulkanDevice({}, "auto"), VulkanUnavailable);
    const std::string message = errorOf(none, "");
    EXPECT_NE(message.find("0: old GPU (discrete GPU"), std::string::npos) << message;
    EXPECT_NE(message.find("unsuitable: no Vulkan 1.2"), std::string::npos) << message;
}

TEST(DeviceSelection, ByIndex) {
    EXPECT_EQ(selectVulkanDevice(kMixed, "0"), 0u);
    EXPECT_EQ(selectVulkanDevice(kMixed, "3"), 3u);
    const std::string message = errorOf(kMixed, "4");
    EXPECT_NE(message.find("index 4 is out of range: there are 4 devices"), std::string::npos)
        << message;
    for (const char* line : {"0: llvmpipe", "1: Intel(R) UHD Graphics 630 (integrated GPU",
                             "2: NVIDIA GeForce RTX 3080 (discrete GPU", "3: NVIDIA GeForce RTX 3090"})
        EXPECT_NE(message.find(line), std::string::npos) << message;
    EXPECT_FALSE(errorOf(kMixed, "99999999999999").empty());  // not a number we accept: a name
}

TEST(DeviceSelection, ByNameSubstringIgnoringCase) {
    EXPECT_EQ(selectVulkanDevice(kMixed, "llvmpipe"), 0u);
    EXPECT_EQ(selectVulkanDevice(kMixed, "LLVMPIPE"), 0u);
    EXPECT_EQ(selectVulkanDevice(kMixed, "rtx 3090"), 3u);
    EXPECT_EQ(selectVulkanDevice(kMixed, "nvidia"), 2u);  // the first match
    const std::string message = errorOf(kMixed, "radeon");
    EXPECT_NE(message.find("no Vulkan device name contains 'radeon'"), std::string::npos) << message;
    EXPECT_NE(message.find("3: NVIDIA GeForce RTX 3090"), std::string::npos) << message;
}

TEST(DeviceSelection, ExplicitlyNamedUnsuitableDeviceIsAnError) {
    const std::vector<VulkanDeviceInfo> devices = {
        device(0, "old GPU", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, "no the scalarBlockLayout feature"),
        device(1, "llvmpipe", VK_PHYSICAL_DEVICE_TYPE_CPU)};
    for (const char* request : {"0", "old"}) {
        const std::string message = errorOf(devices, request);
        EXPECT_NE(message.find("which the renderer cannot use"), std::string::npos) << message;
        EXPECT_NE(message.find("scalarBlockLayout"), std::string::npos) << message;
    }
}

TEST(DeviceSelection, TypeNames) {
    EXPECT_EQ(vulkanDeviceTypeName(VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU), "discrete GPU");
    EXPECT_EQ(vulkanDeviceTypeName(VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU), "integrated GPU");
    EXPECT_EQ(vulkanDeviceTypeName(VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU), "virtual GPU");
    EXPECT_EQ(vulkanDeviceTypeName(VK_PHYSICAL_DEVICE_TYPE_CPU), "CPU");
    EXPECT_EQ(vulkanDeviceTypeName(VK_PHYSICAL_DEVICE_TYPE_OTHER), "other");
    EXPECT_EQ(formatVulkanDeviceList({}), "  (none)\n");
}

class RealDeviceSelectionTest : public test::VulkanTest {};

TEST_F(RealDeviceSelectionTest, ListsTheMachinesDevices) {
    const std::vector<VulkanDeviceInfo> devices = listVulkanDevices();
    ASSERT_FALSE(devices.empty());
    for (uint32_t i = 0; i < devices.size(); ++i) EXPECT_EQ(devices[i].index, i);
    std::printf("Vulkan devices:\n%s", formatVulkanDeviceList(devices).c_str());
    // The shared context picked the device "auto" picks.
    EXPECT_EQ(devices[selectVulkanDevice(devices, "auto")].name, context().deviceName());
}

TEST_F(RealDeviceSelectionTest, SelectsByIndexAndByName) {
    const std::vector<VulkanDeviceInfo> devices = listVulkanDevices();
    const uint32_t chosen = context().deviceInfo().index;
    VulkanContextOptions options = test::testContextOptions();
    options.device = std::to_string(chosen);
    EXPECT_EQ(createContext(options)->deviceName(), context().deviceName());

    bool hasLavapipe = false;
    for (const VulkanDeviceInfo& info : devices)
        hasLavapipe |= info.name.find("llvmpipe") != std::string::npos;
    if (!hasLavapipe) GTEST_SKIP() << "no lavapipe device here";
    options.device = "LLVMpipe";
    std::unique_ptr<VulkanContext> lavapipe = createContext(options);
    EXPECT_NE(lavapipe->deviceName().find("llvmpipe"), std::string::npos);
    EXPECT_TRUE(lavapipe->isSoftwareRasterizer());
}

TEST_F(RealDeviceSelectionTest, BadIndexOrNameFailsListingTheDevices) {
    const std::vector<VulkanDeviceInfo> devices = listVulkanDevices();
    VulkanContextOptions options = test::testContextOptions();
    for (const std::string& request : {std::to_string(devices.size()), std::string("no-such-gpu")}) {
        options.device = request;
        try {
            createContext(options);
            FAIL() << "device '" << request << "' was accepted";
        } catch (const VulkanUnavailable& error) {
            FAIL() << "a bad device string is a user error, not a missing Vulkan: " << error.what();
        } catch (const std::runtime_error& error) {
            const std::string message = error.what();
            EXPECT_NE(message.find(request), std::string::npos) << message;
            EXPECT_NE(message.find("0: " + devices[0].name), std::string::npos) << message;
        }
    }
}

}  // namespace
}  // namespace pg::vk
