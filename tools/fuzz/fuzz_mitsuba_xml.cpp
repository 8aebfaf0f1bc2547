// libFuzzer target: the Mitsuba XML loader (parameters, defaults, includes, refs, transforms,
// every plugin builder). The input is the scene text; it is written next to a scratch directory
// so that <include> and mesh filenames resolve to (missing or fuzzed) files there.
#include <cstdint>
#include <exception>
#include <string>

#include "scenes/mitsuba/mitsuba_loader.h"
#include "scenes/scene_error.h"
#include "tools/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string path = pg::fuzz::writeFuzzInput(data, size, ".xml");
    try {
        pg::Scene scene = pg::loadMitsubaScene(path);
        pg::validateScene(scene);
    } catch (const pg::SceneError&) {
        // Rejected with a message: the expected outcome for bad input.
    }
    return 0;
}
