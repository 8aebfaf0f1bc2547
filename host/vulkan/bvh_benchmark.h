// Raw traversal throughput of the device BVH (shaders/include/bvh_traversal.glsl through
// shaders/tests/bvh_trace.comp, device time from timestamps) against Embree on the same rays and
// the same number of CPU threads (EmbreeScene + traceRecordedRays, as tools/bench_render.cpp
// replays them), for every combination of builder, leaf size, descriptor kind and workgroup
// size asked for, on three ray sets of a scene:
//   primary      one camera ray per pixel in row order (coherent);
//   incoherent   rays from random surface points in random directions;
//   path tracer  the rays the CPU path tracer traces in its first pass (RenderOptions::
//                recordedRays: camera, bounce and shadow rays in the integrator's order).
// A function, not a program, so that the lead's benchmark can print the rows with its own; the
// test tests/vulkan/bvh_benchmark_test.cpp runs it (small in CI, full with PG_BVH_BENCHMARK=1).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "host/vulkan/bvh_builder.h"
#include "host/vulkan/device_ray_tracer.h"
#include "scenes/scene.h"

namespace pg::vk {

class VulkanContext;

struct BvhBenchmarkVariant {
    BvhBuildOptions build;
    DeviceRayTracerOptions tracer;
};

struct BvhBenchmarkConfig {
    int width = 256;                // primary rays: width x (width * film aspect)
    size_t incoherentRays = 1 << 18;
    bool pathTracerRays = true;     // record the CPU path tracer's first pass at the same size
    int embreeThreads = 2;          // Embree's replay threads (the device has as many cores)
    double minimumSeconds = 0.3;    // Embree passes over each ray set take at least this long
    uint32_t devicePasses = 5;      // both rates are those of the fastest of (at least) this many
                                    // passes over the ray set
    std::vector<BvhBenchmarkVariant> variants;  // empty: one default variant
};

struct BvhBenchmarkRow {
    std::string scene, raySet;
    BvhBenchmarkVariant variant;
    size_t rays = 0;
    uint32_t triangles = 0, nodes = 0;
    double buildSeconds = 0.0;         // the builder's wall time
    double sahCost = 0.0;
    double deviceRaysPerSecond = 0.0;  // device time (timestamps) of the fastest pass
    double embreeRaysPerSecond = 0.0;  // wall time of the fastest pass, embreeThreads threads
    // Per second of this process's CPU time (all threads; lavapipe runs in the process), of the
    // pass that used the least: less sensitive to other processes on the machine; times the
    // thread count for a rate comparable with the wall-time ones.
    double deviceRaysPerCpuSecond = 0.0, embreeRaysPerCpuSecond = 0.0;
    uint64_t deviceFound = 0, embreeFound = 0;  // hits + occluded (the same rays: should agree)
};

// Measures every variant on every ray set of `scene` (named `name` in the rows).
std::vector<BvhBenchmarkRow> runBvhBenchmark(VulkanContext& context, const Scene& scene,
                                             const std::string& name,
                                             const BvhBenchmarkConfig& config);

// A Markdown table of the rows, one line each.
std::string formatBvhBenchmark(const std::vector<BvhBenchmarkRow>& rows);

}  // namespace pg::vk
