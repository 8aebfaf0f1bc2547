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
}

}  // namespace
}  // namespace pg
