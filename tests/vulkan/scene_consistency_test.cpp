// Shader-vs-CPU consistency of the scene on the device (shaders/include/scene_access.glsl over
// host/vulkan/device_scene.h): surface interactions, textures and BsdfParams, camera rays,
// filter offsets, ray offsets and shading frames, on the shared scenes and the scenes built in
// code, against the CPU path's own functions. Light sampling: scene_light_consistency_test.cpp.
// Each test prints its worst case.
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "host/bsdf/bsdf.h"
#include "host/ray_offset.h"
#include "host/surface_interaction.h"
#include "host/vulkan/device_scene_buffers.h"
#include "host/vulkan/vulkan_buffer.h"
#include "shaders/shared/scene_test_layout.h"
#include "tests/vulkan/scene_consistency_support.h"
#include "tests/vulkan/vulkan_test_support.h"

namespace pg::test {
namespace {

using namespace pg_shared;

class SceneConsistencyTest : public SceneShaderTest {};

bool sameBits(const glm::vec3& a, const glm::vec3& b) {
    return std::bit_cast<glm::uvec3>(a) == std::bit_cast<glm::uvec3>(b);
}

// Random barycentrics in the triangle, with the corners and edges among them.
glm::vec2 randomBarycentrics(std::mt19937& rng, int index) {
    static const glm::vec2 kSpecial[] = {{0, 0}, {1, 0}, {0, 1}, {0.5f, 0.5f}, {0.5f, 0}, {0, 0.5f}};
    if (index < 6) return kSpecial[index];
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    glm::vec2 b(uniform(rng), uniform(rng));
    if (b.x + b.y > 1.0f) b = glm::vec2(1.0f) - b;
    return b;
}

TEST_F(SceneConsistencyTest, SurfaceInteractionsMatchTheCpu) {
    WorstCase worst;
    size_t bitIdentical = 0, total = 0;
    for (const NamedScene& named : consistencyScenes()) {
        SCOPED_TRACE(named.name);
        const Scene& scene = *named.scene;
        FlattenedScene flat(scene, scene.film.width, scene.film.height);
        ASSERT_GT(flat.data.triangles.size(), 0u);
        vk::DeviceSceneBuffers buffers(context(), flat.data);
        std::mt19937 rng(17);
        std::uniform_int_distribution<uint32_t> triangle(0, uint32_t(flat.data.triangles.size() - 1));
        std::vector<SceneSurfaceQuery> queries(4096);
        for (size_t i = 0; i < queries.size(); ++i) {
            const glm::vec2 b = randomBarycentrics(rng, int(i));
            queries[i] = {i < 6 ? 0u : triangle(rng), b.x, b.y};
        }
        const auto results =
            runner().run<SceneSurfaceQuery, SceneSurfaceResult>("scene_surface.comp", buffers, queries);
        for (size_t i = 0; i < queries.size(); ++i) {
            const glm::uvec2 owner = flat.triangleOwners[queries[i].globalTriangle];
            const pg::SurfaceInteraction cpu =
                surfaceAtBarycentrics(scene, owner.x, owner.y, queries[i].b1, queries[i].b2);
            const SceneSurfaceResult& gpu = results[i];
            ASSERT_EQ(gpu.meshIndex, owner.x) << i;
            ASSERT_EQ(gpu.triangleIndex, owner.y) << i;
            const double difference = std::max(
                {relativeDifference(gpu.point, cpu.position.point),
                 relativeDifference(gpu.error, cpu.position.error),
                 relativeDifference(gpu.geometricNormal, cpu.geometricNormal),
                 relativeDifference(gpu.shadingNormal, cpu.shadingNormal),
                 relativeDifference(glm::vec3(gpu.uv, 0.0f), glm::vec3(cpu.uv, 0.0f))});
            worst.add(difference, named.name + " triangle " + std::to_string(queries[i].globalTriangle) +
                                      " point " + format(gpu.point) + " vs " + format(cpu.position.point));
            EXPECT_LE(difference, 1e-5) << "query " << i;
            bitIdentical += sameBits(gpu.point, cpu.position.point) && sameBits(gpu.error, cpu.position.error);
            ++total;
        }
    }
    std::printf("surface interactions: worst relative difference %.3g (%s); position and error "
                "bit-identical in %zu of %zu\n",
                worst.relative, worst.where.c_str(), bitIdentical, total);
}

// uvs inside [0, 1], slightly outside, and far outside.
glm::vec2 randomUv(std::mt19937& rng, int index) {
    const float ranges[] = {1.0f, 3.0f, 60.0f, 5000.0f};
    const float range = ranges[index % 4];
    std::uniform_real_distribution<float> uniform(index % 4 == 0 ? 0.0f : -range, range);
    return glm::vec2(uniform(rng), uniform(rng));
}

TEST_F(SceneConsistencyTest, TexturesAndBsdfParamsMatchTheCpu) {
    WorstCase worst;
    for (const NamedScene& named : consistencyScenes()) {
        SCOPED_TRACE(named.name);
        const Scene& scene = *named.scene;
        FlattenedScene flat(scene, scene.film.width, scene.film.height);
        vk::DeviceSceneBuffers buffers(context(), flat.data);
        const size_t textureCount = std::max<size_t>(scene.textures.size(), 1);
        std::mt19937 rng(23);
        std::vector<SceneMaterialQuery> queries(std::max<size_t>(2048, 128 * std::max(textureCount, scene.materials.size())));
        for (size_t i = 0; i < queries.size(); ++i) {
            // Without Scene textures, the defaults (always present) are evaluated.
            const uint32_t texture = scene.textures.empty() ? uint32_t(flat.data.textures.size() - 1)
                                                            : uint32_t(i % scene.textures.size());
            queries[i] = {texture, uint32_t(i % scene.materials.size()), randomUv(rng, int(i / textureCount)),
                          std::uniform_real_distribution<float>(0.0f, 1.0f)(rng), PG_SCENE_NONE,
                          glm::vec2(0.0f)};
            // Every other query is on a triangle (mesh attributes read its vertices or face).
            if (i % 2 == 1 && !flat.triangleOwners.empty()) {
                queries[i].globalTriangle = uint32_t(rng() % flat.triangleOwners.size());
                queries[i].barycentric = randomBarycentrics(rng, int(i / 2));
            }
        }
        const auto results = runner().run<SceneMaterialQuery, SceneMaterialResult>(
            "scene_material.comp", buffers, queries);
        for (size_t i = 0; i < queries.size(); ++i) {
            const SceneMaterialQuery& q = queries[i];
            const SceneMaterialResult& gpu = results[i];
            TextureLookup at{q.uv};
            if (q.globalTriangle != PG_SCENE_NONE) {
                const glm::uvec2 owner = flat.triangleOwners[q.globalTriangle];
                at.mesh = int32_t(owner.x);
                at.triangle = owner.y;
                at.barycentric = q.barycentric;
            }
            const Rgb texture = scene.textures.empty() ? Rgb(1.0f) : evalTexture(scene, TextureId(q.texture), at);
            const BsdfParams cpu = resolveBsdfParams(scene, scene.materials[q.material], at);
            const std::string where = named.name + " texture " + std::to_string(q.texture) + " material " +
                                      std::to_string(q.material) + " uv (" + std::to_string(q.uv.x) +
                                      ", " + std::to_string(q.uv.y) + ")";
            const double difference = std::max(
                {relativeDifference(gpu.texture, texture), relativeDifference(gpu.reflectance, cpu.reflectance),
                 relativeDifference(gpu.specularReflectance, cpu.specularReflectance),
                 relativeDifference(gpu.specularTransmittance, cpu.specularTransmittance),
                 relativeDifference(gpu.eta, cpu.eta), relativeDifference(gpu.k, cpu.k),
                 relativeDifference(gpu.eta1, cpu.eta1), relativeDifference(gpu.alphaU, cpu.alphaU),
                 relativeDifference(gpu.alphaV, cpu.alphaV),
                 relativeDifference(gpu.exponent, cpu.exponent)});
            worst.add(difference, where + ": texture " + format(gpu.texture) + " vs " + format(texture));
            ASSERT_LE(difference, 1e-5) << where << ": texture " << format(gpu.texture) << " vs "
                                        << format(texture);
            ASSERT_EQ(gpu.type, uint32_t(cpu.type)) << where;
            ASSERT_EQ((gpu.flags & SCENE_TEST_TWO_SIDED) != 0u, cpu.twoSided) << where;
            ASSERT_EQ((gpu.flags & SCENE_TEST_NONLINEAR) != 0u, cpu.nonlinear) << where;
            ASSERT_EQ(gpu.variant, uint32_t(cpu.wardVariant)) << where;
            const Material& blended = blendedMaterial(scene, scene.materials[q.material], at, q.pick);
            ASSERT_EQ(gpu.blended, uint32_t(&blended - scene.materials.data())) << where << " pick " << q.pick;
            ASSERT_EQ((gpu.flags & SCENE_TEST_BECKMANN) != 0u,
                      cpu.distribution == MicrofacetDistribution::Beckmann)
                << where;
        }
    }
    std::printf("textures and BsdfParams: worst relative difference %.3g (%s)\n", worst.relative,
                worst.where.c_str());
}

// Films of every filter type (Mitsuba's radii and a few others).
std::vector<Film> filterVariants() {
    std::vector<Film> films;
    auto add = [&](FilterType type, float radius, float stddev) {
        Film film;
        film.filter = type;
        film.filterRadius = radius;
        film.gaussianStddev = stddev;
        films.push_back(film);
    };
    add(FilterType::Box, 0.5f, 0.5f);
    add(FilterType::Box, 1.5f, 0.5f);
    add(FilterType::Tent, 1.0f, 0.5f);
    add(FilterType::Tent, 2.5f, 0.5f);
    add(FilterType::Gaussian, 2.0f, 0.5f);  // Mitsuba's default
    add(FilterType::Gaussian, 1.0f, 0.25f);
    add(FilterType::Gaussian, 4.0f, 1.0f);
    add(FilterType::Gaussian, 0.9f, 0.3f);  // radius 3 stddev
    return films;
}

// Uniform numbers in [0, 1) with the extremes the RNG can produce (multiples of 2^-24).
float filterUniform(std::mt19937& rng, int index) {
    const float ulp = 5.9604644775390625e-8f;
    if (index < 16) return float(index) * ulp;
    if (index < 32) return 1.0f - float(index - 15) * ulp;
    if (index < 48) return 0.5f + float(index - 40) * ulp;
    return float(rng() >> 8) * ulp;
}

TEST_F(SceneConsistencyTest, OrthographicCameraRaysMatchTheCpu) {
    // The every-light scene seen by a scaled orthographic camera: same origins (to the rounding
    // of the film point's transform), same directions and near distance.
    Scene scene = makeEveryLightScene();
    scene.camera.projection = CameraProjection::Orthographic;
    scene.camera.cameraToWorld[0] *= 2.5f;
    scene.camera.cameraToWorld[1] *= 2.5f;
    FlattenedScene flat(scene, scene.film.width, scene.film.height);
    vk::DeviceSceneBuffers buffers(context(), flat.data);
    std::mt19937 rng(37);
    std::uniform_real_distribution<float> x(0.0f, float(scene.film.width));
    std::uniform_real_distribution<float> y(0.0f, float(scene.film.height));
    std::vector<SceneCameraQuery> queries(1024);
    for (SceneCameraQuery& query : queries) query = {glm::vec2(x(rng), y(rng)), glm::vec2(0.5f)};
    const auto results =
        runner().run<SceneCameraQuery, SceneCameraResult>("scene_camera.comp", buffers, queries);
    double worst = 0.0;
    for (size_t i = 0; i < queries.size(); ++i) {
        const Ray cpu = flat.camera.generate(queries[i].filmPosition);
        const SceneCameraResult& gpu = results[i];
        const double origin = double(glm::length(gpu.origin - cpu.origin)) /
                              std::max(1.0, double(glm::length(cpu.origin)));
        worst = std::max({worst, origin, relativeDifference(gpu.direction, cpu.direction)});
        ASSERT_LE(origin, 1e-6) << i;
        ASSERT_LE(relativeDifference(gpu.direction, cpu.direction), 1e-6) << i;
        ASSERT_EQ(gpu.tMin, cpu.tMin) << i;
    }
    std::printf("orthographic camera rays: worst relative difference %.3g\n", worst);
}

TEST_F(SceneConsistencyTest, CameraRaysAndFilterOffsetsMatchTheCpu) {
    WorstCase worstRay, worstOffset[3];
    std::vector<std::pair<std::string, Film>> runs;
    for (const NamedScene& named : consistencyScenes()) {
        SCOPED_TRACE(named.name);
        std::vector<Film> films = {named.scene->film};
        if (named.name == "every-light") {
            for (const Film& variant : filterVariants()) films.push_back(variant);
        }
        for (const Film& film : films) {
            const Scene& scene = *named.scene;
            FlattenedScene flat(scene, scene.film.width, scene.film.height, film);
            vk::DeviceSceneBuffers buffers(context(), flat.data);
            std::mt19937 rng(31);
            std::uniform_real_distribution<float> x(-0.25f * float(scene.film.width), 1.25f * float(scene.film.width));
            std::uniform_real_distribution<float> y(-0.25f * float(scene.film.height), 1.25f * float(scene.film.height));
            std::vector<SceneCameraQuery> queries(4096);
            for (size_t i = 0; i < queries.size(); ++i) {
                queries[i] = {glm::vec2(x(rng), y(rng)),
                              glm::vec2(filterUniform(rng, int(i)), filterUniform(rng, int(i + 7) % 4096))};
            }
            const auto results = runner().run<SceneCameraQuery, SceneCameraResult>("scene_camera.comp",
                                                                                    buffers, queries);
            const int type = int(film.filter);
            for (size_t i = 0; i < queries.size(); ++i) {
                const Ray cpu = flat.camera.generate(queries[i].filmPosition);
                const SceneCameraResult& gpu = results[i];
                ASSERT_TRUE(sameBits(gpu.origin, cpu.origin)) << i;
                const double rayDifference = std::max(relativeDifference(gpu.direction, cpu.direction),
                                                      relativeDifference(gpu.tMin, cpu.tMin));
                worstRay.add(rayDifference, named.name + " film position (" +
                                                std::to_string(queries[i].filmPosition.x) + ", " +
                                                std::to_string(queries[i].filmPosition.y) + ")");
                ASSERT_LE(rayDifference, 1e-5) << i;
                const glm::vec2 offset = flat.filter.sampleOffset(queries[i].u);
                const double offsetDifference =
                    std::max(std::abs(double(gpu.filterOffset.x) - offset.x),
                             std::abs(double(gpu.filterOffset.y) - offset.y)) / double(film.filterRadius);
                char where[160];
                std::snprintf(where, sizeof where, "radius %.2f stddev %.2f u (%.9g, %.9g): %.9g vs %.9g",
                              film.filterRadius, film.gaussianStddev, queries[i].u.x, queries[i].u.y,
                              gpu.filterOffset.x, offset.x);
                worstOffset[type].add(offsetDifference, where);
                ASSERT_LE(offsetDifference, 1e-5) << where;
            }
        }
    }
    std::printf("camera rays: worst relative difference %.3g (%s)\n", worstRay.relative,
                worstRay.where.c_str());
    const char* names[] = {"box", "tent", "gaussian"};
    for (int type = 0; type < 3; ++type) {
        std::printf("filter offsets (%s): worst difference %.3g of the radius (%s)\n", names[type],
                    worstOffset[type].relative, worstOffset[type].where.c_str());
    }
}

glm::vec3 randomUnit(std::mt19937& rng) {
    std::normal_distribution<float> normal;
    return glm::normalize(glm::vec3(normal(rng), normal(rng), normal(rng)));
}

TEST_F(SceneConsistencyTest, RayOffsetsAreBitIdenticalAndFramesAgree) {
    const Scene scene = makeEveryLightScene();
    FlattenedScene flat(scene, 8, 8);
    vk::DeviceSceneBuffers buffers(context(), flat.data);
    std::mt19937 rng(41);
    std::uniform_real_distribution<float> exponent(-3.0f, 4.0f), sign(-1.0f, 1.0f), errorScale(0.0f, 4.0f);
    auto randomPoint = [&]() {
        glm::vec3 p;
        for (int c = 0; c < 3; ++c) p[c] = (rng() % 9 == 0) ? 0.0f : std::copysign(std::pow(10.0f, exponent(rng)), sign(rng));
        return p;
    };
    auto randomNormal = [&](int index) {
        if (index % 7 == 0) return glm::vec3(0, index % 2 == 0 ? 1.0f : -1.0f, 0);  // axis-aligned: zeros
        if (index % 7 == 1) return glm::vec3(0, 0, -1.0f);                         // n.z = -1 branch
        return randomUnit(rng);
    };
    std::vector<SceneRayOffsetQuery> queries(4096);
    for (size_t i = 0; i < queries.size(); ++i) {
        SceneRayOffsetQuery& q = queries[i];
        q.point = randomPoint();
        q.error = i % 5 == 0 ? glm::vec3(0.0f) : kPgErrorGamma7 * glm::abs(q.point) * errorScale(rng);
        q.normal = randomNormal(int(i));
        q.direction = randomUnit(rng);
        q.otherPoint = randomPoint();
        q.otherError = kPgErrorGamma7 * glm::abs(q.otherPoint) * errorScale(rng);
        q.otherNormal = randomUnit(rng);
    }
    const auto results = runner().run<SceneRayOffsetQuery, SceneRayOffsetResult>("scene_ray_offset.comp",
                                                                                  buffers, queries);
    WorstCase worstFrame;
    size_t frameBitIdentical = 0;
    for (size_t i = 0; i < queries.size(); ++i) {
        const SceneRayOffsetQuery& q = queries[i];
        const SceneRayOffsetResult& gpu = results[i];
        const pg::PointWithError from{q.point, q.error}, to{q.otherPoint, q.otherError};
        ASSERT_TRUE(sameBits(gpu.origin, offsetRayOrigin(from, q.normal, q.direction)))
            << i << ": " << format(gpu.origin) << " vs " << format(offsetRayOrigin(from, q.normal, q.direction));
        const ShadowSegment segment = spawnShadowSegment(from, q.normal, to, q.otherNormal);
        ASSERT_TRUE(sameBits(gpu.segmentOrigin, segment.origin)) << i;
        ASSERT_TRUE(sameBits(gpu.segmentDirection, segment.direction)) << i;
        ASSERT_EQ(gpu.segmentTMax, segment.tMax) << i;
        const ShadowSegment toPoint = spawnShadowSegmentToPoint(from, q.normal, q.otherPoint);
        ASSERT_TRUE(sameBits(gpu.pointSegmentOrigin, toPoint.origin)) << i;
        ASSERT_TRUE(sameBits(gpu.pointSegmentDirection, toPoint.direction)) << i;
        const pg::ShadingFrame frame = pg::ShadingFrame::fromNormal(q.normal);
        const glm::vec3 local = frame.toLocal(q.direction);
        const double difference = std::max({relativeDifference(gpu.frameS, frame.s),
                                            relativeDifference(gpu.frameT, frame.t),
                                            relativeDifference(gpu.local, local)});
        worstFrame.add(difference, "normal " + format(q.normal));
        EXPECT_LE(difference, 1e-6) << i;
        frameBitIdentical += sameBits(gpu.frameS, frame.s) && sameBits(gpu.frameT, frame.t) &&
                             sameBits(gpu.local, local);
    }
    std::printf("ray offsets and shadow segments: bit-identical in all %zu queries; shading frames: "
                "worst relative difference %.3g, bit-identical in %zu\n",
                queries.size(), worstFrame.relative, frameBitIdentical);
}

// Every table uploads into a buffer of its size; prints the sizes and the upload time.
TEST_F(SceneConsistencyTest, UploadsEveryTable) {
    for (const NamedScene& named : consistencyScenes()) {
        SCOPED_TRACE(named.name);
        const Scene& scene = *named.scene;
        const auto flattenStart = std::chrono::steady_clock::now();
        const DeviceSceneData data = flattenScene(scene, scene.film.width, scene.film.height);
        const double flattenSeconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - flattenStart).count();
        vk::DeviceSceneBuffers buffers(context(), data);
        const std::vector<DeviceSceneTable> tables = deviceSceneTables(data);
        ASSERT_EQ(buffers.tableSizes().size(), tables.size());
        size_t total = 0;
        for (const DeviceSceneTable& table : tables) {
            EXPECT_EQ(buffers.buffer(table.binding).size(), table.bytes) << table.name;
            total += table.bytes;
        }
        EXPECT_EQ(buffers.byteSize(), total);
        std::printf("%s: %s\n  %zu bytes in %zu tables (positions %zu, triangles %zu, image pixels "
                    "%zu, distribution data %zu), flattened in %.2f ms, uploaded in %.2f ms\n",
                    named.name.c_str(), describeSceneFeatures(buffers.features()).c_str(), total,
                    tables.size(), tables[PG_SCENE_POSITIONS_BINDING].bytes,
                    tables[PG_SCENE_TRIANGLES_BINDING].bytes, tables[PG_SCENE_IMAGE_PIXELS_BINDING].bytes,
                    tables[PG_SCENE_DISTRIBUTION_DATA_BINDING].bytes, 1e3 * flattenSeconds,
                    1e3 * buffers.uploadSeconds());
    }
}

// Specialized to what the scene uses, the same shaders give the same bits.
TEST_F(SceneConsistencyTest, SpecializedPipelinesGiveTheSameResults) {
    for (const char* name : {"every-texture", "every-light"}) {
        SCOPED_TRACE(name);
        const Scene scene = std::string(name) == "every-light" ? makeEveryLightScene() : makeEveryTextureScene();
        FlattenedScene flat(scene, scene.film.width, scene.film.height);
        vk::DeviceSceneBuffers buffers(context(), flat.data);
        const auto specialization = vk::sceneSpecializationConstants(flat.data.features());
        std::mt19937 rng(5);
        std::vector<SceneMaterialQuery> materials(512);
        for (size_t i = 0; i < materials.size(); ++i) {
            materials[i] = {uint32_t(i % flat.data.textures.size()), uint32_t(i % scene.materials.size()),
                            randomUv(rng, int(i)), 0.5f, PG_SCENE_NONE, glm::vec2(0.0f)};
        }
        std::vector<SceneCameraQuery> camera(512);
        for (size_t i = 0; i < camera.size(); ++i) {
            camera[i] = {glm::vec2(float(i % 37), float(i % 23)), glm::vec2(filterUniform(rng, int(i)), 0.3f)};
        }
        using M = SceneMaterialResult;
        using C = SceneCameraResult;
        const auto plainMaterials = runner().run<SceneMaterialQuery, M>("scene_material.comp", buffers, materials);
        const auto specialMaterials =
            runner().run<SceneMaterialQuery, M>("scene_material.comp", buffers, materials, specialization);
        const auto plainCamera = runner().run<SceneCameraQuery, C>("scene_camera.comp", buffers, camera);
        const auto specialCamera =
            runner().run<SceneCameraQuery, C>("scene_camera.comp", buffers, camera, specialization);
        for (size_t i = 0; i < materials.size(); ++i) {
            ASSERT_TRUE(sameBits(plainMaterials[i].texture, specialMaterials[i].texture)) << i;
            ASSERT_TRUE(sameBits(plainMaterials[i].reflectance, specialMaterials[i].reflectance)) << i;
        }
        for (size_t i = 0; i < camera.size(); ++i) {
            ASSERT_TRUE(sameBits(plainCamera[i].direction, specialCamera[i].direction)) << i;
            ASSERT_EQ(plainCamera[i].filterOffset, specialCamera[i].filterOffset) << i;
        }
        // Light sampling, the biggest switch: same bits, and the time of one dispatch of 2^16
        // samples (the second run of each pipeline, so compilation is excluded).
        std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
        std::vector<SceneLightSampleQuery> lights(1 << 16);
        for (SceneLightSampleQuery& q : lights) {
            q = {glm::vec3(uniform(rng), uniform(rng), uniform(rng)), uniform(rng), uniform(rng),
                 glm::vec2(uniform(rng), uniform(rng))};
        }
        using L = SceneLightSampleResult;
        auto timedRun = [&](const std::vector<vk::SpecializationConstant>& constants, double* seconds) {
            runner().run<SceneLightSampleQuery, L>("scene_light_sample.comp", buffers, lights, constants);
            const auto start = std::chrono::steady_clock::now();
            auto results = runner().run<SceneLightSampleQuery, L>("scene_light_sample.comp", buffers, lights, constants);
            *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            return results;
        };
        double plainSeconds = 0.0, specialSeconds = 0.0;
        const auto plainLights = timedRun({}, &plainSeconds);
        const auto specialLights = timedRun(specialization, &specialSeconds);
        for (size_t i = 0; i < lights.size(); ++i) {
            ASSERT_EQ(plainLights[i].flags, specialLights[i].flags) << i;
            ASSERT_TRUE(sameBits(plainLights[i].value, specialLights[i].value)) << i;
            ASSERT_EQ(plainLights[i].pdf, specialLights[i].pdf) << i;
        }
        std::printf("%s (%s): 2^16 light samples in %.2f ms unspecialized, %.2f ms specialized\n",
                    name, describeSceneFeatures(flat.data.features()).c_str(), 1e3 * plainSeconds,
                    1e3 * specialSeconds);
    }
}

}  // namespace
}  // namespace pg::test
