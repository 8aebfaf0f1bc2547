// renderScene: the one entry point every front end calls. It picks the backend that
// RenderOptions::backend asks for (the CPU path, the Vulkan compute path, or auto: Vulkan when a
// device exists, else the CPU path with a notice in RenderStats::backendNotice), builds it for
// the scene and runs the backend-neutral schedule (render_session.h) on it.
#pragma once

#include "host/render_options.h"
#include "scenes/scene.h"

namespace pg {

// Renders `scene` (already validated). On the CPU path: bit-identical output for the same
// scene, seed and spp whatever the thread count. Throws std::runtime_error for a scene or
// options it cannot render, and when the Vulkan path is asked for but unavailable.
RenderResult renderScene(const Scene& scene, const RenderOptions& options);

}  // namespace pg
