// What the `render` tool does once its command line is parsed: load the scene (built-in Cornell
// box or a Mitsuba file with -D overrides), apply --res, validate, render with a progress bar,
// write the EXR (+ layers), the PNG preview and the JSON stats, and print the one-line summary.
// tools/render.cpp is a thin main() around this, so tests drive the very same code path.
#pragma once

#include <atomic>
#include <cstdio>
#include <functional>
#include <ostream>

#include "host/render_scene.h"
#include "host/render_cli.h"

namespace pg {

// Exit statuses of the render tool.
constexpr int kExitSuccess = 0;
constexpr int kExitFailure = 1;        // bad scene, unwritable output, render error
constexpr int kExitUsage = 2;          // bad command line
constexpr int kExitInterrupted = 130;  // SIGINT: the completed passes were written

struct RenderCommandIo {
    std::ostream* out = nullptr;          // summary line (stdout in the tool); null: silent
    std::ostream* messages = nullptr;     // warnings and errors (stderr in the tool); null: silent
    std::FILE* progressStream = nullptr;  // progress bar (stderr in the tool); null: none
    bool progressInteractive = false;     // redraw in place (progressStream is a terminal)
    const std::atomic<bool>* cancel = nullptr;  // stop after the current pass when set
    // Extra observer called after every pass (tests use it to cancel at a known pass).
    std::function<void(const RenderProgress&)> onProgress;
};

// Runs the render described by `commandLine` (which must not ask for --help). Returns
// kExitSuccess; kExitInterrupted when `io.cancel` stopped the render early (the completed
// passes were still written, or nothing was when not even one pass had completed); or
// kExitFailure after printing "render: error: <reason>" to io.messages. Never throws.
int runRenderCommand(const RenderCommandLine& commandLine, const RenderCommandIo& io);

// Checks before rendering that `path` can be created: its folder exists and is a folder, and
// the name ends in `extension` (".exr", ".png", ".json"). Throws std::runtime_error naming the
// option, the path and the problem.
void checkOutputPath(const std::string& option, const std::string& path,
                     const std::string& extension);

}  // namespace pg
