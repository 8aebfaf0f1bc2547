// Stanford PLY reader (readPly in mesh_io.h): ascii, binary_little_endian and
// binary_big_endian. The header is parsed into elements and typed properties; the body is read
// element by element through one value source (ascii tokens or bounds-checked binary), so
// unknown elements and properties, lists included, are skipped by exactly their size. The
// scalar properties of the vertex and face elements other than geometry become mesh
// attributes by Mitsuba 3's naming rules (planAttributes).
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>

#include "scenes/io/file_bytes.h"
#include "scenes/io/image_io.h"
#include "scenes/io/mesh_io.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

constexpr uint64_t kMaxPlyFileBytes = uint64_t(4) << 30;  // 4 GiB
constexpr size_t kMaxPlyHeaderBytes = 1 << 20;

enum class PlyScalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };
enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

size_t scalarSize(PlyScalar type) {
    switch (type) {
        case PlyScalar::Int8: case PlyScalar::UInt8: return 1;
        case PlyScalar::Int16: case PlyScalar::UInt16: return 2;
        case PlyScalar::Int32: case PlyScalar::UInt32: case PlyScalar::Float32: return 4;
        case PlyScalar::Float64: return 8;
    }
    return 8;
}

bool isIntegerType(PlyScalar type) {
    return type != PlyScalar::Float32 && type != PlyScalar::Float64;
}

std::optional<PlyScalar> parseScalarType(const std::string& name) {
    if (name == "char" || name == "int8") return PlyScalar::Int8;
    if (name == "uchar" || name == "uint8") return PlyScalar::UInt8;
    if (name == "short" || name == "int16") return PlyScalar::Int16;
    if (name == "ushort" || name == "uint16") return PlyScalar::UInt16;
    if (name == "int" || name == "int32") return PlyScalar::Int32;
    if (name == "uint" || name == "uint32") return PlyScalar::UInt32;
    if (name == "float" || name == "float32") return PlyScalar::Float32;
    if (name == "double" || name == "float64") return PlyScalar::Float64;
    return std::nullopt;
}

struct PlyProperty {
    std::string name;
    bool isList = false;
    PlyScalar countType = PlyScalar::UInt8;  // lists only
    PlyScalar valueType = PlyScalar::Float32;
    int headerLine = 0;
};

struct PlyElement {
    std::string name;
    uint64_t count = 0;
    std::vector<PlyProperty> properties;
    int headerLine = 0;
};

struct PlyHeader {
    PlyFormat format = PlyFormat::Ascii;
    std::vector<PlyElement> elements;
    size_t bodyOffset = 0;
};

std::vector<std::string> splitWords(const std::string& line) {
    std::vector<std::string> words;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
        if (i > start) words.push_back(line.substr(start, i - start));
    }
    return words;
}

