#include "host/render_scene.h"

#include <chrono>
#include <memory>

#include "host/cpu/cpu_backend.h"
#include "host/render_session.h"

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
    std::unique_ptr<RenderBackend> backend =
        std::make_unique<CpuRenderBackend>(scene, settings, options.threads);
    return runRenderSession(scene, options, *backend, start);
}

}  // namespace pg
