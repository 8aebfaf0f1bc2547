// libFuzzer target: the PLY mesh reader.
#include <cstdint>
#include <string>

#include "scenes/io/mesh_io.h"
#include "scenes/scene_error.h"
#include "tools/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string path = pg::fuzz::writeFuzzInput(data, size, ".ply");
    try {
        pg::MeshReadResult result = pg::readPly(path);
        (void)result;
    } catch (const pg::SceneError&) {
    }
    return 0;
}
