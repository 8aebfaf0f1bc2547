// libFuzzer target: Mitsuba's zlib `serialized` mesh reader. The first input byte picks the
// shape index (0-7) so that the offset dictionary is exercised as well as the first stream.
#include <cstdint>
#include <string>

#include "scenes/io/mesh_io.h"
#include "scenes/scene_error.h"
#include "tools/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    int shapeIndex = data[0] & 7;
    std::string path = pg::fuzz::writeFuzzInput(data + 1, size - 1, ".serialized");
    try {
        pg::MeshReadResult result = pg::readSerialized(path, shapeIndex);
        (void)result;
    } catch (const pg::SceneError&) {
    }
    return 0;
}
