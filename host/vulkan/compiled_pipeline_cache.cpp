#include "host/vulkan/compiled_pipeline_cache.h"

namespace pg::vk {

CompiledPipeline::~CompiledPipeline() {
    if (device == VK_NULL_HANDLE) return;
    if (pipeline != VK_NULL_HANDLE) vkDestroyPipeline(device, pipeline, nullptr);
    if (layout != VK_NULL_HANDLE) vkDestroyPipelineLayout(device, layout, nullptr);
    if (setLayout != VK_NULL_HANDLE) vkDestroyDescriptorSetLayout(device, setLayout, nullptr);
}

CompiledPipelineCache::CompiledPipelineCache(size_t capacity) : capacity_(capacity) {}

void CompiledPipelineCache::touch(std::list<Entry>::iterator entry) {
    recency_.splice(recency_.begin(), recency_, entry);
}

std::shared_ptr<const CompiledPipeline> CompiledPipelineCache::findOrCompile(
    const std::string& key, const std::function<std::unique_ptr<CompiledPipeline>()>& compile,
    bool* reused) {
    {
        const std::lock_guard lock(mutex_);
        if (const auto found = index_.find(key); found != index_.end()) {
            ++hits_;
            touch(found->second);
            if (reused) *reused = true;
            return found->second->second;
        }
    }
    std::shared_ptr<const CompiledPipeline> compiled = compile();
    const std::lock_guard lock(mutex_);
    if (reused) *reused = false;
    if (const auto found = index_.find(key); found != index_.end()) {
        // Another thread compiled the same key meanwhile: keep one (ours is destroyed).
        touch(found->second);
        return found->second->second;
    }
    ++misses_;
    if (capacity_ == 0) return compiled;
    recency_.emplace_front(key, compiled);
    index_.emplace(key, recency_.begin());
    while (recency_.size() > capacity_) {
        index_.erase(recency_.back().first);
        recency_.pop_back();
    }
    return compiled;
}

void CompiledPipelineCache::clear() {
    const std::lock_guard lock(mutex_);
    index_.clear();
    recency_.clear();
}

size_t CompiledPipelineCache::size() const {
    const std::lock_guard lock(mutex_);
    return recency_.size();
}

size_t CompiledPipelineCache::hits() const {
    const std::lock_guard lock(mutex_);
    return hits_;
}

size_t CompiledPipelineCache::misses() const {
    const std::lock_guard lock(mutex_);
    return misses_;
}

}  // namespace pg::vk