PlyHeader parseHeader(const std::string& path, const std::vector<unsigned char>& bytes) {
    PlyHeader header;
    size_t position = 0;
    int lineNumber = 0;
    bool sawFormat = false;
    auto fail = [&](const std::string& message) {
        throw SceneError(path + ":" + std::to_string(lineNumber) + ": " + message);
    };
    while (true) {
        if (position >= bytes.size() || position > kMaxPlyHeaderBytes)
            throw SceneError(path + ": PLY header has no end_header line");
        size_t end = position;
        while (end < bytes.size() && bytes[end] != '\n') ++end;
        const std::string line(bytes.begin() + position, bytes.begin() + end);
        position = std::min(end + 1, bytes.size());  // a last line without '\n' ends the file
        ++lineNumber;
        const std::vector<std::string> words = splitWords(line);
        if (lineNumber == 1) {
            if (words.size() != 1 || words[0] != "ply")
                throw SceneError(path + ": not a PLY file (first line is not 'ply')");
            continue;
        }
        if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
        if (words[0] == "format") {
            if (words.size() < 2) fail("format line without a format");
            if (words[1] == "ascii") header.format = PlyFormat::Ascii;
            else if (words[1] == "binary_little_endian") header.format = PlyFormat::BinaryLittleEndian;
            else if (words[1] == "binary_big_endian") header.format = PlyFormat::BinaryBigEndian;
            else fail("unknown PLY format '" + words[1] + "'");
            sawFormat = true;
        } else if (words[0] == "element") {
            if (words.size() != 3) fail("malformed element line '" + line + "'");
            PlyElement element;
            element.name = words[1];
            element.headerLine = lineNumber;
            const char* first = words[2].data();
            const char* last = first + words[2].size();
            auto [ptr, ec] = std::from_chars(first, last, element.count);
            if (ec != std::errc() || ptr != last)
                fail("element '" + element.name + "' has invalid count '" + words[2] + "'");
            header.elements.push_back(element);
        } else if (words[0] == "property") {
            if (header.elements.empty()) fail("property before any element");
            PlyProperty property;
            property.headerLine = lineNumber;
            if (words.size() == 5 && words[1] == "list") {
                auto countType = parseScalarType(words[2]);
                auto valueType = parseScalarType(words[3]);
                if (!countType || !valueType) fail("unknown type in '" + line + "'");
                if (!isIntegerType(*countType)) fail("list count type must be an integer type");
                property.isList = true;
                property.countType = *countType;
                property.valueType = *valueType;
                property.name = words[4];
            } else if (words.size() == 3) {
                auto valueType = parseScalarType(words[1]);
                if (!valueType) fail("unknown property type '" + words[1] + "'");
                property.valueType = *valueType;
                property.name = words[2];
            } else {
                fail("malformed property line '" + line + "'");
            }
            header.elements.back().properties.push_back(property);
        } else if (words[0] == "end_header") {
            break;
        } else {
            fail("unknown PLY header keyword '" + words[0] + "'");
        }
    }
    if (!sawFormat) throw SceneError(path + ": PLY header has no format line");
    header.bodyOffset = position;
    return header;
}

// Reads typed values from the body, ascii or binary, with bounds checks and positions for
// messages.
class PlyValueSource {
public:
    PlyValueSource(const std::string& path, const std::vector<unsigned char>& bytes,
                   const PlyHeader& header)
        : path_(path), bytes_(bytes), format_(header.format), position_(header.bodyOffset) {
        // The body of an ascii file starts on the line after end_header.
        for (size_t i = 0; i < header.bodyOffset; ++i)
            if (bytes[i] == '\n') ++line_;
    }

    size_t remainingBytes() const { return bytes_.size() - position_; }

    // "file:line" (ascii) or "file (byte N)" (binary), for messages.
    std::string where() const {
        if (format_ == PlyFormat::Ascii) return path_ + ":" + std::to_string(line_);
        return path_ + " (byte " + std::to_string(position_) + ")";
    }

    double next(PlyScalar type, const std::string& context) {
        if (format_ == PlyFormat::Ascii) return nextAscii(type, context);
        const size_t size = scalarSize(type);
        if (remainingBytes() < size)
            throw SceneError(path_ + ": PLY file is truncated (ends inside " + context + ")");
        const unsigned char* data = bytes_.data() + position_;
        position_ += size;
        const bool big = format_ == PlyFormat::BinaryBigEndian;
        switch (type) {
            case PlyScalar::Int8: return double(io_detail::decodeScalar<int8_t>(data, big));
            case PlyScalar::UInt8: return double(io_detail::decodeScalar<uint8_t>(data, big));
            case PlyScalar::Int16: return double(io_detail::decodeScalar<int16_t>(data, big));
            case PlyScalar::UInt16: return double(io_detail::decodeScalar<uint16_t>(data, big));
            case PlyScalar::Int32: return double(io_detail::decodeScalar<int32_t>(data, big));
            case PlyScalar::UInt32: return double(io_detail::decodeScalar<uint32_t>(data, big));
            case PlyScalar::Float32: return double(io_detail::decodeScalar<float>(data, big));
            case PlyScalar::Float64: return io_detail::decodeScalar<double>(data, big);
        }
        return 0.0;
    }

private:
    static bool isSpace(unsigned char c) {
        return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
    }

