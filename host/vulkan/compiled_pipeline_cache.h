// The compiled part of compute pipelines, shared within one VulkanContext: the descriptor-set
// layout, the pipeline layout and the VkPipeline that ComputePipelines with equal descriptions
// (shader, bindings, push-constant size, specialization constants) would each create alike.
// A second backend for the same scene and settings (a render split into sample ranges, the
// evaluation program's configurations, a test that renders twice) then compiles nothing:
// lavapipe spends seconds per path-tracing kernel translating SPIR-V to NIR before it consults
// its shader cache, and its VkPipelineCache (Mesa 22.3) stores nothing.
//
// The cache holds the most recently used `capacity` entries; an entry a ComputePipeline still
// uses lives as long as that pipeline. Thread-safe: different keys compile concurrently; two
// threads that compile one key at once keep the first result.
#pragma once

#include <cstddef>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "host/vulkan/vulkan_api.h"

namespace pg::vk {

// Owns its Vulkan objects and destroys them (on the device they were made on).
struct CompiledPipeline {
    VkDevice device = VK_NULL_HANDLE;
    VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
    // Wall-clock seconds vkCreateComputePipelines took when this was compiled.
    double creationSeconds = 0.0;

    CompiledPipeline() = default;
    ~CompiledPipeline();
    CompiledPipeline(const CompiledPipeline&) = delete;
    CompiledPipeline& operator=(const CompiledPipeline&) = delete;
};

class CompiledPipelineCache {
public:
    explicit CompiledPipelineCache(size_t capacity = kDefaultCapacity);

    // The entry for `key`, or the result of `compile()` stored under it (compile runs without
    // the lock held; an exception it throws propagates and stores nothing). `*reused` (when
    // given) tells which.
    std::shared_ptr<const CompiledPipeline> findOrCompile(
        const std::string& key, const std::function<std::unique_ptr<CompiledPipeline>()>& compile,
        bool* reused = nullptr);

    // Drops every entry this cache holds (pipelines still in use stay alive with their users).
    void clear();
    size_t size() const;
    // Lookups answered from the cache and compilations, since creation.
    size_t hits() const;
    size_t misses() const;

    // Enough for every kernel variant of a few backends (each has up to three).
    static constexpr size_t kDefaultCapacity = 12;

private:
    using Entry = std::pair<std::string, std::shared_ptr<const CompiledPipeline>>;
    void touch(std::list<Entry>::iterator entry);  // caller holds mutex_

    size_t capacity_;
    mutable std::mutex mutex_;
    std::list<Entry> recency_;  // most recently used first
    std::unordered_map<std::string, std::list<Entry>::iterator> index_;
    size_t hits_ = 0;
    size_t misses_ = 0;
};

}  // namespace pg::vk
