// Shader-vs-CPU consistency of the lights on the device (shaders/include/scene_lights.glsl over
// the tables host/vulkan/device_scene.cpp copies from the LightSet): light sampling from random
// reference points with the same uniforms (same light, same triangle, wi / value / pdf within
// 1e-4), and the area and environment radiance and densities MIS uses, for every light type on
// the shared scenes and the scenes built in code. Each test prints its worst case.
#include <cmath>
#include <cstdio>
#include <random>

#include <iterator>

#include <gtest/gtest.h>

#include "host/sampling.h"
#include "host/scene_bounds.h"
#include "host/surface_interaction.h"
#include "host/vulkan/device_scene_buffers.h"
#include "shaders/shared/scene_test_layout.h"
#include "tests/vulkan/scene_consistency_support.h"
#include "tests/vulkan/vulkan_test_support.h"

namespace pg::test {
namespace {

using namespace pg_shared;

class SceneLightConsistencyTest : public SceneShaderTest {};

const char* lightTypeName(EmitterType type) {
    static const char* const kNames[] = {"area",   "point",       "spot",     "constant",
                                         "envmap", "directional", "projector"};
    static_assert(std::size(kNames) == kEmitterTypeCount);
    return kNames[int(type)];
}

// Reference points: inside the scene's bounds (grown by a quarter) and on its surfaces.
std::vector<glm::vec3> referencePoints(const FlattenedScene& flat, size_t count, std::mt19937& rng) {
    const SceneBounds bounds = computeSceneBounds(flat.scene);
    const glm::vec3 grow = 0.25f * (bounds.upper - bounds.lower);
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    std::uniform_int_distribution<size_t> triangle(0, flat.triangleOwners.size() - 1);
    std::vector<glm::vec3> points(count);
    for (size_t i = 0; i < count; ++i) {
        if (i % 2 == 0) {
            const glm::uvec2 owner = flat.triangleOwners[triangle(rng)];
            float b1 = uniform(rng), b2 = uniform(rng);
            if (b1 + b2 > 1.0f) b1 = 1.0f - b1, b2 = 1.0f - b2;
            points[i] = surfaceAtBarycentrics(flat.scene, owner.x, owner.y, b1, b2).position.point;
        } else {
            const glm::vec3 t(uniform(rng), uniform(rng), uniform(rng));
            points[i] = bounds.lower - grow + t * (bounds.upper - bounds.lower + 2.0f * grow);
        }
    }
    return points;
}

TEST_F(SceneLightConsistencyTest, LightSamplesMatchTheCpu) {
    WorstCase worst[kEmitterTypeCount];
    size_t samples[kEmitterTypeCount] = {};
    size_t coneSamples = 0;
    for (const NamedScene& named : consistencyScenes()) {
        SCOPED_TRACE(named.name);
        const Scene& scene = *named.scene;
        FlattenedScene flat(scene, scene.film.width, scene.film.height);
        ASSERT_FALSE(flat.lights.empty());
        vk::DeviceSceneBuffers buffers(context(), flat.data);
        std::mt19937 rng(53);
        std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
        const std::vector<glm::vec3> references = referencePoints(flat, 8192, rng);
        std::vector<SceneLightSampleQuery> queries(references.size());
        for (size_t i = 0; i < queries.size(); ++i) {
            queries[i] = {references[i], uniform(rng), uniform(rng), glm::vec2(uniform(rng), uniform(rng))};
        }
        const auto results = runner().run<SceneLightSampleQuery, SceneLightSampleResult>(
            "scene_light_sample.comp", buffers, queries);
        for (size_t i = 0; i < queries.size(); ++i) {
            const SceneLightSampleQuery& q = queries[i];
            const SceneLightSampleResult& gpu = results[i];
            LightSample cpu;
            const bool sampled = flat.lights.sample(q.reference, q.uSelect, q.uTriangle, q.uPoint, &cpu);
            ASSERT_EQ((gpu.flags & SCENE_TEST_SAMPLED) != 0u, sampled) << "query " << i;
            if (!sampled) continue;
            ASSERT_EQ(gpu.lightIndex, cpu.lightIndex) << "query " << i;
            const Light& light = flat.lights.lights()[size_t(cpu.lightIndex)];
            if (light.type == EmitterType::Area) {
                // A sphere seen from outside is sampled by solid angle: no triangle.
                const bool cone = light.sphere && pg_shared::pgSphereConeApplies(
                                                      q.reference, light.sphereCenter, light.sphereRadius);
                const int triangle = cone ? -1
                                          : flat.lights.triangleDistribution(light.triangleDistribution)
                                                .sampleDiscrete(q.uTriangle, nullptr);
                ASSERT_EQ(gpu.triangle, triangle) << "query " << i;
                if (cone) ++coneSamples;
            }
            ASSERT_EQ((gpu.flags & SCENE_TEST_DELTA) != 0u, cpu.isDelta);
            ASSERT_EQ((gpu.flags & SCENE_TEST_INFINITE) != 0u, cpu.isInfinite);
            ASSERT_EQ((gpu.flags & SCENE_TEST_HAS_SURFACE) != 0u, cpu.lightHasSurface);
            // The spot's falloff goes to 0 at the cutoff: relative to the unattenuated value.
            double valueFloor = 1e-30;
            if (light.type == EmitterType::Spot) {
                const glm::vec3 toLight = light.position - q.reference;
                valueFloor = maxComponent(light.emission) / glm::dot(toLight, toLight);
            }
            const double difference = std::max(
                {relativeDifference(gpu.wi, cpu.wi), relativeDifference(gpu.value, cpu.value, valueFloor),
                 relativeDifference(gpu.pdf, cpu.pdf), relativeDifference(gpu.pointOnLight, cpu.pointOnLight.point),
                 relativeDifference(gpu.pointError, cpu.pointOnLight.error),
                 relativeDifference(gpu.lightNormal, cpu.lightNormal)});
            const std::string where = named.name + " " + lightTypeName(light.type) + " light " +
                                      std::to_string(cpu.lightIndex) + " from " + format(q.reference) +
                                      ": pdf " + std::to_string(gpu.pdf) + " vs " + std::to_string(cpu.pdf) +
                                      ", value " + format(gpu.value) + " vs " + format(cpu.value) +
                                      ", wi " + format(gpu.wi) + " vs " + format(cpu.wi);
            worst[int(light.type)].add(difference, where);
            ++samples[int(light.type)];
            EXPECT_LE(difference, 1e-4) << where;
        }
    }
    for (int type = 0; type < kEmitterTypeCount; ++type) {
        EXPECT_GT(samples[type], 100u) << lightTypeName(EmitterType(type)) << " lights barely sampled";
        std::printf("light samples (%s, %zu): worst relative difference %.3g (%s)\n",
                    lightTypeName(EmitterType(type)), samples[type], worst[type].relative,
                    worst[type].where.c_str());
    }
    EXPECT_GT(coneSamples, 100u) << "sphere lights barely sampled by solid angle";
    std::printf("of the area light samples, %zu by a sphere's cone\n", coneSamples);
}

// Per-channel range of a CPU quantity over directions within `epsilon` radians of `direction`
// (the direction and 8 neighbours around it).
struct Range {
    glm::vec3 low, high;
};
template <class Function>
Range cpuRange(const glm::vec3& direction, Function f, float epsilon = 1e-6f) {
    const pg::ShadingFrame frame = pg::ShadingFrame::fromNormal(direction);
    Range range{f(direction), f(direction)};
    for (int k = 0; k < 8; ++k) {
        const float angle = float(k) * 0.25f * kPi;
        const glm::vec3 offset = std::cos(angle) * frame.s + std::sin(angle) * frame.t;
        const glm::vec3 value = f(glm::normalize(direction + epsilon * offset));
        range.low = glm::min(range.low, value);
        range.high = glm::max(range.high, value);
    }
    return range;
}

bool within(const glm::vec3& value, const Range& range) {
    const float slack = 1e-4f * std::max(maxComponent(glm::abs(range.low)), maxComponent(glm::abs(range.high)));
    return glm::all(glm::greaterThanEqual(value, range.low - slack)) &&
           glm::all(glm::lessThanEqual(value, range.high + slack));
}

TEST_F(SceneLightConsistencyTest, AreaAndEnvironmentDensitiesMatchTheCpu) {
    WorstCase worstArea, worstEnvironment, worstRawEnvironment;
    size_t areaQueries = 0, environmentQueries = 0, explainedBySlope = 0;
    for (const NamedScene& named : consistencyScenes()) {
        SCOPED_TRACE(named.name);
        const Scene& scene = *named.scene;
        FlattenedScene flat(scene, scene.film.width, scene.film.height);
        vk::DeviceSceneBuffers buffers(context(), flat.data);
        std::vector<uint32_t> areaLights;
        for (size_t i = 0; i < flat.lights.lights().size(); ++i) {
            if (flat.lights.lights()[i].type == EmitterType::Area) areaLights.push_back(uint32_t(i));
        }
        const std::vector<int>& environmentLights = flat.lights.environmentLights();
        if (areaLights.empty() && environmentLights.empty()) continue;
        std::mt19937 rng(61);
        std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
        const std::vector<glm::vec3> references = referencePoints(flat, 4096, rng);
        std::vector<SceneLightEvalQuery> queries(references.size());
        for (size_t i = 0; i < queries.size(); ++i) {
            SceneLightEvalQuery& q = queries[i];
            q.reference = references[i];
            q.areaLight = PG_SCENE_NONE;
            q.environmentLight = PG_SCENE_NONE;
            if (!areaLights.empty()) {
                q.areaLight = areaLights[i % areaLights.size()];
                const pg_shared::SceneMesh& mesh = flat.data.meshes[flat.lights.lights()[q.areaLight].meshIndex];
                q.globalTriangle = mesh.firstTriangle + uint32_t(rng() % mesh.triangleCount);
                float b1 = uniform(rng), b2 = uniform(rng);
                if (b1 + b2 > 1.0f) b1 = 1.0f - b1, b2 = 1.0f - b2;
                q.barycentrics = glm::vec2(b1, b2);
            }
            if (!environmentLights.empty()) {
                q.environmentLight = uint32_t(environmentLights[i % environmentLights.size()]);
                // Uniform directions, and the envmap's poles and seam.
                q.direction = sampleUniformSphere(glm::vec2(uniform(rng), uniform(rng)));
                if (i % 97 == 0) q.direction = glm::vec3(0, i % 2 == 0 ? 1.0f : -1.0f, 0);
                if (i % 89 == 0) q.direction = glm::normalize(glm::vec3(1e-7f, 0.3f, -1.0f));
            }
        }
        const auto results = runner().run<SceneLightEvalQuery, SceneLightEvalResult>(
            "scene_light_eval.comp", buffers, queries);
        for (size_t i = 0; i < queries.size(); ++i) {
            const SceneLightEvalQuery& q = queries[i];
            const SceneLightEvalResult& gpu = results[i];
            if (q.areaLight != PG_SCENE_NONE) {
                const glm::uvec2 owner = flat.triangleOwners[q.globalTriangle];
                const pg::SurfaceInteraction hit =
                    surfaceAtBarycentrics(scene, owner.x, owner.y, q.barycentrics.x, q.barycentrics.y);
                const glm::vec3 wo = glm::normalize(q.reference - hit.position.point);
                const Rgb radiance = flat.lights.areaRadiance(int(q.areaLight), hit, wo);
                const float pdf = flat.lights.areaPdf(int(q.areaLight), q.reference, hit);
                const double difference = std::max(relativeDifference(gpu.areaRadiance, radiance),
                                                   relativeDifference(gpu.areaPdf, pdf));
                const std::string where = named.name + " area light " + std::to_string(q.areaLight) +
                                          " from " + format(q.reference) + ": pdf " +
                                          std::to_string(gpu.areaPdf) + " vs " + std::to_string(pdf);
                worstArea.add(difference, where);
                EXPECT_LE(difference, 1e-4) << where;
                ++areaQueries;
            }
            if (q.environmentLight != PG_SCENE_NONE) {
                const int light = int(q.environmentLight);
                const Rgb radiance = flat.lights.environmentRadiance(light, q.direction);
                const float pdf = flat.lights.environmentPdf(light, q.direction);
                const double difference = std::max(relativeDifference(gpu.environmentRadiance, radiance),
                                                   relativeDifference(gpu.environmentPdf, pdf));
                worstRawEnvironment.add(difference, named.name + " direction " + format(q.direction));
                const std::string where = named.name + " environment light " +
                                          std::to_string(q.environmentLight) + " direction " +
                                          format(q.direction) + ": pdf " + std::to_string(gpu.environmentPdf) +
                                          " vs " + std::to_string(pdf) + ", radiance " +
                                          format(gpu.environmentRadiance) + " vs " + format(radiance);
                // Beyond 1e-4, the difference must be what moving the direction by 1e-6 rad (a
                // few ulps: the device's acos/atan2 differ from the C library's by up to 3e-7)
                // changes on the CPU: the bilinear slope of a high-contrast texel, a bin edge.
                const Range radianceRange = cpuRange(q.direction, [&](const glm::vec3& d) {
                    return flat.lights.environmentRadiance(light, d);
                });
                const Range pdfRange = cpuRange(q.direction, [&](const glm::vec3& d) {
                    return glm::vec3(flat.lights.environmentPdf(light, d));
                });
                const bool explained = within(gpu.environmentRadiance, radianceRange) &&
                                       within(glm::vec3(gpu.environmentPdf), pdfRange);
                if (difference > 1e-4) {
                    ++explainedBySlope;
                    EXPECT_TRUE(explained) << where;
                } else {
                    worstEnvironment.add(difference, where);
                }
                ++environmentQueries;
            }
        }
    }
    EXPECT_GT(areaQueries, 1000u);
    EXPECT_GT(environmentQueries, 1000u);
    std::printf("area radiance and pdf (%zu): worst relative difference %.3g (%s)\n", areaQueries,
                worstArea.relative, worstArea.where.c_str());
    std::printf("environment radiance and pdf (%zu): worst relative difference %.3g (%s); %zu "
                "beyond 1e-4 (worst %.3g, %s), all within what 1e-6 rad changes on the CPU\n",
                environmentQueries, worstEnvironment.relative, worstEnvironment.where.c_str(),
                explainedBySlope, worstRawEnvironment.relative, worstRawEnvironment.where.c_str());
}

}  // namespace
}  // namespace pg::test
