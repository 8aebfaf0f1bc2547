// For render tests that also run on the Vulkan path: whether a device is there to run them on,
// and a skip (or, with PG_REQUIRE_VULKAN=1 as in CI, a failure) when none is.
#pragma once

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "host/vulkan/vulkan_check.h"
#include "host/vulkan/vulkan_device_selection.h"

namespace pg::test {

// Empty when the Vulkan path has a device to run on, else why not.
inline std::string vulkanUnavailableReason() {
    try {
        for (const vk::VulkanDeviceInfo& device : vk::listVulkanDevices())
            if (device.suitable()) return "";
        return "no suitable Vulkan device";
    } catch (const vk::VulkanUnavailable& error) {
        return error.what();
    }
}

}  // namespace pg::test

// Skips the test without a Vulkan device, or fails it with PG_REQUIRE_VULKAN=1 (as the tests of
// tests/vulkan/ do, so that CI cannot pass by skipping).
#define PG_SKIP_WITHOUT_VULKAN()                                                             \
    do {                                                                                     \
        const std::string reason = ::pg::test::vulkanUnavailableReason();                    \
        if (!reason.empty()) {                                                               \
            const char* required = std::getenv("PG_REQUIRE_VULKAN");                         \
            if (required && std::string(required) == "1") FAIL() << "no Vulkan: " << reason; \
            GTEST_SKIP() << "no Vulkan: " << reason;                                         \
        }                                                                                    \
    } while (0)
