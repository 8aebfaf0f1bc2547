// Mitsuba's `serialized` mesh format (readSerialized in mesh_io.h). Layout, all little endian:
//   per shape:  uint16 0x041C, uint16 version (3 or 4), then one zlib stream holding
//               uint32 flags, [v4: NUL-terminated UTF-8 name], uint64 vertexCount,
//               uint64 triangleCount, positions, [normals], [uvs], [colours], indices
//               (float or double per the flags; uint32 indices, uint64 above 2^32 vertices);
//   at the end: one offset per shape (uint64 in v4, uint32 in v3), then uint32 shape count.
// Only the dictionary and the requested shape's bytes are read; the inflated size is checked
// against what the compressed bytes can possibly hold before anything is allocated.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include <zlib.h>

#include "scenes/io/file_bytes.h"
#include "scenes/io/mesh_io.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

constexpr uint16_t kSerializedMagic = 0x041C;
constexpr uint32_t kHasVertexNormals = 0x0001;
constexpr uint32_t kHasTexcoords = 0x0002;
constexpr uint32_t kHasColors = 0x0008;
constexpr uint32_t kUseFaceNormals = 0x0010;
constexpr uint32_t kSinglePrecision = 0x1000;
constexpr uint32_t kDoublePrecision = 0x2000;
// DEFLATE cannot expand data by more than about 1032:1; anything claiming more is corrupt.
constexpr uint64_t kMaxInflateRatio = 1032;

class SerializedFile {
public:
    explicit SerializedFile(const std::string& path) : path_(path), in_(path, std::ios::binary) {
        if (!in_) throw SceneError(path + ": cannot open serialized mesh file");
        in_.seekg(0, std::ios::end);
        const std::streamoff size = in_.tellg();
        if (size < 0) throw SceneError(path + ": cannot determine the size of the file");
        size_ = uint64_t(size);
    }
    uint64_t size() const { return size_; }

    std::vector<unsigned char> read(uint64_t offset, uint64_t count, const char* what) {
        if (offset > size_ || count > size_ - offset)
            throw SceneError(path_ + ": serialized file is truncated (" + what + " at byte " +
                             std::to_string(offset) + " extends past the end of the " +
                             std::to_string(size_) + "-byte file)");
        std::vector<unsigned char> bytes(static_cast<size_t>(count));
        in_.seekg(std::streamoff(offset));
        if (!in_.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(count)))
            throw SceneError(path_ + ": read error in serialized file (" + what + ")");
        return bytes;
    }

private:
    std::string path_;
    std::ifstream in_;
    uint64_t size_ = 0;
};

struct ShapeDictionary {
    int fileVersion = 0;
    std::vector<uint64_t> offsets;
    uint64_t dictionaryStart = 0;
};

void checkHeader(const std::string& path, const std::vector<unsigned char>& header,
                 uint64_t offset, int* version) {
    const uint16_t magic = io_detail::decodeScalar<uint16_t>(header.data(), false);
    const uint16_t fileVersion = io_detail::decodeScalar<uint16_t>(header.data() + 2, false);
    if (magic != kSerializedMagic) {
        char hex[16];
        std::snprintf(hex, sizeof hex, "0x%04X", unsigned(magic));
        throw SceneError(path + ": bad serialized mesh magic " + hex + " at byte " +
                         std::to_string(offset) + " (expected 0x041C)");
    }
    if (fileVersion != 3 && fileVersion != 4)
        throw SceneError(path + ": unsupported serialized mesh version " +
                         std::to_string(fileVersion) + " (3 and 4 are supported)");
    *version = fileVersion;
}

ShapeDictionary readDictionary(const std::string& path, SerializedFile& file) {
    if (file.size() < 8) throw SceneError(path + ": serialized file is truncated (" +
                                          std::to_string(file.size()) + " bytes)");
    ShapeDictionary dictionary;
    checkHeader(path, file.read(0, 4, "file header"), 0, &dictionary.fileVersion);
    const uint32_t count =
        io_detail::decodeScalar<uint32_t>(file.read(file.size() - 4, 4, "shape count").data(), false);
    const uint64_t offsetSize = dictionary.fileVersion == 4 ? 8 : 4;
    if (count == 0 || uint64_t(count) * offsetSize + 4 + 4 > file.size())
        throw SceneError(path + ": serialized file has an invalid shape count " +
                         std::to_string(count) + " for its " + std::to_string(file.size()) +
                         " bytes (truncated or corrupt)");
    dictionary.dictionaryStart = file.size() - 4 - uint64_t(count) * offsetSize;
    const std::vector<unsigned char> table =
        file.read(dictionary.dictionaryStart, uint64_t(count) * offsetSize, "shape dictionary");
    for (uint32_t i = 0; i < count; ++i) {
        const uint64_t offset = offsetSize == 8
            ? io_detail::decodeScalar<uint64_t>(table.data() + 8 * size_t(i), false)
            : io_detail::decodeScalar<uint32_t>(table.data() + 4 * size_t(i), false);
        if (offset >= dictionary.dictionaryStart || dictionary.dictionaryStart - offset <= 4)
            throw SceneError(path + ": serialized shape " + std::to_string(i) + " offset " +
                             std::to_string(offset) + " lies outside the data (truncated or corrupt)");
        dictionary.offsets.push_back(offset);
    }
    return dictionary;
}

