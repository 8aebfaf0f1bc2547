// Shared fixture of the Vulkan tests (tests/vulkan/): one VulkanContext per test program, with
// the Khronos validation layer on and its messages echoed to stderr, and a check after every test
// that the test produced no validation message.
//
//   class MyTest : public pg::vk::test::VulkanTest {};
//   TEST_F(MyTest, Something) {
//       pg::vk::VulkanContext& vulkan = context();  // the shared context
//       ...                                          // no validation message allowed
//   }
//
// Tests that need a context of their own (other options, a fresh pipeline cache) call
// createContext(options): it validates into this test's own log, which TearDown checks after the
// context is gone (so messages from its destruction count too).
//
// Without any Vulkan device (loader or driver missing) the tests are skipped with the reason;
// with PG_REQUIRE_VULKAN=1 in the environment (tools/setup.sh test sets it) they fail instead,
// so that CI cannot pass by skipping.
#pragma once

#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "host/vulkan/vulkan_context.h"
#include "host/vulkan/vulkan_instance.h"

namespace pg::vk::test {

inline bool vulkanRequired() {
    const char* value = std::getenv("PG_REQUIRE_VULKAN");
    return value && std::strcmp(value, "1") == 0;
}

// Every message of `log`, one per line (for failure output).
inline std::string joinMessages(const std::vector<std::string>& messages) {
    std::string text;
    for (const std::string& message : messages) text += "  " + message + "\n";
    return text;
}

// Options of every test context: validation (with synchronization validation) on, messages
// echoed, pipeline cache in the build tree instead of the user's ~/.cache.
inline VulkanContextOptions testContextOptions() {
    VulkanContextOptions options;
    options.validation = true;
    options.printValidationMessages = true;
    options.pipelineCacheDirectory = std::string(PG_BINARY_DIR) + "/vulkan-test-pipeline-cache";
    return options;
}

// The context shared by the tests of one program, made on first use; its log outlives it.
struct SharedVulkanContext {
    std::shared_ptr<VulkanValidationLog> log = std::make_shared<VulkanValidationLog>(true);
    std::unique_ptr<VulkanContext> context;
    std::string unavailableReason;  // set when no context could be made
    bool attempted = false;
};

// The shared context; create == false: only if a test has made it already (nothing is made at
// the end of a program whose tests never asked for it).
inline SharedVulkanContext& sharedVulkanContext(bool create = true) {
    static SharedVulkanContext shared;
    if (create && !shared.attempted) {
        shared.attempted = true;
        try {
            VulkanContextOptions options = testContextOptions();
            options.validationLog = shared.log;
            shared.context = std::make_unique<VulkanContext>(options);
        } catch (const VulkanUnavailable& error) {
            shared.unavailableReason = error.what();
        }
    }
    return shared;
}

// Destroys the shared context after the last test and checks what its destruction reported
// (objects never destroyed, for instance).
class SharedVulkanEnvironment : public ::testing::Environment {
public:
    void TearDown() override {
        SharedVulkanContext& shared = sharedVulkanContext(/*create=*/false);
        if (!shared.context) return;
        shared.log->clear();
        shared.context.reset();
        EXPECT_TRUE(shared.log->messages().empty())
            << "validation messages while destroying the shared Vulkan context:\n"
            << joinMessages(shared.log->messages());
    }
};

inline ::testing::Environment* const kSharedVulkanEnvironment =
    ::testing::AddGlobalTestEnvironment(new SharedVulkanEnvironment);

class VulkanTest : public ::testing::Test {
protected:
    void SetUp() override {
        SharedVulkanContext& shared = sharedVulkanContext();
        if (!shared.context) {
            if (vulkanRequired())
                FAIL() << "PG_REQUIRE_VULKAN=1 but Vulkan is unavailable: "
                       << shared.unavailableReason;
            GTEST_SKIP() << "Vulkan is unavailable here: " << shared.unavailableReason;
        }
        context_ = shared.context.get();
        context_->clearValidationMessages();
    }

    void TearDown() override {
        if (!context_) return;
        context_->waitIdle();
        EXPECT_TRUE(context_->validationMessages().empty())
            << "validation messages during the test:\n"
            << joinMessages(context_->validationMessages());
        EXPECT_TRUE(ownLog_->messages().empty())
            << "validation messages of the test's own contexts:\n"
            << joinMessages(ownLog_->messages());
    }

    VulkanContext& context() { return *context_; }

    // A context of this test's own (testContextOptions() unless given), validating into the
    // test's own log.
    std::unique_ptr<VulkanContext> createContext(VulkanContextOptions options = testContextOptions()) {
        options.validationLog = ownLog_;
        return std::make_unique<VulkanContext>(options);
    }
    VulkanValidationLog& ownLog() { return *ownLog_; }

private:
    VulkanContext* context_ = nullptr;
    std::shared_ptr<VulkanValidationLog> ownLog_ = std::make_shared<VulkanValidationLog>(true);
};

// Sets an environment variable for the lifetime of the object and restores it afterwards.
class ScopedEnvironment {
public:
    ScopedEnvironment(const char* name, const char* value) : name_(name) {
        if (const char* old = std::getenv(name)) old_ = std::string(old);
        if (value)
            setenv(name, value, 1);
        else
            unsetenv(name);
    }
    ~ScopedEnvironment() {
        if (old_)
            setenv(name_.c_str(), old_->c_str(), 1);
        else
            unsetenv(name_.c_str());
    }
    ScopedEnvironment(const ScopedEnvironment&) = delete;
    ScopedEnvironment& operator=(const ScopedEnvironment&) = delete;

private:
    std::string name_;
    std::optional<std::string> old_;
};

}  // namespace pg::vk::test
