// Mesh clean-up shared by the readers: degenerate-triangle removal, normal repair, validation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io_test_files.h"
#include "scenes/io/mesh_io.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

Mesh twoTriangles() {
    Mesh mesh;
    mesh.name = "test mesh";
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
    mesh.triangles = {{0, 1, 2}, {0, 1, 3}};
    return mesh;
}

TEST(MeshCleanup, DropsZeroAreaKeepsTiny) {
    Mesh mesh = twoTriangles();
    mesh.positions.push_back({1e-20f, 1e-20f, 0});  // tiny but non-zero area
    mesh.triangles.push_back({0, 1, 4});
    mesh.triangles.push_back({2, 2, 2});
    EXPECT_EQ(dropDegenerateTriangles(mesh), 2u);
    ASSERT_EQ(mesh.triangles.size(), 2u);
    EXPECT_EQ(mesh.triangles[0], glm::uvec3(0, 1, 2));
    EXPECT_EQ(mesh.triangles[1], glm::uvec3(0, 1, 4));
}

MeshAttribute makeAttribute(const std::string& name, bool perFace, int dimension,
                            std::vector<float> values) {
    MeshAttribute attribute;
    attribute.name = name;
    attribute.perFace = perFace;
    attribute.dimension = dimension;
    attribute.values = std::move(values);
    return attribute;
}

TEST(MeshCleanup, DropCompactsFaceAttributesWithTheirTriangles) {
    Mesh mesh = twoTriangles();  // triangle 1 is collinear
    mesh.positions.push_back({1e-20f, 1e-20f, 0});
    mesh.triangles.push_back({0, 1, 4});
    mesh.triangles.push_back({2, 2, 2});
    mesh.attributes.push_back(
        makeAttribute("face_id", true, 2, {0, 0.5f, 1, 1.5f, 2, 2.5f, 3, 3.5f}));
    mesh.attributes.push_back(makeAttribute("vertex_w", false, 1, {10, 11, 12, 13, 14}));
    mesh.attributes.push_back(makeAttribute("face_k", true, 1, {5, 6, 7, 8}));
    EXPECT_EQ(dropDegenerateTriangles(mesh), 2u);
    ASSERT_EQ(mesh.triangles.size(), 2u);
    EXPECT_EQ(mesh.attributes[0].values, (std::vector<float>{0, 0.5f, 2, 2.5f}));
    EXPECT_EQ(mesh.attributes[1].values, (std::vector<float>{10, 11, 12, 13, 14}));  // untouched
    EXPECT_EQ(mesh.attributes[2].values, (std::vector<float>{5, 7}));
    // A face attribute that does not match the triangles is refused, not read out of bounds.
    mesh.attributes[2].values.pop_back();
    EXPECT_SCENE_ERROR_CONTAINING(dropDegenerateTriangles(mesh), "test mesh", "face_k",
                                  "1 values for 2 triangles");
}

TEST(MeshCleanup, ValidationChecksAttributes) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    Mesh mesh = twoTriangles();
    mesh.attributes.push_back(makeAttribute("vertex_w", false, 1, {1, 2, nan, 4}));
    EXPECT_SCENE_ERROR_CONTAINING(validateMeshData("m.ply", mesh), "m.ply",
                                  "vertex 2 has a NaN value in attribute 'vertex_w'");
    mesh.attributes[0] = makeAttribute("face_c", true, 3, {0, 0, 0, 1, -inf, 1});
    EXPECT_SCENE_ERROR_CONTAINING(validateMeshData("m.ply", mesh), "m.ply",
                                  "triangle 1 has a -Inf value in attribute 'face_c'");
    mesh.attributes[0] = makeAttribute("vertex_w", false, 2, {1, 2, 3});
    EXPECT_SCENE_ERROR_CONTAINING(validateMeshData("m.ply", mesh), "m.ply", "'vertex_w'",
                                  "3 values for 4 vertices of 2 floats");
    mesh.attributes[0] = makeAttribute("vertex_w", false, 5, std::vector<float>(20, 0.0f));
    EXPECT_SCENE_ERROR_CONTAINING(validateMeshData("m.ply", mesh), "'vertex_w'", "5 floats",
                                  "1 to 4");
    mesh.attributes[0] = makeAttribute("vertex_w", false, 0, {});
    EXPECT_SCENE_ERROR_CONTAINING(validateMeshData("m.ply", mesh), "'vertex_w'", "0 floats");
    mesh.attributes[0] = makeAttribute("vertex_w", false, 1, {1, 2, 3, 4});
    mesh.attributes.push_back(makeAttribute("face_w", true, 1, {1, 2}));
    validateMeshData("m.ply", mesh);  // valid; a face and a vertex attribute may share a stem
    mesh.attributes.push_back(makeAttribute("vertex_w", false, 4, std::vector<float>(16, 0.0f)));
    EXPECT_SCENE_ERROR_CONTAINING(validateMeshData("m.ply", mesh), "m.ply",
                                  "attribute 'vertex_w' already exists");
}

