// The same scene translated far from the origin or scaled by 1e-3 and 1e3 renders the same
// image within noise: the error-bound ray offsets neither leak light nor self-intersect at any
// scale. Also: ray origins spawned on triangles never re-hit their own surface, and shadow rays
// between two mutually visible surfaces are never blocked by the surfaces themselves.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "host/cpu/embree_scene.h"
#include "host/ray_offset.h"
#include "host/rng.h"
#include "host/sampling.h"
#include "host/surface_interaction.h"
#include "render_test_scenes.h"

namespace pg::test {
namespace {

TEST(Robustness, TranslatedAndScaledScenesRenderTheSameImage) {
    const int spp = 8;
    const Scene base = makeSmallCornellBox(32, 32);
    const RenderResult reference = renderWith(base, spp, 2, 3);
    const RenderResult otherSeed = renderWith(base, spp, 2, 4);
    const double noiseRelMse = relativeMse(otherSeed.color.rgb, reference.color.rgb);
    const double referenceMean = imageMean(reference.color.rgb);
    struct Case {
        float scale;
        glm::vec3 offset;
    };
    // The box is 2 units wide with its light 0.01 below the ceiling. At 1e5 a float's ulp is
    // 0.008, so the far translation uses the box scaled to 200 units (a room in cm): that the
    // geometry itself survives the translation is the premise, the offsets are what is tested.
    for (const Case& c : {Case{100.0f, glm::vec3(1e5f, -1e5f, 1e5f)}, Case{1.0f, glm::vec3(1e3f, -1e3f, 2e3f)},
                          Case{1e-3f, glm::vec3(0.0f)}, Case{1e3f, glm::vec3(0.0f)},
                          Case{1e-3f, glm::vec3(1.0f, 2.0f, -3.0f)}}) {
        Scene scene = base;
        transformScene(scene, c.scale, c.offset);
        const RenderResult result = renderWith(scene, spp, 2, 3);
        const double relMse = relativeMse(result.color.rgb, reference.color.rgb);
        const double meanRatio = imageMean(result.color.rgb) / referenceMean;
        std::printf("scale %g offset %g: mean ratio %.5f, relMSE %.5f (two seeds: %.5f)\n",
                    double(c.scale), double(c.offset.x), meanRatio, relMse, noiseRelMse);
        EXPECT_NEAR(meanRatio, 1.0, 0.02) << "scale " << c.scale << " offset " << c.offset.x;
        // Same seed: the paths are the same up to rounding, far closer than independent noise.
        EXPECT_LT(relMse, noiseRelMse) << "scale " << c.scale << " offset " << c.offset.x;
        EXPECT_TRUE(allFinite(result.color.rgb));
    }
}

// A triangle far from the origin and an opposite, parallel one facing it.
Scene makeFacingTriangles(float scale, const glm::vec3& offset) {
    Scene scene;
    const int32_t material = addDiffuseMaterial(scene, Rgb(0.5f));
    auto place = [&](glm::vec3 p) { return scale * p + offset; };
    Mesh lower;
    lower.name = "lower";
    lower.positions = {place({-1, 0, -1}), place({1, 0.01f, -1}), place({0, -0.02f, 1})};
    lower.triangles = {glm::uvec3(0, 1, 2)};
    lower.material = material;
    scene.addMesh(lower);
    Mesh upper;
    upper.name = "upper";
    upper.positions = {place({-1, 1, -1}), place({0, 1.01f, 1}), place({1, 0.98f, -1})};
    upper.triangles = {glm::uvec3(0, 1, 2)};
    upper.material = material;
    scene.addMesh(upper);
    return scene;
}

TEST(Robustness, SpawnedRaysDoNotReHitTheirSurfaceAtAnyScale) {
    for (float scale : {1e-3f, 1.0f, 1e3f}) {
        for (glm::vec3 offset : {glm::vec3(0.0f), glm::vec3(1e5f, 3e4f, -7e4f)}) {
            const Scene scene = makeFacingTriangles(scale, offset);
            const EmbreeScene embree(scene);
            int selfHits = 0, blockedShadowRays = 0;
            const int trials = 2000;
            for (int i = 0; i < trials; ++i) {
                const SampleRng rng(99, uint32_t(i), 0);
                const glm::vec2 b = sampleUniformTriangle(rng.get2D(0));
                const SurfaceInteraction si = surfaceAtBarycentrics(scene, 0, 0, b.x, b.y);
                // Leave on either side; the lower triangle is alone on its far side.
                glm::vec3 w = sampleUniformSphere(rng.get2D(1));
                const float side = glm::dot(w, si.geometricNormal);
                if (side == 0.0f) continue;
                const glm::vec3 origin = offsetRayOrigin(si.position, si.geometricNormal, w);
                const RayHit hit = embree.intersect(origin, w, 0.0f, INFINITY);
                if (hit.hit && hit.meshIndex == 0) ++selfHits;
                // Shadow segment to a point on the upper triangle.
                const glm::vec2 b2 = sampleUniformTriangle(rng.get2D(2));
                const SurfaceInteraction target = surfaceAtBarycentrics(scene, 1, 0, b2.x, b2.y);
                const ShadowSegment segment = spawnShadowSegment(
                    si.position, si.geometricNormal, target.position, target.geometricNormal);
                if (embree.occluded(segment.origin, segment.direction, 0.0f, segment.tMax)) {
                    ++blockedShadowRays;
                }
            }
            EXPECT_EQ(selfHits, 0) << "scale " << scale << " offset " << offset.x;
            EXPECT_EQ(blockedShadowRays, 0) << "scale " << scale << " offset " << offset.x;
        }
    }
}

TEST(Robustness, ExactPointsOnCoordinatePlanesAreOffset) {
    // A floor at y = 0 has an error bound of 0 along y; the origin must still leave the plane.
    Scene scene;
    const int32_t material = addDiffuseMaterial(scene, Rgb(0.5f));
    addQuad(scene, {-1e-3f, 0, -1e-3f}, {-1e-3f, 0, 1e-3f}, {1e-3f, 0, 1e-3f}, {1e-3f, 0, -1e-3f},
            material, "tiny floor at y = 0");
    const EmbreeScene embree(scene);
    const SurfaceInteraction si = surfaceAtBarycentrics(scene, 0, 0, 0.25f, 0.25f);
    EXPECT_EQ(si.position.error.y, 0.0f);
    for (float sign : {1.0f, -1.0f}) {
        const glm::vec3 w = glm::normalize(glm::vec3(0.3f, sign, 0.2f));
        const glm::vec3 origin = offsetRayOrigin(si.position, si.geometricNormal, w);
        EXPECT_GT(origin.y * sign, 0.0f);
        EXPECT_FALSE(embree.intersect(origin, w, 0.0f, INFINITY).hit) << "sign " << sign;
    }
}

}  // namespace
}  // namespace pg::test
