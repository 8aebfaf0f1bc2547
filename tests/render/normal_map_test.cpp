// Normal and bump mapping (Mitsuba's `normalmap`, `bumpmap`): the tangent frame from dp/du, the
// frame a texture's encoded normal gives, the bitmap height gradient, the bumped frame, and what
// a tilted normal does to a lit diffuse plane.
#include <cmath>

#include <gtest/gtest.h>

#include "host/surface_interaction.h"
#include "render_test_scenes.h"
#include "shaders/shared/normal_map_shared.h"

namespace pg::test {
namespace {

using pg_shared::pgBumpMappedFrame;
using pg_shared::pgNormalMappedFrame;
using pg_shared::pgTangentFrame;

// dp/du of pgTriangleUvDerivatives.
glm::vec3 dpduOf(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, bool hasUvs, glm::vec2 uv0,
                         glm::vec2 uv1, glm::vec2 uv2) {
    glm::vec3 dpdu, dpdv;
    pg_shared::pgTriangleUvDerivatives(p0, p1, p2, hasUvs, uv0, uv1, uv2, dpdu, dpdv);
    return dpdu;
}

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
    EXPECT_NEAR(glm::length(dpduOf(p0, p1, p2, true, {0, 0}, {1, 0}, {0, 1}) -
                            glm::vec3(2, 0, 0)),
                0.0f, 1e-6f);
    // Rotated uvs: u runs along z.
    EXPECT_NEAR(glm::length(dpduOf(p0, p1, p2, true, {0, 0}, {0, 1}, {1, 0}) -
                            glm::vec3(0, 0, 4)),
                0.0f, 1e-6f);
    // No uvs (Mitsuba's (b1, b2)) and degenerate uvs: p1 - p0.
    EXPECT_EQ(dpduOf(p0, p1, p2, false, {}, {}, {}), glm::vec3(2, 0, 0));
    EXPECT_EQ(dpduOf(p0, p1, p2, true, {0.5f, 0.5f}, {0.5f, 0.5f}, {0.5f, 0.5f}),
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
Scene makeLitFloor(bool mapped, TextureId bump = kNone, float bumpScale = 1.0f,
                   Image* bumpImage = nullptr) {
    Scene scene;
    Material floor;
    floor.type = MaterialType::Diffuse;
    floor.name = "floor";
    floor.reflectance = scene.addConstantTexture(Rgb(1.0f));
    if (mapped) {
        const glm::vec3 local(std::sin(1.0471976f), 0.0f, std::cos(1.0471976f));
        floor.normalMap = scene.addConstantTexture(0.5f * (local + 1.0f));
    }
    if (bumpImage != nullptr) {
        scene.images.push_back(*bumpImage);
        Texture height;
        height.type = TextureType::Bitmap;
        height.image = int32_t(scene.images.size() - 1);
        height.wrap = TextureWrap::Clamp;
        bump = scene.addTexture(height);
    }
    floor.bumpMap = bump;
    floor.bumpScale = bumpScale;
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

// A grey ramp image: texel i of `width` holds i / width in all channels, so its bilinear
// interpolation is h(u) = u - 1 / (2 width) between the first and last texel centres.
Image makeRamp(int width) {
    Image image;
    image.width = width;
    image.height = 2;
    image.rgb.resize(size_t(3 * width * 2));
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < 3; ++c) image.rgb[size_t(3 * (y * width + x) + c)] = float(x) / float(width);
    return image;
}

TEST(BumpMap, BitmapGradientIsTheDerivativeOfTheBilinearLookup) {
    Scene scene;
    Image image;
    image.width = 5;
    image.height = 3;
    for (int i = 0; i < 5 * 3 * 3; ++i) image.rgb.push_back(float((i * 37) % 11) / 11.0f);
    scene.images.push_back(image);
    for (TextureWrap wrap : {TextureWrap::Repeat, TextureWrap::Mirror, TextureWrap::Clamp}) {
        Texture texture;
        texture.type = TextureType::Bitmap;
        texture.image = 0;
        texture.wrap = wrap;
        texture.uvTransform = glm::mat3(1.7f, 0.4f, 0.0f, -0.3f, 1.2f, 0.0f, 0.1f, 0.2f, 1.0f);
        const TextureId id = scene.addTexture(texture);
        for (glm::vec2 uv : {glm::vec2(0.31f, 0.47f), glm::vec2(0.83f, 0.12f), glm::vec2(1.37f, -0.61f)}) {
            const glm::vec2 gradient = evalTextureLuminanceGradient(scene, id, uv);
            const float h = 1e-3f;
            auto height = [&](glm::vec2 at) {
                return double(pg_shared::pgHeightLuminance(evalTexture(scene, id, at)));
            };
            const double du = (height(uv + glm::vec2(h, 0)) - height(uv - glm::vec2(h, 0))) / (2 * h);
            const double dv = (height(uv + glm::vec2(0, h)) - height(uv - glm::vec2(0, h))) / (2 * h);
            EXPECT_NEAR(gradient.x, du, 2e-3 * (1.0 + std::abs(du))) << int(wrap) << " " << uv.x;
            EXPECT_NEAR(gradient.y, dv, 2e-3 * (1.0 + std::abs(dv))) << int(wrap) << " " << uv.x;
        }
    }
    // Constants, checkerboards and nearest filtering are piecewise constant: no gradient.
    EXPECT_EQ(evalTextureLuminanceGradient(scene, scene.addConstantTexture(Rgb(0.3f)), {0.5f, 0.5f}),
              glm::vec2(0.0f));
    Texture nearest;
    nearest.type = TextureType::Bitmap;
    nearest.image = 0;
    nearest.filter = TextureFilter::Nearest;
    EXPECT_EQ(evalTextureLuminanceGradient(scene, scene.addTexture(nearest), {0.5f, 0.5f}), glm::vec2(0.0f));
}

TEST(BumpMap, FramesTiltWithTheHeightGradient) {
    const glm::vec3 n(0, 1, 0), dpdu(8, 0, 0), dpdv(0, 0, 8);
    const pg_shared::ShadingFrame flat = pgBumpMappedFrame(n, n, dpdu, dpdv, glm::vec2(0.0f));
    expectOrthonormal(flat);
    EXPECT_NEAR(glm::length(flat.n - n), 0.0f, 1e-6f);
    // h = 8 u: the surface rises by 8 per 8 units along x, 45 degrees, the normal leans to -x.
    const pg_shared::ShadingFrame tilted = pgBumpMappedFrame(n, n, dpdu, dpdv, glm::vec2(8.0f, 0.0f));
    expectOrthonormal(tilted);
    EXPECT_NEAR(tilted.n.x, -std::sqrt(0.5f), 1e-6f);
    EXPECT_NEAR(tilted.n.y, std::sqrt(0.5f), 1e-6f);
    // Kept on the geometric normal's side whatever the uv orientation.
    EXPECT_GT(pgBumpMappedFrame(n, n, dpdv, dpdu, glm::vec2(3.0f, -2.0f)).n.y, 0.0f);
    expectOrthonormal(pgBumpMappedFrame(n, n, dpdu, dpdu, glm::vec2(1.0f)));  // degenerate dp/dv
    expectOrthonormal(pgBumpMappedFrame(n, n, dpdu, dpdv, glm::vec2(std::nanf(""))));
}

TEST(BumpMap, ARampTiltsTheLitFloorByItsSlope) {
    // The ramp's h(u) = u (slope 1 per unit u) times scale 8 on a floor of 8 units per u: a
    // 45-degree tilt, cos = 1 / sqrt(2) of the flat floor's E / pi.
    Image ramp = makeRamp(16);
    const RenderResult bumped = renderWith(makeLitFloor(false, kNone, 8.0f, &ramp), 4, 2, 1);
    EXPECT_NEAR(imageMean(bumped.color.rgb), 3.0 / M_PI * std::sqrt(0.5), 2e-4);
    const RenderResult flat = renderWith(makeLitFloor(false, kNone, 0.0f, &ramp), 4, 2, 1);
    EXPECT_NEAR(imageMean(flat.color.rgb), 3.0 / M_PI, 1e-4);
}

}  // namespace
}  // namespace pg::test

namespace pg::test {
namespace {

// Anisotropic materials (alphaU != alphaV on a rough material, or Ward) get the tangent frame
// of dp/du, so alpha_u is the roughness along u as in Mitsuba; isotropic ones keep the frame
// of the normal alone. Turning the uvs by 90 degrees turns the frame with them.
TEST(AnisotropicFrame, FollowsDpDuOnlyWhereTheBsdfIsAnisotropic) {
    Scene scene;
    Mesh quad;
    quad.name = "plate";
    quad.positions = {{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}};
    quad.uvs = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};  // u runs along +z, v along +x
    quad.triangles = {{0, 2, 1}, {0, 3, 2}};
    Material metal;
    metal.type = MaterialType::RoughConductor;
    metal.alphaU = 0.05f;
    metal.alphaV = 0.4f;
    quad.material = scene.addMaterial(metal);
    scene.addMesh(std::move(quad));
    const SurfaceInteraction si = surfaceAtBarycentrics(scene, 0, 0, 0.3f, 0.3f);
    for (const MaterialType type : {MaterialType::RoughConductor, MaterialType::RoughDielectric,
                                    MaterialType::Ward}) {
        Material material = metal;
        material.type = type;
        ASSERT_TRUE(isAnisotropic(material));
        const ShadingFrame frame = materialShadingFrame(scene, material, si);
        EXPECT_NEAR(std::fabs(frame.n.y), 1.0f, 1e-6f);
        EXPECT_NEAR(frame.s.z, 1.0f, 1e-6f) << "s along dp/du = +z, type " << int(type);
        EXPECT_NEAR(glm::length(glm::cross(frame.s, frame.t) - frame.n), 0.0f, 1e-6f);
    }
    Material isotropic = metal;
    isotropic.alphaV = isotropic.alphaU;
    EXPECT_FALSE(isAnisotropic(isotropic));
    const ShadingFrame plain = materialShadingFrame(scene, isotropic, si);
    const ShadingFrame normalOnly = ShadingFrame::fromNormal(si.shadingNormal);
    EXPECT_EQ(plain.s, normalOnly.s);
    EXPECT_EQ(plain.t, normalOnly.t);
    Material diffuse;
    diffuse.alphaU = 0.05f;  // roughness means nothing to a diffuse material
    EXPECT_FALSE(isAnisotropic(diffuse));
}

}  // namespace
}  // namespace pg::test
