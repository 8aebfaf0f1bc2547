#include "host/vulkan/spirv_specialization.h"

#include <stdexcept>
#include <string>
#include <unordered_map>

#include <spirv-tools/optimizer.hpp>

#include "host/vulkan/compute_pipeline.h"

namespace pg::vk {

std::vector<uint32_t> specializeSpirv(std::span<const uint32_t> code,
                                      std::span<const SpecializationConstant> constants) {
    std::unordered_map<uint32_t, std::vector<uint32_t>> values;
    for (const SpecializationConstant& constant : constants) values[constant.id] = {constant.value};

    std::string messages;
    spvtools::Optimizer optimizer(SPV_ENV_VULKAN_1_2);
    optimizer.SetMessageConsumer([&](spv_message_level_t level, const char*,
                                     const spv_position_t& position, const char* message) {
        if (level > SPV_MSG_WARNING) return;
        messages += (messages.empty() ? "" : "; ") + std::string(message) + " (word " +
                    std::to_string(position.index) + ")";
    });
    optimizer.RegisterPass(spvtools::CreateSetSpecConstantDefaultValuePass(values))
        .RegisterPass(spvtools::CreateFreezeSpecConstantValuePass())
        .RegisterPass(spvtools::CreateFoldSpecConstantOpAndCompositePass())
        .RegisterPass(spvtools::CreateDeadBranchElimPass())
        // A local written once in what is left (a flag whose other store was in a dead branch)
        // is read as that value, so the branches on it fold too.
        .RegisterPass(spvtools::CreateLocalSingleStoreElimPass())
        .RegisterPass(spvtools::CreateDeadBranchElimPass())
        .RegisterPass(spvtools::CreateEliminateDeadFunctionsPass())
        .RegisterPass(spvtools::CreateAggressiveDCEPass());
    // glslangValidator wrote and checked the module at build time; validating it again here
    // would cost more than the passes themselves.
    spvtools::OptimizerOptions options;
    options.set_run_validator(false);
    std::vector<uint32_t> specialized;
    if (!optimizer.Run(code.data(), code.size(), &specialized, options))
        throw std::runtime_error("specializing SPIR-V failed: " +
                                 (messages.empty() ? std::string("no message") : messages));
    return specialized;
}

}  // namespace pg::vk
