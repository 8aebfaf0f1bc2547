// Wavefront OBJ reader (readObj in mesh_io.h). A small own parser rather than tinyobjloader:
// tinyobjloader 2.0.0rc10 (Debian 12) silently turns unparsable numbers, "nan" included, into
// 0 and reports out-of-range face indices only as a warning carrying the file's last line
// number, while this reader must name the line of every bad value. Positions, uvs and normals
// have separate index spaces in OBJ; corners are unified into one vertex per distinct
// (position, uv, normal) triple.
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string_view>
#include <unordered_map>

#include "scenes/io/file_bytes.h"
#include "scenes/io/mesh_io.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

constexpr uint64_t kMaxObjFileBytes = uint64_t(4) << 30;  // 4 GiB
constexpr int64_t kNoIndex = -1;

struct ObjCorner {
    int64_t position = kNoIndex;  // 0-based, resolved
    int64_t uv = kNoIndex;
    int64_t normal = kNoIndex;
    bool operator==(const ObjCorner& other) const {
        return position == other.position && uv == other.uv && normal == other.normal;
    }
};

struct ObjCornerHash {
    size_t operator()(const ObjCorner& c) const {
        uint64_t h = uint64_t(c.position) * 0x9E3779B97F4A7C15ull;
        h ^= uint64_t(c.uv) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
        h ^= uint64_t(c.normal) + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
        return size_t(h);
    }
};

struct ObjPolygon {
    size_t firstCorner = 0;
    size_t cornerCount = 0;
    int line = 0;
};

struct ObjData {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec2> uvs;
    std::vector<glm::vec3> normals;
    std::vector<ObjCorner> corners;
    std::vector<ObjPolygon> polygons;
};

// "1 vertex", "4 vertices", "2 normals", "3 texture coordinates".
std::string countText(size_t count, const std::string& what) {
    std::string text = std::to_string(count) + " ";
    if (count == 1) return text + what;
    return text + (what == "vertex" ? std::string("vertices") : what + "s");
}

class ObjLineParser {
public:
    ObjLineParser(const std::string& path, int line, const char* begin, const char* end)
        : path_(path), line_(line), cursor_(begin), end_(end) {}

    std::string where() const { return path_ + ":" + std::to_string(line_); }

    // Next whitespace-separated word, or empty at the end of the line.
    std::string_view word() {
        while (cursor_ < end_ && (*cursor_ == ' ' || *cursor_ == '\t' || *cursor_ == '\r')) ++cursor_;
        const char* start = cursor_;
        while (cursor_ < end_ && *cursor_ != ' ' && *cursor_ != '\t' && *cursor_ != '\r') ++cursor_;
        return std::string_view(start, size_t(cursor_ - start));
    }

    float number(std::string_view token, const char* what) const {
        const char* first = token.data();
        const char* last = first + token.size();
        if (token.empty()) throw SceneError(where() + ": missing " + what);
        if (first < last && *first == '+') ++first;
        double value = 0.0;
        auto [ptr, ec] = std::from_chars(first, last, value);
        if (ec != std::errc() || ptr != last)
            throw SceneError(where() + ": invalid " + what + " '" + std::string(token) + "'");
        return float(value);
    }

    // A required number (missing is an error).
    float requiredNumber(const char* what) { return number(word(), what); }

    // Resolves an OBJ index (1-based, negative = relative to `count` defined so far).
    int64_t index(std::string_view token, size_t count, const char* what) const {
        int64_t value = 0;
        auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
        if (token.empty() || ec != std::errc() || ptr != token.data() + token.size())
            throw SceneError(where() + ": invalid " + what + " index '" + std::string(token) + "'");
        if (value == 0) throw SceneError(where() + ": " + what + " index 0 (OBJ indices start at 1)");
        if (value > 0) return value - 1;  // forward references are checked at the end
        const int64_t resolved = int64_t(count) + value;
        if (resolved < 0)
            throw SceneError(where() + ": face " + what + " index " + std::to_string(value) +
                             " out of range (" + countText(count, what) + " defined so far)");
        return resolved;
    }

private:
    const std::string& path_;
    int line_;
    const char* cursor_;
    const char* end_;
};

void requireFiniteValues(const ObjLineParser& parser, const float* values, int count,
                         const char* what, size_t index) {
    for (int i = 0; i < count; ++i)
        if (!std::isfinite(values[i]))
            throw SceneError(parser.where() + ": " + what + " " + std::to_string(index) + " has " +
                             (std::isnan(values[i]) ? "a NaN" : "an infinite") + " component");
}

void parseFace(ObjLineParser& parser, ObjData& data, int line) {
    ObjPolygon polygon;
    polygon.firstCorner = data.corners.size();
    polygon.line = line;
    for (std::string_view token = parser.word(); !token.empty(); token = parser.word()) {
        ObjCorner corner;
        const size_t slash1 = token.find('/');
        const std::string_view positionPart = token.substr(0, slash1);
        corner.position = parser.index(positionPart, data.positions.size(), "vertex");
        if (slash1 != std::string_view::npos) {
            const std::string_view rest = token.substr(slash1 + 1);
            const size_t slash2 = rest.find('/');
            const std::string_view uvPart = rest.substr(0, slash2);
            if (!uvPart.empty()) corner.uv = parser.index(uvPart, data.uvs.size(), "texture coordinate");
            if (slash2 != std::string_view::npos) {
                const std::string_view normalPart = rest.substr(slash2 + 1);
                if (!normalPart.empty())
                    corner.normal = parser.index(normalPart, data.normals.size(), "normal");
            }
        }
        data.corners.push_back(corner);
    }
    polygon.cornerCount = data.corners.size() - polygon.firstCorner;
    data.polygons.push_back(polygon);
}

