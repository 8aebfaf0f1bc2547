// Runs the render tool's code path (parse -> runRenderCommand) on an argument list and keeps
// what it printed: shared by the tests that drive `render` end to end (tests/frontend/,
// tests/vulkan/).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "host/render_cli.h"
#include "host/render_command.h"

namespace pg::test {

struct CommandOutcome {
    int status = -1;
    std::string out;       // the summary line(s)
    std::string messages;  // warnings and errors
};

// `setup` may add hooks (a cancel flag, a progress observer) to the io before the run.
inline CommandOutcome runRenderArguments(const std::vector<std::string>& arguments,
                                         const std::function<void(RenderCommandIo&)>& setup = {}) {
    std::ostringstream out, messages;
    RenderCommandIo io;
    io.out = &out;
    io.messages = &messages;
    if (setup) setup(io);
    CommandOutcome outcome;
    outcome.status = runRenderCommand(parseRenderCommandLine(arguments), io);
    outcome.out = out.str();
    outcome.messages = messages.str();
    return outcome;
}

// A fixture with a fresh output folder per test: PG_BINARY_DIR/<area>/<test name>, emptied
// before the test and removed after it.
class OutputFolderTest : public ::testing::Test {
protected:
    explicit OutputFolderTest(const char* area) : area_(area) {}
    void SetUp() override {
        folder_ = std::filesystem::path(PG_BINARY_DIR) / area_ /
                  ::testing::UnitTest::GetInstance()->current_test_info()->name();
        std::filesystem::remove_all(folder_);
        std::filesystem::create_directories(folder_);
    }
    void TearDown() override { std::filesystem::remove_all(folder_); }

    std::string file(const std::string& name) const { return (folder_ / name).string(); }

    std::filesystem::path folder_;

private:
    const char* area_;
};

}  // namespace pg::test
