// Mitsuba serialized reader: files encoded here with zlib (versions 3 and 4, single and double
// precision, normals/uvs/colours, face-normal flag, several shapes), the two real files of the
// shared scenes, and every corruption case (magic, version, truncation, bad zlib, huge counts,
// out-of-range indices and shape index, NaN vertices).
#include <gtest/gtest.h>

#include <zlib.h>

#include <cmath>
#include <limits>

#include "io_test_files.h"
#include "scenes/io/mesh_io.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

using io_test::appendBytes;
using io_test::TempDirTest;

struct TestShape {
    std::string name;
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::vec2> uvs;
    std::vector<glm::vec3> colors;
    std::vector<uint32_t> indices;
    bool doublePrecision = false;
    bool faceNormals = false;
};

TestShape tetrahedron() {
    TestShape shape;
    shape.name = "tetra";
    shape.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    shape.normals = {{0, 0, -2}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    shape.uvs = {{0, 0}, {1, 0}, {0, 1}, {0.5f, 0.5f}};
    shape.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    return shape;
}

template <typename Real>
void appendReals(std::string& out, const float* values, size_t count) {
    for (size_t i = 0; i < count; ++i) appendBytes(out, Real(values[i]));
}

// The uncompressed payload of one shape (flags, [name], counts, arrays).
std::string shapePayload(const TestShape& shape, int version, uint64_t claimedVertices = 0) {
    uint32_t flags = shape.doublePrecision ? 0x2000 : 0x1000;
    if (!shape.normals.empty()) flags |= 0x0001;
    if (!shape.uvs.empty()) flags |= 0x0002;
    if (!shape.colors.empty()) flags |= 0x0008;
    if (shape.faceNormals) flags |= 0x0010;
    std::string payload;
    appendBytes(payload, flags);
    if (version == 4) payload += shape.name + '\0';
    appendBytes(payload, claimedVertices ? claimedVertices : uint64_t(shape.positions.size()));
    appendBytes(payload, uint64_t(shape.indices.size() / 3));
    auto arrays = [&](auto real) {
        using Real = decltype(real);
        appendReals<Real>(payload, &shape.positions[0].x, 3 * shape.positions.size());
        if (!shape.normals.empty()) appendReals<Real>(payload, &shape.normals[0].x, 3 * shape.normals.size());
        if (!shape.uvs.empty()) appendReals<Real>(payload, &shape.uvs[0].x, 2 * shape.uvs.size());
        if (!shape.colors.empty()) appendReals<Real>(payload, &shape.colors[0].x, 3 * shape.colors.size());
    };
    if (shape.doublePrecision) arrays(double(0));
    else arrays(float(0));
    for (uint32_t index : shape.indices) appendBytes(payload, index);
    return payload;
}

std::string zlibCompress(const std::string& data) {
    uLongf size = compressBound(uLong(data.size()));
    std::string out(size, '\0');
    EXPECT_EQ(compress2(reinterpret_cast<Bytef*>(out.data()), &size,
                        reinterpret_cast<const Bytef*>(data.data()), uLong(data.size()), 9),
              Z_OK);
    out.resize(size);
    return out;
}

// A complete file from already compressed shape streams.
std::string serializedFile(const std::vector<std::string>& compressedShapes, int version) {
    std::string file;
    std::vector<uint64_t> offsets;
    for (const std::string& compressed : compressedShapes) {
        offsets.push_back(file.size());
        appendBytes(file, uint16_t(0x041C));
        appendBytes(file, uint16_t(version));
        file += compressed;
    }
    for (uint64_t offset : offsets) {
        if (version == 4) appendBytes(file, offset);
        else appendBytes(file, uint32_t(offset));
    }
    appendBytes(file, uint32_t(offsets.size()));
    return file;
}

std::string serializedFile(const std::vector<TestShape>& shapes, int version) {
    std::vector<std::string> compressed;
    for (const TestShape& shape : shapes) compressed.push_back(zlibCompress(shapePayload(shape, version)));
    return serializedFile(compressed, version);
}

class SerializedReaderTest : public TempDirTest {};

TEST_F(SerializedReaderTest, Version4DoublePrecisionWithAllAttributes) {
    TestShape shape = tetrahedron();
    shape.doublePrecision = true;
    shape.colors = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
    const std::string file = writeFile("tetra.serialized", serializedFile({shape}, 4));
    EXPECT_EQ(countSerializedShapes(file), 1);
    const MeshReadResult result = readSerialized(file, 0);
    const Mesh& mesh = result.mesh;
    EXPECT_EQ(mesh.name, "tetra");
    EXPECT_EQ(mesh.positions, shape.positions);
    ASSERT_EQ(mesh.normals.size(), 4u);
    EXPECT_EQ(mesh.normals[0], glm::vec3(0, 0, -1));  // normalised
    EXPECT_EQ(mesh.uvs, shape.uvs);
    ASSERT_EQ(mesh.triangles.size(), 4u);
    EXPECT_EQ(mesh.triangles[0], glm::uvec3(0, 2, 1));
    EXPECT_EQ(mesh.triangles[3], glm::uvec3(1, 2, 3));
    EXPECT_EQ(result.droppedDegenerateTriangles, 0u);
}

TEST_F(SerializedReaderTest, Version3SeveralShapesAndFaceNormalFlag) {
    TestShape first = tetrahedron();
    TestShape second = tetrahedron();
    second.positions[3] = {0, 0, 5};
    second.faceNormals = true;
    second.uvs.clear();
    second.indices.push_back(0);  // plus one zero-area triangle (0, 0, 0)
    second.indices.push_back(0);
    second.indices.push_back(0);
    const std::string file = writeFile("two.serialized", serializedFile({first, second}, 3));
    EXPECT_EQ(countSerializedShapes(file), 2);
    const MeshReadResult result = readSerialized(file, 1);
    EXPECT_EQ(result.mesh.positions[3], glm::vec3(0, 0, 5));
    EXPECT_TRUE(result.mesh.normals.empty());  // face normals requested
    EXPECT_TRUE(result.mesh.uvs.empty());
    EXPECT_EQ(result.mesh.triangles.size(), 4u);
    EXPECT_EQ(result.droppedDegenerateTriangles, 1u);
    EXPECT_EQ(result.mesh.name, "two.serialized#1");  // v3 stores no names
    EXPECT_EQ(readSerialized(file, 0).mesh.positions[3], glm::vec3(0, 0, 1));
}

TEST_F(SerializedReaderTest, ShapeIndexOutOfRange) {
    const std::string file = writeFile("one.serialized", serializedFile({tetrahedron()}, 4));
    EXPECT_SCENE_ERROR_CONTAINING(readSerialized(file, 1), "one.serialized", "shapeIndex 1",
                                  "holds 1 shape)");
    EXPECT_SCENE_ERROR_CONTAINING(readSerialized(file, -1), "shapeIndex -1");
}

TEST_F(SerializedReaderTest, BadMagicAndVersion) {
    std::string file = serializedFile({tetrahedron()}, 4);
    std::string badMagic = file;
    badMagic[0] = 0x1D;
    EXPECT_SCENE_ERROR_CONTAINING(readSerialized(writeFile("magic.serialized", badMagic), 0),
                                  "magic.serialized", "bad serialized mesh magic 0x041D");
    std::string badVersion = file;
    badVersion[2] = 7;
    EXPECT_SCENE_ERROR_CONTAINING(readSerialized(writeFile("version.serialized", badVersion), 0),
                                  "version.serialized", "version 7");
    EXPECT_SCENE_ERROR_CONTAINING(readSerialized(writeFile("tiny.serialized", std::string("\x1c\x04")), 0),
                                  "tiny.serialized", "truncated");
    EXPECT_SCENE_ERROR_CONTAINING(readSerialized(path("missing.serialized"), 0), "missing.serialized",
                                  "cannot open");
}

TEST_F(SerializedReaderTest, TruncatedFilesAreErrors) {
    const std::string compressed = zlibCompress(shapePayload(tetrahedron(), 4));
    // The compressed stream cut in half, the dictionary intact.
    const std::string cutStream = serializedFile({compressed.substr(0, compressed.size() / 2)}, 4);
    EXPECT_SCENE_ERROR_CONTAINING(readSerialized(writeFile("cut.serialized", cutStream), 0),
                                  "cut.serialized", "shape 0", "truncated");
    // A complete stream whose payload is too short (fewer indices than triangles claimed).
    std::string payload = shapePayload(tetrahedron(), 4);
    payload.resize(payload.size() - 8);
    const std::string shortPayload = serializedFile({zlibCompress(payload)}, 4);
    EXPECT_SCENE_ERROR_CONTAINING(readSerialized(writeFile("short.serialized", shortPayload), 0),
                                  "short.serialized", "ends early", "triangle indices");
    // The file itself cut: the dictionary at the end is garbage now.
    const std::string full = serializedFile({tetrahedron(), tetrahedron()}, 4);
    EXPECT_SCENE_ERROR_CONTAINING(
        readSerialized(writeFile("chopped.serialized", full.substr(0, full.size() - 9)), 0),
        "chopped.serialized");
}

TEST_F(SerializedReaderTest, CorruptCompressedDataIsAnError) {
    std::string compressed = zlibCompress(shapePayload(tetrahedron(), 4));
    for (size_t i = 2; i < compressed.size(); i += 3) compressed[i] = char(compressed[i] ^ 0x5A);
    EXPECT_SCENE_ERROR_CONTAINING(
        readSerialized(writeFile("corrupt.serialized", serializedFile({compressed}, 4)), 0),
        "corrupt.serialized", "shape 0");
}

TEST_F(SerializedReaderTest, HugeVertexCountIsRejectedBeforeAllocation) {
    const std::string compressed =
        zlibCompress(shapePayload(tetrahedron(), 4, /*claimedVertices=*/uint64_t(1) << 36));
    EXPECT_SCENE_ERROR_CONTAINING(
        readSerialized(writeFile("huge.serialized", serializedFile({compressed}, 4)), 0),
        "huge.serialized", "68719476736 vertices", "corrupt");
}

TEST_F(SerializedReaderTest, OutOfRangeIndexAndNanVertexAreErrors) {
    TestShape badIndex = tetrahedron();
    badIndex.indices[4] = 17;
    EXPECT_SCENE_ERROR_CONTAINING(
        readSerialized(writeFile("index.serialized", serializedFile({badIndex}, 4)), 0),
        "index.serialized", "shape 0", "triangle 1 index 17 out of range (4 vertices)");
    TestShape nanVertex = tetrahedron();
    nanVertex.positions[2].x = std::numeric_limits<float>::quiet_NaN();
    EXPECT_SCENE_ERROR_CONTAINING(
        readSerialized(writeFile("nan.serialized", serializedFile({nanVertex}, 3)), 0),
        "nan.serialized", "vertex 2 has a NaN coordinate");
}

struct RealSerializedFile {
    const char* relativePath;
    int shapeCount;
};

TEST(SerializedRealFiles, SharedScenesLoadWithFiniteData) {
    const RealSerializedFile files[] = {{"/scenes/torus/meshes.serialized", 6},
                                        {"/scenes/matpreview/matpreview.serialized", 3}};
    for (const RealSerializedFile& real : files) {
        const std::string file = std::string(PG_SHARED_DIR) + real.relativePath;
        ASSERT_EQ(countSerializedShapes(file), real.shapeCount) << file;
        for (int shape = 0; shape < real.shapeCount; ++shape) {
            const MeshReadResult result = readSerialized(file, shape);
            const Mesh& mesh = result.mesh;
            EXPECT_GE(mesh.positions.size(), 3u) << file << " shape " << shape;
            EXPECT_GE(mesh.triangles.size(), 1u) << file << " shape " << shape;
            for (const glm::vec3& p : mesh.positions)
                ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
            for (const glm::vec3& n : mesh.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-5f);
            if (!mesh.normals.empty()) {
                EXPECT_EQ(mesh.normals.size(), mesh.positions.size());
            }
            if (!mesh.uvs.empty()) {
                EXPECT_EQ(mesh.uvs.size(), mesh.positions.size());
            }
            for (const glm::uvec3& t : mesh.triangles)
                ASSERT_TRUE(t.x < mesh.positions.size() && t.y < mesh.positions.size() &&
                            t.z < mesh.positions.size());
        }
    }
    // Sizes known from the files' own headers (torus shape 2: the torus itself).
    const std::string torus = std::string(PG_SHARED_DIR) + "/scenes/torus/meshes.serialized";
    const MeshReadResult ring = readSerialized(torus, 2);
    EXPECT_EQ(ring.mesh.positions.size(), 8385u);
    EXPECT_EQ(ring.mesh.triangles.size() + ring.droppedDegenerateTriangles, 16384u);
    const std::string preview = std::string(PG_SHARED_DIR) + "/scenes/matpreview/matpreview.serialized";
    const MeshReadResult sphere = readSerialized(preview, 2);
    EXPECT_EQ(sphere.mesh.positions.size(), 29439u);
    EXPECT_EQ(sphere.mesh.triangles.size() + sphere.droppedDegenerateTriangles, 57152u);
}

}  // namespace
}  // namespace pg
