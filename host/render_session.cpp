#include "host/render_session.h"

#include <algorithm>
#include <climits>
#include <limits>
#include <memory>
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
    return options.timeLimitSeconds > 0.0 && options.samplesPerPixel < 0;
}

bool hasSampleRange(const RenderOptions& options) { return options.sampleRangeEnd >= 0; }

// Passes of the image this render adds to its film.
int targetSamplesPerPixel(const Scene& scene, const RenderOptions& options) {
    if (hasSampleRange(options)) return options.sampleRangeEnd - options.sampleRangeBegin;
    if (timeOnly(options)) return INT_MAX;
    return options.samplesPerPixel >= 0 ? options.samplesPerPixel
                                        : scene.settings.samplesPerPixel;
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
    settings.strategy = options.lightingStrategy;
    settings.computeVariance = options.computeVariance;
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
        if (options.timeLimitSeconds > 0.0)
            throw std::runtime_error("renderScene: a sample range and a time limit exclude each "
                                     "other (a shard renders exactly its range)");
    }
    if (options.loadedField && !options.guiding.enabled)
        throw std::runtime_error("renderScene: a loaded guiding field needs guiding enabled");
    if (options.loadedField && options.loadedFieldTrainingPasses < 0)
        throw std::runtime_error("renderScene: the loaded field's training passes are negative");
    const int samplesPerPixel = targetSamplesPerPixel(scene, options);
    const bool trainOnly = samplesPerPixel == 0 && options.guiding.enabled &&
                           options.onFieldTrained && !options.loadedField &&
                           !hasSampleRange(options);
    if (samplesPerPixel < 1 && !trainOnly) {
        throw std::runtime_error("renderScene: samples per pixel must be >= 1 (got " +
                                 std::to_string(samplesPerPixel) + ")");
    }
    if (options.guiding.enabled) {
        const std::string problem = validateGuidingOptions(options.guiding);
        if (!problem.empty()) throw std::runtime_error("renderScene: guiding: " + problem);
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

        // The frames of all training iterations, in order: iteration i covers passes
        // [i * samplesPerIteration, ...), split into frames the backend can take.
        struct TrainingFrame {
            uint32_t firstSampleIndex;
            int passCount;
            int iterationEndPasses;  // > 0: last frame of an iteration ending after this many
        };
        const int trainingPasses = guidingOptions.trainingSamplesPerPixel;
        std::vector<TrainingFrame> frames;
        for (int done = 0; done < trainingPasses;) {
            const int passes = std::min(guidingOptions.samplesPerIteration, trainingPasses - done);
            for (int p = 0; p < passes;) {
                const int count = std::min(passes - p, backend.maxPassesPerFrame(true));
                frames.push_back({uint32_t(done + p), count, p + count == passes ? done + passes : 0});
                p += count;
            }
            done += passes;
        }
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
            const auto updateStart = std::chrono::steady_clock::now();
            field->addSamples(samples);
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

        std::vector<guiding::TrainingSample> iterationSamples, completedIteration;
        const auto framesStart = std::chrono::steady_clock::now();
        double deviceSeconds = 0.0;
        if (!frames.empty()) {
            if (cancelled()) {
                stats.cancelled = true;
            } else {
                beginTrainingFrame(frames[0]);
            }
        }
        for (size_t f = 0; f < frames.size() && !stats.cancelled; ++f) {
            FrameResult frame = backend.finishFrame();
            total += frame.counters;
            deviceSeconds += frame.deviceSeconds;
            guidingStats.droppedTrainingSamples += frame.droppedTrainingSamples;
            nextSampleIndex += uint32_t(frame.passesCompleted);
            iterationSamples.insert(iterationSamples.end(), frame.trainingSamples.begin(),
                                    frame.trainingSamples.end());
            if (frame.passesCompleted > 0 && options.onProgress) {
                RenderProgress progress;
                progress.training = true;
                progress.passesDone = int(frames[f].firstSampleIndex) + frame.passesCompleted;
                progress.passesTotal = trainingPasses;
                progress.elapsedSeconds = elapsedSeconds();
                options.onProgress(progress);
            }
            if (frame.passesCompleted < frames[f].passCount) {
                stats.cancelled = true;  // the unfinished iteration is not used
                break;
            }
            const int iterationEnd = frames[f].iterationEndPasses;
            if (iterationEnd > 0) completedIteration.swap(iterationSamples);
            const bool more = f + 1 < frames.size();
            if (more && cancelled()) stats.cancelled = true;
            if (overlap) {
                // The device renders the next frame (with the field it has) while the CPU
                // fits the iteration that just finished.
                if (more && !stats.cancelled) beginTrainingFrame(frames[f + 1]);
                if (iterationEnd > 0) updateField(completedIteration, iterationEnd);
            } else {
                if (iterationEnd > 0) updateField(completedIteration, iterationEnd);
                if (more && !stats.cancelled) beginTrainingFrame(frames[f + 1]);
            }
        }
        if (backend.supportsAsyncFrames() && deviceSeconds > 0.0) {
            guidingStats.trainingFrameSeconds = deviceSeconds;
            guidingStats.deviceIdleSeconds = std::max(
                0.0, std::chrono::duration<double>(std::chrono::steady_clock::now() - framesStart)
                             .count() -
                         deviceSeconds);
        }
        guidingStats.trainingSeconds = elapsedSeconds();
        summarizeField(*field, &guidingStats);
        if (options.onFieldTrained && !stats.cancelled) options.onFieldTrained(*field);
        // The render phase counts its own guided vertices.
        total.guidableVertices = 0;
        total.guidedVertices = 0;
    }

    // --- Rendering: the image's passes (after training, with the field fixed). The time limit
    // and progress count from here; rays and vertices above stay in the totals.
    const double renderStart = elapsedSeconds();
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
            progress.timeLimitSeconds = options.timeLimitSeconds;
            options.onProgress(progress);
        }
        if (options.timeLimitSeconds > 0.0 &&
            elapsedSeconds() - renderStart >= options.timeLimitSeconds)
            break;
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

    stats.wallSeconds = elapsedSeconds();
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
    return result;
}

}  // namespace pg