    double nextAscii(PlyScalar type, const std::string& context) {
        while (position_ < bytes_.size() && isSpace(bytes_[position_])) {
            if (bytes_[position_] == '\n') ++line_;
            ++position_;
        }
        if (position_ >= bytes_.size())
            throw SceneError(path_ + ": PLY file is truncated (ends inside " + context + ")");
        const size_t start = position_;
        while (position_ < bytes_.size() && !isSpace(bytes_[position_])) ++position_;
        const char* first = reinterpret_cast<const char*>(bytes_.data() + start);
        const char* last = reinterpret_cast<const char*>(bytes_.data() + position_);
        if (*first == '+' && last - first > 1) ++first;
        double value = 0.0;
        auto [ptr, ec] = std::from_chars(first, last, value);
        if (ec != std::errc() || ptr != last)
            throw SceneError(path_ + ":" + std::to_string(line_) + ": invalid number '" +
                             std::string(first, size_t(std::min<ptrdiff_t>(last - first, 40))) +
                             "' in " + context);
        if (isIntegerType(type) && std::isfinite(value) && value != std::floor(value))
            throw SceneError(path_ + ":" + std::to_string(line_) + ": '" + std::string(first, last) +
                             "' is not an integer (" + context + ")");
        return value;
    }

    const std::string& path_;
    const std::vector<unsigned char>& bytes_;
    PlyFormat format_;
    size_t position_;
    int line_ = 1;
};

// Smallest number of bytes one instance of `element` can occupy (lists may be empty).
uint64_t minimumElementBytes(const PlyElement& element, PlyFormat format) {
    uint64_t bytes = 0;
    for (const PlyProperty& property : element.properties) {
        if (format == PlyFormat::Ascii) bytes += 1;  // one character per value, at least
        else bytes += scalarSize(property.isList ? property.countType : property.valueType);
    }
    return bytes;
}

int findProperty(const PlyElement& element, std::initializer_list<const char*> names) {
    for (const char* name : names)
        for (size_t i = 0; i < element.properties.size(); ++i)
            if (!element.properties[i].isList && element.properties[i].name == name) return int(i);
    return -1;
}

// A non-negative count or index read as double, for messages: exact below 2^64, otherwise in
// floating-point notation (converting such a value to an integer would be undefined).
std::string countText(double value) {
    if (value >= 0.0 && value < 18446744073709551616.0) return std::to_string(uint64_t(value));
    char text[32];
    std::snprintf(text, sizeof(text), "%.17g", value);
    return text;
}

// Reads a list's element count and checks it against what the file can still hold.
uint64_t readListCount(PlyValueSource& source, const PlyProperty& property,
                       const std::string& context) {
    const double count = source.next(property.countType, context);
    if (!(count >= 0.0))
        throw SceneError(source.where() + ": negative list length " + std::to_string(count) +
                         " in " + context);
    if (count > double(source.remainingBytes()))
        throw SceneError(source.where() + ": list length " +
                         countText(count) + " in " + context +
                         " exceeds the remaining file size (truncated or corrupt)");
    return uint64_t(count);
}

