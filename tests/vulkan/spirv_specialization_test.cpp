// Specialization before the driver (spirv_specialization.h): the constants are baked in (no
// specialization constant or SpecId is left), the material code a scene does not use leaves the
// path-tracing kernel before any driver sees it, and a module the optimizer cannot read is an
// error that says so. (That specialized kernels compute what unspecialized ones do is the
// subject of the shader-vs-CPU tests, which all run specialized modules.)
#include <cstring>
#include <map>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "host/vulkan/compute_pipeline.h"
#include "host/vulkan/shader_registry.h"
#include "host/vulkan/spirv_specialization.h"
#include "shaders/shared/bsdf_params.h"
#include "shaders/shared/scene_layout.h"

namespace pg::vk {
namespace {

constexpr uint32_t kOpName = 5;
constexpr uint32_t kOpFunction = 54;
constexpr uint32_t kOpDecorate = 71;
constexpr uint32_t kDecorationSpecId = 1;
constexpr uint32_t kOpSpecConstantTrue = 48;
constexpr uint32_t kOpSpecConstantOp = 52;

// Counts of the instructions that make a module specializable: OpSpecConstant* and SpecId.
struct SpecializableParts {
    size_t specConstants = 0;
    size_t specIds = 0;
};

// Calls visit(opcode, instruction words) for each instruction after the 5-word header.
template <typename Visit>
void forEachInstruction(std::span<const uint32_t> code, const Visit& visit) {
    for (size_t i = 5; i < code.size();) {
        const uint32_t words = code[i] >> 16;
        if (words == 0 || i + words > code.size()) break;
        visit(code[i] & 0xFFFFu, code.subspan(i, words));
        i += words;
    }
}

SpecializableParts specializableParts(std::span<const uint32_t> code) {
    SpecializableParts parts;
    forEachInstruction(code, [&](uint32_t opcode, std::span<const uint32_t> instruction) {
        if (opcode >= kOpSpecConstantTrue && opcode <= kOpSpecConstantOp) ++parts.specConstants;
        if (opcode == kOpDecorate && instruction.size() >= 3 &&
            instruction[2] == kDecorationSpecId)
            ++parts.specIds;
    });
    return parts;
}

// The names (up to the parameter list glslang appends) of the functions the module defines.
std::set<std::string> functionNames(std::span<const uint32_t> code) {
    std::map<uint32_t, std::string> names;
    std::set<uint32_t> functions;
    forEachInstruction(code, [&](uint32_t opcode, std::span<const uint32_t> instruction) {
        if (opcode == kOpName && instruction.size() >= 3) {
            const char* text = reinterpret_cast<const char*>(&instruction[2]);
            const std::string name(text, strnlen(text, (instruction.size() - 2) * 4));
            names[instruction[1]] = name.substr(0, name.find('('));
        }
        if (opcode == kOpFunction && instruction.size() >= 3) functions.insert(instruction[2]);
    });
    std::set<std::string> defined;
    for (uint32_t function : functions)
        if (names.count(function) != 0) defined.insert(names[function]);
    return defined;
}

TEST(SpirvSpecialization, BakesEveryConstantInAndDropsUnusedMaterials) {
    const std::span<const uint32_t> kernel = findEmbeddedShader("path_trace.comp");
    ASSERT_FALSE(kernel.empty());
    EXPECT_GT(specializableParts(kernel).specIds, 10u);

    // Every material, coating and distribution on (the defaults) against a diffuse-only scene.
    const std::vector<uint32_t> everything = specializeSpirv(kernel, {});
    const SpecializationConstant diffuseOnly[] = {
        {PG_SCENE_MATERIAL_TYPES_ID, 1u << PG_MATERIAL_DIFFUSE},
        {PG_SCENE_HAS_COATINGS_ID, 0u},
        {PG_SCENE_MICROFACET_DISTRIBUTIONS_ID, 0u},
        {9999u, 7u},  // declared by no shader: ignored, as vkCreateComputePipelines ignores it
    };
    const std::vector<uint32_t> diffuse = specializeSpirv(kernel, diffuseOnly);
    for (const std::vector<uint32_t>* module : {&everything, &diffuse}) {
        const SpecializableParts parts = specializableParts(*module);
        EXPECT_EQ(parts.specConstants, 0u);
        EXPECT_EQ(parts.specIds, 0u);
        EXPECT_EQ((*module)[0], kernel[0]);  // still SPIR-V
    }
    EXPECT_LE(everything.size(), kernel.size());
    // A diffuse scene's kernel is much smaller (measured: 56% of the all-on module's words,
    // which are 77% of the unspecialized one's; the BSDFs are called from several places, so
    // what a driver inlines shrinks far more).
    EXPECT_LT(double(diffuse.size()), 0.65 * double(everything.size()))
        << diffuse.size() << " of " << everything.size() << " words";
    // None of the code of what the scene lacks is left: coatings, microfacet distributions,
    // dielectrics, the principled BSDF (the hooks guard them in branches of their own,
    // shaders/shared/bsdf/dispatch.h; a `hook && value` guard kept them all).
    const std::set<std::string> allOn = functionNames(everything);
    const std::set<std::string> diffuseNames = functionNames(diffuse);
    for (const char* name :
         {"pgCoatedSample", "pgCoatedBackSample", "pgCoatedEvalPdf", "pgRoughCoatingTable",
          "pgBeckmannSampleVisibleNormal", "pgGgxSampleVisibleNormal", "pgMicrofacetTerms",
          "pgDielectricSample", "pgResolvePrincipled", "pgPrincipledAlphas"}) {
        EXPECT_EQ(allOn.count(name), 1u) << name << " is not in the all-on kernel";
        EXPECT_EQ(diffuseNames.count(name), 0u) << name << " is in the diffuse scene's kernel";
    }
    EXPECT_EQ(diffuseNames.count("pgDiffuseSample"), 1u);
}

TEST(SpirvSpecialization, AModuleTheOptimizerCannotReadIsAnError) {
    const std::vector<uint32_t> notSpirv = {0x12345678u, 0u, 0u, 0u, 0u};
    try {
        specializeSpirv(notSpirv, {});
        ADD_FAILURE() << "garbage was accepted";
    } catch (const std::runtime_error& error) {
        EXPECT_NE(std::string(error.what()).find("specializing SPIR-V failed"), std::string::npos)
            << error.what();
    }
}

}  // namespace
}  // namespace pg::vk
