#include "host/render_scene.h"

#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>

#include "host/cpu/cpu_backend.h"
#include "host/render_session.h"
#include "host/vulkan/vulkan_backend.h"
#include "host/vulkan/vulkan_check.h"

namespace pg {

const char* renderBackendName(RenderBackendKind kind) {
    switch (kind) {
        case RenderBackendKind::Auto:
            return "auto";
        case RenderBackendKind::Vulkan:
            return "vulkan";
        case RenderBackendKind::Cpu:
            return "cpu";
    }
    return "unknown";
}

bool parseRenderBackend(const std::string& name, RenderBackendKind* kind) {
    for (RenderBackendKind candidate :
         {RenderBackendKind::Auto, RenderBackendKind::Vulkan, RenderBackendKind::Cpu}) {
        if (name == renderBackendName(candidate)) {
            *kind = candidate;
            return true;
        }
    }
    return false;
}

RenderResult renderScene(const Scene& scene, const RenderOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    const IntegratorSettings settings = resolveIntegratorSettings(scene, options);
    checkRenderOptions(scene, options);
    if (options.simd) {
        try {
            guiding::setSimdLevel(*options.simd);
        } catch (const std::invalid_argument& error) {
            throw std::runtime_error(std::string("--simd: ") + error.what());
        }
    }
    std::unique_ptr<RenderBackend> backend;
    std::string notice;
    if (options.backend != RenderBackendKind::Cpu) {
        vk::VulkanBackendOptions vulkan;
        vulkan.device = options.device;
        vulkan.guiding = options.guiding.enabled;
        vulkan.product = options.guiding.product;
        vulkan.maxLobes = options.guiding.field.fit.maxLobes;
        try {
            backend = std::make_unique<vk::VulkanRenderBackend>(scene, settings, vulkan);
        } catch (const vk::VulkanUnavailable& error) {
            if (options.backend == RenderBackendKind::Vulkan) {
                throw std::runtime_error(std::string("--backend vulkan: ") + error.what());
            }
            notice = std::string("no Vulkan device (") + error.what() +
                     "); rendering on the CPU path";
        } catch (const vk::VulkanUnsupportedScene& error) {
            if (options.backend == RenderBackendKind::Vulkan) {
                throw std::runtime_error(std::string("--backend vulkan: ") + error.what());
            }
            notice = std::string(error.what()) + "; rendering on the CPU path";
        } catch (const vk::VulkanDeviceTooSmall& error) {
            if (options.backend == RenderBackendKind::Vulkan) {
                throw std::runtime_error(std::string("--backend vulkan: ") + error.what());
            }
            notice = std::string("the Vulkan device is too small for this render (") +
                     error.what() + "); rendering on the CPU path";
        }
    }
    if (!backend) backend = std::make_unique<CpuRenderBackend>(scene, settings, options.threads);
    RenderResult result = runRenderSession(scene, options, *backend, start);
    // The fallback's reason first, then what the backend says of the scene.
    if (!notice.empty())
        result.stats.backendNotice =
            result.stats.backendNotice.empty() ? notice : notice + "; " + result.stats.backendNotice;
    return result;
}

}  // namespace pg