// Reads one face's index list, fans it into triangles and appends them.
// Returns false for a face with fewer than 3 vertices (counted as degenerate by the caller).
bool readFace(PlyValueSource& source, const PlyProperty& property, uint64_t faceIndex,
              uint64_t vertexCount, std::vector<uint32_t>& corners,
              std::vector<glm::uvec3>& triangles) {
    const std::string context = "face " + std::to_string(faceIndex);
    const uint64_t count = readListCount(source, property, context);
    corners.clear();
    for (uint64_t k = 0; k < count; ++k) {
        const double index = source.next(property.valueType, context);
        if (!(index >= 0.0) || index != std::floor(index))
            throw SceneError(source.where() + ": face " + std::to_string(faceIndex) +
                             " has invalid vertex index " + std::to_string(index));
        if (index >= double(vertexCount))
            throw SceneError(source.where() + ": face " + std::to_string(faceIndex) + " index " +
                             countText(index) + " out of range (" +
                             std::to_string(vertexCount) + " vertices)");
        corners.push_back(uint32_t(index));
    }
    if (corners.size() < 3) return false;
    for (size_t k = 1; k + 1 < corners.size(); ++k)
        triangles.emplace_back(corners[0], corners[k], corners[k + 1]);
    return true;
}

// Consumes one property value (or list) that the reader does not use.
void skipProperty(PlyValueSource& source, const PlyProperty& property, const std::string& context) {
    if (!property.isList) {
        source.next(property.valueType, context);
        return;
    }
    const uint64_t count = readListCount(source, property, context);
    for (uint64_t k = 0; k < count; ++k) source.next(property.valueType, context);
}

// --- Mesh attributes (Mitsuba 3's find_other_fields in src/shapes/ply.cpp) -------------------

// One attribute of an element: its name and the properties that hold its floats, in order.
struct AttributePlan {
    std::string name;                // "vertex_color", "face_weight"
    std::vector<size_t> properties;  // indices into PlyElement::properties
};

// The postfix categories of grouped properties, by position in the group.
constexpr const char* kPostfixCategories[] = {"xyzw", "rgba", "0123", "1234"};
constexpr int kColorCategory = 1;  // <prefix>_r _g _b: "<element>_<prefix>_color"

