#include "host/vulkan/device_ray_tracer.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>

#include "host/vulkan/command_stream.h"
#include "host/vulkan/compute_pipeline.h"
#include "host/vulkan/descriptor_set.h"
#include "host/vulkan/device_bvh.h"
#include "host/vulkan/vulkan_buffer.h"
#include "host/vulkan/vulkan_context.h"

namespace pg::vk {

using bvh_layout::BvhTracePush;
using bvh_layout::BvhTraceRay;
using bvh_layout::PgHit;

double DeviceTraceTiming::raysPerSecond() const {
    return minimumPassSeconds > 0.0 ? double(raysPerPass) / minimumPassSeconds : 0.0;
}

double DeviceTraceTiming::raysPerCpuSecond() const {
    return minimumPassCpuSeconds > 0.0 ? double(raysPerPass) / minimumPassCpuSeconds : 0.0;
}

double processCpuTimeSeconds() {
    timespec now{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
    return double(now.tv_sec) + 1e-9 * double(now.tv_nsec);
}

namespace {

ComputePipelineDescription traceDescription(const DeviceRayTracerOptions& options,
                                            const VulkanContext& context) {
    if (options.workgroupSize == 0 ||
        options.workgroupSize > context.limits().maxComputeWorkGroupSize[0] ||
        options.workgroupSize > context.limits().maxComputeWorkGroupInvocations) {
        throw std::runtime_error("DeviceRayTracer: workgroup size " +
                                 std::to_string(options.workgroupSize) +
                                 " is 0 or above the device's maxComputeWorkGroupSize[0] (" +
                                 std::to_string(context.limits().maxComputeWorkGroupSize[0]) + ")");
    }
    ComputePipelineDescription description;
    description.shader = options.access == BvhBufferAccess::TexelBuffers
                             ? "tests/bvh_trace.comp"
                             : "tests/bvh_trace_storage.comp";
    description.bindings = DeviceBvhBuffers::pipelineBindings(options.access);
    description.bindings.push_back({PG_BVH_TRACE_RAYS_BINDING, DescriptorKind::StorageBuffer});
    description.bindings.push_back({PG_BVH_TRACE_HITS_BINDING, DescriptorKind::StorageBuffer});
    description.pushConstantSize = sizeof(BvhTracePush);
    description.specialization = {{PG_BVH_TRACE_WORKGROUP_SIZE_ID, options.workgroupSize}};
    description.maxDescriptorSets = 1;
    return description;
}

}  // namespace

DeviceRayTracer::DeviceRayTracer(VulkanContext& context, const DeviceBvh& bvh,
                                 const DeviceRayTracerOptions& options)
    : context_(context), options_(options), bvhBuffers_(context, bvh) {
    pipeline_ = std::make_unique<ComputePipeline>(context, traceDescription(options_, context));
    set_ = std::make_unique<DescriptorSet>(*pipeline_);
    bvhBuffers_.bind(*set_);
}

DeviceRayTracer::~DeviceRayTracer() = default;

void DeviceRayTracer::uploadRays(const std::vector<RecordedRay>& rays) {
    if (rays.size() >= (size_t(1) << 32))
        throw std::runtime_error("DeviceRayTracer: " + std::to_string(rays.size()) + " rays (< 2^32)");
    if (!rays_ || rays.size() > capacity_) {
        capacity_ = std::max<size_t>(rays.size(), 1);
        rays_ = std::make_unique<VulkanBuffer>(context_, capacity_ * sizeof(BvhTraceRay),
                                               VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                               VulkanMemoryKind::DeviceLocal);
        hits_ = std::make_unique<VulkanBuffer>(context_, capacity_ * sizeof(PgHit),
                                               VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                               VulkanMemoryKind::DeviceLocal);
        set_->bindBuffer(PG_BVH_TRACE_RAYS_BINDING, *rays_);
        set_->bindBuffer(PG_BVH_TRACE_HITS_BINDING, *hits_);
    }
    std::vector<BvhTraceRay> packed(rays.size());
    for (size_t i = 0; i < rays.size(); ++i) {
        const RecordedRay& ray = rays[i];
        packed[i] = {ray.origin, ray.tMin, ray.direction, ray.tMax,
                     ray.occlusion ? PG_BVH_TRACE_OCCLUSION : 0u};
    }
    rays_->uploadValues(std::span<const BvhTraceRay>(packed));
}

void DeviceRayTracer::recordPass(CommandStream& stream, uint32_t count) {
    const uint64_t maxGroups = context_.limits().maxComputeWorkGroupCount[0];
    const uint64_t maxRaysPerDispatch = maxGroups * options_.workgroupSize;
    for (uint64_t first = 0; first < count; first += maxRaysPerDispatch) {
        const uint32_t chunk = uint32_t(std::min<uint64_t>(maxRaysPerDispatch, count - first));
        const uint32_t groups = (chunk + options_.workgroupSize - 1) / options_.workgroupSize;
        stream.dispatch(*pipeline_, *set_, BvhTracePush{chunk, uint32_t(first)}, groups);
    }
}

std::vector<DeviceRayResult> DeviceRayTracer::trace(const std::vector<RecordedRay>& rays) {
    std::vector<DeviceRayResult> results(rays.size());
    if (rays.empty()) return results;
    uploadRays(rays);
    CommandStream stream(context_, 0);
    recordPass(stream, uint32_t(rays.size()));
    stream.computeToHostBarrier();
    stream.submitAndWait();
    const std::vector<PgHit> hits = hits_->downloadValues<PgHit>(rays.size());
    for (size_t i = 0; i < rays.size(); ++i) {
        DeviceRayResult& result = results[i];
        result.hit = hits[i].triangle != PG_BVH_NO_TRIANGLE;
        if (!rays[i].occlusion && result.hit) {
            result.triangle = hits[i].triangle;
            result.t = hits[i].t;
            result.u = hits[i].u;
            result.v = hits[i].v;
        }
    }
    return results;
}

DeviceTraceTiming DeviceRayTracer::traceTimed(const std::vector<RecordedRay>& rays,
                                              uint32_t passes) {
    DeviceTraceTiming timing;
    timing.raysPerPass = rays.size();
    timing.passes = passes;
    if (rays.empty() || passes == 0) return timing;
    uploadRays(rays);
    {
        CommandStream warmUp(context_, 0);
        recordPass(warmUp, uint32_t(rays.size()));
        warmUp.submitAndWait();
    }
    CommandStream stream(context_, 2);
    timing.timestamped = stream.timestampsAvailable();
    double total = 0.0;
    for (uint32_t pass = 0; pass < passes; ++pass) {
        stream.writeTimestamp("start");
        recordPass(stream, uint32_t(rays.size()));
        stream.writeTimestamp("end");
        const auto start = std::chrono::steady_clock::now();
        const double cpuStart = processCpuTimeSeconds();
        stream.submitAndWait();
        const double cpuSeconds = processCpuTimeSeconds() - cpuStart;
        const double wallSeconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const std::optional<double> deviceSeconds = stream.secondsBetween("start", "end");
        if (!deviceSeconds) timing.timestamped = false;
        const double seconds = deviceSeconds.value_or(wallSeconds);
        total += seconds;
        timing.wallSeconds += wallSeconds;
        timing.minimumPassSeconds = pass == 0 ? seconds : std::min(timing.minimumPassSeconds, seconds);
        timing.minimumPassCpuSeconds =
            pass == 0 ? cpuSeconds : std::min(timing.minimumPassCpuSeconds, cpuSeconds);
    }
    timing.meanPassSeconds = total / passes;
    return timing;
}

}  // namespace pg::vk
