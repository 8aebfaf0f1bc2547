// Specialization before the driver sees a shader: the specialization constants' values baked
// into the SPIR-V (OpSpecConstant* become constants, OpSpecConstantOp/Composite fold), then the
// code they switch off removed (branches on constant conditions, locals stored once read as
// their value so that branches on them fold too, functions no longer called, dead
// instructions), with SPIRV-Tools' optimizer.
//
// Why: a driver's SPIR-V front end translates every function it is given before it folds the
// specialization constants. Mesa's (lavapipe) translates the whole module to NIR and inlines
// every call before dead control flow is removed, so the path-tracing kernel, which holds every
// material, light, texture and guiding product (shaders/include/scene_access.glsl), took about
// 3.5 s per pipeline on these machines whatever the scene used; handed the specialized module
// it takes about 1 s or less, and the passes here about 0.3 s.
//
// Only constants, control flow on constants and unreachable code change: no arithmetic is
// folded or reordered, so the kernel computes bit for bit what the unspecialized one would with
// the same constants (the shader-vs-CPU consistency tests rely on that).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace pg::vk {

struct SpecializationConstant;

// `code` with `constants` baked in and what they switch off removed. A constant id the module
// does not declare is ignored (as vkCreateComputePipelines ignores it); constants not given keep
// their defaults. Throws std::runtime_error with the optimizer's messages when the module cannot
// be processed.
std::vector<uint32_t> specializeSpirv(std::span<const uint32_t> code,
                                      std::span<const SpecializationConstant> constants);

}  // namespace pg::vk
