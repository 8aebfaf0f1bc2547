// The CPU path as a render backend (render_backend.h): Embree BVH + the unidirectional path
// tracer with NEE and MIS (path_tracer.h), guided by the field itself (direct calls into
// guiding/). A frame is one pass; rows of the film are handed out to the threads and a pass is
// merged into the film only when complete, so a cancelled frame adds nothing. Training passes
// gather their samples per row (row order), so the field sees the same sample sequence whatever
// the thread count. Bit-identical images for the same scene, seed and spp on any thread count.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "host/camera_ray.h"
#include "host/cpu/embree_scene.h"
#include "host/cpu/path_tracer.h"
#include "host/film.h"
#include "host/lights/light_set.h"
#include "host/render_backend.h"
#include "scenes/scene.h"

namespace pg {

class CpuRenderBackend : public RenderBackend {
public:
    // Builds the BVH and the light set of `scene` (validated; it must outlive the backend).
    // `threads`: 0 = all hardware threads. Throws std::runtime_error for a scene it cannot
    // render (Embree failure, a mesh without a valid material).
    CpuRenderBackend(const Scene& scene, const IntegratorSettings& settings, int threads);

    std::string kind() const override { return "cpu"; }
    std::string deviceDescription() const override;
    int cpuThreads() const override { return threadCount_; }
    int maxPassesPerFrame(bool) const override { return 1; }
    void setGuiding(const GuidingSetup& setup) override;
    FrameResult renderFrame(const FrameRequest& request,
                            const std::atomic<bool>* cancel) override;
    FilmSums readFilm() override;

private:
    struct alignas(64) ThreadState {
        PathCounters counters;
        TrainingPathRecorder recorder;
    };
    // One pass (sample index `sampleIndex` of every pixel) into pass_. Returns false when
    // cancelled. Adds the counters to `counters`; training samples land in rowSamples_.
    bool renderPass(uint32_t sampleIndex, const PathGuiding* guiding, bool training,
                    std::vector<RecordedRay>* recordedRays, size_t maxRecordedRays,
                    const std::atomic<bool>* cancel, FrameCounters* counters);

    const Scene& scene_;
    IntegratorSettings settings_;
    int threadCount_;
    EmbreeScene embree_;
    LightSet lights_;
    PathTracer tracer_;
    CameraRayGenerator camera_;
    FilterSampler filter_;
    FilmAccumulator film_;
    FilmPass pass_;
    std::vector<ThreadState> threadStates_;
    std::vector<std::vector<guiding::TrainingSample>> rowSamples_;
    std::vector<RayRecorder> rowRays_;
    PathGuiding guiding_;  // field null: unguided
};

}  // namespace pg
