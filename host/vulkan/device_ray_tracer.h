// Traces ray sets through the scene's BVH on the device with shaders/tests/bvh_trace.comp (the
// traversal of shaders/include/bvh_traversal.glsl and nothing else): the consistency test holds
// its results against Embree, the benchmarks time it for the raw traversal rate.
//
//   DeviceRayTracer tracer(context, buildDeviceBvh(scene));
//   std::vector<DeviceRayResult> results = tracer.trace(rays);  // one per RecordedRay
//   DeviceTraceTiming timing = tracer.traceTimed(rays, 5);       // device seconds per pass
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "host/recorded_ray.h"
#include "host/vulkan/device_bvh_buffers.h"
#include "shaders/shared/bvh_layout.h"

namespace pg {
struct DeviceBvh;
}

namespace pg::vk {

class ComputePipeline;
class DescriptorSet;
class VulkanBuffer;
class VulkanContext;

struct DeviceRayTracerOptions {
    // Invocations per workgroup (the shader's local_size_x, a specialization constant).
    uint32_t workgroupSize = PG_BVH_TRACE_DEFAULT_WORKGROUP_SIZE;
    // Texel buffers (bvh_trace.comp) or storage buffers (bvh_trace_storage.comp).
    BvhBufferAccess access = BvhBufferAccess::TexelBuffers;
};

// The result of one ray.
struct DeviceRayResult {
    bool hit = false;  // closest-hit ray: something was hit; occlusion ray: occluded
    // Closest-hit rays that hit: the global triangle index (bvh_layout.h), the ray parameter and
    // Embree's barycentrics. Otherwise PG_BVH_NO_TRIANGLE and zeros.
    uint32_t triangle = PG_BVH_NO_TRIANGLE;
    float t = 0.0f, u = 0.0f, v = 0.0f;
};

struct DeviceTraceTiming {
    uint64_t raysPerPass = 0;
    uint32_t passes = 0;
    // Device time of the fastest pass and the mean over passes (timestamps; wall time of the
    // submit where the queue has none), and the wall time of all passes' submits.
    double minimumPassSeconds = 0.0;
    double meanPassSeconds = 0.0;
    double wallSeconds = 0.0;
    // The least CPU time of this process (all threads) during one pass's submit: on a CPU device
    // (lavapipe) the device's own work, less sensitive than wall time to other processes.
    double minimumPassCpuSeconds = 0.0;
    bool timestamped = false;  // every pass had device timestamps
    // raysPerPass / minimumPassSeconds.
    double raysPerSecond() const;
    // raysPerPass / minimumPassCpuSeconds.
    double raysPerCpuSecond() const;
};

// CPU seconds this process has used so far (all threads).
double processCpuTimeSeconds();

class DeviceRayTracer {
public:
    // Uploads the BVH and builds the trace pipeline. Throws std::runtime_error (invalid workgroup
    // size, device limits, Vulkan errors).
    DeviceRayTracer(VulkanContext& context, const DeviceBvh& bvh,
                    const DeviceRayTracerOptions& options = {});
    ~DeviceRayTracer();
    DeviceRayTracer(const DeviceRayTracer&) = delete;
    DeviceRayTracer& operator=(const DeviceRayTracer&) = delete;

    // Traces every ray (closest hit, or occlusion where ray.occlusion) in one submit and returns
    // the results in ray order.
    std::vector<DeviceRayResult> trace(const std::vector<RecordedRay>& rays);

    // Traces `rays` once untimed (the first dispatch compiles the pipeline on lavapipe), then
    // `passes` times, one submit each, timed by timestamps around the pass.
    DeviceTraceTiming traceTimed(const std::vector<RecordedRay>& rays, uint32_t passes);

    const DeviceRayTracerOptions& options() const { return options_; }

private:
    void uploadRays(const std::vector<RecordedRay>& rays);
    // Records the dispatches covering rays [0, count) (several when one would exceed the
    // device's workgroup count limit).
    void recordPass(class CommandStream& stream, uint32_t count);

    VulkanContext& context_;
    DeviceRayTracerOptions options_;
    DeviceBvhBuffers bvhBuffers_;
    std::unique_ptr<ComputePipeline> pipeline_;
    std::unique_ptr<DescriptorSet> set_;
    std::unique_ptr<VulkanBuffer> rays_, hits_;
    size_t capacity_ = 0;  // rays the buffers hold
};

}  // namespace pg::vk