// Streaming zlib inflation of one shape's bytes with exact-length reads.
class ShapeInflater {
public:
    ShapeInflater(const std::string& path, int shapeIndex, std::vector<unsigned char> compressed)
        : path_(path), shapeIndex_(shapeIndex), compressed_(std::move(compressed)) {
        if (compressed_.size() > size_t(std::numeric_limits<uInt>::max()))
            throw SceneError(where() + ": compressed shape larger than 4 GiB (unsupported)");
        stream_.next_in = compressed_.data();
        stream_.avail_in = uInt(compressed_.size());
        if (inflateInit(&stream_) != Z_OK)
            throw SceneError(path + ": zlib initialisation failed");
    }
    ~ShapeInflater() { inflateEnd(&stream_); }
    ShapeInflater(const ShapeInflater&) = delete;
    ShapeInflater& operator=(const ShapeInflater&) = delete;

    uint64_t compressedSize() const { return compressed_.size(); }

    void read(void* destination, size_t count, const std::string& what) {
        stream_.next_out = static_cast<Bytef*>(destination);
        size_t left = count;
        while (left > 0) {
            const uInt chunk = uInt(std::min<size_t>(left, size_t(1) << 30));
            stream_.avail_out = chunk;
            const int status = inflate(&stream_, Z_NO_FLUSH);
            left -= chunk - stream_.avail_out;
            if (left == 0) break;
            if (status == Z_STREAM_END || (status == Z_BUF_ERROR && stream_.avail_in == 0) ||
                (status == Z_OK && stream_.avail_in == 0 && stream_.avail_out != 0))
                throw SceneError(where() + ": data ends early (in " + what + "; truncated file)");
            if (status != Z_OK && status != Z_BUF_ERROR)
                throw SceneError(where() + ": corrupt compressed data in " + what + " (" +
                                 (stream_.msg ? stream_.msg : "zlib error " + std::to_string(status)) +
                                 ")");
        }
    }

    template <typename T>
    T scalar(const std::string& what) {
        unsigned char raw[sizeof(T)];
        read(raw, sizeof(T), what);
        return io_detail::decodeScalar<T>(raw, false);
    }

    std::string where() const { return path_ + ": shape " + std::to_string(shapeIndex_); }

private:
    std::string path_;
    int shapeIndex_;
    std::vector<unsigned char> compressed_;
    z_stream stream_{};
};

// Reads `count` vectors of N components stored as float or double, converted to float.
template <int N>
std::vector<glm::vec<N, float>> readVectors(ShapeInflater& inflater, uint64_t count,
                                            bool doublePrecision, const std::string& what) {
    std::vector<glm::vec<N, float>> result(static_cast<size_t>(count));
    const size_t components = size_t(N) * size_t(count);
    if (doublePrecision) {
        std::vector<double> values(components);
        inflater.read(values.data(), components * sizeof(double), what);
        for (size_t i = 0; i < components; ++i) result[i / N][int(i % N)] = float(values[i]);
    } else {
        std::vector<float> values(components);
        inflater.read(values.data(), components * sizeof(float), what);
        for (size_t i = 0; i < components; ++i) result[i / N][int(i % N)] = values[i];
    }
    return result;
}

}  // namespace

int countSerializedShapes(const std::string& path) {
    SerializedFile file(path);
    return int(readDictionary(path, file).offsets.size());
}

