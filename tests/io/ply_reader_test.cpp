// PLY reader: ascii, binary little and big endian with skipped elements/properties/lists,
// polygon fans, uv property aliases, normal normalisation, and every bad-input case.
#include <gtest/gtest.h>

#include <cmath>

#include "io_test_files.h"
#include "scenes/io/mesh_io.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

using io_test::appendBytes;
using io_test::TempDirTest;

class PlyReaderTest : public TempDirTest {};

const char* kAsciiQuadAndTriangle =
    "ply\n"
    "format ascii 1.0\n"
    "comment a unit quad and a triangle above it\n"
    "obj_info written by hand\n"
    "element vertex 5\n"
    "property float x\n"
    "property float y\n"
    "property float z\n"
    "property float nx\n"
    "property float ny\n"
    "property float nz\n"
    "property float u\n"
    "property float v\n"
    "element face 2\n"
    "property list uchar int vertex_indices\n"
    "element edge 1\n"
    "property int vertex1\n"
    "property int vertex2\n"
    "end_header\n"
    "0 0 0  0 0 2  0 0\n"
    "1 0 0  0 0 2  1 0\n"
    "1 1 0  0 0 2  1 1\n"
    "0 1 0  0 0 2  0 1\n"
    "0.5 0.5 1  0 3 0  0.5 0.5\n"
    "4 0 1 2 3\n"
    "3 0 1 4\n"
    "0 1\n";

TEST_F(PlyReaderTest, AsciiQuadIsFannedAndNormalsNormalised) {
    const MeshReadResult result = readPly(writeFile("quad.ply", std::string(kAsciiQuadAndTriangle)));
    const Mesh& mesh = result.mesh;
    ASSERT_EQ(mesh.positions.size(), 5u);
    ASSERT_EQ(mesh.normals.size(), 5u);
    ASSERT_EQ(mesh.uvs.size(), 5u);
    ASSERT_EQ(mesh.triangles.size(), 3u);
    EXPECT_EQ(mesh.triangles[0], glm::uvec3(0, 1, 2));
    EXPECT_EQ(mesh.triangles[1], glm::uvec3(0, 2, 3));
    EXPECT_EQ(mesh.triangles[2], glm::uvec3(0, 1, 4));
    EXPECT_EQ(mesh.positions[4], glm::vec3(0.5f, 0.5f, 1.0f));
    EXPECT_EQ(mesh.normals[0], glm::vec3(0, 0, 1));
    EXPECT_EQ(mesh.normals[4], glm::vec3(0, 1, 0));
    EXPECT_EQ(mesh.uvs[2], glm::vec2(1, 1));
    EXPECT_EQ(result.droppedDegenerateTriangles, 0u);
    EXPECT_EQ(mesh.name, "quad.ply");
    EXPECT_TRUE(mesh.attributes.empty());
    EXPECT_TRUE(result.warnings.empty());
}

// Binary PLY with skipped properties of every kind: a uchar colour, a double extra value, an
// int list on vertices, and an extra float list and int flag on faces; uvs named s, t.
std::string binaryPly(bool bigEndian, const char* countType, bool countIsShort) {
    std::string file = std::string("ply\nformat ") +
                       (bigEndian ? "binary_big_endian" : "binary_little_endian") +
                       " 1.0\n"
                       "element vertex 4\n"
                       "property double x\nproperty double y\nproperty float z\n"
                       "property uchar red\n"
                       "property list uchar int skipme\n"
                       "property float s\nproperty float t\n"
                       "property double extra\n"
                       "element material 2\nproperty list uchar float rgb\n"
                       "element face 2\n"
                       "property list uchar float texcoord\n"
                       "property list " + std::string(countType) + " uint vertex_indices\n"
                       "property int flags\n"
                       "end_header\n";
    const float xyz[4][3] = {{0, 0, 0}, {2, 0, 0}, {2, 3, 0}, {0, 3, 1}};
    for (int i = 0; i < 4; ++i) {
        appendBytes(file, double(xyz[i][0]), bigEndian);
        appendBytes(file, double(xyz[i][1]), bigEndian);
        appendBytes(file, float(xyz[i][2]), bigEndian);
        appendBytes(file, uint8_t(200), bigEndian);
        appendBytes(file, uint8_t(i % 3), bigEndian);  // list of i % 3 ints
        for (int k = 0; k < i % 3; ++k) appendBytes(file, int32_t(-7), bigEndian);
        appendBytes(file, float(0.25f * float(i)), bigEndian);
        appendBytes(file, float(1.0f - 0.25f * float(i)), bigEndian);
        appendBytes(file, double(1e300), bigEndian);
    }
    for (int m = 0; m < 2; ++m) {
        appendBytes(file, uint8_t(3), bigEndian);
        for (int k = 0; k < 3; ++k) appendBytes(file, float(0.5f), bigEndian);
    }
    const std::vector<std::vector<uint32_t>> faces = {{0, 1, 2, 3}, {3, 2, 1}};
    for (const auto& face : faces) {
        appendBytes(file, uint8_t(2), bigEndian);
        appendBytes(file, float(9), bigEndian);
        appendBytes(file, float(9), bigEndian);
        if (countIsShort) appendBytes(file, uint16_t(face.size()), bigEndian);
        else appendBytes(file, uint8_t(face.size()), bigEndian);
        for (uint32_t index : face) appendBytes(file, index, bigEndian);
        appendBytes(file, int32_t(42), bigEndian);
    }
    return file;
}

