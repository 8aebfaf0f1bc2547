// The small interface between the render session (render_session.h: the backend-neutral
// schedule of training iterations, field updates and render frames) and a backend that traces
// paths: the CPU path (host/cpu/cpu_backend.h, Embree) or the Vulkan compute path
// (host/vulkan/). A backend renders frames into its own film and hands back what the schedule
// needs: counters and, for training frames, the training samples (Eq. 9).
//
// Vocabulary: a pass is one sample in every pixel (sample index s of every pixel); a frame is
// passCount consecutive passes rendered in one go (the CPU path renders frames of one pass, the
// Vulkan path several per submit). Sample indices key the counter-based random numbers
// (host/rng.h), so which frame renders a pass does not change its result.
#pragma once

#include <atomic>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "guiding/field.h"
#include "guiding/training_sample.h"
#include "host/film_sums.h"
#include "host/guiding_options.h"
#include "host/recorded_ray.h"
#include "host/render_options.h"

namespace pg {

// What both backends trace with: the render's options resolved against the scene's settings
// (render_session.h resolveIntegratorSettings).
struct IntegratorSettings {
    int width = 0, height = 0;      // film size (> 0)
    uint64_t seed = 0;
    int maxDepth = -1;              // Mitsuba semantics; -1 unbounded, 0 renders black
    bool russianRoulette = true;
    int russianRouletteDepth = 5;   // RR applies once depth (vertices so far) >= this
    bool nullInterfacesCountDepth = false;  // RenderSettings::nullInterfacesCountDepth
    bool hideEmitters = false;              // RenderSettings::hideEmitters
    int directEmitterSamples = 1;           // RenderSettings::directEmitterSamples
    int directBsdfSamples = 1;              // RenderSettings::directBsdfSamples
    LightingStrategy strategy = LightingStrategy::NeeMis;
    bool computeVariance = false;   // film layers to keep
    bool computeAlbedo = false;
    bool computeNormal = false;
};

// Sums over the paths of a frame.
struct FrameCounters {
    uint64_t rays = 0;              // intersection + occlusion queries
    uint64_t vertices = 0;          // surface hits
    uint64_t nonFiniteSamples = 0;  // camera samples whose radiance was NaN/Inf (set to 0)
    uint64_t guidableVertices = 0;  // vertices that had a guiding distribution
    uint64_t guidedVertices = 0;    // of which took their direction from it

    FrameCounters& operator+=(const FrameCounters& other) {
        rays += other.rays;
        vertices += other.vertices;
        nonFiniteSamples += other.nonFiniteSamples;
        guidableVertices += other.guidableVertices;
        guidedVertices += other.guidedVertices;
        return *this;
    }
};

struct FrameRequest {
    uint32_t firstSampleIndex = 0;  // pass p of the frame renders sample index first + p
    int passCount = 1;              // >= 1
    // Training frame: the paths record training samples and the image is discarded (not added
    // to the film). Otherwise the passes are added to the film.
    bool training = false;
    // Training only: passes whose sample index is >= this record direct light times its MIS
    // weight (NEE-aware training past the burn-in, Sec. 5); the others record it unweighted.
    uint32_t misWeightedDirectLightFromSampleIndex = std::numeric_limits<uint32_t>::max();
    // Guide the paths with the field last given to setGuiding (if any).
    bool guided = false;
    // Record the rays of the frame's first pass here (row order, at most maxRecordedRays).
    std::vector<RecordedRay>* recordedRays = nullptr;
    size_t maxRecordedRays = 0;
};

struct FrameResult {
    // Whole passes completed: passCount, or fewer when the cancel flag stopped the frame (the
    // film then holds only the completed passes; a training frame's samples are those of the
    // completed passes).
    int passesCompleted = 0;
    FrameCounters counters;
    // Training frames: the samples of every completed pass, pass after pass, each pass in
    // pixel order (rows top to bottom), so the field sees the same sequence on any machine.
    std::vector<guiding::TrainingSample> trainingSamples;
    // Training frames: samples the backend could not keep (a full device buffer). Counted and
    // reported, never silent.
    uint64_t droppedTrainingSamples = 0;
    // Device time of the frame (timestamps), 0 when the backend does not measure it (the CPU).
    double deviceSeconds = 0.0;
};

// How guided paths sample (the field itself is passed alongside).
struct GuidingSetup {
    const guiding::Field* field = nullptr;  // null: no guiding
    GuidingProduct product = GuidingProduct::Cosine;
    float bsdfSelectionProbability = 0.5f;  // alpha of Eq. 3
};

class RenderBackend {
public:
    virtual ~RenderBackend() = default;

