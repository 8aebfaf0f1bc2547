// The flattened scene (host/vulkan/device_scene.h) on the host, without a device: the global
// triangle numbering, records equal to the Scene's, sampling tables that are the CPU path's own,
// the feature bits, the shared constants, and the float Gaussian filter solver the shaders run
// (compiled here as C++) against the CPU's double-precision one.
#include <cmath>
#include <cstring>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "host/ray_offset.h"
#include "host/scene_bounds.h"
#include "host/vulkan/device_scene_buffers.h"
#include "shaders/shared/bsdf_params.h"
#include "shaders/shared/filter_shared.h"
#include "tests/vulkan/scene_consistency_support.h"

namespace pg::test {
namespace {

using ::testing::HasSubstr;
using vk::SpecializationConstant;
using vk::sceneSpecializationConstants;

TEST(DeviceScene, FollowsTheGlobalTriangleNumbering) {
    for (const Scene& scene : {makeCornellBoxScene(), makeEveryLightScene(), makeEveryTextureScene()}) {
        const DeviceSceneData data = flattenScene(scene, 16, 12);
        ASSERT_EQ(data.meshes.size(), scene.meshes.size());
        uint32_t global = 0;
        for (size_t m = 0; m < scene.meshes.size(); ++m) {
            const Mesh& mesh = scene.meshes[m];
            const pg_shared::SceneMesh& flat = data.meshes[m];
            ASSERT_TRUE(flat.flags & PG_MESH_IN_BVH);
            EXPECT_EQ(flat.firstTriangle, global);
            EXPECT_EQ(flat.triangleCount, mesh.triangles.size());
            EXPECT_EQ(flat.material, uint32_t(mesh.material));
            EXPECT_EQ((flat.flags & PG_MESH_HAS_NORMALS) != 0u, !mesh.normals.empty());
            EXPECT_EQ((flat.flags & PG_MESH_HAS_UVS) != 0u, !mesh.uvs.empty());
            for (size_t t = 0; t < mesh.triangles.size(); ++t) {
                const glm::uvec4 triangle = data.triangles[global + t];
                EXPECT_EQ(glm::uvec3(triangle), mesh.triangles[t]);
                EXPECT_EQ(triangle.w, m);
            }
            for (size_t v = 0; v < mesh.positions.size(); ++v) {
                EXPECT_EQ(data.positions[flat.firstVertex + v], mesh.positions[v]);
                if (!mesh.normals.empty()) {
                    EXPECT_EQ(data.normals[flat.firstNormal + v], mesh.normals[v]);
                }
                if (!mesh.uvs.empty()) {
                    EXPECT_EQ(data.uvs[flat.firstUv + v], mesh.uvs[v]);
                }
            }
            global += uint32_t(mesh.triangles.size());
        }
        EXPECT_EQ(data.header.triangleCount, global);
        EXPECT_EQ(data.header.layoutVersion, PG_SCENE_LAYOUT_VERSION);
    }
}

TEST(DeviceScene, MeshesWithoutTrianglesGetNoGlobalTriangles) {
    Scene scene = makeEveryLightScene();
    Mesh empty;
    empty.name = "no triangles";
    empty.positions = {{0, 0, 0}};
    empty.material = 0;
    scene.meshes.insert(scene.meshes.begin() + 1, empty);
    for (Emitter& emitter : scene.emitters) {
        if (emitter.mesh >= 1) ++emitter.mesh;
    }
    const DeviceSceneData data = flattenScene(scene, 8, 8);
    EXPECT_EQ(data.meshes[1].flags & PG_MESH_IN_BVH, 0u);
    EXPECT_EQ(data.meshes[1].firstTriangle, PG_SCENE_NONE);
    EXPECT_EQ(data.meshes[2].firstTriangle, scene.meshes[0].triangles.size());
    EXPECT_EQ(data.header.triangleCount, data.triangles.size());
}

TEST(DeviceScene, SamplingTablesAreTheCpusOwn) {
    const Scene scene = makeEveryLightScene();
    FlattenedScene flat(scene, 64, 48);
    const DeviceSceneData& data = flat.data;
    auto tableOf = [&](uint32_t index) {
        const pg_shared::SceneDistribution& d = data.distributions[index];
        return std::vector<float>(data.distributionData.begin() + d.offset,
                                  data.distributionData.begin() + d.offset + 2 * d.count + 1);
    };
    EXPECT_EQ(tableOf(data.header.lightSelection), flat.lights.selectionDistribution().table());
    ASSERT_EQ(data.lights.size(), flat.lights.lights().size());
    int environmentMaps = 0;
    for (size_t i = 0; i < data.lights.size(); ++i) {
        const Light& light = flat.lights.lights()[i];
        const pg_shared::SceneLight& record = data.lights[i];
        EXPECT_EQ(record.type, uint32_t(light.type));
        EXPECT_EQ(record.selectionProbability, flat.lights.selectionProbability(int(i)));
        if (light.type == EmitterType::Area) {
            EXPECT_EQ(tableOf(record.distribution),
                      flat.lights.triangleDistribution(light.triangleDistribution).table());
            EXPECT_EQ(data.meshes[record.mesh].light, i);
        }
        if (light.type == EmitterType::Envmap) {
            const pg_shared::SceneEnvironmentMap& map = data.environmentMaps[record.environmentMap];
            const PiecewiseConstant2D& distribution =
                flat.lights.environmentMap(light.environmentMap).distribution();
            EXPECT_EQ(tableOf(map.marginal), distribution.marginal().table());
            for (int row = 0; row < distribution.height(); ++row) {
                EXPECT_EQ(tableOf(map.firstConditional + uint32_t(row)), distribution.conditional(row).table());
            }
            ++environmentMaps;
        }
    }
    EXPECT_EQ(environmentMaps, 1);
    EXPECT_EQ(data.filterTable, flat.filter.inverseCdfTable());
    EXPECT_EQ(data.filterTable.size(), size_t(FilterSampler::tableSize() + 1));
    EXPECT_EQ(std::memcmp(&data.header.camera, &flat.camera.camera(), sizeof(pg_shared::SceneCamera)), 0);
    ASSERT_EQ(data.environmentLights.size(), flat.lights.environmentLights().size());
}

TEST(DeviceScene, FeaturesSayWhatTheSceneUses) {
    const DeviceSceneData lights = flattenScene(makeEveryLightScene(), 8, 8);
    EXPECT_EQ(lights.features().materialTypes, 1u << PG_MATERIAL_DIFFUSE);
    EXPECT_EQ(lights.features().lightTypes, (1u << PG_LIGHT_TYPE_COUNT) - 1u);
    EXPECT_EQ(lights.features().flags, PG_SCENE_FEATURE_SHADING_NORMALS | PG_SCENE_FEATURE_UVS |
                                           PG_SCENE_FEATURE_ENVMAP | PG_SCENE_FEATURE_ENVIRONMENT |
                                           PG_SCENE_FEATURE_SPHERE_LIGHTS |
                                           PG_SCENE_FEATURE_CHECKERBOARD_TEXTURES |  // the spot's
                                           PG_SCENE_FEATURE_BITMAP_TEXTURES);  // the projector's
    EXPECT_EQ(lights.features().filterType, PG_FILTER_GAUSSIAN);
    EXPECT_EQ(describeSceneFeatures(lights.features()),
              "materials diffuse; lights area, point, spot, constant, envmap, directional, projector "
              "(spheres by solid angle); textures "
              "bitmap, checkerboard; vertex normals, uvs; microfacets none; filter gaussian");

    const DeviceSceneData textures = flattenScene(makeEveryTextureScene(), 8, 8);
    EXPECT_EQ(textures.features().materialTypes, (1u << PG_MATERIAL_TYPE_COUNT) - 1u);
    EXPECT_EQ(textures.features().lightTypes, 1u << PG_LIGHT_AREA);
    EXPECT_EQ(textures.features().flags,
              PG_SCENE_FEATURE_BITMAP_TEXTURES | PG_SCENE_FEATURE_CHECKERBOARD_TEXTURES |
                  PG_SCENE_FEATURE_UVS | PG_SCENE_FEATURE_GGX | PG_SCENE_FEATURE_BECKMANN |
                  PG_SCENE_FEATURE_ANISOTROPIC |      // (its Ward is anisotropic)
                  PG_SCENE_FEATURE_COATINGS |         // (its plastic is coated)
                  PG_SCENE_FEATURE_MESH_ATTRIBUTES);  // (its quads' vertex colours, face weights)
    EXPECT_THAT(describeSceneFeatures(textures.features()),
                HasSubstr("; microfacets ggx, beckmann;"));
    const std::vector<SpecializationConstant> constants =
        sceneSpecializationConstants(textures.features());
    bool sawDistributions = false;
    for (const SpecializationConstant& constant : constants) {
        if (constant.id != PG_SCENE_MICROFACET_DISTRIBUTIONS_ID) continue;
        EXPECT_EQ(constant.value, (1u << PG_MICROFACET_GGX) | (1u << PG_MICROFACET_BECKMANN));
        sawDistributions = true;
    }
    EXPECT_TRUE(sawDistributions);
    EXPECT_EQ(textures.features().filterType, PG_FILTER_BOX);

    const DeviceSceneData cornell = flattenScene(makeCornellBoxScene(), 8, 8);
    EXPECT_EQ(cornell.features().materialTypes, 1u << PG_MATERIAL_DIFFUSE);
    EXPECT_EQ(cornell.features().lightTypes, 1u << PG_LIGHT_AREA);
    EXPECT_EQ(cornell.features().flags, 0u);
}

TEST(DeviceScene, EmptySceneFlattens) {
    Scene scene;
    const DeviceSceneData data = flattenScene(scene, 4, 4);
    EXPECT_EQ(data.header.meshCount, 0u);
    EXPECT_EQ(data.header.triangleCount, 0u);
    EXPECT_EQ(data.header.lightCount, 0u);
    EXPECT_EQ(data.header.lightSelection, PG_SCENE_NONE);
    EXPECT_EQ(data.textures.size(), 2u);  // the two default constants
    const std::vector<DeviceSceneTable> tables = deviceSceneTables(data);
    ASSERT_EQ(tables.size(), size_t(PG_SCENE_BINDING_COUNT));
    for (uint32_t binding = 0; binding < PG_SCENE_BINDING_COUNT; ++binding) {
        EXPECT_EQ(tables[binding].binding, binding);
    }
    EXPECT_EQ(tables[PG_SCENE_HEADER_BINDING].bytes, sizeof(pg_shared::SceneHeader));
    EXPECT_EQ(tables[PG_SCENE_TEXTURES_BINDING].bytes, 2 * sizeof(pg_shared::SceneTexture));
}

TEST(DeviceScene, SharedConstantsAreTheCpus) {
    EXPECT_EQ(pg_shared::kPgErrorGamma7, errorGamma(7));
    EXPECT_EQ(pg_shared::kPgMinimumRayOffset, kMinimumRayOffset);
    EXPECT_EQ(pg_shared::kPgShadowRayTMax, kShadowRayTMax);
    for (float x : {0.0f, -0.0f, 1.0f, -1.0f, 1e-40f, -1e-40f, 3.4e38f, -3.4e38f, INFINITY, -INFINITY}) {
        EXPECT_EQ(std::bit_cast<uint32_t>(pg_shared::pgNextFloatUp(x)),
                  std::bit_cast<uint32_t>(std::nextafter(x, INFINITY))) << x;
        EXPECT_EQ(std::bit_cast<uint32_t>(pg_shared::pgNextFloatDown(x)),
                  std::bit_cast<uint32_t>(std::nextafter(x, -INFINITY))) << x;
    }
}

// The shaders' float solver of the truncated Gaussian (filter_shared.h), here with the C
// library's exp, against the CPU's double-precision solver, for all u = k / 2^18 and the
// extremes: the algorithm itself is accurate; the device adds only its exp's error.
TEST(DeviceScene, FloatGaussianFilterSolverMatchesTheCpu) {
    for (const auto& [stddev, radius] : {std::pair{0.5f, 2.0f}, {0.25f, 1.0f}, {1.0f, 4.0f}, {0.3f, 0.9f}, {0.5f, 3.0f}}) {
        Film film;
        film.filter = FilterType::Gaussian;
        film.gaussianStddev = stddev;
        film.filterRadius = radius;
        const FilterSampler sampler(film);
        const pg_shared::SceneFilter record = makeSceneFilter(sampler);
        double worst = 0.0;
        constexpr uint32_t kCount = 1u << 18;
        for (uint32_t k = 0; k < kCount; ++k) {
            float u = float(k) / float(kCount);
            if (k < 64) u = float(k) * 0x1p-24f;
            if (k >= kCount - 64) u = 1.0f - float(kCount - k) * 0x1p-24f;
            const float x = pg_shared::pgSampleGaussianFilter1D(sampler.inverseCdfTable().data(), record, u);
            worst = std::max(worst, std::abs(double(x) - sampler.sample1D(u)));
        }
        EXPECT_LE(worst, 1e-6 * radius) << "stddev " << stddev << " radius " << radius;
    }
}

}  // namespace
}  // namespace pg::test
