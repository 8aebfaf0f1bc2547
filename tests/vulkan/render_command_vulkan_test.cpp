// The render tool's own code path (parse -> runRenderCommand) on the Vulkan path: the default
// backend is the Vulkan path where a device exists and the summary names it; a bad --device is
// an error that lists the devices; guiding through the command line trains on the device; the
// JSON stats name the backend. (The other front-end tests run on the CPU path.)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "frontend/render_command_runner.h"
#include "host/render_cli.h"
#include "host/render_command.h"
#include "vulkan_test_support.h"

namespace pg::vk {
namespace {

namespace fs = std::filesystem;

class RenderCommandVulkanTest : public test::VulkanTest {
protected:
    void SetUp() override {
        test::VulkanTest::SetUp();
        folder_ = fs::path(PG_BINARY_DIR) / "vulkan_test_output" /
                  ::testing::UnitTest::GetInstance()->current_test_info()->name();
        fs::remove_all(folder_);
        fs::create_directories(folder_);
    }
    void TearDown() override {
        fs::remove_all(folder_);
        test::VulkanTest::TearDown();
    }
    std::string file(const std::string& name) const { return (folder_ / name).string(); }

    using Outcome = pg::test::CommandOutcome;
    Outcome run(const std::vector<std::string>& arguments) {
        return pg::test::runRenderArguments(arguments);
    }
    fs::path folder_;
};

TEST_F(RenderCommandVulkanTest, TheDefaultBackendIsTheVulkanPathAndTheSummaryNamesTheDevice) {
    const Outcome outcome = run({"--res", "12x8", "--spp", "2", "--max-depth", "3", "--out",
                                 file("default.exr"), "--stats", file("stats.json")});
    ASSERT_EQ(outcome.status, kExitSuccess) << outcome.messages;
    EXPECT_NE(outcome.out.find(" on vulkan (" + context().deviceName() + ")"), std::string::npos)
        << outcome.out;
    EXPECT_TRUE(fs::exists(file("default.exr")));
    std::ifstream stats(file("stats.json"));
    std::stringstream text;
    text << stats.rdbuf();
    EXPECT_NE(text.str().find("\"backend\": \"vulkan\""), std::string::npos) << text.str();
}

TEST_F(RenderCommandVulkanTest, ABadDeviceIsAnErrorListingTheDevices) {
    const Outcome outcome = run({"--res", "8x8", "--spp", "1", "--backend", "vulkan", "--device",
                                 "no-such-gpu", "--out", file("never.exr")});
    EXPECT_EQ(outcome.status, kExitFailure);
    EXPECT_NE(outcome.messages.find("no-such-gpu"), std::string::npos) << outcome.messages;
    EXPECT_NE(outcome.messages.find(context().deviceName()), std::string::npos) << outcome.messages;
    EXPECT_FALSE(fs::exists(file("never.exr")));
}

TEST_F(RenderCommandVulkanTest, GuidedRenderTrainsOnTheDevice) {
    const Outcome outcome =
        run({"--res", "16x12", "--spp", "2", "--max-depth", "4", "--backend", "vulkan", "--out",
             file("guided.exr"), "--guiding", "on", "--guide-train-spp", "8",
             "--guide-tree-threshold", "200", "--guide-overlap", "on"});
    ASSERT_EQ(outcome.status, kExitSuccess) << outcome.messages;
    EXPECT_NE(outcome.out.find(" on vulkan ("), std::string::npos) << outcome.out;
    EXPECT_NE(outcome.out.find("guiding: 8 training spp in 2 iterations"), std::string::npos)
        << outcome.out;
}

// --guide-train-time on the device (issue #9): training stops with the iteration during which
// its budget ran out, whole iterations only, with the device's overlapped schedule (no frame
// is begun once the budget has run out; the CPU path's tests cover the schedule in turn). Only
// bounds no machine can break.
TEST_F(RenderCommandVulkanTest, TrainingTimeBudgetWorksOnTheDevice) {
    for (const char* overlap : {"on"}) {
        const std::string stats = file(std::string("stats_") + overlap + ".json");
        const Outcome outcome =
            run({"--res", "16x12", "--spp", "1", "--max-depth", "4", "--backend", "vulkan",
                 "--out", file("timed.exr"), "--guiding", "on", "--guide-train-time", "0.3",
                 "--guide-iteration-spp", "2", "--guide-tree-threshold", "200",
                 "--guide-overlap", overlap, "--stats", stats});
        ASSERT_EQ(outcome.status, kExitSuccess) << outcome.messages;
        EXPECT_NE(outcome.out.find(" on vulkan ("), std::string::npos) << outcome.out;
        EXPECT_NE(outcome.out.find(" s of a 0.30 s budget"), std::string::npos) << outcome.out;
        std::ifstream stream(stats);
        std::stringstream text;
        text << stream.rdbuf();
        const std::string json = text.str();
        auto value = [&](const std::string& key) {
            const size_t at = json.find("\"" + key + "\": ");
            EXPECT_NE(at, std::string::npos) << key;
            return at == std::string::npos ? std::string()
                                           : json.substr(at + key.size() + 4,
                                                         json.find_first_of(",\n", at) -
                                                             (at + key.size() + 4));
        };
        const int iterations = std::stoi(value("guiding_training_iterations"));
        EXPECT_GE(iterations, 1) << overlap;
        EXPECT_EQ(std::stoi(value("guiding_training_spp")), 2 * iterations) << overlap;
        EXPECT_GE(std::stod(value("guiding_training_seconds")), 0.3) << overlap;
        EXPECT_EQ(value("guiding_training_end"), "\"time\"") << overlap;
        EXPECT_EQ(value("spp"), "1") << overlap;
    }
}

// Without a Vulkan driver, auto renders on the CPU path with a one-line notice, and vulkan
// fails with a message saying what is missing.
TEST(RenderCommandWithoutVulkan, AutoFallsBackToTheCpuPathAndVulkanFailsClearly) {
    test::ScopedEnvironment icd("VK_ICD_FILENAMES", "/nonexistent/pg_no_driver.json");
    test::ScopedEnvironment drivers("VK_DRIVER_FILES", "/nonexistent/pg_no_driver.json");
    const fs::path folder = fs::path(PG_BINARY_DIR) / "vulkan_test_output" / "no_driver";
    fs::remove_all(folder);
    fs::create_directories(folder);
    auto run = [&](const std::vector<std::string>& arguments, std::string* out,
                   std::string* messages) {
        std::ostringstream outStream, messageStream;
        RenderCommandIo io;
        io.out = &outStream;
        io.messages = &messageStream;
        const int status = runRenderCommand(parseRenderCommandLine(arguments), io);
        *out = outStream.str();
        *messages = messageStream.str();
        return status;
    };
    std::string out, messages;
    EXPECT_EQ(run({"--res", "8x6", "--spp", "1", "--out", (folder / "auto.exr").string()}, &out,
                  &messages),
              kExitSuccess)
        << messages;
    EXPECT_NE(out.find(" on cpu ("), std::string::npos) << out;
    EXPECT_NE(messages.find("render: notice: no Vulkan device"), std::string::npos) << messages;
    EXPECT_NE(messages.find("rendering on the CPU path"), std::string::npos) << messages;
    EXPECT_EQ(run({"--res", "8x6", "--spp", "1", "--backend", "vulkan", "--out",
                   (folder / "vulkan.exr").string()},
                  &out, &messages),
              kExitFailure);
    EXPECT_NE(messages.find("render: error: --backend vulkan: "), std::string::npos) << messages;
    EXPECT_NE(messages.find("mesa-vulkan-drivers"), std::string::npos) << messages;
    fs::remove_all(folder);
}

}  // namespace
}  // namespace pg::vk