MeshReadResult readSerialized(const std::string& path, int shapeIndex) {
    SerializedFile file(path);
    const ShapeDictionary dictionary = readDictionary(path, file);
    const size_t shapeCount = dictionary.offsets.size();
    if (shapeIndex < 0 || size_t(shapeIndex) >= shapeCount)
        throw SceneError(path + ": shapeIndex " + std::to_string(shapeIndex) +
                         " out of range (the file holds " + std::to_string(shapeCount) +
                         " shape" + (shapeCount == 1 ? ")" : "s)"));
    const uint64_t offset = dictionary.offsets[size_t(shapeIndex)];
    // The shape's stream ends where the next shape (in file order) or the dictionary begins.
    uint64_t end = dictionary.dictionaryStart;
    for (uint64_t other : dictionary.offsets)
        if (other > offset && other < end) end = other;
    int version = 0;
    checkHeader(path, file.read(offset, 4, "shape header"), offset, &version);
    ShapeInflater inflater(path, shapeIndex, file.read(offset + 4, end - offset - 4, "shape data"));

    const uint32_t flags = inflater.scalar<uint32_t>("flags");
    Mesh mesh;
    if (version == 4) {
        std::string name;
        for (char c = char(inflater.scalar<uint8_t>("shape name")); c != '\0';
             c = char(inflater.scalar<uint8_t>("shape name"))) {
            name.push_back(c);
            if (name.size() > 4096) throw SceneError(inflater.where() + ": shape name too long");
        }
        mesh.name = name;
    }
    const uint64_t vertexCount = inflater.scalar<uint64_t>("vertex count");
    const uint64_t triangleCount = inflater.scalar<uint64_t>("triangle count");
    if ((flags & kSinglePrecision) && (flags & kDoublePrecision))
        throw SceneError(inflater.where() + ": flags claim both single and double precision");
    const bool doublePrecision = (flags & kDoublePrecision) != 0;
    const uint64_t realSize = doublePrecision ? 8 : 4;
    const uint64_t perVertex = 3 + ((flags & kHasVertexNormals) ? 3 : 0) +
                               ((flags & kHasTexcoords) ? 2 : 0) + ((flags & kHasColors) ? 3 : 0);
    const bool wideIndices = vertexCount > 0xFFFFFFFFull;
    const uint64_t maxCount = uint64_t(1) << 40;  // keeps the products below from overflowing
    if (vertexCount > maxCount || triangleCount > maxCount ||
        vertexCount * perVertex * realSize + triangleCount * 3 * (wideIndices ? 8 : 4) >
            inflater.compressedSize() * kMaxInflateRatio)
        throw SceneError(inflater.where() + ": header claims " + std::to_string(vertexCount) +
                         " vertices and " + std::to_string(triangleCount) + " triangles, more "
                         "than its " + std::to_string(inflater.compressedSize()) +
                         " compressed bytes can hold (corrupt file)");
    if (wideIndices)
        throw SceneError(inflater.where() + ": " + std::to_string(vertexCount) +
                         " vertices exceed the renderer's 32-bit indices");

    mesh.positions = readVectors<3>(inflater, vertexCount, doublePrecision, "vertex positions");
    if (flags & kHasVertexNormals)
        mesh.normals = readVectors<3>(inflater, vertexCount, doublePrecision, "vertex normals");
    if (flags & kHasTexcoords)
        mesh.uvs = readVectors<2>(inflater, vertexCount, doublePrecision, "texture coordinates");
    if (flags & kHasColors) readVectors<3>(inflater, vertexCount, doublePrecision, "vertex colors");
    std::vector<uint32_t> indices(static_cast<size_t>(3 * triangleCount));
    inflater.read(indices.data(), indices.size() * sizeof(uint32_t), "triangle indices");
    mesh.triangles.resize(static_cast<size_t>(triangleCount));
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        mesh.triangles[t] = glm::uvec3(indices[3 * t], indices[3 * t + 1], indices[3 * t + 2]);
        for (int k = 0; k < 3; ++k)
            if (mesh.triangles[t][k] >= vertexCount)
                throw SceneError(inflater.where() + ": triangle " + std::to_string(t) + " index " +
                                 std::to_string(mesh.triangles[t][k]) + " out of range (" +
                                 std::to_string(vertexCount) + " vertices)");
    }
    // Mitsuba's "face normals" flag: render with geometric normals.
    if (flags & kUseFaceNormals) mesh.normals.clear();
    validateMeshData(inflater.where(), mesh);  // names the shape in messages
    if (mesh.name.empty())
        mesh.name = std::filesystem::path(path).filename().string() + "#" + std::to_string(shapeIndex);
    return finishReadMesh(path, std::move(mesh));
}

}  // namespace pg
