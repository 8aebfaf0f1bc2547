// The BVH traversal benchmark (host/vulkan/bvh_benchmark.h). In CI: one small run on the
// Cornell box, checking that it measures (positive rates) and that the device and Embree find
// the same number of hits on the same rays. With PG_BVH_BENCHMARK=1 in the environment: the full
// measurement on every shared scene (builders, leaf sizes 1-4, texel vs storage buffers,
// workgroup sizes 64/128/256), printed as a table; PG_BVH_BENCHMARK_SCENE=<substring> keeps only
// the shared scenes whose path contains it, PG_BVH_BENCHMARK_VARIANTS=default measures only the
// default variant, =builds only the builders and leaf sizes, =tracers only the buffer kinds,
// workgroup sizes.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "host/vulkan/bvh_benchmark.h"
#include "scenes/mitsuba/mitsuba_loader.h"
#include "tests/vulkan/bvh_test_support.h"
#include "tests/vulkan/vulkan_test_support.h"

namespace pg::vk {
namespace {

class BvhBenchmarkTest : public test::VulkanTest {};

bool fullBenchmark() {
    const char* value = std::getenv("PG_BVH_BENCHMARK");
    return value && std::strcmp(value, "1") == 0;
}

std::string environment(const char* name) {
    const char* value = std::getenv(name);
    return value ? value : "";
}

void expectSameFinds(const std::vector<BvhBenchmarkRow>& rows) {
    for (const BvhBenchmarkRow& row : rows) {
        SCOPED_TRACE(row.scene + " " + row.raySet);
        EXPECT_GT(row.deviceRaysPerSecond, 0.0);
        EXPECT_GT(row.embreeRaysPerSecond, 0.0);
        // Ties never change whether a ray hits; tolerance-band cases are rare.
        const double allowed = 1e-4 * double(row.rays);
        EXPECT_LE(std::abs(double(row.deviceFound) - double(row.embreeFound)), allowed)
            << row.deviceFound << " vs " << row.embreeFound;
    }
}

TEST_F(BvhBenchmarkTest, MeasuresTraversalAgainstEmbree) {
    BvhBenchmarkConfig config;
    std::vector<std::string> scenes;
    if (fullBenchmark()) {
        const std::string filter = environment("PG_BVH_BENCHMARK_SCENE");
        for (const std::string& file : test::sharedSceneFiles())
            if (file.find(filter) != std::string::npos) scenes.push_back(file);
        const std::string which = environment("PG_BVH_BENCHMARK_VARIANTS");
        const bool builds = which.empty() || which == "builds";
        const bool tracers = which.empty() || which == "tracers";
        if (which == "default") config.variants.push_back({});
        for (BvhBuilderKind builder : {BvhBuilderKind::BinnedSah, BvhBuilderKind::Embree}) {
            for (uint32_t leaf = 1; leaf <= 4; ++leaf) {
                BvhBenchmarkVariant variant;
                variant.build.builder = builder;
                variant.build.maxLeafSize = leaf;
                if (builds) config.variants.push_back(variant);
            }
        }
        for (BvhBufferAccess access : {BvhBufferAccess::TexelBuffers, BvhBufferAccess::StorageBuffers}) {
            for (uint32_t workgroup : {64u, 128u, 256u}) {
                BvhBenchmarkVariant variant;
                variant.tracer = {workgroup, access};
                if (tracers) config.variants.push_back(variant);
            }
        }
    } else {
        scenes = {std::string(PG_SHARED_DIR) + "/scenes/cornell-box/scene.xml"};
        config.width = 48;
        config.incoherentRays = 4096;
        config.minimumSeconds = 0.02;
        config.devicePasses = 1;
    }
    std::vector<BvhBenchmarkRow> all;
    for (const std::string& file : scenes) {
        const Scene scene = loadMitsubaScene(file);
        const std::filesystem::path path(file);
        const std::string name = (path.parent_path().filename() / path.filename()).string();
        const std::vector<BvhBenchmarkRow> rows = runBvhBenchmark(context(), scene, name, config);
        expectSameFinds(rows);
        all.insert(all.end(), rows.begin(), rows.end());
        if (fullBenchmark()) std::printf("%s", formatBvhBenchmark(rows).c_str());
    }
    std::printf("[bvh benchmark] on %s\n%s", context().deviceName().c_str(),
                formatBvhBenchmark(all).c_str());
}

}  // namespace
}  // namespace pg::vk
