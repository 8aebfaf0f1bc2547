// The built-in default scene: the classic Cornell box.
//
// Geometry: the measured data of the real box published by the Cornell Program of Computer
// Graphics, "Cornell Box Data" (http://www.graphics.cornell.edu/online/box/data.html), in its
// units (millimetres): x from 0 (green wall) to ~556 (red wall), y up from the floor (0) to the
// ceiling (548.8), z from the open front (0) to the back wall (559.2). The vertices below are
// that table's, corner for corner (the red wall is slightly non-planar in the measurements and
// stays so: each quad is two triangles).
//
// Camera: the same page's camera: position (278, 273, -800), looking along +z, up +y, focal
// length 35 mm on a 25 mm x 25 mm film, i.e. a field of view of 2 atan(12.5 / 35) = 39.3077
// degrees. Looking along +z with +y up, world +x is on the image's left, so the red wall
// (x ~ 556) is on the left and the green wall (x = 0) on the right, as in the photographs.
//
// Reflectances and light: the published data are spectral; we use the RGB values of Benedikt
// Bitterli's widely used Mitsuba/Tungsten version of the scene (also in
// ../shared/scenes/cornell-box/scene.xml): white (0.725, 0.71, 0.68), red (0.63, 0.065, 0.05),
// green (0.14, 0.45, 0.091), light radiance (17, 12, 4). All surfaces are two-sided diffuse, as
// there. The light is the measured 130 x 105 mm rectangle at the ceiling's height, facing down
// (one-sided, like Mitsuba's area lights); instead of overlapping a coplanar ceiling quad (which
// would z-fight), the ceiling is built as four strips around the light's opening.
//
// Film: 256 x 256 with Mitsuba's default reconstruction filter (gaussian, stddev 0.5 px,
// radius 2 px), 64 samples per pixel, unbounded depth with Russian roulette from depth 5.
#include <array>
#include <glm/glm.hpp>

#include "scenes/scene.h"

