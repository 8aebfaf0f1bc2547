// renderScene's contract: image orientation (camera +x is the image's left), every material
// and light type renders finite values, layers and statistics, cancellation and time limits
// keep whole passes, the recorded ray set replays through Embree, bad scenes are errors.
#include <atomic>
#include <cmath>

#include <gtest/gtest.h>

#include "host/camera_ray.h"
#include "host/cpu/embree_scene.h"
#include "render_test_scenes.h"

namespace pg::test {
namespace {

double columnRange(const RenderResult& result, int x0, int x1, int channel) {
    const int w = result.color.width, h = result.color.height;
    double sum = 0.0;
    for (int y = 0; y < h; ++y) {
        for (int x = x0; x < x1; ++x) sum += result.color.rgb[3 * size_t(y * w + x) + size_t(channel)];
    }
    return sum / double((x1 - x0) * h);
}

TEST(Renderer, CameraPlusXIsTheImageLeft) {
    // The small Cornell box has its red wall at +x: it must appear on the left.
    const Scene scene = makeSmallCornellBox(32, 32);
    const RenderResult result = renderWith(scene, 4, 2, 1);
    const double leftRed = columnRange(result, 0, 6, 0), leftGreen = columnRange(result, 0, 6, 1);
    const double rightRed = columnRange(result, 26, 32, 0), rightGreen = columnRange(result, 26, 32, 1);
    EXPECT_GT(leftRed, 2.0 * leftGreen);
    EXPECT_GT(rightGreen, 2.0 * rightRed);
}

// One quad per material type inside the small Cornell box, plus every kind of light.
Scene makeEverythingScene() {
    Scene scene = makeSmallCornellBox(24, 24);
    const MaterialType types[] = {MaterialType::Conductor,      MaterialType::RoughConductor,
                                  MaterialType::Dielectric,     MaterialType::ThinDielectric,
                                  MaterialType::RoughDielectric, MaterialType::Plastic,
                                  MaterialType::RoughPlastic};
    int index = 0;
    for (MaterialType type : types) {
        Material material;
        material.type = type;
        material.name = "material " + std::to_string(int(type));
        material.reflectance = scene.addConstantTexture(Rgb(0.4f, 0.5f, 0.6f));
        material.specularReflectance = scene.addConstantTexture(Rgb(1.0f));
        material.specularTransmittance = scene.addConstantTexture(Rgb(1.0f));
        material.eta = Rgb(0.2f, 0.9f, 1.1f);
        material.k = Rgb(3.9f, 2.4f, 2.2f);
        material.alphaU = material.alphaV = 0.2f;
        const int32_t id = scene.addMaterial(material);
        const float x = -0.9f + 0.25f * float(index++);
        addQuad(scene, {x, -0.9f, 0.2f}, {x, -0.2f, 0.6f}, {x + 0.2f, -0.2f, 0.6f},
                {x + 0.2f, -0.9f, 0.2f}, id, material.name.c_str());
    }
    Emitter point;
    point.type = EmitterType::Point;
    point.radiance = Rgb(0.5f);
    point.position = glm::vec3(0.5f, 0.5f, -0.5f);
    scene.addEmitter(point);
    Emitter spot;
    spot.type = EmitterType::Spot;
    spot.radiance = Rgb(2.0f);
    spot.position = glm::vec3(-0.5f, 0.8f, -0.5f);
    spot.direction = glm::vec3(0.2f, -1.0f, 0.5f);
    scene.addEmitter(spot);
    Emitter sky;
    sky.type = EmitterType::Constant;
    sky.radiance = Rgb(0.2f);
    scene.addEmitter(sky);
    Emitter sun;
    sun.type = EmitterType::Directional;
    sun.radiance = Rgb(1.0f);
    sun.direction = glm::vec3(0.1f, -0.2f, 1.0f);
    scene.addEmitter(sun);
    Image sky2;
    sky2.width = 4;
    sky2.height = 2;
    sky2.rgb = {1, 2, 3, 0, 0, 0, 4, 4, 4, 0.5f, 0.5f, 0.5f, 1, 1, 1, 2, 2, 2, 0, 0, 0, 9, 0, 0};
    scene.images.push_back(sky2);
    Emitter envmap;
    envmap.type = EmitterType::Envmap;
    envmap.image = 0;
    scene.addEmitter(envmap);
    return scene;
}

TEST(Renderer, EveryMaterialAndLightRendersFiniteValues) {
    const Scene scene = makeEverythingScene();
    RenderOptions options;
    options.computeVariance = options.computeAlbedo = options.computeNormal = true;
    for (LightingStrategy strategy : {LightingStrategy::NeeMis, LightingStrategy::BsdfSamplingOnly,
                                      LightingStrategy::LightSamplingOnly}) {
        options.lightingStrategy = strategy;
        const RenderResult result = renderWith(scene, 8, 2, 9, options);
        EXPECT_TRUE(allFinite(result.color.rgb));
        EXPECT_TRUE(allFinite(result.variance));
        EXPECT_TRUE(allFinite(result.albedo));
        EXPECT_TRUE(allFinite(result.normal));
        EXPECT_EQ(result.stats.nonFiniteSamples, 0u);
        EXPECT_GT(imageMean(result.color.rgb), 0.0);
        EXPECT_EQ(result.color.rgb.size(), 3u * 24u * 24u);
        EXPECT_EQ(result.stats.paths, 8u * 24u * 24u);
        EXPECT_GT(result.stats.rays, result.stats.paths);
        EXPECT_GT(result.stats.averagePathLength, 1.0);
    }
}

TEST(Renderer, CancellationKeepsWholePasses) {
    const Scene scene = makeSmallCornellBox(16, 16);
    std::atomic<bool> cancel{false};
    RenderOptions options;
    options.cancel = &cancel;
    int progressCalls = 0;
    options.onProgress = [&](const RenderProgress& progress) {
        ++progressCalls;
        EXPECT_EQ(progress.passesTotal, 50);
        if (progress.passesDone == 3) cancel = true;
    };
    const RenderResult result = renderWith(scene, 50, 2, 1, options);
    EXPECT_TRUE(result.stats.cancelled);
    EXPECT_EQ(result.stats.samplesPerPixel, 3);
    EXPECT_EQ(progressCalls, 3);
    // The same three passes as an uncancelled 3-spp render.
    EXPECT_EQ(result.color.rgb, renderWith(scene, 3, 1, 1).color.rgb);
}

// Camera rays end at the far clip plane (Mitsuba's far_clip): with the plane in front of every
// surface the image is black (no environment), with the default 1e4 it is not.
TEST(Renderer, FarClipPlaneEndsCameraRays) {
    Scene scene = makeSmallCornellBox(16, 16);
    const RenderResult seen = renderWith(scene, 2, 2, 1);
    double seenSum = 0.0;
    for (float value : seen.color.rgb) seenSum += value;
    EXPECT_GT(seenSum, 0.0);
    scene.camera.farClip = 1.5f * scene.camera.nearClip;
    const RenderResult clipped = renderWith(scene, 2, 2, 1);
    for (float value : clipped.color.rgb) ASSERT_EQ(value, 0.0f);
    EXPECT_EQ(clipped.stats.rays, clipped.stats.paths);  // one camera ray each, nothing hit
}

TEST(Renderer, OrthographicCameraShootsParallelRaysFromTheScaledFilm) {
    // Mitsuba's orthographic sensor: camera-space x in [-1, 1] (the image's left at +x), y in
    // [-h / w, h / w] (up at +y), rays along camera +z from the near plane, maxt = far - near;
    // to_world's scale sizes the film.
    Camera camera;
    camera.projection = CameraProjection::Orthographic;
    camera.nearClip = 0.5f;
    camera.farClip = 20.0f;
    glm::mat4 toWorld(1.0f);
    toWorld[0] = glm::vec4(3.0f, 0.0f, 0.0f, 0.0f);
    toWorld[1] = glm::vec4(0.0f, 3.0f, 0.0f, 0.0f);
    toWorld[3] = glm::vec4(1.0f, 2.0f, -5.0f, 1.0f);
    camera.cameraToWorld = toWorld;
    const CameraRayGenerator rays(camera, 40, 20);
    const Ray centre = rays.generate(glm::vec2(20.0f, 10.0f));
    EXPECT_NEAR(glm::length(centre.origin - glm::vec3(1.0f, 2.0f, -4.5f)), 0.0f, 1e-6f);
    EXPECT_EQ(centre.direction, glm::vec3(0.0f, 0.0f, 1.0f));
    EXPECT_EQ(centre.tMin, 0.0f);
    EXPECT_EQ(centre.tMax, 19.5f);
    const Ray topLeft = rays.generate(glm::vec2(0.0f, 0.0f));
    EXPECT_NEAR(glm::length(topLeft.origin - glm::vec3(1.0f + 3.0f, 2.0f + 1.5f, -4.5f)), 0.0f, 1e-5f);
    EXPECT_EQ(topLeft.direction, centre.direction);
    const Ray bottomRight = rays.generate(glm::vec2(40.0f, 20.0f));
    EXPECT_NEAR(glm::length(bottomRight.origin - glm::vec3(1.0f - 3.0f, 2.0f - 1.5f, -4.5f)), 0.0f,
                1e-5f);
}

TEST(Renderer, OrthographicImageOfTheBoxIsIndependentOfDistance) {
    // Moving an orthographic camera back along its axis changes nothing it sees (no
    // perspective): the same pixels, up to the path tracer's noise (same seed, same sampling).
    Scene near = makeSmallCornellBox(16, 16);
    near.camera.projection = CameraProjection::Orthographic;
    glm::mat4 toWorld = near.camera.cameraToWorld;
    toWorld[0] *= 0.3f;
    toWorld[1] *= 0.3f;
    near.camera.cameraToWorld = toWorld;
    Scene far = near;
    far.camera.cameraToWorld[3] -= 0.5f * far.camera.cameraToWorld[2];  // half a unit further back
    const RenderResult a = renderWith(near, 8, 2, 1);
    const RenderResult b = renderWith(far, 8, 2, 1);
    double sumA = 0.0, sumB = 0.0;
    for (float value : a.color.rgb) sumA += value;
    for (float value : b.color.rgb) sumB += value;
    EXPECT_GT(sumA, 0.0);
    EXPECT_NEAR(sumA / sumB, 1.0, 0.02);
    const double leftRed = columnRange(a, 0, 3, 0), leftGreen = columnRange(a, 0, 3, 1);
    EXPECT_GT(leftRed, leftGreen);  // still the red wall on the left
}

TEST(Renderer, TimeLimitWithoutSppStopsAfterAPass) {
    const Scene scene = makeSmallCornellBox(16, 16);
    RenderOptions options;
    options.timeLimitSeconds = 0.2;
    options.samplesPerPixel = -1;
    options.threads = 2;
    const RenderResult result = renderScene(scene, options);
    EXPECT_GE(result.stats.samplesPerPixel, 1);
    EXPECT_GE(result.stats.wallSeconds, 0.2);  // (no upper bound: this machine is shared)
    EXPECT_FALSE(result.stats.cancelled);
}

TEST(Renderer, RecordedRaysReplayThroughEmbree) {
    const Scene scene = makeSmallCornellBox(16, 16);
    std::vector<RecordedRay> rays;
    RenderOptions options;
    options.recordedRays = &rays;
    const RenderResult result = renderWith(scene, 2, 2, 1, options);
    // Pass 0's rays only: about half of all rays of the two passes.
    EXPECT_GT(rays.size(), result.stats.rays / 4);
    EXPECT_LT(rays.size(), result.stats.rays);
    const EmbreeScene embree(scene);
    const uint64_t found = traceRecordedRays(embree, rays, 0, rays.size());
    EXPECT_GT(found, 0u);
    EXPECT_LE(found, rays.size());
    // The limit is respected.
    std::vector<RecordedRay> few;
    options.recordedRays = &few;
    options.maxRecordedRays = 16 * 5;
    renderWith(scene, 1, 2, 1, options);
    EXPECT_LE(few.size(), 80u);
    EXPECT_GT(few.size(), 0u);
}

TEST(Renderer, BadScenesAreErrors) {
    Scene scene = makeSmallCornellBox(8, 8);
    scene.meshes[0].material = 99;
    EXPECT_THROW(renderWith(scene, 1, 1, 0), std::runtime_error);
    Scene badIndex = makeSmallCornellBox(8, 8);
    badIndex.meshes[1].triangles[0].y = 17;
    EXPECT_THROW(renderWith(badIndex, 1, 1, 0), std::runtime_error);
    Scene nanVertex = makeSmallCornellBox(8, 8);
    nanVertex.meshes[2].positions[0].x = NAN;
    EXPECT_THROW(renderWith(nanVertex, 1, 1, 0), std::runtime_error);
    Scene zeroFilm = makeSmallCornellBox(0, 8);
    EXPECT_THROW(renderWith(zeroFilm, 1, 1, 0), std::runtime_error);
    Scene noImage = makeSmallCornellBox(8, 8);
    Emitter envmap;
    envmap.type = EmitterType::Envmap;
    envmap.image = 3;
    noImage.addEmitter(envmap);
    EXPECT_THROW(renderWith(noImage, 1, 1, 0), std::runtime_error);
}

}  // namespace
}  // namespace pg::test
