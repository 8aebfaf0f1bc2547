// Knobs of guided rendering, on either backend (paper Sec. 3.2, 4, 5): how the guiding field is
// trained before the image is rendered, and how each path vertex combines guiding with BSDF
// sampling. Part of RenderOptions (render_options.h); the `render` tool sets them from its
// --guide-* options (render_cli.h).
//
// Rendering with guiding on runs in two phases:
//  1. Training: trainingSamplesPerPixel passes, in iterations of samplesPerIteration passes
//     (with a time budget, trainingTimeSeconds, until the iteration during which it ran out:
//     the number of iterations is then not known in advance). Every iteration renders with
//     the field as it is, records one training sample per non-delta path vertex (Eq. 9:
//     position, sampled direction, its pdf, an estimate of the incident radiance along it, the
//     distance to where that radiance came from) and then runs one field update on them
//     (Sec. 4.2 incremental, or the exponential baseline). The training images are not part
//     of the result (as in the paper's evaluation, Sec. 6).
//  2. Rendering: the requested samples per pixel with the field fixed.
#pragma once

#include <climits>
#include <cstdint>
#include <string>

#include "guiding/field.h"

namespace pg {

// What the guiding distribution p_g of a vertex is proportional to.
enum class GuidingProduct : uint32_t {
    Radiance = 0,  // the incident radiance mixture itself (Eq. 4 left)
    Cosine = 1,    // times the clamped cosine around the normal (Eq. 4 right)
    Bsdf = 2,      // times a two-lobe approximation of BSDF x cosine (Eq. 5, Sec. 5)
};

// "radiance" | "cosine" | "bsdf".
const char* guidingProductName(GuidingProduct product);
// Parses a name of guidingProductName; returns false for anything else.
bool parseGuidingProduct(const std::string& name, GuidingProduct* product);

// GuidingOptions::trainingSamplesPerPixel with no budget in samples per pixel: only a time
// budget (trainingTimeSeconds, or RenderOptions::totalTimeSeconds) ends training.
constexpr int kUnboundedTrainingPasses = INT_MAX;

struct GuidingOptions {
    bool enabled = false;
    // Training budget: passes (samples per pixel) spent on training before rendering. 0 with
    // guiding enabled renders with an untrained field (pure BSDF sampling): allowed, to measure.
    // kUnboundedTrainingPasses: none (a time budget must then be given).
    int trainingSamplesPerPixel = 32;
    // Training budget in seconds of training wall time (the training frames and the field
    // updates; render --guide-train-time), > 0: training stops after the iteration during which
    // this much time has elapsed, or after trainingSamplesPerPixel passes if that comes first.
    // Every iteration is a whole one (samplesPerIteration passes, the last one capped by the
    // spp budget), so the field is the one a run with an spp budget of the passes it ran
    // trains. 0: none. Not with RenderOptions::totalTimeSeconds (which gives training a share
    // of the total instead).
    double trainingTimeSeconds = 0.0;
    // With RenderOptions::totalTimeSeconds: the share of the time left when training begins
    // that training gets, in (0, 1) (render --guide-train-share); the rest renders.
    double trainingShareOfTotalTime = 0.3;
    // Passes per training iteration (Sec. 6: 4 spp per incremental iteration).
    int samplesPerIteration = 4;
    // alpha of Eq. 3, the probability of sampling the BSDF instead of the guiding distribution.
    // Negative: the paper's choice for the product (Sec. 5): 0.25 for Bsdf, 0.5 otherwise.
    float bsdfSelectionProbability = -1.0f;
    GuidingProduct product = GuidingProduct::Cosine;
    // NEE-aware training (Sec. 5): direct light that reached a vertex by a sampled direction is
    // recorded times its MIS weight w_path of Eq. 36, once the burn-in is over (the first
    // neeBurnInSamplesPerPixel training passes record it unweighted). Without NEE in the
    // integrator (LightingStrategy::BsdfSamplingOnly) w_path is 1 anyway.
    bool neeAwareTraining = true;
    int neeBurnInSamplesPerPixel = 12;
    // Overlapped training (backends with asynchronous frames, i.e. the Vulkan path): the device
    // renders the next training frame with the previous field while the CPU fits the samples
    // of the frame just finished, so each iteration renders with the field one update older.
    // Off: render -> update -> upload -> render, strictly in turn.
    bool overlapTraining = false;
    // The field: tree threshold (splitSampleThreshold), max lobes, split/merge thresholds,
    // parallax, splatting, training scheme. threads and seed are set by the renderer from
    // RenderOptions (threads, seed).
    guiding::FieldConfig field;

