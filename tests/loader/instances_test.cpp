// <shape type="shapegroup"> and <shape type="instance"> (Mitsuba 0.6 and 3), kept instanced by
// the loader: the first instance of a group places its shapes once in the group's space
// (Scene::instanceGroups), every instance adds its to_world (Scene::instances), composed after
// the shapes' own; the group renders nothing by itself. Written out by flattenInstances
// (scenes/instances.h): positions, normals, windings and analytic spheres of the copies, shared
// materials; references by name, and the errors Mitsuba gives (no group, something else given
// to an instance, emitters and sensors in a group, nested instancing, cycles).
#include "scenes/instances.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "loader_test_helpers.h"

namespace pg::loader_test {
namespace {

using ::testing::HasSubstr;


// A group of a rectangle moved up by 1 (diffuse) and a sphere of radius 0.5 (the bsdf "metal").
constexpr const char* kGroup =
    "<bsdf type=\"conductor\" id=\"metal\"/>\n"
    "<shape type=\"shapegroup\" id=\"g\">\n"
    "  <shape type=\"rectangle\"><transform name=\"to_world\"><translate z=\"1\"/></transform>\n"
    "    <bsdf type=\"diffuse\"/></shape>\n"
    "  <shape type=\"sphere\"><float name=\"radius\" value=\"0.5\"/><ref id=\"metal\"/></shape>\n"
    "</shape>\n";

// The meshes the world draws, in order: the scene's own and then, per instance, its copies
// (flattenInstances' order, the emptied group meshes left out).
std::vector<Mesh> worldMeshes(const Scene& scene) {
    std::vector<Mesh> meshes;
    for (Mesh& mesh : flattenInstances(scene).meshes)
        if (isWorldMesh(mesh) && !mesh.triangles.empty()) meshes.push_back(std::move(mesh));
    return meshes;
}

// Within a few float roundings: a group's shapes are placed in the group's space and then by
// the instance (two transforms, as in Mitsuba), a shape written out by the product of both.
void expectNear(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b,
                const std::string& what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    for (size_t i = 0; i < a.size(); ++i)
        for (int axis = 0; axis < 3; ++axis)
            EXPECT_NEAR(a[i][axis], b[i][axis], 1e-6f * (1.0f + std::fabs(b[i][axis])))
                << what << " " << i;
}

void expectSameMesh(const Mesh& a, const Mesh& b, const std::string& what) {
    expectNear(a.positions, b.positions, what + " positions");
    expectNear(a.normals, b.normals, what + " normals");
    EXPECT_EQ(a.uvs, b.uvs) << what;
    EXPECT_EQ(a.triangles, b.triangles) << what;
    EXPECT_EQ(a.analyticSphere, b.analyticSphere) << what;
    expectNear({a.sphereCenter}, {b.sphereCenter}, what + " centre");
    EXPECT_NEAR(a.sphereRadius, b.sphereRadius, 1e-6f * b.sphereRadius) << what;
}

TEST(Instances, AGroupOfTwoShapesInstancedTwice) {
    const Scene scene = load(std::string(kGroup) +
                             "<shape type=\"instance\" id=\"a\"><ref id=\"g\"/></shape>\n"
                             "<shape type=\"instance\" id=\"b\"><ref id=\"g\"/>\n"
                             "  <transform name=\"to_world\"><scale value=\"2\"/>"
                             "<translate x=\"10\"/></transform></shape>");
    // One copy of the group's two meshes, in its space, and two placements of it.
    ASSERT_EQ(scene.meshes.size(), 2u);
    ASSERT_EQ(scene.instanceGroups.size(), 1u);
    EXPECT_EQ(scene.instanceGroups[0].name, "g");
    EXPECT_EQ(scene.instanceGroups[0].meshes, (std::vector<int32_t>{0, 1}));
    EXPECT_EQ(scene.meshes[0].group, 0);
    EXPECT_EQ(scene.meshes[1].group, 0);
    ASSERT_EQ(scene.instances.size(), 2u);
    EXPECT_EQ(scene.instances[0].name, "a");
    EXPECT_EQ(scene.instances[1].group, 0);
    EXPECT_EQ(scene.instances[1].toWorld[3], glm::vec4(10, 0, 0, 1));
    EXPECT_NO_THROW(validateScene(scene));

    const std::vector<Mesh> world = worldMeshes(scene);
    ASSERT_EQ(world.size(), 4u);
    EXPECT_EQ(world[0].name, "a/rectangle@test.xml:4");
    EXPECT_EQ(world[3].name, "b/sphere@test.xml:6");
    // The materials are the group's, shared by the instances: diffuse and "metal".
    EXPECT_EQ(scene.materials.size(), 2u);
    EXPECT_EQ(world[0].material, world[2].material);
    EXPECT_EQ(world[1].material, world[3].material);
    EXPECT_NE(world[0].material, world[1].material);
    EXPECT_EQ(scene.materials[size_t(world[1].material)].name, "metal");

    // The instance's to_world applies after the shape's own: 2 (p + (0, 0, 1)) + (10, 0, 0),
    // exactly (dyadic numbers).
    const Mesh& rectangle = world[2];
    ASSERT_EQ(rectangle.positions.size(), world[0].positions.size());
    for (size_t i = 0; i < rectangle.positions.size(); ++i) {
        const glm::vec3 p = world[0].positions[i];
        EXPECT_EQ(p.z, 1.0f);
        EXPECT_EQ(rectangle.positions[i], 2.0f * p + glm::vec3(10, 0, 0));
    }
    EXPECT_EQ(rectangle.normals, world[0].normals);  // a uniform scale keeps them
    for (const glm::vec3& n : rectangle.normals) EXPECT_EQ(n, glm::vec3(0, 0, 1));
    EXPECT_EQ(rectangle.uvs, world[0].uvs);
    EXPECT_EQ(faceNormal(rectangle, 0), glm::vec3(0, 0, 1));
    const Mesh& sphere = world[3];
    EXPECT_EQ(sphere.normals, world[1].normals);
    EXPECT_TRUE(sphere.analyticSphere);
    EXPECT_EQ(sphere.sphereCenter, glm::vec3(10, 0, 0));
    EXPECT_EQ(sphere.sphereRadius, 1.0f);
    EXPECT_EQ(world[1].sphereRadius, 0.5f);

    // The same shapes written out with the composed transforms give the same meshes (up to
    // rounding).
    const Scene direct = load(
        "<bsdf type=\"conductor\" id=\"metal\"/>\n"
        "<shape type=\"rectangle\"><transform name=\"to_world\"><translate z=\"1\"/></transform>"
        "<bsdf type=\"diffuse\"/></shape>\n"
        "<shape type=\"sphere\"><float name=\"radius\" value=\"0.5\"/><ref id=\"metal\"/></shape>\n"
        "<shape type=\"rectangle\"><transform name=\"to_world\"><translate z=\"1\"/>"
        "<scale value=\"2\"/><translate x=\"10\"/></transform><bsdf type=\"diffuse\"/></shape>\n"
        "<shape type=\"sphere\"><float name=\"radius\" value=\"0.5\"/><ref id=\"metal\"/>"
        "<transform name=\"to_world\"><scale value=\"2\"/><translate x=\"10\"/></transform></shape>");
    ASSERT_EQ(direct.meshes.size(), 4u);
    for (size_t i = 0; i < 4; ++i) expectSameMesh(world[i], direct.meshes[i], std::to_string(i));
}

// Under any transform (a rotation, a non-uniform scale), the copy of a shape without its own
// to_world is that shape written with the instance's to_world: positions by the matrix,
// normals by its inverse transpose.
TEST(Instances, CopiesAreTheShapesWrittenWithTheInstancesTransform) {
    const std::string transform =
        "<transform name=\"to_world\"><scale x=\"1\" y=\"3\" z=\"0.5\"/>"
        "<rotate x=\"1\" y=\"2\" z=\"0.3\" angle=\"37\"/><translate x=\"0.25\" y=\"-4\"/></transform>";
    const Scene instanced = load(
        "<shape type=\"shapegroup\" id=\"g\"><shape type=\"sphere\"/><shape type=\"cube\"/>"
        "<shape type=\"cylinder\"><float name=\"radius\" value=\"0.3\"/></shape></shape>\n"
        "<shape type=\"instance\"><ref id=\"g\"/>" + transform + "</shape>");
    const Scene direct = load("<shape type=\"sphere\">" + transform + "</shape>\n"
                              "<shape type=\"cube\">" + transform + "</shape>\n"
                              "<shape type=\"cylinder\"><float name=\"radius\" value=\"0.3\"/>" +
                              transform + "</shape>");
    const std::vector<Mesh> world = worldMeshes(instanced);
    ASSERT_EQ(world.size(), 3u);
    ASSERT_EQ(direct.meshes.size(), 3u);
    for (size_t i = 0; i < 3; ++i) expectSameMesh(world[i], direct.meshes[i], std::to_string(i));
    EXPECT_FALSE(world[0].analyticSphere);  // not a similarity
    // The normals follow the inverse transpose: still perpendicular to the transformed surface.
    const Mesh& cube = world[1];
    for (size_t t = 0; t < cube.triangles.size(); ++t)
        EXPECT_NEAR(glm::dot(faceNormal(cube, t), cube.normals.empty()
                                                      ? faceNormal(cube, t)
                                                      : cube.normals[cube.triangles[t].x]),
                    1.0f, 1e-5f);
}

// A mirroring to_world on an instance swaps the winding: the geometric normal stays the one
// the transform gives the shape's own (Mitsuba transforms the group's normals as normals),
// where a shape written with that to_world keeps its winding (Mitsuba's meshes take their face
// normals from the transformed vertices).
TEST(Instances, AMirroringTransformFlipsTheWinding) {
    const std::string mirror = "<transform name=\"to_world\"><scale x=\"-1\"/></transform>";
    const Scene scene = load(
        "<shape type=\"shapegroup\" id=\"g\"><shape type=\"rectangle\"/>"
        "<shape type=\"sphere\"><point name=\"center\" x=\"3\" y=\"0\" z=\"0\"/></shape></shape>\n"
        "<shape type=\"instance\"><ref id=\"g\"/>" + mirror + "</shape>\n"
        "<shape type=\"rectangle\">" + mirror + "</shape>");
    ASSERT_EQ(scene.instances.size(), 1u);
    EXPECT_TRUE(scene.instances[0].mirrors);
    const std::vector<Mesh> world = worldMeshes(scene);
    ASSERT_EQ(world.size(), 3u);  // the rectangle written out, then the instance's two copies
    const Mesh& rectangle = world[1];
    for (size_t t = 0; t < rectangle.triangles.size(); ++t)
        EXPECT_EQ(faceNormal(rectangle, t), glm::vec3(0, 0, 1));
    for (const glm::vec3& n : rectangle.normals) EXPECT_EQ(n, glm::vec3(0, 0, 1));
    EXPECT_EQ(faceNormal(world[0], 0), glm::vec3(0, 0, -1));  // written out: not swapped
    EXPECT_EQ(world[0].positions, rectangle.positions);
    // The mirrored sphere still faces outwards and keeps its analytic centre and radius.
    const Mesh& sphere = world[2];
    EXPECT_TRUE(sphere.analyticSphere);
    EXPECT_EQ(sphere.sphereCenter, glm::vec3(-3, 0, 0));
    EXPECT_EQ(sphere.sphereRadius, 1.0f);
    for (size_t t = 0; t < sphere.triangles.size(); ++t) {
        const glm::uvec3& tri = sphere.triangles[t];
        const glm::vec3 centroid =
            (sphere.positions[tri.x] + sphere.positions[tri.y] + sphere.positions[tri.z]) / 3.0f;
        EXPECT_GT(glm::dot(faceNormal(sphere, t), centroid - sphere.sphereCenter), 0.0f) << t;
        EXPECT_GT(glm::dot(sphere.normals[tri.x], sphere.positions[tri.x] - sphere.sphereCenter), 0.0f);
    }
}

TEST(Instances, FlipAndFaceNormalsOfTheGroupsShapesAndTheLegacyDialect) {
    const Scene scene = load(
        "<shape type=\"shapegroup\" id=\"g\">"
        "<shape type=\"rectangle\"><boolean name=\"flipNormals\" value=\"true\"/></shape>"
        "<shape type=\"sphere\"><boolean name=\"faceNormals\" value=\"true\"/></shape></shape>\n"
        "<shape type=\"instance\"><ref id=\"g\"/><transform name=\"toWorld\">"
        "<translate z=\"5\"/></transform></shape>", {}, "0.6.0");
    const std::vector<Mesh> world = worldMeshes(scene);
    ASSERT_EQ(world.size(), 2u);
    EXPECT_EQ(faceNormal(world[0], 0), glm::vec3(0, 0, -1));
    for (const glm::vec3& n : world[0].normals) EXPECT_EQ(n, glm::vec3(0, 0, -1));
    for (const glm::vec3& p : world[0].positions) EXPECT_EQ(p.z, 5.0f);
    EXPECT_TRUE(world[1].normals.empty());
    EXPECT_EQ(world[1].sphereCenter, glm::vec3(0, 0, 5));
}

// The group may be given by a named <ref>, nested in the instance, or declared after it.
TEST(Instances, ReferencesByNameNestedGroupsAndForwardReferences) {
    const Scene scene = load(
        "<shape type=\"instance\"><ref name=\"shapegroup\" id=\"g\"/></shape>\n"
        "<shape type=\"instance\"><shape type=\"shapegroup\"><shape type=\"disk\"/></shape></shape>\n"
        "<shape type=\"shapegroup\" id=\"g\"><shape type=\"cube\"/></shape>");
    ASSERT_EQ(scene.instanceGroups.size(), 2u);
    const std::vector<Mesh> world = worldMeshes(scene);
    ASSERT_EQ(world.size(), 2u);
    EXPECT_EQ(world[0].triangles.size(), 12u);
    EXPECT_THAT(world[1].name, HasSubstr("disk@"));
    EXPECT_TRUE(scene.warnings.empty()) << allWarnings(scene);
}

// A group no instance places renders nothing (as in Mitsuba), with a warning; it is still
// built, so its errors stop the load as Mitsuba's do.
TEST(Instances, UnreferencedGroupsRenderNothing) {
    const Scene scene = load("<shape type=\"shapegroup\" id=\"g\"><shape type=\"cube\">"
                             "<bsdf type=\"plastic\"/></shape></shape>\n"
                             "<shape type=\"disk\"/>");
    ASSERT_EQ(scene.meshes.size(), 1u);
    EXPECT_EQ(scene.materials.size(), 1u);  // the disk's default diffuse only
    EXPECT_EQ(countWarningsContaining(scene, "no instance refers to this shapegroup"), 1)
        << allWarnings(scene);
    EXPECT_THAT(loadError("<shape type=\"shapegroup\">\n<shape type=\"teapot\"/></shape>"),
                HasSubstr("test.xml:3: shape 'teapot': unsupported shape type"));
}

// However many instances there are, the group's meshes are held once: the scene's mesh data
// stay what one copy needs, where the flattened scene grows with the instances.
TEST(Instances, ManyInstancesHoldOneCopyOfTheirGroup) {
    std::string body =
        "<shape type=\"shapegroup\" id=\"g\"><shape type=\"sphere\"/>"
        "<shape type=\"cube\"/></shape>\n";
    for (int i = 0; i < 100; ++i)
        body +=
            "<shape type=\"instance\"><ref id=\"g\"/><transform name=\"to_world\">"
            "<translate x=\"" +
            std::to_string(3 * i) + "\"/></transform></shape>\n";
    const Scene scene = load(body);
    ASSERT_EQ(scene.meshes.size(), 2u);
    ASSERT_EQ(scene.instances.size(), 100u);
    const MeshDataSize held = meshDataSize(scene);
    const MeshDataSize flattened = flattenedMeshDataSize(scene);
    const size_t groupTriangles =
        scene.meshes[0].triangles.size() + scene.meshes[1].triangles.size();
    EXPECT_EQ(held.triangles, groupTriangles);
    EXPECT_EQ(flattened.triangles, 100 * groupTriangles);
    EXPECT_EQ(flattened.bytes, 100 * held.bytes);
    EXPECT_EQ(meshDataSize(flattenInstances(scene)).bytes, flattened.bytes);
    EXPECT_TRUE(scene.warnings.empty()) << allWarnings(scene);
}

// validateScene holds instancing to its invariants: groups and meshes name each other, no
// emitter in a group, instances place an existing group by a finite, invertible transform.
TEST(Instances, ValidationRefusesBrokenInstancing) {
    const Scene good =
        load(std::string(kGroup) + "<shape type=\"instance\" id=\"a\"><ref id=\"g\"/></shape>");
    ASSERT_NO_THROW(validateScene(good));
    auto errorOf = [](const Scene& scene) {
        try {
            validateScene(scene);
        } catch (const SceneError& error) {
            return std::string(error.what());
        }
        return std::string();
    };
    Scene scene = good;
    scene.instances[0].group = 3;
    EXPECT_THAT(errorOf(scene), HasSubstr("instance 0 'a': instance group index 3 out of range"));
    scene = good;
    scene.instances[0] = makeInstance(0, glm::mat4(0.0f), "a", {});
    EXPECT_THAT(errorOf(scene), HasSubstr("to_world is singular"));
    scene = good;
    scene.instances[0].toWorld[3][0] = NAN;
    EXPECT_THAT(errorOf(scene), HasSubstr("to_world is not finite"));
    scene = good;
    scene.instances[0].mirrors = true;
    EXPECT_THAT(errorOf(scene), HasSubstr("mirrors does not match"));
    scene = good;
    scene.meshes[1].group = kNone;
    EXPECT_THAT(errorOf(scene),
                HasSubstr("instance group 0 'g': mesh 1 is out of range or not in this group"));
    scene = good;
    scene.instanceGroups[0].meshes = {0};
    EXPECT_THAT(errorOf(scene), HasSubstr("instance group 0 does not list this mesh"));
    scene = good;
    Emitter area;
    area.mesh = 0;
    scene.meshes[0].emitter = scene.addEmitter(area);
    EXPECT_THAT(errorOf(scene), HasSubstr("an area emitter cannot be in an instance group"));
}

TEST(Instances, ErrorsNameTheFileAndLine) {
    EXPECT_THAT(loadError("<shape type=\"instance\">\n</shape>"),
                HasSubstr("test.xml:2: shape 'instance': refers to no shapegroup"));
    EXPECT_THAT(loadError("<bsdf type=\"diffuse\" id=\"white\"/>\n"
                          "<shape type=\"instance\">\n<ref id=\"white\"/></shape>"),
                HasSubstr("test.xml:4: shape 'instance': <ref id=\"white\"> (test.xml:2) is <bsdf "
                          "type=\"diffuse\">, not a shapegroup"));
    EXPECT_THAT(loadError("<shape type=\"cube\" id=\"box\"/>\n"
                          "<shape type=\"instance\"><ref id=\"box\"/></shape>"),
                HasSubstr("is <shape type=\"cube\">, not a shapegroup"));
    EXPECT_THAT(loadError("<shape type=\"instance\"><ref id=\"nothing\"/></shape>"),
                HasSubstr("no object with this id"));
    const std::string group = "<shape type=\"shapegroup\" id=\"g\"><shape type=\"cube\"/></shape>\n";
    EXPECT_THAT(loadError(group + "<shape type=\"instance\"><ref id=\"g\"/>\n"
                                  "<emitter type=\"area\"><rgb name=\"radiance\" value=\"1\"/>"
                                  "</emitter></shape>"),
                HasSubstr("test.xml:4: shape 'instance': nested <emitter> is <emitter type=\"area\">, "
                          "not a shapegroup"));
    // Mitsuba 3 refuses a bsdf on an instance; Mitsuba 0.6 keeps one that nothing reads.
    EXPECT_THAT(loadError(group + "<shape type=\"instance\"><ref id=\"g\"/>\n"
                                  "<bsdf type=\"diffuse\"/></shape>"),
                HasSubstr("test.xml:4: shape 'instance': nested <bsdf> is <bsdf type=\"diffuse\">"));
    const Scene legacy = load(group + "<shape type=\"instance\"><ref id=\"g\"/>"
                                      "<bsdf type=\"diffuse\"/></shape>", {}, "0.6.0");
    EXPECT_EQ(legacy.meshes.size(), 1u);
    EXPECT_EQ(countWarningsContaining(legacy, "an instance's bsdf is ignored"), 1);
    // Two groups: Mitsuba 3 refuses them, Mitsuba 0.6 keeps the last.
    const std::string two = "<shape type=\"shapegroup\" id=\"h\"><shape type=\"disk\"/>"
                            "<shape type=\"disk\"/></shape>\n"
                            "<shape type=\"instance\"><ref id=\"g\"/>\n<ref id=\"h\"/></shape>";
    EXPECT_THAT(loadError(group + two), HasSubstr("has more than one shapegroup"));
    const Scene lastGroup = load(group + two, {}, "0.6.0");
    EXPECT_EQ(lastGroup.meshes.size(), 2u);
    EXPECT_EQ(countWarningsContaining(lastGroup, "using the last (test.xml:5)"), 1);

    // Emitters and sensors cannot be instanced (Mitsuba 0.6 and 3).
    EXPECT_THAT(loadError("<shape type=\"shapegroup\" id=\"g\"><shape type=\"disk\">\n"
                          "<emitter type=\"area\"><rgb name=\"radiance\" value=\"1\"/></emitter>"
                          "</shape></shape>\n<shape type=\"instance\"><ref id=\"g\"/></shape>"),
                HasSubstr("test.xml:3: shape 'disk': a shape inside a shapegroup cannot have an "
                          "emitter"));
    EXPECT_THAT(loadError("<emitter type=\"area\" id=\"light\"><rgb name=\"radiance\" value=\"1\"/>"
                          "</emitter>\n<shape type=\"shapegroup\" id=\"g\"><shape type=\"disk\">"
                          "<ref id=\"light\"/></shape></shape>\n"
                          "<shape type=\"instance\"><ref id=\"g\"/></shape>"),
                HasSubstr("cannot have an emitter"));
    EXPECT_THAT(loadError("<shape type=\"shapegroup\" id=\"g\"><shape type=\"disk\">\n"
                          "<sensor type=\"irradiancemeter\"/></shape></shape>"),
                HasSubstr("test.xml:3: shape 'disk': a shape inside a shapegroup cannot have a sensor"));
    // Nested instancing is refused; a group that would contain itself is named as a cycle.
    EXPECT_THAT(loadError(group + "<shape type=\"shapegroup\" id=\"outer\">\n"
                                  "<shape type=\"instance\"><ref id=\"g\"/></shape></shape>"),
                HasSubstr("test.xml:4: shape 'shapegroup' (id \"outer\"): <shape type=\"instance\"> "
                          "inside a shapegroup: nested instancing is not permitted"));
    EXPECT_THAT(loadError(group + "<shape type=\"shapegroup\" id=\"outer\">\n"
                                  "<ref id=\"g\"/></shape>"),
                HasSubstr("<shape type=\"shapegroup\"> inside a shapegroup"));
    const std::string cycle = loadError(
        "<shape type=\"shapegroup\" id=\"g\"><shape type=\"cube\"/>\n"
        "<shape type=\"instance\"><ref id=\"g\"/></shape></shape>\n"
        "<shape type=\"instance\"><ref id=\"g\"/></shape>");
    EXPECT_THAT(cycle, HasSubstr("test.xml:3:"));
    EXPECT_THAT(cycle, HasSubstr("a cycle"));
    EXPECT_THAT(loadError("<shape type=\"shapegroup\" id=\"g\">\n<ref id=\"g\"/></shape>"),
                HasSubstr("test.xml:3: shape 'shapegroup' (id \"g\"): <shape type=\"shapegroup\"> "
                          "inside a shapegroup: nested instancing is not permitted (Mitsuba 0.6 "
                          "and 3 refuse it); here the group would contain itself (a cycle)"));
    EXPECT_THAT(loadError("<shape type=\"shapegroup\">\n<bsdf type=\"diffuse\"/></shape>"),
                HasSubstr("test.xml:3: shape 'shapegroup': a shapegroup holds only shapes"));
    // The instance's transform is checked as a shape's is.
    EXPECT_THAT(loadError(group + "<shape type=\"instance\"><ref id=\"g\"/><transform "
                                  "name=\"to_world\"><scale x=\"0\"/></transform></shape>"),
                HasSubstr("test.xml:3: shape 'instance': to_world is singular"));
}

}  // namespace
}  // namespace pg::loader_test
