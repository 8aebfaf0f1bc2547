// Support of the scene consistency tests (scene_consistency_test.cpp, scene_light_consistency_
// test.cpp, device_scene_test.cpp): the scenes they run on (the shared scenes and small scenes
// built in code that cover every light type, texture kind and wrap mode), the CPU objects a
// flattened scene was made from, a runner for the shaders/tests/scene_*.comp shaders, and the
// worst-case bookkeeping the tests report.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "host/camera_ray.h"
#include "host/film.h"
#include "host/lights/light_set.h"
#include "host/vulkan/compute_pipeline.h"
#include "host/vulkan/device_scene.h"
#include "scenes/scene.h"
#include "tests/vulkan/vulkan_test_support.h"

namespace pg::vk {
class DeviceSceneBuffers;
class VulkanContext;
}  // namespace pg::vk

namespace pg::test {

// Every light type (one- and two-sided area, point, spot, constant, an envmap made in code,
// directional), meshes with and without normals and uvs. Passes validateScene.
Scene makeEveryLightScene();
// One material of every type, every texture kind (constant, bitmap nearest / bilinear in each
// wrap mode, checkerboard, transformed uvs) on small quads under one area light, box filter.
Scene makeEveryTextureScene();

struct NamedScene {
    std::string name;
    std::shared_ptr<Scene> scene;
};
// The first .xml (sorted) of every folder of PG_SHARED_DIR/scenes, then the two scenes above,
// loaded once per program. Fails the calling test (ADD_FAILURE) for a shared scene that does
// not load.
const std::vector<NamedScene>& consistencyScenes();

// The CPU objects of a scene as the CPU path builds them, and its flattened copy.
struct FlattenedScene {
    FlattenedScene(const Scene& scene, int width, int height);
    FlattenedScene(const Scene& scene, int width, int height, const Film& film);
    const Scene& scene;
    LightSet lights;
    CameraRayGenerator camera;
    FilterSampler filter;
    DeviceSceneData data;
    // Global triangle -> (mesh, local triangle), from data.meshes.
    std::vector<glm::uvec2> triangleOwners;
};

// Runs shaders/tests/<shader> over `queries` with the scene bound, returning one result per query.
class SceneShaderRunner {
public:
    explicit SceneShaderRunner(vk::VulkanContext& context) : context_(context) {}

    template <class Query, class Result>
    std::vector<Result> run(const std::string& shader, const vk::DeviceSceneBuffers& scene,
                            const std::vector<Query>& queries,
                            const std::vector<vk::SpecializationConstant>& specialization = {}) {
        std::vector<Result> results(queries.size());
        runBytes(shader, scene, queries.data(), sizeof(Query) * queries.size(), results.data(),
                 sizeof(Result) * results.size(), uint32_t(queries.size()), specialization);
        return results;
    }

private:
    void runBytes(const std::string& shader, const vk::DeviceSceneBuffers& scene,
                  const void* queries, size_t queryBytes, void* results, size_t resultBytes,
                  uint32_t count, const std::vector<vk::SpecializationConstant>& specialization);
    vk::VulkanContext& context_;
    std::map<std::string, std::unique_ptr<vk::ComputePipeline>> pipelines_;
};

// A test on the shared validated context whose SceneShaderRunner (and so its compiled
// pipelines) lives for the whole test suite.
class SceneShaderTest : public vk::test::VulkanTest {
protected:
    static void TearDownTestSuite() { runner_.reset(); }
    SceneShaderRunner& runner() {
        if (!runner_) runner_ = std::make_unique<SceneShaderRunner>(context());
        return *runner_;
    }

private:
    static inline std::unique_ptr<SceneShaderRunner> runner_;
};

// The largest relative difference seen, and where.
struct WorstCase {
    double relative = 0.0;
    std::string where;
    void add(double value, const std::string& description) {
        if (value > relative || where.empty()) {
            relative = value;
            where = description;
        }
    }
};

// max_i |a_i - b_i| / max(max_i |a_i|, max_i |b_i|, floor).
double relativeDifference(const glm::vec3& a, const glm::vec3& b, double floor = 1e-30);
double relativeDifference(float a, float b, double floor = 1e-30);
std::string format(const glm::vec3& v);

}  // namespace pg::test