TEST(MeshCleanup, DropsTrianglesWithOverflowingArea) {
    Mesh mesh = twoTriangles();
    const float big = std::numeric_limits<float>::max();
    mesh.positions = {{-big, -big, 0}, {big, -big, 0}, {0, big, 0}, {0, 0, 0}};
    mesh.triangles = {{0, 1, 2}};
    // Double precision keeps this finite: it is a valid (huge) triangle.
    EXPECT_EQ(dropDegenerateTriangles(mesh), 0u);
}

TEST(MeshCleanup, OutOfRangeIndexThrowsInsteadOfReadingOutOfBounds) {
    Mesh mesh = twoTriangles();
    mesh.triangles.push_back({0, 1, 7});
    EXPECT_SCENE_ERROR_CONTAINING(dropDegenerateTriangles(mesh), "test mesh", "triangle 2",
                                  "index 7 out of range (4 vertices)");
}

TEST(MeshCleanup, ZeroNormalsAreRepairedFromAdjacentFaces) {
    Mesh mesh = twoTriangles();
    mesh.triangles = {{0, 1, 2}};
    mesh.normals = {{0, 0, 5}, {0, 0, 0}, {0, 3, 4}, {0, 0, 0}};
    EXPECT_EQ(normalizeShadingNormals(mesh), 2u);
    EXPECT_EQ(mesh.normals[0], glm::vec3(0, 0, 1));
    EXPECT_EQ(mesh.normals[1], glm::vec3(0, 0, 1));  // from the face (0, 1, 2)
    EXPECT_NEAR(mesh.normals[2].y, 0.6f, 1e-7f);
    EXPECT_NEAR(mesh.normals[2].z, 0.8f, 1e-7f);
    EXPECT_EQ(mesh.normals[3], glm::vec3(0, 0, 1));  // unused vertex: default
}

TEST(MeshCleanup, ValidationNamesVertexAndTriangle) {
    Mesh mesh = twoTriangles();
    mesh.positions[3].y = std::numeric_limits<float>::quiet_NaN();
    EXPECT_SCENE_ERROR_CONTAINING(validateMeshData("m.ply", mesh), "m.ply",
                                  "vertex 3 has a NaN coordinate");
    mesh = twoTriangles();
    mesh.uvs = {{0, 0}, {1, 0}, {0, std::numeric_limits<float>::infinity()}, {1, 1}};
    EXPECT_SCENE_ERROR_CONTAINING(validateMeshData("m.ply", mesh),
                                  "vertex 2 has a +Inf texture coordinate");
    mesh = twoTriangles();
    mesh.normals = {{0, 0, 1}};
    EXPECT_SCENE_ERROR_CONTAINING(validateMeshData("m.ply", mesh), "1 normals for 4 vertices");
    mesh = twoTriangles();
    mesh.triangles[1].z = 4;
    EXPECT_SCENE_ERROR_CONTAINING(validateMeshData("m.ply", mesh),
                                  "triangle 1 index 4 out of range (4 vertices)");
}

TEST(MeshCleanup, FinishSetsNameAndSource) {
    const MeshReadResult result = finishReadMesh("/some/dir/thing.ply", twoTriangles(), 5);
    EXPECT_EQ(result.mesh.name, "test mesh");  // kept when set
    EXPECT_EQ(result.mesh.source.file, "/some/dir/thing.ply");
    EXPECT_EQ(result.droppedDegenerateTriangles, 6u);  // 1 collinear + 5 from the reader
    Mesh unnamed = twoTriangles();
    unnamed.name.clear();
    EXPECT_EQ(finishReadMesh("/some/dir/thing.ply", unnamed).mesh.name, "thing.ply");
    EXPECT_TRUE(result.warnings.empty());
    const MeshReadResult warned =
        finishReadMesh("/some/dir/thing.ply", twoTriangles(), 0, {"thing.ply:3: one", "two"});
    EXPECT_EQ(warned.warnings, (std::vector<std::string>{"thing.ply:3: one", "two"}));
}

}  // namespace
}  // namespace pg
