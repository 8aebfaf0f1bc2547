// The embedded shader registry: every shaders/**/*.comp is there under its path relative to
// shaders/, as SPIR-V, and each of its build-time variants under that path plus ":<variant>".
#include <algorithm>

#include <gtest/gtest.h>

#include "host/vulkan/shader_registry.h"

namespace pg::vk {
namespace {

TEST(ShaderRegistry, ListsTheTestShadersSortedAsSpirv) {
    const std::span<const EmbeddedShader> shaders = embeddedShaders();
    std::vector<std::string_view> names;
    for (const EmbeddedShader& shader : shaders) {
        names.push_back(shader.name);
        ASSERT_GE(shader.words.size(), 5u) << shader.name;  // the SPIR-V header is 5 words
        EXPECT_EQ(shader.words[0], 0x07230203u) << shader.name;  // the magic number
        EXPECT_GE(shader.words[1], 0x00010500u) << shader.name;  // SPIR-V 1.5 (Vulkan 1.2)
    }
    EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
    for (const char* name : {"tests/add_arrays.comp", "tests/feature_probe.comp",
                             "tests/fill_pattern.comp", "tests/texel_buffers.comp"})
        EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
}

// A "// shader-variant: <variant> <MACRO>" line adds the shader built with -D<MACRO>=1 as
// "<name>:<variant>" (cmake/pg_shaders.cmake): path_trace.comp's direct estimator and media.
TEST(ShaderRegistry, ListsBuildTimeVariantsBesideTheirShader) {
    const std::span<const uint32_t> kernel = findEmbeddedShader("path_trace.comp");
    ASSERT_FALSE(kernel.empty());
    for (const char* name : {"path_trace.comp:direct", "path_trace.comp:media"}) {
        const std::span<const uint32_t> variant = findEmbeddedShader(name);
        ASSERT_FALSE(variant.empty()) << name;
        EXPECT_EQ(variant[0], 0x07230203u) << name;
        // The variant has its code compiled in: more SPIR-V, not the same words.
        EXPECT_GT(variant.size(), kernel.size()) << name;
    }
    EXPECT_TRUE(findEmbeddedShader("path_trace.comp:").empty());
    EXPECT_TRUE(findEmbeddedShader("path_trace.comp:nonexistent").empty());
}

TEST(ShaderRegistry, FindsByPathRelativeToShaders) {
    const std::span<const uint32_t> fill = findEmbeddedShader("tests/fill_pattern.comp");
    ASSERT_FALSE(fill.empty());
    EXPECT_EQ(fill[0], 0x07230203u);
    EXPECT_TRUE(findEmbeddedShader("fill_pattern.comp").empty());
    EXPECT_TRUE(findEmbeddedShader("shaders/tests/fill_pattern.comp").empty());
    EXPECT_TRUE(findEmbeddedShader("").empty());
}

}  // namespace
}  // namespace pg::vk