void expectBinaryMesh(const MeshReadResult& result) {
    const Mesh& mesh = result.mesh;
    ASSERT_EQ(mesh.positions.size(), 4u);
    EXPECT_TRUE(mesh.normals.empty());
    ASSERT_EQ(mesh.uvs.size(), 4u);
    ASSERT_EQ(mesh.triangles.size(), 3u);
    EXPECT_EQ(mesh.positions[2], glm::vec3(2, 3, 0));
    EXPECT_EQ(mesh.positions[3], glm::vec3(0, 3, 1));
    EXPECT_EQ(mesh.uvs[3], glm::vec2(0.75f, 0.25f));
    EXPECT_EQ(mesh.triangles[0], glm::uvec3(0, 1, 2));
    EXPECT_EQ(mesh.triangles[1], glm::uvec3(0, 2, 3));
    EXPECT_EQ(mesh.triangles[2], glm::uvec3(3, 2, 1));
    // `red` alone, `extra` and the face's `flags` form no mesh attribute (no r g b triple, no
    // <prefix>_<postfix> name): each is ignored with a warning. The lists are skipped silently.
    EXPECT_TRUE(mesh.attributes.empty());
    ASSERT_EQ(result.warnings.size(), 3u);
    EXPECT_NE(result.warnings[0].find("'red'"), std::string::npos) << result.warnings[0];
    EXPECT_NE(result.warnings[1].find("'extra'"), std::string::npos) << result.warnings[1];
    EXPECT_NE(result.warnings[2].find("'flags' of element 'face'"), std::string::npos)
        << result.warnings[2];
}

TEST_F(PlyReaderTest, BinaryLittleAndBigEndianSkipUnknownData) {
    expectBinaryMesh(readPly(writeFile("le.ply", binaryPly(false, "uchar", false))));
    expectBinaryMesh(readPly(writeFile("be.ply", binaryPly(true, "uchar", false))));
    expectBinaryMesh(readPly(writeFile("be16.ply", binaryPly(true, "ushort", true))));
    expectBinaryMesh(readPly(writeFile("le16.ply", binaryPly(false, "uint16", true))));
}

TEST_F(PlyReaderTest, TruncatedBinaryIsAnError) {
    const std::string full = binaryPly(false, "uchar", false);
    EXPECT_SCENE_ERROR_CONTAINING(readPly(writeFile("cut.ply", full.substr(0, full.size() - 5))),
                                  "cut.ply", "truncated");
    // Cut inside the vertex data: the element no longer fits, caught before reading.
    const size_t header = full.find("end_header\n") + 11;
    EXPECT_SCENE_ERROR_CONTAINING(readPly(writeFile("cut2.ply", full.substr(0, header + 30))),
                                  "cut2.ply");
}

TEST_F(PlyReaderTest, HugeElementCountIsRejectedBeforeAllocation) {
    const std::string file =
        "ply\nformat binary_little_endian 1.0\nelement vertex 1099511627776\n"
        "property float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n" +
        std::string(64, '\0');
    EXPECT_SCENE_ERROR_CONTAINING(readPly(writeFile("huge.ply", file)), "huge.ply:3",
                                  "1099511627776", "truncated or corrupt");
}

std::string asciiTriangles(const std::string& vertexLines, int vertexCount,
                           const std::string& faceLines, int faceCount) {
    return "ply\nformat ascii 1.0\nelement vertex " + std::to_string(vertexCount) +
           "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
           std::to_string(faceCount) + "\nproperty list uchar int vertex_indices\nend_header\n" +
           vertexLines + faceLines;
}

TEST_F(PlyReaderTest, OutOfRangeAndNegativeIndicesAreErrors) {
    const std::string vertices = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
    EXPECT_SCENE_ERROR_CONTAINING(
        readPly(writeFile("range.ply", asciiTriangles(vertices, 4, "3 0 1 2\n3 0 1 99\n", 2))),
        "range.ply:15", "face 1 index 99 out of range (4 vertices)");
    EXPECT_SCENE_ERROR_CONTAINING(
        readPly(writeFile("negative.ply", asciiTriangles(vertices, 4, "3 0 -1 2\n", 1))),
        "negative.ply", "face 0", "invalid vertex index");
    EXPECT_SCENE_ERROR_CONTAINING(
        readPly(writeFile("fraction.ply", asciiTriangles(vertices, 4, "3 0 1.5 2\n", 1))),
        "fraction.ply:14", "not an integer");
}