    // "cpu" or "vulkan".
    virtual std::string kind() const = 0;
    // What it runs on, for the summary line ("2 threads", "llvmpipe (LLVM 15.0.6, 256 bits)").
    virtual std::string deviceDescription() const = 0;
    // Worker threads the backend uses on the CPU (the CPU path's threads; 0 for a device).
    virtual int cpuThreads() const = 0;
    // One line on what the backend does differently from the scene as given (the Vulkan path's
    // flattened instances), or "". The session reports it (RenderStats::backendNotice).
    virtual std::string sceneNotice() const { return ""; }
    // Passes the backend prefers per frame (the schedule never asks for more in one frame).
    virtual int maxPassesPerFrame(bool training) const = 0;

    // The field to guide with from now on (called after every field update; the field object
    // stays alive and unchanged until the next call). A device backend exports and uploads it.
    virtual void setGuiding(const GuidingSetup& setup) = 0;

    // Renders one frame. Polls `cancel` (may be null) between work items.
    virtual FrameResult renderFrame(const FrameRequest& request,
                                    const std::atomic<bool>* cancel) = 0;

    // Asynchronous frames, for the overlapped training schedule (render_session.h): a backend
    // that snapshots the field in setGuiding (a device with its own copy of the exported field)
    // can render a frame while the caller updates the field. beginFrame starts the frame and
    // returns; finishFrame waits for it and returns its result. Between the two the caller may
    // update the field and call setGuiding: the new field takes effect from the next
    // beginFrame (the running frame keeps the one it started with). Backends that read the
    // field in place (the CPU path) do not support this; the defaults then render the whole
    // frame in beginFrame.
    virtual bool supportsAsyncFrames() const { return false; }
    virtual void beginFrame(const FrameRequest& request, const std::atomic<bool>* cancel) {
        pendingResult_ = renderFrame(request, cancel);
    }
    virtual FrameResult finishFrame() { return std::move(pendingResult_); }

    // The film of all non-training passes so far: its exact sums (film_sums.h).
    virtual FilmSums readFilm() = 0;

    // Hands back the trainingSamples of a FrameResult the caller has consumed (its contents
    // are discarded): the next training frame fills it again instead of a new vector. A frame's
    // samples are tens of MB; allocated per frame, they went back to the OS and were faulted
    // in again every time (0.55 s of a 9.6 s CPU training run on the box whose light faces the
    // ceiling). Optional: without it the backend allocates.
    void recycleTrainingSamples(std::vector<guiding::TrainingSample>&& buffer) {
        if (buffer.capacity() > spareTrainingSamples_.capacity())
            spareTrainingSamples_ = std::move(buffer);
        spareTrainingSamples_.clear();
    }

protected:
    // An empty vector for a training frame's samples: the recycled one, if any.
    std::vector<guiding::TrainingSample> takeTrainingSampleBuffer() {
        return std::exchange(spareTrainingSamples_, {});  // recycleTrainingSamples cleared it
    }

private:
    FrameResult pendingResult_;  // the synchronous default of beginFrame / finishFrame
    std::vector<guiding::TrainingSample> spareTrainingSamples_;
};

}  // namespace pg
