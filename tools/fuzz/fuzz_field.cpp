// libFuzzer target: the saved-field reader (guiding/field_io.h), straight from bytes.
#include <cstdint>
#include <span>
#include <stdexcept>

#include "guiding/field_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        guiding::Field field = guiding::deserializeField(std::span<const uint8_t>(data, size), "fuzz");
        (void)field;
    } catch (const guiding::FieldFileError&) {
    }
    return 0;
}
