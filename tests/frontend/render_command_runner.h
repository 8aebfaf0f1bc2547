// Runs the render tool's code path (parse -> runRenderCommand) on an argument list and keeps
// what it printed: shared by the tests that drive `render` end to end (tests/frontend/,
// tests/vulkan/).
#pragma once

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

}  // namespace pg::test
