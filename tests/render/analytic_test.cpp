// Renders whose exact answer is known: a diffuse plane under a constant environment, a
// directional, a point and a spot light, and the furnace (a closed box whose walls all emit and
// reflect), including Mitsuba's max-depth semantics.
#include <cmath>

#include <gtest/gtest.h>

#include "host/sampling.h"
#include "render_test_scenes.h"

namespace pg::test {
namespace {

// A large diffuse plane y = 0 (normal +y) and a camera above it looking straight down.
Scene makePlaneScene(Rgb albedo, float cameraHeight, float fovDegrees, int size) {
    Scene scene;
    const int32_t material = addDiffuseMaterial(scene, albedo, false);
    const float extent = 1000.0f;
    addQuadFacing(scene, {-extent, 0, -extent}, {extent, 0, -extent}, {extent, 0, extent},
                  {-extent, 0, extent}, {0, 1, 0}, material, "plane");
    scene.camera = lookAtCamera({0, cameraHeight, 0}, {0, 0, 0}, {0, 0, 1}, fovDegrees);
    scene.film.width = size;
    scene.film.height = size;
    scene.film.filter = FilterType::Box;
    scene.film.filterRadius = 0.5f;
    return scene;
}

void expectChannelMeans(const RenderResult& result, Rgb expected, double relativeTolerance) {
    const std::vector<float>& rgb = result.color.rgb;
    for (int c = 0; c < 3; ++c) {
        double sum = 0.0;
        for (size_t i = size_t(c); i < rgb.size(); i += 3) sum += rgb[i];
        const double mean = sum / double(rgb.size() / 3);
        EXPECT_NEAR(mean, expected[c], relativeTolerance * expected[c]) << "channel " << c;
    }
    EXPECT_TRUE(allFinite(rgb));
    EXPECT_EQ(result.stats.nonFiniteSamples, 0u);
}

TEST(Analytic, DiffusePlaneUnderConstantEnvironmentGivesAlbedoTimesRadiance) {
    const Rgb albedo(0.2f, 0.5f, 0.8f);
    const Rgb environment(1.0f, 2.0f, 0.5f);
    Scene scene = makePlaneScene(albedo, 2.0f, 40.0f, 32);
    Emitter constant;
    constant.type = EmitterType::Constant;
    constant.radiance = environment;
    scene.addEmitter(constant);
    for (LightingStrategy strategy : {LightingStrategy::NeeMis, LightingStrategy::BsdfSamplingOnly,
                                      LightingStrategy::LightSamplingOnly}) {
        RenderOptions options;
        options.lightingStrategy = strategy;
        const RenderResult result = renderWith(scene, 16, 2, 1, options);
        expectChannelMeans(result, albedo * environment, 0.01);
    }
}

TEST(Analytic, ConstantEnvmapMatchesConstantEnvironment) {
    const Rgb albedo(0.6f);
    Scene scene = makePlaneScene(albedo, 2.0f, 40.0f, 32);
    Image image;
    image.width = 8;
    image.height = 4;
    image.rgb.assign(3 * 8 * 4, 1.5f);
    scene.images.push_back(image);
    Emitter envmap;
    envmap.type = EmitterType::Envmap;
    envmap.image = 0;
    envmap.scale = 2.0f;
    scene.addEmitter(envmap);
    expectChannelMeans(renderWith(scene, 16, 2, 1), albedo * 3.0f, 0.01);
}

TEST(Analytic, DirectionalLightGivesLambertCosine) {
    const Rgb albedo(0.5f, 0.7f, 0.9f);
    Scene scene = makePlaneScene(albedo, 2.0f, 40.0f, 16);
    Emitter sun;
    sun.type = EmitterType::Directional;
    sun.radiance = Rgb(3.0f);
    const float angle = glm::radians(60.0f);
    sun.direction = glm::vec3(std::sin(angle), -std::cos(angle), 0.0f);  // travelling down
    scene.addEmitter(sun);
    // L = albedo / pi * E * cos(theta).
    expectChannelMeans(renderWith(scene, 4, 2, 1), albedo * (kInvPi * 3.0f * std::cos(angle)), 1e-4);
}

// Per-pixel expected radiance of the plane y = 0 lit by an isotropic point light (and a spot
// light whose beam covers the view) of intensity I at height h above the origin:
// albedo / pi * E with E = I * h / d^3, averaged over the pixel.
TEST(Analytic, PointLightMatchesIrradianceOverPiTimesAlbedo) {
    const Rgb albedo(0.8f, 0.5f, 0.3f);
    const int size = 32;
    const float cameraHeight = 3.0f, fov = 30.0f, lightHeight = 1.0f;
    for (EmitterType type : {EmitterType::Point, EmitterType::Spot}) {
        Scene scene = makePlaneScene(albedo, cameraHeight, fov, size);
        Emitter light;
        light.type = type;
        light.radiance = Rgb(5.0f);
        light.position = glm::vec3(0.0f, lightHeight, 0.0f);
        light.direction = glm::vec3(0.0f, -1.0f, 0.0f);
        light.cutoffAngleDegrees = 89.0f;  // spot: the whole visible plane is inside the beam
        light.beamWidthDegrees = 85.0f;
        scene.addEmitter(light);
        const RenderResult result = renderWith(scene, 64, 2, 3);
        const float tanHalf = std::tan(glm::radians(fov) * 0.5f);
        const glm::mat3 toWorld(scene.camera.cameraToWorld);
        // Irradiance at the plane point seen through film position (fx, fy).
        auto irradianceAt = [&](float fx, float fy) {
            // Camera looks down -y with up = +z; image left is camera +x.
            const float ndcX = 2.0f * fx / float(size) - 1.0f;
            const float ndcY = 2.0f * fy / float(size) - 1.0f;
            const glm::vec3 d = toWorld * glm::vec3(-ndcX * tanHalf, -ndcY * tanHalf, 1.0f);
            const glm::vec3 hit = glm::vec3(0, cameraHeight, 0) + d * (cameraHeight / -d.y);
            const float distance = glm::length(light.position - hit);
            return 5.0f * lightHeight / (distance * distance * distance);
        };
        double maxRelativeError = 0.0, sumRelativeError = 0.0;
        for (int y = 0; y < size; ++y) {
            for (int x = 0; x < size; ++x) {
                // The pixel's box-filtered expectation: average over an 8 x 8 sub-grid.
                double irradiance = 0.0;
                for (int sy = 0; sy < 8; ++sy) {
                    for (int sx = 0; sx < 8; ++sx) {
                        irradiance += irradianceAt(float(x) + (float(sx) + 0.5f) / 8.0f,
                                                   float(y) + (float(sy) + 0.5f) / 8.0f) / 64.0;
                    }
                }
                for (int c = 0; c < 3; ++c) {
                    const double expected = albedo[c] * kInvPi * irradiance;
                    const double actual = result.color.rgb[3 * size_t(y * size + x) + size_t(c)];
                    const double relativeError = std::abs(actual - expected) / expected;
                    maxRelativeError = std::max(maxRelativeError, relativeError);
                    sumRelativeError += relativeError;
                }
            }
        }
        // What remains is the noise of 64 jittered positions per pixel (~0.2% per pixel).
        EXPECT_LT(sumRelativeError / double(3 * size * size), 0.003) << "emitter type " << int(type);
        EXPECT_LT(maxRelativeError, 0.015) << "emitter type " << int(type);
    }
}

TEST(Analytic, SpotLightIsDarkOutsideItsCutoff) {
    Scene scene = makePlaneScene(Rgb(0.5f), 3.0f, 60.0f, 32);
    Emitter spot;
    spot.type = EmitterType::Spot;
    spot.radiance = Rgb(5.0f);
    spot.position = glm::vec3(0.0f, 1.0f, 0.0f);
    spot.direction = glm::vec3(0.0f, -1.0f, 0.0f);
    spot.cutoffAngleDegrees = 20.0f;
    spot.beamWidthDegrees = 15.0f;
    scene.addEmitter(spot);
    const RenderResult result = renderWith(scene, 2, 2, 3);
    // Centre pixel: inside the beam, E = I / h^2. Corner pixel: far outside the cutoff.
    const int centre = 3 * (16 * 32 + 16);
    EXPECT_NEAR(result.color.rgb[size_t(centre)], 0.5f * kInvPi * 5.0f, 0.02f);
    EXPECT_EQ(result.color.rgb[0], 0.0f);
}

// The furnace: every wall of a closed box emits Le (towards the inside) and reflects with
// albedo rho, so the radiance everywhere is Le * sum_{k < maxDepth} rho^k = Le / (1 - rho)
// unbounded. Exercises NEE + MIS on area lights, RR and the depth semantics at once.
Scene makeFurnace(float albedo, Rgb emitted) {
    Scene scene;
    const int32_t material = addDiffuseMaterial(scene, Rgb(albedo), false);
    const int32_t first = addClosedBox(scene, {-1, -1, -1}, {1, 1, 1}, material);
    for (int32_t mesh = first; mesh < first + 6; ++mesh) makeAreaLight(scene, mesh, emitted);
    scene.camera = lookAtCamera({0.1f, 0.2f, -0.5f}, {0.3f, 0.1f, 1.0f}, {0, 1, 0}, 90.0f);
    scene.film.width = 24;
    scene.film.height = 24;
    scene.film.filter = FilterType::Box;
    scene.film.filterRadius = 0.5f;
    return scene;
}

TEST(Analytic, FurnaceBoxConvergesToGeometricSeries) {
    const float rho = 0.5f;
    const Rgb emitted(1.0f, 0.5f, 2.0f);
    Scene scene = makeFurnace(rho, emitted);
    for (int rr : {0, 1}) {
        RenderOptions options;
        options.russianRoulette = rr;
        scene.settings.russianRouletteDepth = 2;
        const RenderResult result = renderWith(scene, 16, 2, 5, options);
        expectChannelMeans(result, emitted / (1.0f - rho), 0.01);
    }
    for (int maxDepth : {1, 2, 3}) {
        RenderOptions options;
        options.maxDepth = maxDepth;
        double series = 0.0;
        for (int k = 0; k < maxDepth; ++k) series += std::pow(double(rho), k);
        const RenderResult result = renderWith(scene, 16, 2, 5, options);
        expectChannelMeans(result, emitted * float(series), 0.01);
    }
    RenderOptions blackOptions;
    blackOptions.maxDepth = 0;
    EXPECT_EQ(imageMean(renderWith(scene, 1, 2, 5, blackOptions).color.rgb), 0.0);
}

TEST(Analytic, OneSidedEmitterIsDarkFromBehindAndTwoSidedIsNot) {
    for (bool twoSided : {false, true}) {
        Scene scene = makePlaneScene(Rgb(0.0f), 2.0f, 40.0f, 8);
        // The plane faces +y; a light facing away from the camera (normal -y) seen from above.
        scene.meshes.clear();
        const int32_t material = addDiffuseMaterial(scene, Rgb(0.0f), true);
        const int32_t mesh = addQuadFacing(scene, {-10, 0, -10}, {10, 0, -10}, {10, 0, 10},
                                           {-10, 0, 10}, {0, -1, 0}, material, "light");
        makeAreaLight(scene, mesh, Rgb(2.0f), twoSided);
        const double mean = imageMean(renderWith(scene, 2, 2, 1).color.rgb);
        EXPECT_NEAR(mean, twoSided ? 2.0 : 0.0, 1e-6) << "twoSided " << twoSided;
    }
}

}  // namespace
}  // namespace pg::test
