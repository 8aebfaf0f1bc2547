// Command line of the `render` tool:
//   render [SCENE.xml] [--spp N] [--time S | --total-time S] [--out F.exr] [--png F.png] [--seed S]
//          [--threads N] [--max-depth D] [--res WxH] [--rr on|off]
//          [--layers variance,albedo,normal] [--stats F.json] [-D name=value ...]
//          [--backend auto|vulkan|cpu] [--device D] [--simd scalar|sse4|avx2]
//          [--guiding on|off] [--guide-* ...] [--save-field F.pgf] [--load-field F.pgf]
//          [--sample-range A:B] [--help]
// Parsing is pure (no I/O): it turns the argument list into a RenderCommandLine or throws
// CommandLineError with a message that names the offending argument and value.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "host/render_options.h"

namespace pg {

// A malformed command line (unknown option, missing or out-of-range value, ...). The message
// is complete ("--spp expects a positive integer, got 'abc'"); callers print it with the
// program name and exit with status 2.
class CommandLineError : public std::invalid_argument {
public:
    explicit CommandLineError(const std::string& message) : std::invalid_argument(message) {}
};

// Everything the user asked for. Sentinel values mean "not given: use the scene's setting".
struct RenderCommandLine {
    std::string scenePath;               // empty: the built-in Cornell box
    int samplesPerPixel = -1;            // --spp; -1: scene's (or unbounded with --time)
    double timeLimitSeconds = 0.0;       // --time; 0: none
    double totalTimeSeconds = 0.0;       // --total-time; 0: none
    std::string exrPath = "render.exr";  // --out
    std::string pngPath;                 // --png; empty: no preview
    int64_t seed = -1;                   // --seed; -1: scene's
    int threads = 0;                     // --threads; 0: all hardware threads
    int maxDepth = -2;                   // --max-depth; -2: scene's, -1: unbounded
    int filmWidth = 0, filmHeight = 0;   // --res; 0: scene's film size
    int russianRoulette = -1;            // --rr; -1: scene's, 0 off, 1 on
    bool varianceLayer = false, albedoLayer = false, normalLayer = false;  // --layers
    bool secondMomentLayer = false;  // --layers m2 (also a scene's Mitsuba `moment` integrator)
    std::string statsPath;                          // --stats; empty: no JSON file
    std::map<std::string, std::string> parameters;  // -D name=value (Mitsuba <default> overrides)
    bool showHelp = false;                          // --help / -h: print usage, do nothing else
    RenderBackendKind backend = RenderBackendKind::Auto;  // --backend
    std::string device;                             // --device; empty: auto
    std::optional<guiding::SimdLevel> simd;         // --simd; unset: the widest the CPU has
    GuidingOptions guiding;                         // --guiding, --guide-* (see renderUsage);
                                                    // with a training time budget (--guide-
                                                    // train-time, or --total-time with guiding
                                                    // and no --load-field) and no --guide-
                                                    // train-spp, trainingSamplesPerPixel is
                                                    // kUnboundedTrainingPasses
    std::string guidingOptionGiven;                 // last --guide-* seen (for the error if
                                                    // guiding stays off)
    bool trainingSppGiven = false;                  // --guide-train-spp was given
    bool trainingShareGiven = false;                // --guide-train-share was given
    std::string saveFieldPath;                      // --save-field: write the trained field
    std::string loadFieldPath;                      // --load-field: render with this field
    std::string saveTrainingSamplesPath;            // --save-training-samples: the .pgs file
    int sampleRangeBegin = 0, sampleRangeEnd = -1;  // --sample-range A:B; end -1: not given
};

// Parses `arguments` (argv[1..], without the program name). Options may be written
// `--spp 64` or `--spp=64`, `-D name=value` or `-Dname=value`. A later occurrence of the same
// option overrides an earlier one; -D parameters accumulate. Throws CommandLineError.
RenderCommandLine parseRenderCommandLine(const std::vector<std::string>& arguments);

// The --help text. `programName` is shown in the usage line.
std::string renderUsage(const std::string& programName);

// The renderer options this command line asks for (everything but file names and the scene).
// `cancel` is passed through as RenderOptions::cancel (may be null).
RenderOptions makeRenderOptions(const RenderCommandLine& commandLine,
                                const std::atomic<bool>* cancel);

}  // namespace pg
