// What every front end (the render tool, benchmarks, tests) asks of a render and gets back,
// whichever backend renders it (render_scene.h: the CPU path or the Vulkan path). Members may be
// added; meanings stay.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "guiding/training_sample.h"
#include "guiding/vmm_simd_level.h"
#include "host/film_sums.h"
#include "host/guiding_options.h"
#include "host/recorded_ray.h"
#include "scenes/scene.h"

namespace pg {

// Which estimators of direct light the path tracer combines (for tests and comparisons; all
// three converge to the same image).
enum class LightingStrategy : uint32_t {
    NeeMis = 0,            // next-event estimation + BSDF sampling, power heuristic (default)
    BsdfSamplingOnly = 1,  // emission found by BSDF sampling only (delta lights still use NEE)
    LightSamplingOnly = 2, // NEE only; emission hits count only directly or after delta bounces
};

// Which backend renders (render --backend).
enum class RenderBackendKind : uint32_t {
    Auto = 0,    // the Vulkan path when a Vulkan device exists, else the CPU path (with a notice)
    Vulkan = 1,  // the Vulkan compute path; an error when no Vulkan device exists
    Cpu = 2,     // the CPU path (Embree)
};

// "auto" | "vulkan" | "cpu".
const char* renderBackendName(RenderBackendKind kind);
// Parses a name of renderBackendName; returns false for anything else.
bool parseRenderBackend(const std::string& name, RenderBackendKind* kind);

struct RenderProgress {
    bool training = false;    // a guiding training pass (passes count training passes then)
    int passesDone = 0;       // completed samples per pixel
    int passesTotal = 0;      // target spp (0 when only a time limit is set)
    double elapsedSeconds = 0.0;    // since this phase (training, or rendering) began
    double timeLimitSeconds = 0.0;  // this phase's time limit (training: its time budget;
                                    // rendering: --time, or what a total budget left); 0: none
};

struct RenderOptions {
    int samplesPerPixel = -1;        // -1: use scene.settings.samplesPerPixel
    double timeLimitSeconds = 0.0;   // > 0: stop after the render frame during which this much
                                     // time has elapsed since rendering (after training) began
    // > 0: training plus rendering take about this long (render --total-time): counted from
    // when the render began (RenderStats::wallSeconds; the backend's set-up included), training
    // gets guiding.trainingShareOfTotalTime of what is left when it begins (as its time budget,
    // with guiding on and no loaded field) and the render stops after the frame during which
    // the total is reached (or at samplesPerPixel, if given, whichever first). Excludes
    // timeLimitSeconds and guiding.trainingTimeSeconds. Not with a sample range.
    double totalTimeSeconds = 0.0;
    int threads = 0;                 // 0: all hardware threads (CPU path and the field's fit)
    int64_t seed = -1;               // -1: use scene.settings.seed
    int maxDepth = -2;               // -2: use scene.settings.maxDepth (-1 = unbounded)
    int russianRoulette = -1;        // -1: scene setting, 0 off, 1 on
    bool computeVariance = false;    // per-pixel sample variance layer
    bool computeAlbedo = false;      // first-hit albedo layer
    bool computeNormal = false;      // first-hit shading normal layer
    bool computeSecondMoment = false;  // per-pixel mean of the squared samples (Mitsuba's moment)
    // Polled between work items; when it becomes true the render stops and returns what it has
    // (every pixel has the same number of completed samples: whole passes only).
    const std::atomic<bool>* cancel = nullptr;
    // Called from the calling thread after every completed frame (the CPU path: every pass).
    std::function<void(const RenderProgress&)> onProgress;
    LightingStrategy lightingStrategy = LightingStrategy::NeeMis;
    // When set, receives the rays (intersection and occlusion) the integrator traced in the
    // first render pass, in row order, at most maxRecordedRays of them: the benchmarks' ray set
    // for raw traversal throughput. CPU path only.
    std::vector<RecordedRay>* recordedRays = nullptr;
    size_t maxRecordedRays = size_t(1) << 22;
    // A shard of the image (render --sample-range A:B): render only the image's passes
    // sampleRangeBegin .. sampleRangeEnd - 1 (instead of 0 .. spp - 1), so that renders of
    // disjoint ranges merge exactly into the image of all of them (film_sums.h). Unset when
    // sampleRangeEnd < 0. Not with a time limit.
    int sampleRangeBegin = 0;
    int sampleRangeEnd = -1;
    // A field trained before (render --load-field; guiding.enabled must be set): training is
    // skipped and the image is rendered with this field, its passes starting at sample index
    // loadedFieldTrainingPasses, as in the run that trained it, so the image is the same as if
    // this render had trained the field itself.
    std::shared_ptr<const guiding::Field> loadedField;
    int loadedFieldTrainingPasses = 0;
    // Called once, from the calling thread, when training has finished (before the image's
    // passes), with the trained field and what training did (its passes, iterations and
    // budgets: render --save-field records them). With it set and guiding on, 0 samples per
    // pixel is allowed: train only.
    std::function<void(const guiding::Field&, const GuidingStats&)> onFieldTrained;
    // Called from the calling thread with each training iteration's samples, as the field
    // receives them (before its update; invalid ones included: the field counts and drops
    // them). render --save-training-samples writes them to a .pgs file for pg_train. Like
    // onFieldTrained, it allows 0 samples per pixel (train only).
    std::function<void(std::span<const guiding::TrainingSample>)> onTrainingBatch;
    // Path guiding (guiding_options.h): off by default. Training passes use sample indices
    // 0..trainingSamplesPerPixel-1 and the render passes the ones after, so a guided render
    // never reuses a training path's random numbers.
    GuidingOptions guiding;
    // Backend (render_scene.h) and, for the Vulkan path, the device: "" or "auto", an index
    // into the device list, or a case-insensitive substring of the device name.
    RenderBackendKind backend = RenderBackendKind::Cpu;
    std::string device;
    // Instruction set of the guiding library's kernels on the CPU (the fit, and the CPU path's
    // guided vertices); unset: the widest the CPU supports. Scalar is the reference the shaders
    // are held to; pinning it makes guided CPU images the same on every machine.
    std::optional<guiding::SimdLevel> simd;
};

struct RenderStats {
    double wallSeconds = 0.0;        // setupSeconds + guiding.trainingSeconds + renderSeconds
    double setupSeconds = 0.0;       // building the backend (BVH, device, pipelines)
    double renderSeconds = 0.0;      // the image's passes after training (reading the film back
                                     // included)
    double renderTimeBudgetSeconds = 0.0;  // the render passes' time limit (timeLimitSeconds, or
                                           // what totalTimeSeconds left them; 0: none)
    double totalTimeBudgetSeconds = 0.0;   // RenderOptions::totalTimeSeconds (0: none)
    int samplesPerPixel = 0;         // completed
    uint64_t paths = 0;              // camera paths of the image (training paths not included)
    uint64_t rays = 0;               // intersection + occlusion rays (training included)
    double averagePathLength = 0.0;  // mean number of surface vertices per path
    int threads = 0;
    bool cancelled = false;
    uint64_t nonFiniteSamples = 0;   // samples whose radiance was NaN/Inf (counted, then zeroed)
                                     // (training passes included)
    GuidingStats guiding;            // what training and guided rendering did (if enabled)
    std::string backend;             // "cpu" or "vulkan": the backend that rendered
    std::string device;              // what it ran on ("2 threads", "llvmpipe (LLVM 15.0.6)")
    std::string backendNotice;       // why the backend differs from the one asked for (auto),
                                     // and what it does differently with the scene
                                     // (RenderBackend::sceneNotice)
};

struct RenderResult {
    Image color;                     // linear RGB, film size
    std::vector<float> variance;     // 3 * w * h: sample variance of the pixel estimate (if asked)
    std::vector<float> albedo;       // 3 * w * h (if asked)
    std::vector<float> normal;       // 3 * w * h (if asked)
    std::vector<float> secondMoment; // 3 * w * h: mean of the squared samples (if asked)
    // The film's exact sums (film_sums.h): what the layers above are computed from, and what a
    // shard of a render (RenderOptions::sampleRange) hands to the merge.
    FilmSums filmSums;
    RenderStats stats;
};

}  // namespace pg
