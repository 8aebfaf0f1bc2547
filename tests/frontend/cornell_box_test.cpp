// The built-in default scene: valid, and the classic Cornell box in structure and orientation.
#include <gtest/gtest.h>

#include <glm/glm.hpp>
#include <map>
#include <string>
#include <tuple>

#include "scenes/scene.h"

namespace pg {
namespace {

const Mesh& meshNamed(const Scene& scene, const std::string& name) {
    for (const Mesh& mesh : scene.meshes) {
        if (mesh.name == name) return mesh;
    }
    throw std::runtime_error("no mesh named " + name);
}

glm::vec3 faceNormal(const Mesh& mesh, const glm::uvec3& triangle) {
    return glm::cross(mesh.positions[triangle.y] - mesh.positions[triangle.x],
                      mesh.positions[triangle.z] - mesh.positions[triangle.x]);
}

glm::vec3 triangleCentroid(const Mesh& mesh, const glm::uvec3& triangle) {
    return (mesh.positions[triangle.x] + mesh.positions[triangle.y] + mesh.positions[triangle.z]) /
           3.0f;
}

double meshArea(const Mesh& mesh) {
    double area = 0.0;
    for (const glm::uvec3& triangle : mesh.triangles) {
        area += 0.5 * double(glm::length(faceNormal(mesh, triangle)));
    }
    return area;
}

Rgb reflectanceOf(const Scene& scene, const Mesh& mesh) {
    const Material& material = scene.materials.at(size_t(mesh.material));
    EXPECT_EQ(material.type, MaterialType::Diffuse);
    return scene.textures.at(size_t(material.reflectance)).value;
}

// Camera-space position (Mitsuba convention: +x is the image's left, +z the view direction).
glm::vec3 toCamera(const Scene& scene, glm::vec3 world) {
    return glm::vec3(glm::inverse(scene.camera.cameraToWorld) * glm::vec4(world, 1.0f));
}

glm::vec3 meshCentroid(const Mesh& mesh) {
    glm::vec3 sum(0.0f);
    for (const glm::vec3& p : mesh.positions) sum += p;
    return sum / float(mesh.positions.size());
}

TEST(CornellBox, PassesValidation) { EXPECT_NO_THROW(validateScene(makeCornellBoxScene())); }

TEST(CornellBox, HasTheClassicParts) {
    Scene scene = makeCornellBoxScene();
    EXPECT_EQ(scene.meshes.size(), 8u);
    for (const char* name : {"floor", "ceiling", "back wall", "green wall (right)",
                             "red wall (left)", "short block", "tall block", "light"}) {
        EXPECT_NO_THROW(meshNamed(scene, name)) << name;
    }
    EXPECT_EQ(reflectanceOf(scene, meshNamed(scene, "red wall (left)")), Rgb(0.63f, 0.065f, 0.05f));
    EXPECT_EQ(reflectanceOf(scene, meshNamed(scene, "green wall (right)")),
              Rgb(0.14f, 0.45f, 0.091f));
    for (const char* white : {"floor", "ceiling", "back wall", "short block", "tall block"}) {
        EXPECT_EQ(reflectanceOf(scene, meshNamed(scene, white)), Rgb(0.725f, 0.71f, 0.68f))
            << white;
    }
    ASSERT_EQ(scene.emitters.size(), 1u);
    const Emitter& light = scene.emitters[0];
    EXPECT_EQ(light.type, EmitterType::Area);
    EXPECT_EQ(light.radiance, Rgb(17.0f, 12.0f, 4.0f));
    EXPECT_FALSE(light.twoSided);
    ASSERT_GE(light.mesh, 0);
    EXPECT_EQ(scene.meshes[size_t(light.mesh)].name, "light");
    EXPECT_EQ(scene.meshes[size_t(light.mesh)].emitter, 0);
    int emissive = 0;
    for (const Mesh& mesh : scene.meshes) emissive += mesh.emitter != kNone;
    EXPECT_EQ(emissive, 1);

    EXPECT_EQ(scene.film.width, 256);
    EXPECT_EQ(scene.film.height, 256);
    EXPECT_EQ(scene.film.filter, FilterType::Gaussian);
    EXPECT_EQ(scene.settings.samplesPerPixel, 64);
    EXPECT_TRUE(scene.settings.russianRoulette);
    EXPECT_NEAR(scene.camera.fovDegrees, 39.3077f, 1e-4f);
}

TEST(CornellBox, LightIsTheMeasuredRectangleInTheCeilingFacingDown) {
    Scene scene = makeCornellBoxScene();
    const Mesh& light = meshNamed(scene, "light");
    EXPECT_NEAR(meshArea(light), 130.0 * 105.0, 1e-2);
    for (const glm::uvec3& triangle : light.triangles) {
        glm::vec3 n = glm::normalize(faceNormal(light, triangle));
        EXPECT_NEAR(n.y, -1.0f, 1e-6f);
    }
    for (const glm::vec3& p : light.positions) EXPECT_EQ(p.y, 548.8f);
    // The ceiling has an opening exactly where the light is: together they tile the ceiling.
    const Mesh& ceiling = meshNamed(scene, "ceiling");
    EXPECT_NEAR(meshArea(ceiling) + meshArea(light), 556.0 * 559.2, 0.5);
}

TEST(CornellBox, WallsFaceTheRoomAndBlocksFaceOutwards) {
    Scene scene = makeCornellBoxScene();
    const glm::vec3 roomCenter(278.0f, 274.4f, 279.6f);
    for (const char* wall :
         {"floor", "ceiling", "back wall", "green wall (right)", "red wall (left)", "light"}) {
        const Mesh& mesh = meshNamed(scene, wall);
        for (const glm::uvec3& triangle : mesh.triangles) {
            EXPECT_GT(
                glm::dot(faceNormal(mesh, triangle), roomCenter - triangleCentroid(mesh, triangle)),
                0.0f)
                << wall;
        }
    }
    for (const char* block : {"short block", "tall block"}) {
        const Mesh& mesh = meshNamed(scene, block);
        EXPECT_EQ(mesh.triangles.size(), 10u) << block;  // top + four sides, on the floor
        glm::vec3 center = meshCentroid(mesh);
        for (const glm::uvec3& triangle : mesh.triangles) {
            EXPECT_GT(
                glm::dot(faceNormal(mesh, triangle), triangleCentroid(mesh, triangle) - center),
                0.0f)
                << block;
        }
        // Consistent orientation: every edge above the floor is shared by exactly two
        // triangles that traverse it in opposite directions.
        using Point = std::tuple<float, float, float>;
        std::map<std::pair<Point, Point>, int> directedEdges;
        for (const glm::uvec3& triangle : mesh.triangles) {
            for (int i = 0; i < 3; ++i) {
                glm::vec3 a = mesh.positions[triangle[i]],
                          b = mesh.positions[triangle[(i + 1) % 3]];
                directedEdges[{Point(a.x, a.y, a.z), Point(b.x, b.y, b.z)}]++;
            }
        }
        for (const auto& [edge, count] : directedEdges) {
            EXPECT_EQ(count, 1) << block << ": an edge is traversed twice in one direction";
            bool onFloor = std::get<1>(edge.first) == 0.0f && std::get<1>(edge.second) == 0.0f;
            if (!onFloor) {
                EXPECT_EQ(directedEdges.count({edge.second, edge.first}), 1u) << block;
            }
        }
    }
}

TEST(CornellBox, GeometryStaysInsideTheMeasuredRoom) {
    Scene scene = makeCornellBoxScene();
    for (const Mesh& mesh : scene.meshes) {
        for (const glm::vec3& p : mesh.positions) {
            EXPECT_GE(p.x, 0.0f);
            EXPECT_LE(p.x, 556.0f);
            EXPECT_GE(p.y, 0.0f);
            EXPECT_LE(p.y, 548.8f);
            EXPECT_GE(p.z, 0.0f);
            EXPECT_LE(p.z, 559.2f);
        }
    }
    EXPECT_NEAR(meshNamed(scene, "tall block").positions[0].y, 330.0f, 0.0f);
}

TEST(CornellBox, CameraSeesRedOnTheLeftAndGreenOnTheRight) {
    Scene scene = makeCornellBoxScene();
    // Cornell's camera position, looking along +z.
    EXPECT_EQ(glm::vec3(scene.camera.cameraToWorld[3]), glm::vec3(278.0f, 273.0f, -800.0f));
    glm::vec3 red = toCamera(scene, meshCentroid(meshNamed(scene, "red wall (left)")));
    glm::vec3 green = toCamera(scene, meshCentroid(meshNamed(scene, "green wall (right)")));
    EXPECT_GT(red.x, 0.0f);  // camera +x is the image's left
    EXPECT_LT(green.x, 0.0f);
    glm::vec3 ceiling = toCamera(scene, meshCentroid(meshNamed(scene, "ceiling")));
    glm::vec3 floor = toCamera(scene, meshCentroid(meshNamed(scene, "floor")));
    EXPECT_GT(ceiling.y, floor.y);  // up is up
    for (const Mesh& mesh : scene.meshes) {
        for (const glm::vec3& p : mesh.positions) EXPECT_GT(toCamera(scene, p).z, 0.0f);
    }
    // The open front (z = 0) fills the view: its corners lie inside the field of view.
    float fovX = 0, fovY = 0;
    scene.camera.fieldOfView(scene.film.width, scene.film.height, &fovX, &fovY);
    glm::vec3 corner = toCamera(scene, glm::vec3(556.0f, 548.8f, 0.0f));
    EXPECT_LT(std::abs(corner.x / corner.z), std::tan(0.5f * fovX));
    EXPECT_LT(std::abs(corner.y / corner.z), std::tan(0.5f * fovY));
}

}  // namespace
}  // namespace pg