// Which scalar properties of `element` form which attributes. `elementPrefix` is "vertex_" or
// "face_"; `reserved[p]` marks the properties the reader already uses (positions, normals,
// uvs). Properties that fit no attribute are reported in `warnings` ("<path>:<line>: ...").
std::vector<AttributePlan> planAttributes(const std::string& path, const PlyElement& element,
                                          const std::string& elementPrefix,
                                          std::vector<bool> reserved,
                                          std::vector<std::string>& warnings) {
    std::vector<AttributePlan> plans;
    auto warn = [&](const PlyProperty& property, const std::string& message) {
        warnings.push_back(path + ":" + std::to_string(property.headerLine) + ": " + message);
    };
    auto findUnreserved = [&](const char* name) {
        const int p = findProperty(element, {name});
        return p >= 0 && !reserved[size_t(p)] ? p : -1;
    };

    // Colour without a prefix: r g b [a], else red green blue [alpha].
    for (const auto& names : {std::array<const char*, 4>{"r", "g", "b", "a"},
                              std::array<const char*, 4>{"red", "green", "blue", "alpha"}}) {
        AttributePlan color{elementPrefix + "color", {}};
        for (int k = 0; k < 4; ++k) {
            const int p = findUnreserved(names[size_t(k)]);
            if (p >= 0) color.properties.push_back(size_t(p));
            else if (k < 3) break;
        }
        if (color.properties.size() < 3) continue;
        for (size_t p : color.properties) reserved[p] = true;
        plans.push_back(std::move(color));
        break;
    }

    // Groups of consecutive <prefix>_<postfix> properties.
    struct Group {
        std::string prefix;
        int category = -1;
        std::vector<size_t> properties;
        bool ignored = false;  // already warned about: its properties are swallowed silently
    };
    std::optional<Group> open;
    std::set<std::string> usedPrefixes;
    auto name = [&](const Group& group) {
        return elementPrefix + group.prefix + (group.category == kColorCategory ? "_color" : "");
    };
    auto close = [&]() {
        if (!open) return;
        Group group = std::move(*open);
        open.reset();
        usedPrefixes.insert(group.prefix);
        if (group.ignored) return;
        if (group.properties.size() != 1 && group.properties.size() != 3) {
            warn(element.properties[group.properties[0]],
                 "attribute must have 1 or 3 fields (had " +
                     std::to_string(group.properties.size()) + "): " + name(group) + " ignored");
            return;
        }
        plans.push_back({name(group), std::move(group.properties)});
    };
    for (size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& property = element.properties[p];
        if (property.isList || reserved[p]) continue;
        const size_t underscore = property.name.rfind('_');
        if (underscore == std::string::npos || underscore == 0) {
            close();
            warn(property, "property '" + property.name + "' of element '" + element.name +
                               "' ignored: attribute properties are named <prefix>_<x|r|0|1...>");
            continue;
        }
        const std::string prefix = property.name.substr(0, underscore);
        const std::string postfix = property.name.substr(underscore + 1);
        if (postfix.size() != 1) {
            close();
            warn(property, "property '" + property.name + "' of element '" + element.name +
                               "' ignored: an attribute postfix after '_' is one character");
            continue;
        }
        if (open && open->prefix != prefix) close();
        if (open) {
            if (open->ignored) continue;
            const size_t position = open->properties.size();
            const char* category = kPostfixCategories[open->category];
            if (position < 4 && postfix[0] == category[position]) {
                open->properties.push_back(p);
                continue;
            }
            warn(property,
                 "attribute postfix sequence is invalid: " + name(*open) + " ignored ('" +
                     property.name + "' follows '" +
                     element.properties[open->properties.back()].name + "')");
            open->ignored = true;
            continue;
        }
        open = Group{prefix, -1, {}, false};
        if (usedPrefixes.count(prefix) != 0) {
            warn(property, "attribute prefix '" + prefix +
                               "' already used by earlier properties: '" + property.name +
                               "' ignored");
            open->ignored = true;
            continue;
        }
        for (int c = 0; c < 4; ++c)
            if (postfix[0] == kPostfixCategories[c][0]) open->category = c;
        if (open->category < 0) {
            warn(property, "attribute can't start with postfix '" + postfix + "': " +
                               elementPrefix + prefix + " ignored (the first is _x, _r, _0 or _1)");
            open->ignored = true;
            continue;
        }
        open->properties.push_back(p);
    }
    close();
    return plans;
}

const char* nonFiniteName(float value) {
    if (std::isnan(value)) return "a NaN";
    return value > 0 ? "a +Inf" : "a -Inf";
}

// The largest value of an integer type, for normalisation.
double integerTypeMax(PlyScalar type) {
    switch (type) {
        case PlyScalar::Int8: return 127.0;
        case PlyScalar::UInt8: return 255.0;
        case PlyScalar::Int16: return 32767.0;
        case PlyScalar::UInt16: return 65535.0;
        case PlyScalar::Int32: return 2147483647.0;
        case PlyScalar::UInt32: return 4294967295.0;
        default: return 1.0;
    }
}

// A stored attribute value as Mitsuba reads it: integers with Struct's Normalized | Gamma flags
// (value / type maximum, at least -1, then the sRGB curve on the magnitude); floats as stored.
float attributeValue(double stored, PlyScalar type) {
    if (!isIntegerType(type)) return float(stored);
    const float normalized = float(std::max(stored / integerTypeMax(type), -1.0));
    return std::copysign(srgbToLinear(std::fabs(normalized)), normalized);
}

// Empty attributes for `plans`, with room for `count` entries.
std::vector<MeshAttribute> makeAttributes(const std::vector<AttributePlan>& plans, bool perFace,
                                          uint64_t count) {
    std::vector<MeshAttribute> attributes;
    for (const AttributePlan& plan : plans) {
        MeshAttribute attribute;
        attribute.name = plan.name;
        attribute.perFace = perFace;
        attribute.dimension = int(plan.properties.size());
        attribute.values.reserve(size_t(count) * plan.properties.size());
        attributes.push_back(std::move(attribute));
    }
    return attributes;
}

}  // namespace

