// Compiled pipelines shared within a context (compiled_pipeline_cache.h): equal descriptions
// share one VkPipeline and compile once, any difference that changes the compiled code or its
// layout compiles anew, each ComputePipeline keeps a descriptor pool of its own, the cache holds
// the most recently used entries, and a second backend for the same scene compiles nothing and
// renders the same image.
#include <chrono>
#include <stdexcept>

#include <gtest/gtest.h>

#include "host/render_session.h"
#include "host/vulkan/command_stream.h"
#include "host/vulkan/compiled_pipeline_cache.h"
#include "host/vulkan/compute_pipeline.h"
#include "host/vulkan/descriptor_set.h"
#include "host/vulkan/vulkan_backend.h"
#include "host/vulkan/vulkan_buffer.h"
#include "scenes/scene.h"
#include "shaders/shared/test_layout.h"
#include "tests/vulkan/vulkan_test_support.h"

namespace pg::vk {
namespace {

using namespace test_layout;

// An entry without Vulkan objects (its destructor destroys nothing), for the bookkeeping tests.
std::unique_ptr<CompiledPipeline> emptyEntry(double seconds) {
    auto entry = std::make_unique<CompiledPipeline>();
    entry->creationSeconds = seconds;
    return entry;
}

TEST(CompiledPipelineCache, CompilesOnceAndKeepsTheMostRecentlyUsed) {
    CompiledPipelineCache cache(2);
    int compilations = 0;
    auto compile = [&] {
        ++compilations;
        return emptyEntry(double(compilations));
    };
    bool reused = true;
    const auto a = cache.findOrCompile("a", compile, &reused);
    EXPECT_FALSE(reused);
    EXPECT_EQ(cache.findOrCompile("a", compile, &reused), a);
    EXPECT_TRUE(reused);
    EXPECT_EQ(compilations, 1);
    const auto b = cache.findOrCompile("b", compile);
    EXPECT_NE(b, a);
    cache.findOrCompile("a", compile);  // a is now the most recently used
    cache.findOrCompile("c", compile);  // evicts b
    EXPECT_EQ(cache.size(), 2u);
    EXPECT_EQ(compilations, 3);
    EXPECT_EQ(cache.findOrCompile("a", compile), a);
    EXPECT_NE(cache.findOrCompile("b", compile, &reused), b);  // compiled again
    EXPECT_FALSE(reused);
    EXPECT_EQ(compilations, 4);
    EXPECT_EQ(cache.hits(), 3u);
    EXPECT_EQ(cache.misses(), 4u);
    // An evicted entry that someone still holds stays valid.
    EXPECT_EQ(b->creationSeconds, 2.0);
}

TEST(CompiledPipelineCache, AFailedCompilationStoresNothing) {
    CompiledPipelineCache cache;
    EXPECT_THROW(cache.findOrCompile(
                     "broken", []() -> std::unique_ptr<CompiledPipeline> {
                         throw std::runtime_error("vkCreateComputePipelines failed");
                     }),
                 std::runtime_error);
    EXPECT_EQ(cache.size(), 0u);
    bool reused = true;
    cache.findOrCompile("broken", [] { return emptyEntry(1.0); }, &reused);
    EXPECT_FALSE(reused);
}

TEST(CompiledPipelineCache, CapacityZeroCachesNothing) {
    CompiledPipelineCache cache(0);
    int compilations = 0;
    auto compile = [&] {
        ++compilations;
        return emptyEntry(0.0);
    };
    cache.findOrCompile("a", compile);
    cache.findOrCompile("a", compile);
    EXPECT_EQ(compilations, 2);
    EXPECT_EQ(cache.size(), 0u);
}

TEST(CompiledPipelineKey, NamesEverythingThatChangesTheCompiledPipeline) {
    ComputePipelineDescription base;
    base.shader = "tests/fill_pattern.comp";
    base.bindings = {{0, DescriptorKind::StorageBuffer}};
    base.pushConstantSize = 12;
    base.specialization = {{0, 64}};
    const std::string key = compiledPipelineKey(base);
    ComputePipelineDescription other = base;
    other.maxDescriptorSets = 9;  // sizes the pool only
    EXPECT_EQ(compiledPipelineKey(other), key);
    other = base;
    other.shader = "tests/add_arrays.comp";
    EXPECT_NE(compiledPipelineKey(other), key);
    other = base;
    other.bindings[0].kind = DescriptorKind::UniformBuffer;
    EXPECT_NE(compiledPipelineKey(other), key);
    other = base;
    other.bindings[0].binding = 1;
    EXPECT_NE(compiledPipelineKey(other), key);
    other = base;
    other.pushConstantSize = 16;
    EXPECT_NE(compiledPipelineKey(other), key);
    other = base;
    other.specialization[0].value = 32;
    EXPECT_NE(compiledPipelineKey(other), key);
    other = base;
    other.specialization.push_back({1, 0});
    EXPECT_NE(compiledPipelineKey(other), key);
}

class CompiledPipelineSharingTest : public test::VulkanTest {};

ComputePipelineDescription fillDescription(uint32_t workgroupSize, uint32_t maxSets) {
    ComputePipelineDescription description;
    description.shader = "tests/fill_pattern.comp";
    description.bindings = {{TEST_FILL_OUTPUT_BINDING, DescriptorKind::StorageBuffer}};
    description.pushConstantSize = sizeof(FillPatternPush);
    description.specialization = {{TEST_WORKGROUP_SIZE_ID, workgroupSize}};
    description.maxDescriptorSets = maxSets;
    return description;
}

TEST_F(CompiledPipelineSharingTest, EqualDescriptionsShareOnePipelineAndHavePoolsOfTheirOwn) {
    const size_t missesBefore = context().compiledPipelines().misses();
    ComputePipeline first(context(), fillDescription(32, 1));
    ComputePipeline second(context(), fillDescription(32, 1));
    ComputePipeline otherSize(context(), fillDescription(64, 1));
    EXPECT_EQ(first.handle(), second.handle());
    EXPECT_EQ(first.layout(), second.layout());
    EXPECT_EQ(first.setLayout(), second.setLayout());
    EXPECT_EQ(second.creationSeconds(), 0.0);  // nothing was compiled for it
    EXPECT_NE(otherSize.handle(), first.handle());
    EXPECT_EQ(context().compiledPipelines().misses(), missesBefore + 2);
    // Each has its own pool of one set: both sets exist at once.
    EXPECT_NE(first.descriptorPool(), second.descriptorPool());
    DescriptorSet firstSet(first);
    DescriptorSet secondSet(second);
    constexpr uint32_t kCount = 100;
    VulkanBuffer a(context(), kCount * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VulkanMemoryKind::DeviceLocal);
    VulkanBuffer b(context(), kCount * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VulkanMemoryKind::DeviceLocal);
    firstSet.bindBuffer(TEST_FILL_OUTPUT_BINDING, a);
    secondSet.bindBuffer(TEST_FILL_OUTPUT_BINDING, b);
    CommandStream stream(context());
    stream.dispatch(first, firstSet, FillPatternPush{kCount, 2, 1}, (kCount + 31) / 32);
    stream.dispatch(second, secondSet, FillPatternPush{kCount, 5, 0}, (kCount + 31) / 32);
    stream.submitAndWait();
    const std::vector<uint32_t> valuesA = a.downloadValues<uint32_t>(kCount);
    const std::vector<uint32_t> valuesB = b.downloadValues<uint32_t>(kCount);
    for (uint32_t i = 0; i < kCount; ++i) {
        EXPECT_EQ(valuesA[i], 2 * i + 1);
        EXPECT_EQ(valuesB[i], 5 * i);
    }
}

TEST_F(CompiledPipelineSharingTest, ASecondBackendForTheSameSceneCompilesNothing) {
    Scene scene = makeCornellBoxScene();
    scene.film.width = 12;
    scene.film.height = 10;
    RenderOptions options;
    options.samplesPerPixel = 2;
    options.seed = 9;
    options.guiding.enabled = true;
    options.guiding.trainingSamplesPerPixel = 4;
    const IntegratorSettings settings = resolveIntegratorSettings(scene, options);
    VulkanBackendOptions backendOptions;
    backendOptions.context = &context();
    backendOptions.guiding = true;
    backendOptions.product = options.guiding.product;
    RenderResult images[2];
    size_t compiled[2];
    for (int i = 0; i < 2; ++i) {
        const size_t before = context().compiledPipelines().misses();
        VulkanRenderBackend backend(scene, settings, backendOptions);
        compiled[i] = context().compiledPipelines().misses() - before;
        images[i] = runRenderSession(scene, options, backend, std::chrono::steady_clock::now());
    }
    EXPECT_EQ(compiled[0], 3u);  // unguided, guided, guided with training
    EXPECT_EQ(compiled[1], 0u);
    EXPECT_EQ(images[0].color.rgb, images[1].color.rgb);
}

}  // namespace
}  // namespace pg::vk
