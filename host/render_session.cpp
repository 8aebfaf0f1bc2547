#include "host/render_session.h"

#include <algorithm>
#include <climits>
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

int targetSamplesPerPixel(const Scene& scene, const RenderOptions& options) {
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
    const int samplesPerPixel = targetSamplesPerPixel(scene, options);
    if (samplesPerPixel < 1) {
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
    if (guidingOptions.enabled) {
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
        const uint32_t misWeightedFrom =
            guidingOptions.neeAwareTraining
                ? uint32_t(std::max(guidingOptions.neeBurnInSamplesPerPixel, 0))
                : std::numeric_limits<uint32_t>::max();
        std::vector<guiding::TrainingSample> iterationSamples;
        for (int done = 0; done < trainingPasses && !stats.cancelled;) {
            const int passes =
                std::min(guidingOptions.samplesPerIteration, trainingPasses - done);
            iterationSamples.clear();
            for (int p = 0; p < passes;) {
                if (cancelled()) {
                    stats.cancelled = true;
                    break;
                }
                FrameRequest request;
                request.firstSampleIndex = nextSampleIndex;
                request.passCount = std::min(passes - p, backend.maxPassesPerFrame(true));
                request.training = true;
                request.guided = true;
                request.misWeightedDirectLightFromSampleIndex = misWeightedFrom;
                FrameResult frame = backend.renderFrame(request, options.cancel);
                total += frame.counters;
                guidingStats.droppedTrainingSamples += frame.droppedTrainingSamples;
                nextSampleIndex += uint32_t(frame.passesCompleted);
                p += frame.passesCompleted;
                iterationSamples.insert(iterationSamples.end(), frame.trainingSamples.begin(),
                                        frame.trainingSamples.end());
                if (frame.passesCompleted > 0 && options.onProgress) {
                    RenderProgress progress;
                    progress.training = true;
                    progress.passesDone = done + p;
                    progress.passesTotal = trainingPasses;
                    progress.elapsedSeconds = elapsedSeconds();
                    options.onProgress(progress);
                }
                if (frame.passesCompleted < request.passCount) {
                    stats.cancelled = true;
                    break;
                }
            }
            if (stats.cancelled) break;
            done += passes;
            const auto updateStart = std::chrono::steady_clock::now();
            field->addSamples(iterationSamples);
            const guiding::FieldUpdateReport report = field->update();
            guidingStats.updateSeconds +=
                std::chrono::duration<double>(std::chrono::steady_clock::now() - updateStart)
                    .count();
            guidingStats.trainingSamples += iterationSamples.size();
            guidingStats.rejectedSamples += report.rejected.total();
            guidingStats.trainingPasses = done;
            ++guidingStats.trainingIterations;
            const auto uploadStart = std::chrono::steady_clock::now();
            backend.setGuiding(setup);
            guidingStats.uploadSeconds +=
                std::chrono::duration<double>(std::chrono::steady_clock::now() - uploadStart)
                    .count();
        }
        guidingStats.trainingSeconds = elapsedSeconds();
        summarizeField(*field, &guidingStats);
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
        request.firstSampleIndex = nextSampleIndex + uint32_t(rendered);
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

    FilmImage film = backend.readFilm();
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