MeshReadResult readPly(const std::string& path) {
    const std::vector<unsigned char> bytes = io_detail::readFileBytes(path, "PLY", kMaxPlyFileBytes);
    const PlyHeader header = parseHeader(path, bytes);

    // Bounded allocation: every element must fit in what is left of the file.
    const uint64_t bodyBytes = bytes.size() - header.bodyOffset;
    uint64_t vertexCount = 0;
    bool hasVertices = false, hasFaces = false;
    for (const PlyElement& element : header.elements) {
        const uint64_t minimum = std::max<uint64_t>(1, minimumElementBytes(element, header.format));
        if (element.count > bodyBytes / minimum)
            throw SceneError(path + ":" + std::to_string(element.headerLine) + ": element '" +
                             element.name + "' claims " + std::to_string(element.count) +
                             " entries, more than the " + std::to_string(bodyBytes) +
                             " bytes of data can hold (truncated or corrupt file)");
        if (element.name == "vertex") {
            if (hasVertices) throw SceneError(path + ": PLY file has two vertex elements");
            hasVertices = true;
            vertexCount = element.count;
        }
        if (element.name == "face") hasFaces = true;
    }
    if (!hasVertices) throw SceneError(path + ": PLY file has no vertex element");
    if (!hasFaces) throw SceneError(path + ": PLY file has no face element (point clouds are not supported)");
    if (vertexCount > uint64_t(std::numeric_limits<uint32_t>::max()))
        throw SceneError(path + ": PLY file has too many vertices (" + std::to_string(vertexCount) + ")");

    Mesh mesh;
    std::vector<std::string> warnings;
    size_t degenerateFaces = 0;
    PlyValueSource source(path, bytes, header);
    std::vector<uint32_t> corners;
    for (const PlyElement& element : header.elements) {
        if (element.name == "vertex") {
            const int x = findProperty(element, {"x"}), y = findProperty(element, {"y"}),
                      z = findProperty(element, {"z"});
            if (x < 0 || y < 0 || z < 0)
                throw SceneError(path + ":" + std::to_string(element.headerLine) +
                                 ": vertex element lacks x, y or z");
            const int nx = findProperty(element, {"nx"}), ny = findProperty(element, {"ny"}),
                      nz = findProperty(element, {"nz"});
            const bool hasNormals = nx >= 0 && ny >= 0 && nz >= 0;
            if (!hasNormals && (nx >= 0 || ny >= 0 || nz >= 0))
                throw SceneError(path + ":" + std::to_string(element.headerLine) +
                                 ": vertex element has only some of nx, ny, nz");
            const int u = findProperty(element, {"u", "s", "texture_u", "texture_s"});
            const int v = findProperty(element, {"v", "t", "texture_v", "texture_t"});
            const bool hasUvs = u >= 0 && v >= 0;
            if (!hasUvs && (u >= 0 || v >= 0))
                throw SceneError(path + ":" + std::to_string(element.headerLine) +
                                 ": vertex element has only one texture coordinate");
            std::vector<bool> reserved(element.properties.size(), false);
            for (int p : {x, y, z, nx, ny, nz, u, v})
                if (p >= 0) reserved[size_t(p)] = true;
            const std::vector<AttributePlan> plans =
                planAttributes(path, element, "vertex_", reserved, warnings);
            std::vector<MeshAttribute> attributes = makeAttributes(plans, false, element.count);
            mesh.positions.resize(element.count);
            if (hasNormals) mesh.normals.resize(element.count);
            if (hasUvs) mesh.uvs.resize(element.count);
            std::vector<double> values(element.properties.size(), 0.0);
            for (uint64_t i = 0; i < element.count; ++i) {
                const std::string context = "vertex " + std::to_string(i);
                for (size_t p = 0; p < element.properties.size(); ++p) {
                    if (element.properties[p].isList) skipProperty(source, element.properties[p], context);
                    else values[p] = source.next(element.properties[p].valueType, context);
                }
                mesh.positions[i] = glm::vec3(float(values[x]), float(values[y]), float(values[z]));
                if (hasNormals)
                    mesh.normals[i] = glm::vec3(float(values[nx]), float(values[ny]), float(values[nz]));
                if (hasUvs) mesh.uvs[i] = glm::vec2(float(values[u]), float(values[v]));
                for (size_t a = 0; a < plans.size(); ++a)
                    for (size_t p : plans[a].properties)
                        attributes[a].values.push_back(
                            attributeValue(values[p], element.properties[p].valueType));
            }
            for (MeshAttribute& attribute : attributes)
                mesh.attributes.push_back(std::move(attribute));
        } else if (element.name == "face") {
            int indexProperty = -1;
            for (size_t p = 0; p < element.properties.size(); ++p)
                if (element.properties[p].isList && (element.properties[p].name == "vertex_indices" ||
                                                     element.properties[p].name == "vertex_index"))
                    indexProperty = int(p);
            if (indexProperty < 0)
                throw SceneError(path + ":" + std::to_string(element.headerLine) +
                                 ": face element has no vertex_indices list");
            if (!isIntegerType(element.properties[size_t(indexProperty)].valueType))
                throw SceneError(path + ":" + std::to_string(element.headerLine) +
                                 ": face vertex indices must have an integer type");
            const std::vector<AttributePlan> plans = planAttributes(
                path, element, "face_", std::vector<bool>(element.properties.size(), false),
                warnings);
            std::vector<MeshAttribute> attributes = makeAttributes(plans, true, element.count);
            std::vector<double> values(element.properties.size(), 0.0);
            std::vector<float> faceValues;
            for (uint64_t f = 0; f < element.count; ++f) {
                const std::string context = "face " + std::to_string(f);
                const size_t trianglesBefore = mesh.triangles.size();
                for (size_t p = 0; p < element.properties.size(); ++p) {
                    if (int(p) == indexProperty) {
                        if (!readFace(source, element.properties[p], f, vertexCount, corners,
                                      mesh.triangles))
                            ++degenerateFaces;
                    } else if (element.properties[p].isList) {
                        skipProperty(source, element.properties[p], context);
                    } else {
                        values[p] = source.next(element.properties[p].valueType, context);
                    }
                }
                // The face's values, once for every triangle of its fan.
                const size_t fanTriangles = mesh.triangles.size() - trianglesBefore;
                for (size_t a = 0; a < plans.size(); ++a) {
                    faceValues.clear();
                    for (size_t p : plans[a].properties) {
                        const float value =
                            attributeValue(values[p], element.properties[p].valueType);
                        if (!std::isfinite(value))
                            throw SceneError(source.where() + ": face " + std::to_string(f) +
                                             " has " + nonFiniteName(value) +
                                             " value in attribute '" + plans[a].name + "'");
                        faceValues.push_back(value);
                    }
                    for (size_t k = 0; k < fanTriangles; ++k)
                        attributes[a].values.insert(attributes[a].values.end(), faceValues.begin(),
                                                    faceValues.end());
                }
            }
            for (MeshAttribute& attribute : attributes)
                mesh.attributes.push_back(std::move(attribute));
        } else {
            for (uint64_t i = 0; i < element.count; ++i)
                for (const PlyProperty& property : element.properties)
                    skipProperty(source, property, element.name + " " + std::to_string(i));
        }
    }
    Mesh named = std::move(mesh);
    named.name = std::filesystem::path(path).filename().string();
    return finishReadMesh(path, std::move(named), degenerateFaces, std::move(warnings));
}

}  // namespace pg
