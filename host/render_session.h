// The render schedule, written once for every backend (ARCHITECTURE.md "render session"):
// resolve the options against the scene, then with guiding on train first (Sec. 3.2 forward
// learning, Sec. 6 set-up):
//
//   for each training iteration (samplesPerIteration passes), until the spp budget is spent or
//   the iteration during which the training time budget ran out is done:
//       frames of training passes -> training samples (Eq. 9) -> Field::addSamples
//       Field::update (incremental Sec. 4.2, or the exponential baseline)
//       backend.setGuiding(field)      (the Vulkan path exports and uploads it here)
//   render frames with the field fixed until the spp or the time limit is reached
//
// A total time budget (RenderOptions::totalTimeSeconds) gives training its share of what is
// left of it when training begins and the render frames the rest.
//
// and gather the statistics. The backend (render_backend.h) only renders frames; everything
// about budgets, iterations, progress, cancellation and stats lives here.
#pragma once

#include <chrono>

#include "host/render_backend.h"
#include "host/render_options.h"
#include "scenes/scene.h"

namespace pg {

// The options resolved against the scene's settings. Throws std::runtime_error for a film
// size that is not positive.
IntegratorSettings resolveIntegratorSettings(const Scene& scene, const RenderOptions& options);

// Checks what the schedule needs before a backend is built (spp >= 1, valid guiding options);
// throws std::runtime_error naming the problem ("renderScene: ...").
void checkRenderOptions(const Scene& scene, const RenderOptions& options);

// Runs the schedule on `backend`, which was built for `scene` with
// resolveIntegratorSettings(scene, options). `wallStart`: when the render began (backend
// construction included), for RenderStats::wallSeconds.
RenderResult runRenderSession(const Scene& scene, const RenderOptions& options,
                              RenderBackend& backend,
                              std::chrono::steady_clock::time_point wallStart);

}  // namespace pg
