// libFuzzer target: the training-sample file reader (.pgs, ../shared/formats/guiding-samples.md).
#include <cstdint>
#include <string>

#include "guiding/sample_files.h"
#include "tools/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string path = pg::fuzz::writeFuzzInput(data, size, ".pgs");
    try {
        guiding::TrainingSampleFile file = guiding::readTrainingSampleFile(path);
        (void)file;
    } catch (const guiding::SampleFileError&) {
    }
    return 0;
}
