// The compute shaders compiled into this binary. Every shaders/**/*.comp is compiled to SPIR-V
// at build time (glslangValidator -V --target-env vulkan1.2) and embedded as a uint32_t array
// in namespace pg::spirv (generated/shaders/<path with '/' and '.' as '_'>.h in the build tree);
// the generated shader_registry.cpp lists them all by their path relative to shaders/, and a
// shader's build-time variants ("// shader-variant:" lines) by that path plus ":<variant>".
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace pg::vk {

struct EmbeddedShader {
    std::string_view name;            // path relative to shaders/, e.g. "tests/fill_pattern.comp"
                                      // (a variant: "path_trace.comp:direct")
    std::span<const uint32_t> words;  // SPIR-V, starting with the magic number 0x07230203
};

// Every embedded shader, sorted by name.
std::span<const EmbeddedShader> embeddedShaders();

// The SPIR-V of shader `name` (path relative to shaders/); empty when no such shader is
// embedded.
std::span<const uint32_t> findEmbeddedShader(std::string_view name);

}  // namespace pg::vk