TEST_F(PlyReaderTest, NonFiniteVertexIsAnErrorNamingTheVertex) {
    const std::string file =
        asciiTriangles("0 0 0\n1 0 0\n0 nan 0\n", 3, "3 0 1 2\n", 1);
    EXPECT_SCENE_ERROR_CONTAINING(readPly(writeFile("nan.ply", file)), "nan.ply",
                                  "vertex 2 has a NaN coordinate");
    const std::string inf = asciiTriangles("0 0 0\n1 0 0\n0 0 -inf\n", 3, "3 0 1 2\n", 1);
    EXPECT_SCENE_ERROR_CONTAINING(readPly(writeFile("inf.ply", inf)), "inf.ply",
                                  "vertex 2 has a -Inf coordinate");
}

TEST_F(PlyReaderTest, ZeroAreaTrianglesAndShortFacesAreDroppedAndCounted) {
    // Face 1 repeats a vertex, face 2 is collinear, face 3 has only two vertices.
    const std::string file = asciiTriangles("0 0 0\n1 0 0\n0 1 0\n2 0 0\n", 4,
                                            "3 0 1 2\n3 0 1 1\n3 0 1 3\n2 0 1\n", 4);
    const MeshReadResult result = readPly(writeFile("degenerate.ply", file));
    EXPECT_EQ(result.mesh.triangles.size(), 1u);
    EXPECT_EQ(result.droppedDegenerateTriangles, 3u);
}

TEST_F(PlyReaderTest, MalformedFilesAreErrors) {
    EXPECT_SCENE_ERROR_CONTAINING(readPly(writeFile("magic.ply", std::string("plx\nformat ascii 1.0\n"))),
                                  "magic.ply", "not a PLY file");
    EXPECT_SCENE_ERROR_CONTAINING(readPly(writeFile("noend.ply", std::string("ply\nformat ascii 1.0\n"))),
                                  "noend.ply", "end_header");
    EXPECT_SCENE_ERROR_CONTAINING(
        readPly(writeFile("format.ply", std::string("ply\nformat binary_middle_endian 1.0\nend_header\n"))),
        "format.ply:2", "binary_middle_endian");
    EXPECT_SCENE_ERROR_CONTAINING(
        readPly(writeFile("type.ply", std::string("ply\nformat ascii 1.0\nelement vertex 1\n"
                                                  "property float128 x\nend_header\n0\n"))),
        "type.ply:4", "float128");
    EXPECT_SCENE_ERROR_CONTAINING(
        readPly(writeFile("noface.ply", std::string("ply\nformat ascii 1.0\nelement vertex 1\n"
                                                    "property float x\nproperty float y\n"
                                                    "property float z\nend_header\n0 0 0\n"))),
        "noface.ply", "no face element");
    EXPECT_SCENE_ERROR_CONTAINING(
        readPly(writeFile("noz.ply", std::string("ply\nformat ascii 1.0\nelement vertex 1\n"
                                                 "property float x\nproperty float y\n"
                                                 "element face 0\nproperty list uchar int vertex_indices\n"
                                                 "end_header\n0 0\n"))),
        "noz.ply:3", "x, y or z");
    EXPECT_SCENE_ERROR_CONTAINING(
        readPly(writeFile("word.ply", asciiTriangles("0 0 0\n1 zero 0\n0 1 0\n", 3, "3 0 1 2\n", 1))),
        "word.ply:11", "invalid number 'zero'", "vertex 1");
    EXPECT_SCENE_ERROR_CONTAINING(readPly(path("missing.ply")), "missing.ply", "cannot open");
    EXPECT_SCENE_ERROR_CONTAINING(readPly(writeFile("empty.ply", std::string())), "empty.ply",
                                  "empty");
}

TEST_F(PlyReaderTest, NegativeBinaryListCountIsAnError) {
    std::string file =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
        "property float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list char int vertex_indices\nend_header\n";
    for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) appendBytes(file, v);
    appendBytes(file, int8_t(-3));
    file += std::string(12, '\0');
    EXPECT_SCENE_ERROR_CONTAINING(readPly(writeFile("negcount.ply", file)), "negcount.ply",
                                  "negative list length");
    // A list length larger than the rest of the file.
    std::string big = file;
    big[big.size() - 13] = char(127);
    EXPECT_SCENE_ERROR_CONTAINING(readPly(writeFile("bigcount.ply", big)), "bigcount.ply",
                                  "truncated");
}

}  // namespace
}  // namespace pg