namespace pg {
namespace {

using Quad = std::array<glm::vec3, 4>;

const char* const kBuiltInSource = "<built-in cornell box>";

// Ceiling height and the light's opening in it (Cornell data).
constexpr float kCeilingY = 548.8f;
constexpr float kLightMinX = 213.0f, kLightMaxX = 343.0f;
constexpr float kLightMinZ = 227.0f, kLightMaxZ = 332.0f;
constexpr float kCeilingMinX = 0.0f, kCeilingMaxX = 556.0f;
constexpr float kCeilingMinZ = 0.0f, kCeilingMaxZ = 559.2f;

// Appends `quad` (corners in order around its boundary) as two triangles whose geometric
// normal (cross(b - a, c - a), counter-clockwise winding) points towards `reference` when
// `facing` is +1 and away from it when -1.
void appendQuad(Mesh& mesh, const Quad& quad, glm::vec3 reference, float facing) {
    glm::vec3 normal = glm::cross(quad[1] - quad[0], quad[2] - quad[0]);
    glm::vec3 centroid = 0.25f * (quad[0] + quad[1] + quad[2] + quad[3]);
    bool pointsToReference = glm::dot(normal, reference - centroid) > 0.0f;
    bool flip = pointsToReference != (facing > 0.0f);
    uint32_t base = uint32_t(mesh.positions.size());
    for (const glm::vec3& corner : quad) mesh.positions.push_back(corner);
    if (flip) {
        mesh.triangles.push_back({base, base + 2, base + 1});
        mesh.triangles.push_back({base, base + 3, base + 2});
    } else {
        mesh.triangles.push_back({base, base + 1, base + 2});
        mesh.triangles.push_back({base, base + 2, base + 3});
    }
}

glm::vec3 ceilingPoint(float x, float z) { return glm::vec3(x, kCeilingY, z); }

Quad ceilingRectangle(float minX, float maxX, float minZ, float maxZ) {
    return {ceilingPoint(maxX, minZ), ceilingPoint(maxX, maxZ), ceilingPoint(minX, maxZ),
            ceilingPoint(minX, minZ)};
}

// A block from its four top corners (Cornell data order) and its height; outward normals.
Mesh makeBlock(const std::string& name, const Quad& top, int32_t material) {
    Mesh mesh;
    mesh.name = name;
    mesh.material = material;
    mesh.source = SourceLocation{kBuiltInSource, 0};
    // The block's centre: the mean of its top corners, halfway down to the floor.
    glm::vec3 center = 0.25f * (top[0] + top[1] + top[2] + top[3]);
    center.y *= 0.5f;
    appendQuad(mesh, top, center, -1.0f);
    for (size_t i = 0; i < 4; ++i) {
        glm::vec3 a = top[i], b = top[(i + 1) % 4];
        Quad side = {glm::vec3(a.x, 0.0f, a.z), a, b, glm::vec3(b.x, 0.0f, b.z)};
        appendQuad(mesh, side, center, -1.0f);
    }
    return mesh;
}

Mesh makeWall(const std::string& name, std::initializer_list<Quad> quads, int32_t material,
              glm::vec3 interior) {
    Mesh mesh;
    mesh.name = name;
    mesh.material = material;
    mesh.source = SourceLocation{kBuiltInSource, 0};
    for (const Quad& quad : quads) appendQuad(mesh, quad, interior, +1.0f);
    return mesh;
}

int32_t addDiffuse(Scene& scene, const std::string& name, Rgb reflectance) {
    Material material;
    material.type = MaterialType::Diffuse;
    material.name = name;
    material.twoSided = true;
    material.reflectance = scene.addConstantTexture(reflectance);
    material.source = SourceLocation{kBuiltInSource, 0};
    return scene.addMaterial(material);
}

}  // namespace

Scene makeCornellBoxScene() {
    Scene scene;
    scene.sourcePath = kBuiltInSource;

    const int32_t white = addDiffuse(scene, "white", Rgb(0.725f, 0.71f, 0.68f));
    const int32_t red = addDiffuse(scene, "red", Rgb(0.63f, 0.065f, 0.05f));
    const int32_t green = addDiffuse(scene, "green", Rgb(0.14f, 0.45f, 0.091f));
    const int32_t lightMaterial = addDiffuse(scene, "light", Rgb(0.0f));

    // A point inside the room: wall normals face it.
    const glm::vec3 interior(278.0f, 274.4f, 279.6f);

    scene.addMesh(makeWall("floor",
                           {{glm::vec3(552.8f, 0.0f, 0.0f), glm::vec3(0.0f, 0.0f, 0.0f),
                             glm::vec3(0.0f, 0.0f, 559.2f), glm::vec3(549.6f, 0.0f, 559.2f)}},
                           white, interior));
    scene.addMesh(makeWall("ceiling",
                           {ceilingRectangle(kCeilingMinX, kCeilingMaxX, kCeilingMinZ, kLightMinZ),
                            ceilingRectangle(kCeilingMinX, kCeilingMaxX, kLightMaxZ, kCeilingMaxZ),
                            ceilingRectangle(kCeilingMinX, kLightMinX, kLightMinZ, kLightMaxZ),
                            ceilingRectangle(kLightMaxX, kCeilingMaxX, kLightMinZ, kLightMaxZ)},
                           white, interior));
    scene.addMesh(makeWall("back wall",
                           {{glm::vec3(549.6f, 0.0f, 559.2f), glm::vec3(0.0f, 0.0f, 559.2f),
                             glm::vec3(0.0f, 548.8f, 559.2f), glm::vec3(556.0f, 548.8f, 559.2f)}},
                           white, interior));
    scene.addMesh(makeWall("green wall (right)",
                           {{glm::vec3(0.0f, 0.0f, 559.2f), glm::vec3(0.0f, 0.0f, 0.0f),
                             glm::vec3(0.0f, 548.8f, 0.0f), glm::vec3(0.0f, 548.8f, 559.2f)}},
                           green, interior));
    scene.addMesh(makeWall("red wall (left)",
                           {{glm::vec3(552.8f, 0.0f, 0.0f), glm::vec3(549.6f, 0.0f, 559.2f),
                             glm::vec3(556.0f, 548.8f, 559.2f), glm::vec3(556.0f, 548.8f, 0.0f)}},
                           red, interior));
    scene.addMesh(makeBlock("short block",
                            {glm::vec3(130.0f, 165.0f, 65.0f), glm::vec3(82.0f, 165.0f, 225.0f),
                             glm::vec3(240.0f, 165.0f, 272.0f), glm::vec3(290.0f, 165.0f, 114.0f)},
                            white));
    scene.addMesh(makeBlock("tall block",
                            {glm::vec3(423.0f, 330.0f, 247.0f), glm::vec3(265.0f, 330.0f, 296.0f),
                             glm::vec3(314.0f, 330.0f, 456.0f), glm::vec3(472.0f, 330.0f, 406.0f)},
                            white));

    // The light: facing down into the room (one-sided emitter).
    Mesh light =
        makeWall("light", {ceilingRectangle(kLightMinX, kLightMaxX, kLightMinZ, kLightMaxZ)},
                 lightMaterial, interior);
    const int32_t lightMesh = scene.addMesh(std::move(light));
    Emitter emitter;
    emitter.type = EmitterType::Area;
    emitter.radiance = Rgb(17.0f, 12.0f, 4.0f);
    emitter.mesh = lightMesh;
    emitter.twoSided = false;
    emitter.source = SourceLocation{kBuiltInSource, 0};
    scene.meshes[size_t(lightMesh)].emitter = scene.addEmitter(emitter);

    // Camera: Cornell's pinhole at (278, 273, -800) looking along +z. Camera space (Mitsuba):
    // +x = image left, +y = up, +z = view direction; here those are world +x, +y, +z.
    glm::mat4 cameraToWorld(1.0f);
    cameraToWorld[3] = glm::vec4(278.0f, 273.0f, -800.0f, 1.0f);
    scene.camera.cameraToWorld = cameraToWorld;
    scene.camera.fovDegrees = 39.3077f;
    scene.camera.fovAxis = FovAxis::X;
    scene.camera.nearClip = 1.0f;  // 1 mm

    scene.film.width = 256;
    scene.film.height = 256;
    scene.film.filter = FilterType::Gaussian;
    scene.film.gaussianStddev = 0.5f;
    scene.film.filterRadius = 2.0f;

    scene.settings.samplesPerPixel = 64;
    scene.settings.maxDepth = -1;
    scene.settings.russianRoulette = true;
    scene.settings.russianRouletteDepth = 5;
    scene.settings.seed = 0;
    scene.settings.integratorType = "path";
    return scene;
}

}  // namespace pg
