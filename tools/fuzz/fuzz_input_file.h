// Shared by the libFuzzer targets: the readers under test take paths, so each input is written
// to a private file in /dev/shm (or $TMPDIR) first. One file per process, rewritten per input.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace pg::fuzz {

inline std::string fuzzScratchDirectory() {
    const char* tmp = std::getenv("TMPDIR");
    std::string dir = (tmp && *tmp) ? tmp : "/dev/shm";
    return dir;
}

// Writes `data` to a per-process file with the given extension and returns its path.
inline std::string writeFuzzInput(const uint8_t* data, size_t size, const std::string& extension) {
    std::string path = fuzzScratchDirectory() + "/pg_fuzz_" + std::to_string(getpid()) + extension;
    FILE* file = std::fopen(path.c_str(), "wb");
    if (!file) std::abort();
    if (size > 0 && std::fwrite(data, 1, size, file) != size) std::abort();
    std::fclose(file);
    return path;
}

}  // namespace pg::fuzz
