// libFuzzer target: the query file reader (.pgq, ../shared/formats/guiding-samples.md).
#include <cstdint>
#include <string>

#include "guiding/sample_files.h"
#include "tools/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string path = pg::fuzz::writeFuzzInput(data, size, ".pgq");
    try {
        guiding::QueryFile file = guiding::readQueryFile(path);
        (void)file;
    } catch (const guiding::SampleFileError&) {
    }
    return 0;
}
