// Normal mapping (Mitsuba's `normalmap`): the tangent frame from dp/du, the frame a texture's
// encoded normal gives, and what a tilted normal does to a lit diffuse plane.
#include <cmath>

#include <gtest/gtest.h>

#include "host/surface_interaction.h"
#include "render_test_scenes.h"
#include "shaders/shared/normal_map_shared.h"

namespace pg::test {
namespace {

using pg_shared::pgNormalMappedFrame;
using pg_shared::pgTangentFrame;
using pg_shared::pgTriangleDpDu;

void expectOrthonormal(const pg_shared::ShadingFrame& f) {
    EXPECT_NEAR(glm::length(f.s), 1.0f, 1e-6f);
    EXPECT_NEAR(glm::length(f.t), 1.0f, 1e-6f);
    EXPECT_NEAR(glm::length(f.n), 1.0f, 1e-6f);
    EXPECT_NEAR(glm::dot(f.s, f.t), 0.0f, 1e-6f);
    EXPECT_NEAR(glm::dot(f.s, f.n), 0.0f, 1e-6f);
    EXPECT_NEAR(glm::length(glm::cross(f.s, f.t) - f.n), 0.0f, 1e-6f);  // right-handed
}

TEST(NormalMap, DpDuFollowsTheUvParameterisation) {
    // uv = (x / 2, z / 4) on a plane: dp/du = (2, 0, 0).
    const glm::vec3 p0(0, 0, 0), p1(2, 0, 0), p2(0, 0, 4);
    EXPECT_NEAR(glm::length(pgTriangleDpDu(p0, p1, p2, true, {0, 0}, {1, 0}, {0, 1}) -
                            glm::vec3(2, 0, 0)),
                0.0f, 1e-6f);
    // Rotated uvs: u runs along z.
    EXPECT_NEAR(glm::length(pgTriangleDpDu(p0, p1, p2, true, {0, 0}, {0, 1}, {1, 0}) -
                            glm::vec3(0, 0, 4)),
                0.0f, 1e-6f);
    // No uvs (Mitsuba's (b1, b2)) and degenerate uvs: p1 - p0.
    EXPECT_EQ(pgTriangleDpDu(p0, p1, p2, false, {}, {}, {}), glm::vec3(2, 0, 0));
    EXPECT_EQ(pgTriangleDpDu(p0, p1, p2, true, {0.5f, 0.5f}, {0.5f, 0.5f}, {0.5f, 0.5f}),
              glm::vec3(2, 0, 0));
}

TEST(NormalMap, FramesAreOrthonormalAndFollowTheEncodedNormal) {
    const glm::vec3 n = glm::normalize(glm::vec3(0.1f, 1.0f, -0.2f));
    const glm::vec3 dpdu(1.0f, 0.3f, 0.0f);
    const pg_shared::ShadingFrame tangent = pgTangentFrame(n, dpdu);
    expectOrthonormal(tangent);
    EXPECT_EQ(tangent.n, n);
    EXPECT_GT(glm::dot(tangent.s, dpdu), 0.0f);
    // The "flat" encoding (0.5, 0.5, 1) keeps the normal.
    const pg_shared::ShadingFrame flat = pgNormalMappedFrame(n, dpdu, glm::vec3(0.5f, 0.5f, 1.0f));
    expectOrthonormal(flat);
    EXPECT_NEAR(glm::length(flat.n - n), 0.0f, 1e-6f);
    // Tilted by 60 degrees towards the tangent.
    const glm::vec3 local(std::sin(1.0471976f), 0.0f, std::cos(1.0471976f));
    const pg_shared::ShadingFrame tilted = pgNormalMappedFrame(n, dpdu, 0.5f * (local + 1.0f));
    expectOrthonormal(tilted);
    EXPECT_NEAR(glm::dot(tilted.n, n), 0.5f, 1e-5f);
    EXPECT_NEAR(glm::dot(tilted.n, tangent.s), std::sin(1.0471976f), 1e-5f);
    // Degenerate inputs: dp/du along n, zero dp/du, a zero or NaN encoding.
    expectOrthonormal(pgTangentFrame(n, n));
    expectOrthonormal(pgTangentFrame(n, glm::vec3(0.0f)));
    EXPECT_EQ(pgNormalMappedFrame(n, dpdu, glm::vec3(0.5f)).n, tangent.n);
    EXPECT_EQ(pgNormalMappedFrame(n, dpdu, glm::vec3(std::nanf(""))).n, tangent.n);
}

// A unit-albedo diffuse floor under a directional light from straight above, seen from above:
// its radiance is E cos(theta) / pi with theta the angle between the (mapped) normal and the
// light, so a map tilting the normal by 60 degrees halves it.
Scene makeLitFloor(bool mapped) {
    Scene scene;
    Material floor;
    floor.type = MaterialType::Diffuse;
    floor.name = "floor";
    floor.reflectance = scene.addConstantTexture(Rgb(1.0f));
    if (mapped) {
        const glm::vec3 local(std::sin(1.0471976f), 0.0f, std::cos(1.0471976f));
        floor.normalMap = scene.addConstantTexture(0.5f * (local + 1.0f));
    }
    const int32_t material = scene.addMaterial(floor);
    Mesh quad;
    quad.name = "floor";
    quad.positions = {{-4, 0, -4}, {4, 0, -4}, {4, 0, 4}, {-4, 0, 4}};
    quad.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    quad.triangles = {{0, 2, 1}, {0, 3, 2}};
    quad.material = material;
    scene.addMesh(std::move(quad));
    Emitter sun;
    sun.type = EmitterType::Directional;
    sun.direction = glm::vec3(0, -1, 0);
    sun.radiance = Rgb(3.0f);
    scene.addEmitter(sun);
    scene.camera = lookAtCamera({0, 3, 0.01f}, {0, 0, 0}, {0, 0, 1}, 30.0f);
    scene.film.width = scene.film.height = 8;
    scene.film.filter = FilterType::Box;
    scene.film.filterRadius = 0.5f;
    scene.settings.maxDepth = 2;
    return scene;
}

TEST(NormalMap, ATiltedNormalChangesTheCosineOfDirectLight) {
    const RenderResult plain = renderWith(makeLitFloor(false), 4, 2, 1);
    const RenderResult mapped = renderWith(makeLitFloor(true), 4, 2, 1);
    const double plainMean = imageMean(plain.color.rgb), mappedMean = imageMean(mapped.color.rgb);
    EXPECT_NEAR(plainMean, 3.0 / M_PI, 1e-4);
    EXPECT_NEAR(mappedMean, 0.5 * 3.0 / M_PI, 1e-4);
}

}  // namespace
}  // namespace pg::test
