// OBJ reader: quads and polygons fanned, negative (relative) indices, missing normals, vertex
// unification across v/vt/vn, and errors that name the line.
#include <gtest/gtest.h>

#include "io_test_files.h"
#include "scenes/io/mesh_io.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

using io_test::TempDirTest;

class ObjReaderTest : public TempDirTest {};

TEST_F(ObjReaderTest, QuadWithNegativeIndicesAndNoNormals) {
    const std::string file = writeFile("quad.obj",
                                       "# a unit quad\n"
                                       "mtllib nothing.mtl\n"
                                       "o quad\n"
                                       "v 0 0 0\n"
                                       "v 1 0 0\n"
                                       "v 1 1 0\n"
                                       "v 0 1 0 1.0\n"
                                       "vt 0 0\n"
                                       "vt 1 0\n"
                                       "vt 1 1\n"
                                       "vt 0 1 0\n"
                                       "usemtl white\n"
                                       "s off\n"
                                       "f -4/-4 -3/-3 -2/-2 -1/-1\r\n");
    const MeshReadResult result = readObj(file);
    const Mesh& mesh = result.mesh;
    ASSERT_EQ(mesh.positions.size(), 4u);
    EXPECT_TRUE(mesh.normals.empty());
    ASSERT_EQ(mesh.uvs.size(), 4u);
    ASSERT_EQ(mesh.triangles.size(), 2u);
    EXPECT_EQ(mesh.triangles[0], glm::uvec3(0, 1, 2));
    EXPECT_EQ(mesh.triangles[1], glm::uvec3(0, 2, 3));
    EXPECT_EQ(mesh.positions[2], glm::vec3(1, 1, 0));
    EXPECT_EQ(mesh.uvs[3], glm::vec2(0, 1));
    EXPECT_EQ(result.droppedDegenerateTriangles, 0u);
    EXPECT_EQ(mesh.name, "quad.obj");
}

TEST_F(ObjReaderTest, CornersWithDifferentNormalsBecomeSeparateVertices) {
    // Two faces of a cube's corner share position 1 but not its normal.
    const std::string file = writeFile("corner.obj",
                                       "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 1 0 1\n"
                                       "vn 0 0 -3\nvn 1 0 0\n"
                                       "f 1//1 2//1 3//1\n"
                                       "f 2//2 4//2 3//2\n");
    const Mesh mesh = readObj(file).mesh;
    ASSERT_EQ(mesh.positions.size(), 6u);  // 3 + 3: no corner shares (position, normal)
    ASSERT_EQ(mesh.normals.size(), 6u);
    EXPECT_TRUE(mesh.uvs.empty());
    EXPECT_EQ(mesh.normals[0], glm::vec3(0, 0, -1));  // normalised
    EXPECT_EQ(mesh.normals[3], glm::vec3(1, 0, 0));
    EXPECT_EQ(mesh.positions[3], mesh.positions[1]);
}

TEST_F(ObjReaderTest, SharedCornersAreMergedAndPartialUvsDropped) {
    // Pentagon (fanned to 3 triangles) sharing vertices; only one face corner has a uv, so uvs
    // are dropped for the whole mesh; positive forward references are allowed.
    const std::string file = writeFile("pentagon.obj",
                                       "f 1 2 3 4 5\n"
                                       "f 1/1 5 6\n"
                                       "v 0 0 0\nv 2 0 0\nv 3 2 0\nv 1 3 0\nv -1 2 0\nv -2 0 0\n"
                                       "vt 0.5 0.5\n");
    const MeshReadResult result = readObj(file);
    EXPECT_EQ(result.mesh.positions.size(), 6u);
    EXPECT_TRUE(result.mesh.uvs.empty());
    ASSERT_EQ(result.mesh.triangles.size(), 4u);
    EXPECT_EQ(result.mesh.triangles[2], glm::uvec3(0, 3, 4));
    EXPECT_EQ(result.mesh.triangles[3], glm::uvec3(0, 4, 5));
}

TEST_F(ObjReaderTest, IndexErrorsNameTheLine) {
    const std::string vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
    EXPECT_SCENE_ERROR_CONTAINING(readObj(writeFile("range.obj", vertices + "f 1 2 3\nf 1 2 99\n")),
                                  "range.obj:6", "face vertex index 99 out of range (4 vertices)");
    EXPECT_SCENE_ERROR_CONTAINING(readObj(writeFile("rel.obj", vertices + "f -1 -2 -9\n")),
                                  "rel.obj:5", "index -9 out of range");
    EXPECT_SCENE_ERROR_CONTAINING(readObj(writeFile("zero.obj", vertices + "f 0 1 2\n")),
                                  "zero.obj:5", "index 0");
    EXPECT_SCENE_ERROR_CONTAINING(readObj(writeFile("vt.obj", vertices + "vt 0 0\nf 1/1 2/2 3/1\n")),
                                  "vt.obj:6", "texture coordinate index 2 out of range");
    EXPECT_SCENE_ERROR_CONTAINING(readObj(writeFile("word.obj", vertices + "f 1 two 3\n")),
                                  "word.obj:5", "invalid vertex index 'two'");
}

TEST_F(ObjReaderTest, BadNumbersAndNonFiniteValuesNameTheLine) {
    EXPECT_SCENE_ERROR_CONTAINING(readObj(writeFile("nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n")),
                                  "nan.obj:2", "vertex 2 has a NaN component");
    EXPECT_SCENE_ERROR_CONTAINING(readObj(writeFile("inf.obj", "v 0 0 0\nvn inf 0 0\n")),
                                  "inf.obj:2", "normal 1 has an infinite component");
    EXPECT_SCENE_ERROR_CONTAINING(readObj(writeFile("abc.obj", "v 0 abc 0\n")), "abc.obj:1",
                                  "invalid vertex coordinate 'abc'");
    EXPECT_SCENE_ERROR_CONTAINING(readObj(writeFile("short.obj", "v 0 0\n")), "short.obj:1",
                                  "missing vertex coordinate");
    EXPECT_SCENE_ERROR_CONTAINING(readObj(writeFile("faceless.obj", "v 0 0 0\n")), "faceless.obj",
                                  "no faces");
    EXPECT_SCENE_ERROR_CONTAINING(readObj(path("missing.obj")), "missing.obj", "cannot open");
}

TEST_F(ObjReaderTest, DegenerateFacesAreDroppedAndCounted) {
    const std::string file = writeFile("degenerate.obj",
                                       "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\n"
                                       "f 1 2 3\n"
                                       "f 1 2 4\n"   // collinear
                                       "f 1 1 3\n"   // repeated vertex
                                       "f 1 2\n");   // not a polygon
    const MeshReadResult result = readObj(file);
    EXPECT_EQ(result.mesh.triangles.size(), 1u);
    EXPECT_EQ(result.droppedDegenerateTriangles, 3u);
}

}  // namespace
}  // namespace pg
