#include "host/render_session.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "host/parallel_for.h"
#include "host/scene_bounds.h"

namespace pg {
namespace {

guiding::PositionBounds fieldBounds(const SceneBounds& bounds) {
    guiding::PositionBounds result;
    if (bounds.empty) {
        // A scene lit only by lights at infinity with no geometry: no vertex is ever made.
        result.lower = glm::vec3(-1.0f);
        result.upper = glm::vec3(1.0f);
        return result;
    }
    result.lower = bounds.lower;
    result.upper = bounds.upper;
    return result;
}

bool timeOnly(const RenderOptions& options) {
    return (options.timeLimitSeconds > 0.0 || options.totalTimeSeconds > 0.0) &&
           options.samplesPerPixel < 0;
}

bool hasSampleRange(const RenderOptions& options) { return options.sampleRangeEnd >= 0; }

// Passes of the image this render adds to its film.
int targetSamplesPerPixel(const Scene& scene, const RenderOptions& options) {
    if (hasSampleRange(options)) return options.sampleRangeEnd - options.sampleRangeBegin;
    if (timeOnly(options)) return INT_MAX;
    return options.samplesPerPixel >= 0 ? options.samplesPerPixel
                                        : scene.settings.samplesPerPixel;
}

// One frame of training passes.
struct TrainingFrame {
    uint32_t firstSampleIndex;
    int passCount;
    int iterationEndPasses;  // > 0: last frame of an iteration ending after this many passes
};

// The training frames in order, one at a time (with a time budget the number of iterations is
// not known in advance): iteration i covers passes [i * samplesPerIteration, ...) up to the spp
// budget `trainingPasses`, split into frames of at most `maxPassesPerFrame`. Returns the frame
// after `previous` (the first one when there is none), or nothing once the budget is spent.
std::optional<TrainingFrame> nextTrainingFrame(const std::optional<TrainingFrame>& previous,
                                               int trainingPasses, int samplesPerIteration,
                                               int maxPassesPerFrame) {
    const int64_t start =
        previous ? int64_t(previous->firstSampleIndex) + previous->passCount : 0;
    if (start >= trainingPasses) return std::nullopt;
    const int64_t iterationStart = start - start % samplesPerIteration;
    const int64_t iterationEnd =
        std::min<int64_t>(iterationStart + samplesPerIteration, trainingPasses);
    const int count = int(std::min<int64_t>(iterationEnd - start, maxPassesPerFrame));
    return TrainingFrame{uint32_t(start), count,
                         start + count == iterationEnd ? int(iterationEnd) : 0};
}

// The field's summary after training (GuidingStats).
void summarizeField(const guiding::Field& field, GuidingStats* stats) {
    stats->regions = field.regions().size();
    size_t valid = 0;
    double lobes = 0.0;
    for (const guiding::FieldRegion& region : field.regions()) {
        if (region.fit.valid) {
            ++valid;
            lobes += region.fit.mixture.lobeCount;
        }
    }
    stats->validRegions = valid;
    stats->averageLobeCount = valid > 0 ? lobes / double(valid) : 0.0;
    stats->fieldBytes = field.fieldMemoryBytes();
}

}  // namespace

IntegratorSettings resolveIntegratorSettings(const Scene& scene, const RenderOptions& options) {
    IntegratorSettings settings;
    settings.width = scene.film.width;
    settings.height = scene.film.height;
    if (settings.width <= 0 || settings.height <= 0) {
        throw std::runtime_error("renderScene: film size " + std::to_string(settings.width) +
                                 " x " + std::to_string(settings.height) + " is not positive");
    }
    settings.seed = options.seed >= 0 ? uint64_t(options.seed) : scene.settings.seed;
    settings.maxDepth = options.maxDepth >= -1 ? options.maxDepth : scene.settings.maxDepth;
    settings.russianRoulette =
        options.russianRoulette < 0 ? scene.settings.russianRoulette : options.russianRoulette != 0;
    settings.russianRouletteDepth = scene.settings.russianRouletteDepth;
    settings.nullInterfacesCountDepth = scene.settings.nullInterfacesCountDepth;
    settings.hideEmitters = scene.settings.hideEmitters;
    settings.directEmitterSamples = scene.settings.directEmitterSamples;
    settings.directBsdfSamples = scene.settings.directBsdfSamples;
    settings.strategy = options.lightingStrategy;
    // The second moment comes from the same sums of squares as the variance.
    settings.computeVariance = options.computeVariance || options.computeSecondMoment;
    settings.computeAlbedo = options.computeAlbedo;
    settings.computeNormal = options.computeNormal;
    return settings;
}

void checkRenderOptions(const Scene& scene, const RenderOptions& options) {
    if (hasSampleRange(options)) {
        if (options.sampleRangeBegin < 0 || options.sampleRangeEnd <= options.sampleRangeBegin) {
            throw std::runtime_error("renderScene: sample range " +
                                     std::to_string(options.sampleRangeBegin) + ":" +
                                     std::to_string(options.sampleRangeEnd) +
                                     " is empty or negative (want 0 <= A < B)");
        }
        if (options.timeLimitSeconds > 0.0 || options.totalTimeSeconds > 0.0 ||
            (options.guiding.enabled && options.guiding.trainingTimeSeconds > 0.0))
            throw std::runtime_error("renderScene: a sample range and a time limit exclude each "
                                     "other (a shard renders exactly its range)");
    }
    if (!std::isfinite(options.timeLimitSeconds) || options.timeLimitSeconds < 0.0 ||
        !std::isfinite(options.totalTimeSeconds) || options.totalTimeSeconds < 0.0)
        throw std::runtime_error("renderScene: time limits must be finite and >= 0 (0: none)");
    if (options.totalTimeSeconds > 0.0 && options.timeLimitSeconds > 0.0)
        throw std::runtime_error("renderScene: a total time budget and a render time limit "
                                 "exclude each other");
    if (options.loadedField && !options.guiding.enabled)
        throw std::runtime_error("renderScene: a loaded guiding field needs guiding enabled");
    if (options.loadedField && options.loadedFieldTrainingPasses < 0)
        throw std::runtime_error("renderScene: the loaded field's training passes are negative");
    const int samplesPerPixel = targetSamplesPerPixel(scene, options);
    const bool trainOnly = samplesPerPixel == 0 && options.guiding.enabled &&
                           (options.onFieldTrained || options.onTrainingBatch) &&
                           !options.loadedField &&
                           !hasSampleRange(options);
    if (samplesPerPixel < 1 && !trainOnly) {
        throw std::runtime_error("renderScene: samples per pixel must be >= 1 (got " +
                                 std::to_string(samplesPerPixel) + ")");
    }
    const IntegratorSettings integrator = resolveIntegratorSettings(scene, options);
    if (usesDirectEstimator(integrator.maxDepth, integrator.directEmitterSamples,
                            integrator.directBsdfSamples)) {
        const std::string counts = "a 'direct' integrator with emitter_samples " +
                                   std::to_string(integrator.directEmitterSamples) +
                                   " and bsdf_samples " +
                                   std::to_string(integrator.directBsdfSamples);
        if (options.guiding.enabled)
            throw std::runtime_error("renderScene: guiding trains on paths, and " + counts +
                                     " renders none past the first hit: render it unguided, or "
                                     "with one emitter and one BSDF sample");
        if (options.lightingStrategy != LightingStrategy::NeeMis)
            throw std::runtime_error("renderScene: " + counts + " picks its own lighting "
                                     "strategies; it takes no other");
    }
    if (options.guiding.enabled) {
        const GuidingOptions& guiding = options.guiding;
        const std::string problem = validateGuidingOptions(guiding);
        if (!problem.empty()) throw std::runtime_error("renderScene: guiding: " + problem);
        if (options.totalTimeSeconds > 0.0 && guiding.trainingTimeSeconds > 0.0)
            throw std::runtime_error("renderScene: guiding: a total time budget and a training "
                                     "time budget exclude each other (training gets its share "
                                     "of the total)");
        if (options.loadedField && guiding.trainingTimeSeconds > 0.0)
            throw std::runtime_error("renderScene: guiding: a loaded field is not trained: no "
                                     "training time budget");
        if (!options.loadedField && guiding.trainingSamplesPerPixel == kUnboundedTrainingPasses &&
            guiding.trainingTimeSeconds <= 0.0 && options.totalTimeSeconds <= 0.0)
            throw std::runtime_error("renderScene: guiding: unbounded training samples per pixel "
                                     "need a training time budget");
    }
}

RenderResult runRenderSession(const Scene& scene, const RenderOptions& options,
                              RenderBackend& backend,
                              std::chrono::steady_clock::time_point wallStart) {
    const IntegratorSettings settings = resolveIntegratorSettings(scene, options);
    checkRenderOptions(scene, options);
    const int samplesPerPixel = targetSamplesPerPixel(scene, options);
    const GuidingOptions& guidingOptions = options.guiding;
    const int threadCount = resolveThreadCount(options.threads);

    auto elapsedSeconds = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart)
            .count();
    };
    auto cancelled = [&] { return options.cancel != nullptr && options.cancel->load(); };

    RenderResult result;
    RenderStats& stats = result.stats;
    GuidingStats& guidingStats = stats.guiding;
    FrameCounters total;
    uint32_t nextSampleIndex = 0;
    stats.setupSeconds = elapsedSeconds();
    stats.totalTimeBudgetSeconds = options.totalTimeSeconds;

    // --- Training (guiding on): iterations of samplesPerIteration passes, one update each. ---
    std::unique_ptr<guiding::Field> field;
    if (guidingOptions.enabled && options.loadedField) {
        // Rendering with a field trained before: no training; the image's passes start where
        // they started in the run that trained it.
        guidingStats.enabled = true;
        guidingStats.bsdfSelectionProbability = guidingOptions.resolvedBsdfSelectionProbability();
        GuidingSetup setup;
        setup.field = options.loadedField.get();
        setup.product = guidingOptions.product;
        setup.bsdfSelectionProbability = guidingStats.bsdfSelectionProbability;
        const auto uploadStart = std::chrono::steady_clock::now();
        backend.setGuiding(setup);
        guidingStats.uploadSeconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - uploadStart).count();
        summarizeField(*options.loadedField, &guidingStats);
        nextSampleIndex = uint32_t(options.loadedFieldTrainingPasses);
    } else if (guidingOptions.enabled) {
        // Training time counts from here (the field's construction and first hand-over
        // included). A total time budget gives training its share of what is left of it.
        const double trainingStart = elapsedSeconds();
        auto trainingElapsed = [&] { return elapsedSeconds() - trainingStart; };
        const bool timeBudgeted =
            guidingOptions.trainingTimeSeconds > 0.0 || options.totalTimeSeconds > 0.0;
        const double timeBudget =
            options.totalTimeSeconds > 0.0
                ? guidingOptions.trainingShareOfTotalTime *
                      std::max(0.0, options.totalTimeSeconds - trainingStart)
                : guidingOptions.trainingTimeSeconds;
        guidingStats.trainingTimeBudgetSeconds = timeBudgeted ? timeBudget : 0.0;
        guidingStats.trainingPassesBudget = guidingOptions.trainingSamplesPerPixel;

        guiding::FieldConfig fieldConfig = guidingOptions.field;
        fieldConfig.threads = threadCount;
        fieldConfig.seed = settings.seed ^ fieldConfig.seed;
        field = std::make_unique<guiding::Field>(fieldBounds(computeSceneBounds(scene)),
                                                 fieldConfig);
        guidingStats.enabled = true;
        guidingStats.bsdfSelectionProbability = guidingOptions.resolvedBsdfSelectionProbability();
        GuidingSetup setup;
        setup.field = field.get();
        setup.product = guidingOptions.product;
        setup.bsdfSelectionProbability = guidingStats.bsdfSelectionProbability;
        backend.setGuiding(setup);

        const int trainingPasses = guidingOptions.trainingSamplesPerPixel;
        auto frameAfter = [&](const std::optional<TrainingFrame>& previous) {
            return nextTrainingFrame(previous, trainingPasses, guidingOptions.samplesPerIteration,
                                     backend.maxPassesPerFrame(true));
        };
        const uint32_t misWeightedFrom =
            guidingOptions.neeAwareTraining
                ? uint32_t(std::max(guidingOptions.neeBurnInSamplesPerPixel, 0))
                : std::numeric_limits<uint32_t>::max();
        const bool overlap = guidingOptions.overlapTraining && backend.supportsAsyncFrames();
        guidingStats.overlapped = overlap;
        auto beginTrainingFrame = [&](const TrainingFrame& frame) {
            FrameRequest request;
            request.firstSampleIndex = frame.firstSampleIndex;
            request.passCount = frame.passCount;
            request.training = true;
            request.guided = true;
            request.misWeightedDirectLightFromSampleIndex = misWeightedFrom;
            backend.beginFrame(request, options.cancel);
        };
        // One training iteration's update: Eq. 28-29 (or the exponential refit) on its samples,
        // then the field goes to the backend (export + upload on the Vulkan path).
        auto updateField = [&](std::vector<guiding::TrainingSample>& samples, int passesDone) {
            if (options.onTrainingBatch) options.onTrainingBatch(samples);
            const auto updateStart = std::chrono::steady_clock::now();
            field->addSamples(samples);
            guidingStats.peakSampleBytes =
                std::max(guidingStats.peakSampleBytes, field->sampleBufferBytes());
            const guiding::FieldUpdateReport report = field->update();
            guidingStats.updateSeconds +=
                std::chrono::duration<double>(std::chrono::steady_clock::now() - updateStart)
                    .count();
            guidingStats.trainingSamples += samples.size();
            guidingStats.rejectedSamples += report.rejected.total();
            guidingStats.trainingPasses = passesDone;
            ++guidingStats.trainingIterations;
            const auto uploadStart = std::chrono::steady_clock::now();
            backend.setGuiding(setup);
            guidingStats.uploadSeconds +=
                std::chrono::duration<double>(std::chrono::steady_clock::now() - uploadStart)
                    .count();
            samples.clear();
        };
        // The time budget ends training with the iteration during which it ran out: no frame
        // of another iteration is begun (so every iteration is whole and none is thrown away).
        auto stopAtTimeBudget = [&](std::optional<TrainingFrame>& next) {
            if (next && timeBudgeted && trainingElapsed() >= timeBudget) {
                next.reset();
                guidingStats.trainingEnd = TrainingEnd::TimeBudget;
            }
        };

        std::vector<guiding::TrainingSample> iterationSamples, completedIteration;
        const auto framesStart = std::chrono::steady_clock::now();
        double deviceSeconds = 0.0;
        std::optional<TrainingFrame> current = frameAfter(std::nullopt);
        if (current) {
            if (cancelled()) {
                stats.cancelled = true;
            } else {
                beginTrainingFrame(*current);
            }
        }
        while (current && !stats.cancelled) {
            FrameResult frame = backend.finishFrame();
            total += frame.counters;
            deviceSeconds += frame.deviceSeconds;
            guidingStats.droppedTrainingSamples += frame.droppedTrainingSamples;
            nextSampleIndex += uint32_t(frame.passesCompleted);
            // The frame's buffer becomes the iteration's when that is empty (no copy); the one
            // left over goes back to the backend for its next frame.
            if (iterationSamples.empty()) {
                iterationSamples.swap(frame.trainingSamples);
            } else {
                iterationSamples.insert(iterationSamples.end(), frame.trainingSamples.begin(),
                                        frame.trainingSamples.end());
            }
            backend.recycleTrainingSamples(std::move(frame.trainingSamples));
            if (frame.passesCompleted > 0 && options.onProgress) {
                RenderProgress progress;
                progress.training = true;
                progress.passesDone = int(current->firstSampleIndex) + frame.passesCompleted;
                progress.passesTotal =
                    trainingPasses == kUnboundedTrainingPasses ? 0 : trainingPasses;
                progress.elapsedSeconds = trainingElapsed();
                progress.timeLimitSeconds = timeBudgeted ? std::max(timeBudget, 1e-9) : 0.0;
                options.onProgress(progress);
            }
            if (frame.passesCompleted < current->passCount) {
                stats.cancelled = true;  // the unfinished iteration is not used
                break;
            }
            const int iterationEnd = current->iterationEndPasses;
            if (iterationEnd > 0) completedIteration.swap(iterationSamples);
            std::optional<TrainingFrame> next = frameAfter(current);
            if (next && cancelled()) stats.cancelled = true;
            if (overlap) {
                // The device renders the next frame (with the field it has) while the CPU
                // fits the iteration that just finished; the budget is looked at before.
                if (iterationEnd > 0) stopAtTimeBudget(next);
                if (next && !stats.cancelled) beginTrainingFrame(*next);
                if (iterationEnd > 0) updateField(completedIteration, iterationEnd);
            } else {
                if (iterationEnd > 0) updateField(completedIteration, iterationEnd);
                if (iterationEnd > 0) stopAtTimeBudget(next);
                if (next && !stats.cancelled) beginTrainingFrame(*next);
            }
            current = next;
        }
        if (backend.supportsAsyncFrames() && deviceSeconds > 0.0) {
            guidingStats.trainingFrameSeconds = deviceSeconds;
            guidingStats.deviceIdleSeconds = std::max(
                0.0, std::chrono::duration<double>(std::chrono::steady_clock::now() - framesStart)
                             .count() -
                         deviceSeconds);
        }
        if (stats.cancelled) {
            guidingStats.trainingEnd = TrainingEnd::Cancelled;
        } else if (guidingStats.trainingEnd != TrainingEnd::TimeBudget) {
            guidingStats.trainingEnd = TrainingEnd::SppBudget;
        }
        guidingStats.trainingSeconds = trainingElapsed();
        field->releaseWorkBuffers();  // the render passes do not update the field
        summarizeField(*field, &guidingStats);
        if (options.onFieldTrained && !stats.cancelled)
            options.onFieldTrained(*field, guidingStats);
        // The render phase counts its own guided vertices.
        total.guidableVertices = 0;
        total.guidedVertices = 0;
    }

    // --- Rendering: the image's passes (after training, with the field fixed). The time limit
    // and progress count from here (a total time budget leaves the rendering what training did
    // not use of it); rays and vertices above stay in the totals.
    const double renderStart = elapsedSeconds();
    const bool renderTimed = options.timeLimitSeconds > 0.0 || options.totalTimeSeconds > 0.0;
    const double renderTimeLimit = options.timeLimitSeconds > 0.0
                                       ? options.timeLimitSeconds
                                       : options.totalTimeSeconds - renderStart;
    if (renderTimed) stats.renderTimeBudgetSeconds = std::max(renderTimeLimit, 0.0);
    int rendered = 0;
    bool recordRays = options.recordedRays != nullptr;
    while (rendered < samplesPerPixel && !stats.cancelled) {
        if (cancelled()) {
            stats.cancelled = true;
            break;
        }
        FrameRequest request;
        request.firstSampleIndex =
            nextSampleIndex + uint32_t(options.sampleRangeBegin) + uint32_t(rendered);
        request.passCount = std::min(samplesPerPixel - rendered, backend.maxPassesPerFrame(false));
        request.guided = guidingOptions.enabled;
        if (recordRays) {
            request.recordedRays = options.recordedRays;
            request.maxRecordedRays = options.maxRecordedRays;
            recordRays = false;
        }
        const FrameResult frame = backend.renderFrame(request, options.cancel);
        total += frame.counters;
        rendered += frame.passesCompleted;
        if (frame.passesCompleted < request.passCount) {
            stats.cancelled = true;
            break;
        }
        if (options.onProgress) {
            RenderProgress progress;
            progress.passesDone = rendered;
            progress.passesTotal = timeOnly(options) ? 0 : samplesPerPixel;
            progress.elapsedSeconds = elapsedSeconds() - renderStart;
            progress.timeLimitSeconds = renderTimed ? std::max(renderTimeLimit, 1e-9) : 0.0;
            options.onProgress(progress);
        }
        if (renderTimed && elapsedSeconds() - renderStart >= renderTimeLimit) break;
    }
    guidingStats.guidableVertices = total.guidableVertices;
    guidingStats.guidedVertices = total.guidedVertices;

    result.filmSums = backend.readFilm();
    FilmImage film = filmImageFromSums(result.filmSums);
    result.color.width = settings.width;
    result.color.height = settings.height;
    result.color.rgb = std::move(film.color);
    result.color.path = scene.sourcePath;
    if (options.computeVariance) result.variance = std::move(film.variance);
    if (options.computeAlbedo) result.albedo = std::move(film.albedo);
    if (options.computeNormal) result.normal = std::move(film.normal);
    if (options.computeSecondMoment) result.secondMoment = std::move(film.secondMoment);

    stats.wallSeconds = elapsedSeconds();
    stats.renderSeconds = stats.wallSeconds - renderStart;
    stats.samplesPerPixel = film.passes;
    stats.paths = uint64_t(film.passes) * uint64_t(settings.width) * uint64_t(settings.height);
    // Training paths are traced too (rays and vertices below include them).
    const uint64_t trainingPaths = uint64_t(guidingStats.trainingPasses) *
                                   uint64_t(settings.width) * uint64_t(settings.height);
    stats.rays = total.rays;
    stats.averagePathLength = stats.paths + trainingPaths > 0
                                  ? double(total.vertices) / double(stats.paths + trainingPaths)
                                  : 0.0;
    stats.threads = backend.cpuThreads() > 0 ? backend.cpuThreads() : threadCount;
    stats.nonFiniteSamples = total.nonFiniteSamples;
    stats.backend = backend.kind();
    stats.device = backend.deviceDescription();
    stats.backendNotice = backend.sceneNotice();
    return result;
}

}  // namespace pg
