// libFuzzer target: the image readers used for textures and environment maps (PNG, JPEG, HDR,
// EXR; the format is chosen by content, so one target covers all of them).
#include <cstdint>
#include <string>

#include "scenes/io/image_io.h"
#include "scenes/scene_error.h"
#include "tools/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string path = pg::fuzz::writeFuzzInput(data, size, ".img");
    try {
        pg::Image image = pg::readImage(path);
        (void)image;
    } catch (const pg::SceneError&) {
    }
    return 0;
}