    // alpha actually used (resolves the negative default).
    float resolvedBsdfSelectionProbability() const {
        if (bsdfSelectionProbability >= 0.0f) return bsdfSelectionProbability;
        return product == GuidingProduct::Bsdf ? 0.25f : 0.5f;
    }
};

// Checks the options; returns an empty string when valid, otherwise what is wrong (naming the
// knob and its value). Includes validateFieldConfig of the field part.
std::string validateGuidingOptions(const GuidingOptions& options);

// What ended the training phase (GuidingStats::trainingEnd).
enum class TrainingEnd : uint32_t {
    NotRun = 0,      // guiding off, or a loaded field
    SppBudget = 1,   // trainingSamplesPerPixel passes are done
    TimeBudget = 2,  // the iteration during which the time budget ran out is done
    Cancelled = 3,   // RenderOptions::cancel (an unfinished iteration is not used)
};

// "none" | "spp" | "time" | "cancelled".
const char* trainingEndName(TrainingEnd end);

// What guided rendering did, for RenderStats.
struct GuidingStats {
    bool enabled = false;
    int trainingPasses = 0;          // training samples per pixel completed
    int trainingIterations = 0;      // field updates
    double trainingSeconds = 0.0;    // wall time of the training phase (rendering + updates;
                                     // from the first training frame's set-up, the backend's
                                     // construction not included: RenderStats::setupSeconds)
    int trainingPassesBudget = 0;    // the spp budget (kUnboundedTrainingPasses: none)
    // The time budget training had (0: none; with a total time budget, training's share of it).
    double trainingTimeBudgetSeconds = 0.0;
    TrainingEnd trainingEnd = TrainingEnd::NotRun;  // what ended training
    double updateSeconds = 0.0;      // of which spent in Field::update
    double uploadSeconds = 0.0;      // of which spent handing the field to the backend (the
                                     // Vulkan path: export + upload)
    uint64_t trainingSamples = 0;    // samples handed to the field
    uint64_t rejectedSamples = 0;    // of which the field refused (non-finite etc.)
    uint64_t droppedTrainingSamples = 0;  // samples a backend could not keep (full buffer)
    bool overlapped = false;         // the overlapped training schedule ran
    double trainingFrameSeconds = 0.0;  // training frames: from begin to the end of their wait
    double deviceIdleSeconds = 0.0;  // asynchronous backends: time between one training frame's
                                     // end and the next one's start (the fit or the upload kept
                                     // the device waiting)
    uint64_t guidedVertices = 0;     // render-phase vertices whose direction came from p_g
    uint64_t guidableVertices = 0;   // render-phase vertices that had a fitted distribution
    size_t regions = 0;              // field leaves after training
    size_t validRegions = 0;         // of which have a fitted mixture
    double averageLobeCount = 0.0;   // over the valid regions
    size_t fieldBytes = 0;           // Field::fieldMemoryBytes after training
    // Largest Field::sampleBufferBytes during training (the queued batch, and the exponential
    // scheme's kept samples): the sample memory of the paper's Table 1.
    size_t peakSampleBytes = 0;
    float bsdfSelectionProbability = 0.0f;  // alpha used
};

}  // namespace pg