ObjData parseObj(const std::string& path, const std::vector<unsigned char>& bytes) {
    ObjData data;
    const char* text = reinterpret_cast<const char*>(bytes.data());
    const char* end = text + bytes.size();
    int line = 0;
    for (const char* lineStart = text; lineStart < end;) {
        const char* lineEnd = lineStart;
        while (lineEnd < end && *lineEnd != '\n') ++lineEnd;
        ++line;
        ObjLineParser parser(path, line, lineStart, lineEnd);
        const std::string_view keyword = parser.word();
        if (keyword == "v") {
            float p[3];
            for (float& value : p) value = parser.requiredNumber("vertex coordinate");
            requireFiniteValues(parser, p, 3, "vertex", data.positions.size() + 1);
            data.positions.emplace_back(p[0], p[1], p[2]);
        } else if (keyword == "vt") {
            float uv[2] = {parser.requiredNumber("texture coordinate"), 0.0f};
            const std::string_view second = parser.word();
            if (!second.empty()) uv[1] = parser.number(second, "texture coordinate");
            requireFiniteValues(parser, uv, 2, "texture coordinate", data.uvs.size() + 1);
            data.uvs.emplace_back(uv[0], uv[1]);
        } else if (keyword == "vn") {
            float n[3];
            for (float& value : n) value = parser.requiredNumber("normal component");
            requireFiniteValues(parser, n, 3, "normal", data.normals.size() + 1);
            data.normals.emplace_back(n[0], n[1], n[2]);
        } else if (keyword == "f") {
            parseFace(parser, data, line);
        }
        // Everything else (comments, o, g, s, usemtl, mtllib, l, p, vp, ...) does not
        // change the geometry of a single-material triangle mesh and is skipped.
        lineStart = lineEnd + 1;
    }
    return data;
}

// Checks positive (possibly forward) references against the final counts.
void checkIndices(const std::string& path, const ObjData& data) {
    for (const ObjPolygon& polygon : data.polygons) {
        for (size_t k = 0; k < polygon.cornerCount; ++k) {
            const ObjCorner& corner = data.corners[polygon.firstCorner + k];
            auto check = [&](int64_t index, size_t count, const char* what) {
                if (index != kNoIndex && uint64_t(index) >= count)
                    throw SceneError(path + ":" + std::to_string(polygon.line) + ": face " + what +
                                     " index " + std::to_string(index + 1) + " out of range (" +
                                     countText(count, what) + ")");
            };
            check(corner.position, data.positions.size(), "vertex");
            check(corner.uv, data.uvs.size(), "texture coordinate");
            check(corner.normal, data.normals.size(), "normal");
        }
    }
}

}  // namespace

MeshReadResult readObj(const std::string& path) {
    const std::vector<unsigned char> bytes = io_detail::readFileBytes(path, "OBJ", kMaxObjFileBytes);
    const ObjData data = parseObj(path, bytes);
    checkIndices(path, data);
    if (data.polygons.empty()) throw SceneError(path + ": OBJ file has no faces");

    // A uv (normal) channel is kept only if every corner has one.
    bool allUvs = true, allNormals = true;
    for (const ObjCorner& corner : data.corners) {
        allUvs = allUvs && corner.uv != kNoIndex;
        allNormals = allNormals && corner.normal != kNoIndex;
    }

    Mesh mesh;
    mesh.name = std::filesystem::path(path).filename().string();
    std::unordered_map<ObjCorner, uint32_t, ObjCornerHash> vertexOf;
    std::vector<uint32_t> polygonVertices;
    size_t degeneratePolygons = 0;
    for (const ObjPolygon& polygon : data.polygons) {
        if (polygon.cornerCount < 3) {
            ++degeneratePolygons;
            continue;
        }
        polygonVertices.clear();
        for (size_t k = 0; k < polygon.cornerCount; ++k) {
            ObjCorner corner = data.corners[polygon.firstCorner + k];
            if (!allUvs) corner.uv = kNoIndex;
            if (!allNormals) corner.normal = kNoIndex;
            auto [it, inserted] = vertexOf.try_emplace(corner, uint32_t(mesh.positions.size()));
            if (inserted) {
                if (mesh.positions.size() >= size_t(std::numeric_limits<uint32_t>::max()))
                    throw SceneError(path + ": OBJ file has too many vertices");
                mesh.positions.push_back(data.positions[size_t(corner.position)]);
                if (allUvs) mesh.uvs.push_back(data.uvs[size_t(corner.uv)]);
                if (allNormals) mesh.normals.push_back(data.normals[size_t(corner.normal)]);
            }
            polygonVertices.push_back(it->second);
        }
        for (size_t k = 1; k + 1 < polygonVertices.size(); ++k)
            mesh.triangles.emplace_back(polygonVertices[0], polygonVertices[k], polygonVertices[k + 1]);
    }
    return finishReadMesh(path, std::move(mesh), degeneratePolygons);
}

}  // namespace pg
