#include "scenes/io/file_bytes.h"

#include <fstream>

namespace pg::io_detail {

std::vector<unsigned char> readFileBytes(const std::string& path, const char* what,
                                         uint64_t maxBytes) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw SceneError(path + ": cannot open " + what + " file");
    const std::streamoff size = in.tellg();
    if (size < 0) throw SceneError(path + ": cannot determine the size of the " + what + " file");
    if (size == 0) throw SceneError(path + ": " + what + " file is empty");
    if (uint64_t(size) > maxBytes)
        throw SceneError(path + ": " + what + " file is " + std::to_string(size) +
                         " bytes, larger than the limit of " + std::to_string(maxBytes));
    std::vector<unsigned char> bytes(static_cast<size_t>(size));
    in.seekg(0);
    if (!in.read(reinterpret_cast<char*>(bytes.data()), size))
        throw SceneError(path + ": read error in " + what + " file");
    return bytes;
}

}  // namespace pg::io_detail
