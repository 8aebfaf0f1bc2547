// <shape> elements: mesh files (obj, ply), built-in shapes with to_world, sphere center/radius,
// flip_normals and face_normals, and the errors of bad shapes.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "loader_test_helpers.h"
#include "scenes/mitsuba/shape_builder.h"

namespace pg::loader_test {
namespace {

using ::testing::HasSubstr;


glm::vec3 boundsMin(const Mesh& mesh) {
    glm::vec3 m(INFINITY);
    for (const glm::vec3& p : mesh.positions) m = glm::min(m, p);
    return m;
}
glm::vec3 boundsMax(const Mesh& mesh) {
    glm::vec3 m(-INFINITY);
    for (const glm::vec3& p : mesh.positions) m = glm::max(m, p);
    return m;
}

constexpr const char* kQuadObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n";

TEST(Shapes, ObjIsTransformedAndGetsComputedNormalsAndFlippedV) {
    TemporaryFolder folder;
    folder.write("meshes/quad.obj", kQuadObj);
    std::string xml = sceneXml(
        "<shape type=\"obj\" id=\"quad\"><string name=\"filename\" value=\"meshes/quad.obj\"/>"
        "<transform name=\"toWorld\"><scale value=\"2\"/><translate z=\"3\"/></transform></shape>", "0.6.0");
    Scene scene = loadMitsubaSceneFromString(xml, folder.path("scene.xml"));
    ASSERT_EQ(scene.meshes.size(), 1u);
    const Mesh& mesh = scene.meshes[0];
    EXPECT_EQ(mesh.name, "quad");
    EXPECT_EQ(mesh.triangles.size(), 2u);
    EXPECT_EQ(boundsMax(mesh), glm::vec3(2, 2, 3));
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    for (const glm::vec3& n : mesh.normals) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
    ASSERT_EQ(mesh.uvs.size(), mesh.positions.size());
    for (size_t i = 0; i < mesh.positions.size(); ++i)  // Mitsuba flips OBJ v by default
        EXPECT_FLOAT_EQ(mesh.uvs[i].y, 1.0f - mesh.positions[i].y / 2.0f);
}

TEST(Shapes, PlyFileFaceNormalsAndFlipNormals) {
    TemporaryFolder folder;
    folder.write("tri.ply",
                 "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                 "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                 "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                 "0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n");
    std::string xml = sceneXml(
        "<shape type=\"ply\"><string name=\"filename\" value=\"tri.ply\"/>"
        "<boolean name=\"face_normals\" value=\"true\"/></shape>\n"
        "<shape type=\"ply\"><string name=\"filename\" value=\"tri.ply\"/>"
        "<boolean name=\"flip_normals\" value=\"true\"/></shape>");
    Scene scene = loadMitsubaSceneFromString(xml, folder.path("scene.xml"));
    ASSERT_EQ(scene.meshes.size(), 2u);
    EXPECT_TRUE(scene.meshes[0].normals.empty());
    EXPECT_NEAR(faceNormal(scene.meshes[0], 0).z, 1.0f, 1e-6f);
    EXPECT_NEAR(faceNormal(scene.meshes[1], 0).z, -1.0f, 1e-6f);
    for (const glm::vec3& n : scene.meshes[1].normals) EXPECT_NEAR(n.z, -1.0f, 1e-6f);
}

TEST(Shapes, MissingOrBrokenMeshFilesNameTheShape) {
    std::string missing = loadError("<shape type=\"obj\">\n<string name=\"filename\" value=\"nope.obj\"/>\n</shape>");
    EXPECT_THAT(missing, HasSubstr("test.xml:3"));
    EXPECT_THAT(missing, HasSubstr("filename"));
    EXPECT_THAT(missing, HasSubstr("nope.obj"));
    TemporaryFolder folder;
    folder.write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 nan\nf 1 2 3\n");
    folder.write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    folder.write("truncated.serialized", "\x1c\x04");
    folder.write("truncated.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
    folder.write("folder.obj/placeholder", "");  // a directory where a mesh should be
    folder.write("faceless.obj", "v 0 0 0\n");
    for (const char* shape : {"<shape type=\"obj\"><string name=\"filename\" value=\"bad.obj\"/></shape>",
                              "<shape type=\"obj\"><string name=\"filename\" value=\"range.obj\"/></shape>",
                              "<shape type=\"serialized\"><string name=\"filename\" value=\"truncated.serialized\"/></shape>",
                              "<shape type=\"ply\"><string name=\"filename\" value=\"truncated.ply\"/></shape>",
                              "<shape type=\"obj\"><string name=\"filename\" value=\"folder.obj\"/></shape>",
                              "<shape type=\"obj\"><string name=\"filename\" value=\"faceless.obj\"/></shape>"}) {
        try {
            loadMitsubaSceneFromString(sceneXml(shape), folder.path("scene.xml"));
            ADD_FAILURE() << "loaded " << shape;
        } catch (const SceneError& error) {
            EXPECT_THAT(error.what(), HasSubstr("scene.xml:2")) << shape;
        }
    }
    EXPECT_THAT(loadError("<shape type=\"obj\"/>"), HasSubstr("filename"));
    // An OBJ whose only triangle has zero area loads as nothing, and says so.
    folder.write("degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
    Scene empty = loadMitsubaSceneFromString(
        sceneXml("<shape type=\"obj\"><string name=\"filename\" value=\"degenerate.obj\"/></shape>"),
        folder.path("scene.xml"));
    EXPECT_TRUE(empty.meshes.empty());
    EXPECT_EQ(countWarningsContaining(empty, "zero-area"), 1) << allWarnings(empty);
    EXPECT_EQ(countWarningsContaining(empty, "no triangles"), 1) << allWarnings(empty);
}

TEST(Shapes, BuiltinsWithToWorld) {
    Scene scene = load(
        "<shape type=\"rectangle\"><transform name=\"to_world\"><rotate x=\"1\" angle=\"-90\"/>"
        "<translate y=\"5\"/></transform></shape>\n"
        "<shape type=\"cube\"><transform name=\"to_world\"><scale value=\"0.5\"/></transform></shape>\n"
        "<shape type=\"disk\"/>");
    ASSERT_EQ(scene.meshes.size(), 3u);
    // The rectangle now faces +y at height 5.
    EXPECT_NEAR(faceNormal(scene.meshes[0], 0).y, 1.0f, 1e-5f);
    EXPECT_NEAR(boundsMin(scene.meshes[0]).y, 5.0f, 1e-5f);
    for (const glm::vec3& n : scene.meshes[0].normals) EXPECT_NEAR(n.y, 1.0f, 1e-5f);
    EXPECT_EQ(boundsMax(scene.meshes[1]), glm::vec3(0.5f));
    EXPECT_EQ(scene.meshes[2].name, "disk@test.xml:4");
}

TEST(Shapes, SpheresUnderSimilaritiesKeepTheirAnalyticCentreAndRadius) {
    // What the sphere lights' solid-angle sampling needs: centre and radius in world space,
    // only while the shape is still a sphere with outward normals.
    Scene scene = load(
        "<shape type=\"sphere\"><point name=\"center\" x=\"1\" y=\"2\" z=\"3\"/><float name=\"radius\" value=\"0.5\"/>"
        "<transform name=\"to_world\"><rotate y=\"1\" angle=\"30\"/><scale value=\"2\"/><translate x=\"10\"/></transform></shape>\n"
        "<shape type=\"sphere\"><transform name=\"to_world\"><scale x=\"1\" y=\"2\" z=\"1\"/></transform></shape>\n"
        "<shape type=\"sphere\"><boolean name=\"flip_normals\" value=\"true\"/></shape>\n"
        "<shape type=\"cube\"/>");
    ASSERT_EQ(scene.meshes.size(), 4u);
    const Mesh& similar = scene.meshes[0];
    ASSERT_TRUE(similar.analyticSphere);
    EXPECT_NEAR(similar.sphereRadius, 1.0f, 1e-5f);
    for (size_t i = 0; i < similar.positions.size(); i += 53)
        EXPECT_NEAR(glm::length(similar.positions[i] - similar.sphereCenter), similar.sphereRadius, 1e-4f);
    EXPECT_FALSE(scene.meshes[1].analyticSphere);  // an ellipsoid
    EXPECT_FALSE(scene.meshes[2].analyticSphere);  // emits inwards
    EXPECT_FALSE(scene.meshes[3].analyticSphere);
}

TEST(Shapes, SphereCenterRadiusThenToWorld) {
    Scene scene = load(
        "<shape type=\"sphere\"><point name=\"center\" x=\"1\" y=\"2\" z=\"3\"/><float name=\"radius\" value=\"0.5\"/>"
        "<transform name=\"to_world\"><translate x=\"10\"/></transform></shape>");
    const Mesh& mesh = scene.meshes[0];
    glm::vec3 lo = boundsMin(mesh), hi = boundsMax(mesh);
    glm::vec3 center = (lo + hi) * 0.5f;
    EXPECT_NEAR(center.x, 11.0f, 1e-4f);
    EXPECT_NEAR(center.y, 2.0f, 1e-4f);
    EXPECT_NEAR(center.z, 3.0f, 1e-4f);
    EXPECT_NEAR(hi.z - lo.z, 1.0f, 1e-4f);
    for (size_t i = 0; i < mesh.positions.size(); i += 97) {
        glm::vec3 radial = mesh.positions[i] - glm::vec3(11, 2, 3);
        EXPECT_NEAR(glm::length(radial), 0.5f, 1e-4f);
        EXPECT_GT(glm::dot(mesh.normals[i], radial), 0.0f);
    }
    EXPECT_THAT(loadError("<shape type=\"sphere\">\n<float name=\"radius\" value=\"0\"/>\n</shape>"),
                HasSubstr("test.xml:3"));
}

TEST(Shapes, UnsupportedAndAmbiguousShapes) {
    std::string message = loadError("<shape type=\"linearcurve\"/>");
    EXPECT_THAT(message, HasSubstr("test.xml:2"));
    EXPECT_THAT(message, HasSubstr("linearcurve"));
    EXPECT_THAT(message, HasSubstr("disk, cylinder"));
    EXPECT_THAT(loadError("<shape type=\"cube\"><bsdf type=\"diffuse\"/><bsdf type=\"diffuse\"/></shape>"),
                HasSubstr("more than one bsdf"));
    EXPECT_THAT(loadError("<shape type=\"cube\"><transform name=\"to_world\"><scale value=\"0\"/></transform></shape>"),
                HasSubstr("singular"));
    EXPECT_THAT(loadError("<shape type=\"cube\"><ref name=\"interior\" id=\"m\"/></shape><bsdf type=\"diffuse\" id=\"m\"/>"),
                HasSubstr("test.xml:2: shape 'cube': parameter 'interior': does not refer to a <medium>"));
}

TEST(Shapes, ComputedNormalsAreAngleWeighted) {
    // A unit cube corner shared by three faces gets the diagonal direction.
    Mesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}};  // outward normals -z, -y, -x
    std::vector<glm::vec3> normals = mitsuba::computeVertexNormals(mesh);
    glm::vec3 expected = -glm::normalize(glm::vec3(1, 1, 1));
    EXPECT_NEAR(glm::length(normals[0] - expected), 0.0f, 1e-5f);
}

}  // namespace
}  // namespace pg::loader_test
