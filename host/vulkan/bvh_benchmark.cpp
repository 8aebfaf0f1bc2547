#include "host/vulkan/bvh_benchmark.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include "host/cpu/embree_scene.h"
#include "host/parallel_for.h"
#include "host/render_scene.h"
#include "host/vulkan/bvh_ray_sets.h"
#include "host/vulkan/device_bvh.h"
#include "host/vulkan/vulkan_context.h"

namespace pg::vk {
namespace {

struct RaySet {
    std::string name;
    std::vector<RecordedRay> rays;
};

struct EmbreeRate {
    double raysPerSecond = 0.0, raysPerCpuSecond = 0.0;
    uint64_t found = 0;
};

// Replays `rays` through Embree on `threads` threads, whole passes until at least
// `minimumSeconds` and `minimumPasses` passed; the rates are those of the fastest pass (the
// device rate is its fastest pass too, so both are the least disturbed by other processes).
EmbreeRate embreeRate(const EmbreeScene& embree, const std::vector<RecordedRay>& rays, int threads,
                      double minimumSeconds, uint32_t minimumPasses) {
    EmbreeRate rate;
    if (rays.empty()) return rate;
    constexpr size_t kChunk = 4096;
    const int64_t chunks = int64_t((rays.size() + kChunk - 1) / kChunk);
    std::vector<uint64_t> perThread(size_t(threads), 0);
    double elapsed = 0.0, fastest = 0.0, leastCpu = 0.0;
    for (uint32_t pass = 0; pass < minimumPasses || elapsed < minimumSeconds; ++pass) {
        std::fill(perThread.begin(), perThread.end(), 0);
        const auto start = std::chrono::steady_clock::now();
        const double cpuStart = processCpuTimeSeconds();
        parallelFor(chunks, threads, [&](int64_t chunk, int thread) {
            const size_t begin = size_t(chunk) * kChunk;
            perThread[size_t(thread)] +=
                traceRecordedRays(embree, rays, begin, std::min(rays.size(), begin + kChunk));
        });
        const double cpuSeconds = processCpuTimeSeconds() - cpuStart;
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        elapsed += seconds;
        fastest = pass == 0 ? seconds : std::min(fastest, seconds);
        leastCpu = pass == 0 ? cpuSeconds : std::min(leastCpu, cpuSeconds);
    }
    for (uint64_t count : perThread) rate.found += count;
    rate.raysPerSecond = fastest > 0.0 ? double(rays.size()) / fastest : 0.0;
    rate.raysPerCpuSecond = leastCpu > 0.0 ? double(rays.size()) / leastCpu : 0.0;
    return rate;
}

std::vector<RaySet> benchmarkRaySets(const Scene& scene, const SceneTriangles& triangles,
                                     const BvhBenchmarkConfig& config) {
    const int width = std::max(1, config.width);
    const int height = std::max(
        1, int(std::lround(double(width) * scene.film.height / std::max(1, scene.film.width))));
    std::vector<RaySet> sets;
    sets.push_back({"primary", primaryRays(scene, width, height)});
    sets.push_back({"incoherent", randomSurfaceRays(triangles.triangles, config.incoherentRays, 1)});
    if (config.pathTracerRays) {
        Scene small = scene;
        small.film.width = width;
        small.film.height = height;
        RaySet recorded{"path tracer", {}};
        RenderOptions options;
        options.samplesPerPixel = 1;
        options.threads = config.embreeThreads;
        options.recordedRays = &recorded.rays;
        renderScene(small, options);
        sets.push_back(std::move(recorded));
    }
    return sets;
}

}  // namespace

std::vector<BvhBenchmarkRow> runBvhBenchmark(VulkanContext& context, const Scene& scene,
                                             const std::string& name,
                                             const BvhBenchmarkConfig& config) {
    const SceneTriangles triangles = gatherSceneTriangles(scene);
    const std::vector<RaySet> sets = benchmarkRaySets(scene, triangles, config);
    const EmbreeScene embree(scene);
    std::vector<EmbreeRate> embreeRates;
    for (const RaySet& set : sets)
        embreeRates.push_back(embreeRate(embree, set.rays, config.embreeThreads,
                                         config.minimumSeconds, config.devicePasses));
    std::vector<BvhBenchmarkVariant> variants = config.variants;
    if (variants.empty()) variants.push_back({});
    std::vector<BvhBenchmarkRow> rows;
    // One BVH per distinct build (builder, leaf size).
    std::map<std::pair<int, uint32_t>, DeviceBvh> bvhs;
    for (const BvhBenchmarkVariant& variant : variants) {
        const auto key = std::make_pair(int(variant.build.builder), variant.build.maxLeafSize);
        if (!bvhs.count(key)) bvhs.emplace(key, buildDeviceBvh(triangles.triangles, variant.build));
        const DeviceBvh& bvh = bvhs.at(key);
        DeviceRayTracer tracer(context, bvh, variant.tracer);
        for (size_t s = 0; s < sets.size(); ++s) {
            BvhBenchmarkRow row;
            row.scene = name;
            row.raySet = sets[s].name;
            row.variant = variant;
            row.rays = sets[s].rays.size();
            row.triangles = bvh.sceneTriangleCount;
            row.nodes = bvh.nodeCount();
            row.buildSeconds = bvh.buildSeconds;
            row.sahCost = bvh.statistics.sahCost;
            row.embreeRaysPerSecond = embreeRates[s].raysPerSecond;
            row.embreeFound = embreeRates[s].found;
            row.embreeRaysPerCpuSecond = embreeRates[s].raysPerCpuSecond;
            if (!sets[s].rays.empty()) {
                const DeviceTraceTiming timing = tracer.traceTimed(sets[s].rays, config.devicePasses);
                row.deviceRaysPerSecond = timing.raysPerSecond();
                row.deviceRaysPerCpuSecond = timing.raysPerCpuSecond();
                for (const DeviceRayResult& result : tracer.trace(sets[s].rays))
                    row.deviceFound += result.hit ? 1 : 0;
            }
            rows.push_back(row);
        }
    }
    return rows;
}

std::string formatBvhBenchmark(const std::vector<BvhBenchmarkRow>& rows) {
    std::string text =
        "| scene | rays | builder | leaf | buffers | workgroup | triangles | nodes | build ms | "
        "SAH | device Mrays/s | Embree Mrays/s | device / Embree | device Mrays/CPU-s | "
        "Embree Mrays/CPU-s | device / Embree (CPU) | found (device / Embree) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    auto ratio = [](double a, double b) { return b > 0.0 ? a / b : 0.0; };
    for (const BvhBenchmarkRow& row : rows) {
        char line[640];
        std::snprintf(line, sizeof line,
                      "| %s | %s (%zu) | %s | %u | %s | %u | %u | %u | %.1f | %.1f | %.2f | %.2f | "
                      "%.2f | %.2f | %.2f | %.2f | %llu / %llu |\n",
                      row.scene.c_str(), row.raySet.c_str(), row.rays,
                      bvhBuilderKindName(row.variant.build.builder), row.variant.build.maxLeafSize,
                      bvhBufferAccessName(row.variant.tracer.access),
                      row.variant.tracer.workgroupSize, row.triangles, row.nodes,
                      1e3 * row.buildSeconds, row.sahCost, 1e-6 * row.deviceRaysPerSecond,
                      1e-6 * row.embreeRaysPerSecond,
                      ratio(row.deviceRaysPerSecond, row.embreeRaysPerSecond),
                      1e-6 * row.deviceRaysPerCpuSecond, 1e-6 * row.embreeRaysPerCpuSecond,
                      ratio(row.deviceRaysPerCpuSecond, row.embreeRaysPerCpuSecond),
                      (unsigned long long)row.deviceFound, (unsigned long long)row.embreeFound);
        text += line;
    }
    return text;
}

}  // namespace pg::vk
