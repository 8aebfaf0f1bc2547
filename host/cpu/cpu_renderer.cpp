// renderScene (cpu_renderer.h): pass loop over the film. One pass = one sample in every pixel,
// rows handed out to the threads; a pass is merged into the film only when complete, so a
// cancelled render returns whole passes only. With guiding on, training passes come first
// (guiding_options.h): they gather training samples per row (row order, so the field sees the
// same sample sequence whatever the thread count) and update the field after every iteration.
#include "host/cpu/cpu_renderer.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <climits>
#include <stdexcept>
#include <string>

#include "host/cpu/camera_ray.h"
#include "host/cpu/embree_scene.h"
#include "host/cpu/film.h"
#include "host/cpu/guiding_options.h"
#include "host/cpu/parallel_for.h"
#include "host/cpu/path_tracer.h"
#include "host/cpu/rng.h"
#include "host/lights/light_set.h"

namespace pg {
namespace {

struct alignas(64) ThreadCounters {
    PathCounters counters;
    TrainingPathRecorder recorder;
};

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

}  // namespace

RenderResult renderScene(const Scene& scene, const RenderOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    const int width = scene.film.width, height = scene.film.height;
    if (width <= 0 || height <= 0) {
        throw std::runtime_error("renderScene: film size " + std::to_string(width) + " x " +
                                 std::to_string(height) + " is not positive");
    }
    const bool timeOnly = options.timeLimitSeconds > 0.0 && options.samplesPerPixel < 0;
    const int samplesPerPixel = timeOnly ? INT_MAX
                                : options.samplesPerPixel >= 0 ? options.samplesPerPixel
                                                               : scene.settings.samplesPerPixel;
    if (samplesPerPixel < 1) {
        throw std::runtime_error("renderScene: samples per pixel must be >= 1 (got " +
                                 std::to_string(samplesPerPixel) + ")");
    }
    const uint64_t seed = options.seed >= 0 ? uint64_t(options.seed) : scene.settings.seed;

    PathTracerSettings settings;
    settings.maxDepth = options.maxDepth >= -1 ? options.maxDepth : scene.settings.maxDepth;
    settings.russianRoulette =
        options.russianRoulette < 0 ? scene.settings.russianRoulette : options.russianRoulette != 0;
    settings.russianRouletteDepth = scene.settings.russianRouletteDepth;
    settings.strategy = options.lightingStrategy;

    const GuidingOptions& guidingOptions = options.guiding;
    if (guidingOptions.enabled) {
        const std::string problem = validateGuidingOptions(guidingOptions);
        if (!problem.empty()) throw std::runtime_error("renderScene: guiding: " + problem);
    }

    const EmbreeScene embree(scene);
    const LightSet lights(scene, embree.bounds().center(), embree.bounds().radius());
    const PathTracer tracer(scene, embree, lights, settings);
    const CameraRayGenerator camera(scene.camera, width, height);
    const FilterSampler filter(scene.film);
    const int threadCount = resolveThreadCount(options.threads);

    RenderResult result;
    FilmAccumulator film(width, height, options.computeVariance, options.computeAlbedo,
                         options.computeNormal);
    FilmPass pass = film.makePass();
    std::vector<ThreadCounters> threadCounters(static_cast<size_t>(threadCount));
    PathCounters total;
    std::vector<RayRecorder> rowRays;  // pass 0, one per row (row order = deterministic)

    auto elapsedSeconds = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    auto cancelled = [&] { return options.cancel != nullptr && options.cancel->load(); };

    // One pass over the film (sample index `sampleIndex` of every pixel) into `pass`, with the
    // given guiding (null: none). Returns false when cancelled. Counters are summed into
    // `total`; with `training`, each row's training samples land in rowSamples[row].
    std::vector<std::vector<guiding::TrainingSample>> rowSamples;
    auto renderPass = [&](uint32_t sampleIndex, const PathGuiding* guiding, bool training,
                          bool recordRays) {
        if (recordRays) {
            rowRays.assign(size_t(height), RayRecorder{});
            for (RayRecorder& row : rowRays) row.limit = options.maxRecordedRays / size_t(height);
        }
        for (ThreadCounters& counters : threadCounters) counters.counters = PathCounters{};
        if (training) {
            rowSamples.resize(size_t(height));
            for (auto& row : rowSamples) row.clear();
        }
        const bool complete = parallelFor(
            height, threadCount,
            [&](int64_t row, int threadIndex) {
                ThreadCounters& thread = threadCounters[size_t(threadIndex)];
                PathCounters& counters = thread.counters;
                RayRecorder* recorder = recordRays ? &rowRays[size_t(row)] : nullptr;
                PathGuiding rowGuiding;
                if (guiding != nullptr) {
                    rowGuiding = *guiding;
                    if (training) {
                        rowGuiding.recorder = &thread.recorder;
                        rowGuiding.trainingSamples = &rowSamples[size_t(row)];
                    }
                }
                for (int x = 0; x < width; ++x) {
                    const uint32_t pixelIndex = uint32_t(row) * uint32_t(width) + uint32_t(x);
                    const SampleRng rng(seed, pixelIndex, sampleIndex);
                    const glm::vec2 offset =
                        filter.sampleOffset(rng.get2D(PathDimensions::kCameraFilter));
                    const glm::vec2 filmPosition(float(x) + 0.5f + offset.x,
                                                 float(row) + 0.5f + offset.y);
                    const PathResult path =
                        tracer.trace(camera.generate(filmPosition), rng, &counters, recorder,
                                     guiding != nullptr ? &rowGuiding : nullptr);
                    pass.color[pixelIndex] = path.radiance;
                    if (!pass.albedo.empty()) pass.albedo[pixelIndex] = path.albedo;
                    if (!pass.normal.empty()) pass.normal[pixelIndex] = path.normal;
                }
            },
            cancelled);
        if (!complete) return false;
        for (const ThreadCounters& counters : threadCounters) {
            total.rays += counters.counters.rays;
            total.vertices += counters.counters.vertices;
            total.nonFiniteSamples += counters.counters.nonFiniteSamples;
            total.guidableVertices += counters.counters.guidableVertices;
            total.guidedVertices += counters.counters.guidedVertices;
        }
        return true;
    };

    // --- Training (guiding on): iterations of samplesPerIteration passes, one update each. ---
    std::unique_ptr<guiding::Field> field;
    PathGuiding renderGuiding;
    GuidingStats& guidingStats = result.stats.guiding;
    uint32_t nextSampleIndex = 0;
    if (guidingOptions.enabled) {
        guiding::FieldConfig fieldConfig = guidingOptions.field;
        fieldConfig.threads = threadCount;
        fieldConfig.seed = seed ^ fieldConfig.seed;
        field = std::make_unique<guiding::Field>(fieldBounds(embree.bounds()), fieldConfig);
        guidingStats.enabled = true;
        guidingStats.bsdfSelectionProbability = guidingOptions.resolvedBsdfSelectionProbability();
        renderGuiding.field = field.get();
        renderGuiding.product = guidingOptions.product;
        renderGuiding.bsdfSelectionProbability = guidingStats.bsdfSelectionProbability;

        const int trainingPasses = guidingOptions.trainingSamplesPerPixel;
        std::vector<guiding::TrainingSample> iterationSamples;
        for (int done = 0; done < trainingPasses && !result.stats.cancelled;) {
            const int passes =
                std::min(guidingOptions.samplesPerIteration, trainingPasses - done);
            iterationSamples.clear();
            for (int p = 0; p < passes; ++p) {
                PathGuiding trainingGuiding = renderGuiding;
                trainingGuiding.misWeightedDirectLight =
                    guidingOptions.neeAwareTraining &&
                    done + p >= guidingOptions.neeBurnInSamplesPerPixel;
                if (cancelled() || !renderPass(nextSampleIndex, &trainingGuiding, true, false)) {
                    result.stats.cancelled = true;
                    break;
                }
                ++nextSampleIndex;
                for (const auto& row : rowSamples)
                    iterationSamples.insert(iterationSamples.end(), row.begin(), row.end());
                if (options.onProgress) {
                    RenderProgress progress;
                    progress.training = true;
                    progress.passesDone = done + p + 1;
                    progress.passesTotal = trainingPasses;
                    progress.elapsedSeconds = elapsedSeconds();
                    options.onProgress(progress);
                }
            }
            if (result.stats.cancelled) break;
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
        }
        guidingStats.trainingSeconds = elapsedSeconds();
        guidingStats.regions = field->regions().size();
        size_t valid = 0;
        double lobes = 0.0;
        for (const guiding::FieldRegion& region : field->regions()) {
            if (region.fit.valid) {
                ++valid;
                lobes += region.fit.mixture.lobeCount;
            }
        }
        guidingStats.validRegions = valid;
        guidingStats.averageLobeCount = valid > 0 ? lobes / double(valid) : 0.0;
        guidingStats.fieldBytes = field->fieldMemoryBytes();
        // The render phase counts its own guided vertices.
        total.guidableVertices = 0;
        total.guidedVertices = 0;
    }
    // --- Rendering: the image's passes (after training, with the field fixed). The time limit
    // and progress count from here; rays and vertices above stay in the totals.
    const double renderStart = elapsedSeconds();

    for (int passIndex = 0; passIndex < samplesPerPixel && !result.stats.cancelled; ++passIndex) {
        if (cancelled()) {
            result.stats.cancelled = true;
            break;
        }
        const bool recordThisPass = passIndex == 0 && options.recordedRays != nullptr;
        if (!renderPass(nextSampleIndex + uint32_t(passIndex),
                        guidingOptions.enabled ? &renderGuiding : nullptr, false,
                        recordThisPass)) {
            result.stats.cancelled = true;
            break;
        }
        film.addPass(pass);
        if (recordThisPass) {
            options.recordedRays->clear();
            for (const RayRecorder& row : rowRays) {
                options.recordedRays->insert(options.recordedRays->end(), row.rays.begin(),
                                             row.rays.end());
            }
            rowRays.clear();
        }
        if (options.onProgress) {
            RenderProgress progress;
            progress.passesDone = film.passes();
            progress.passesTotal = timeOnly ? 0 : samplesPerPixel;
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

    result.color.width = width;
    result.color.height = height;
    result.color.rgb = film.colorMean();
    result.color.path = scene.sourcePath;
    if (options.computeVariance) result.variance = film.varianceOfMean();
    if (options.computeAlbedo) result.albedo = film.albedoMean();
    if (options.computeNormal) result.normal = film.normalMean();

    RenderStats& stats = result.stats;
    stats.wallSeconds = elapsedSeconds();
    stats.samplesPerPixel = film.passes();
    stats.paths = uint64_t(film.passes()) * uint64_t(width) * uint64_t(height);
    // Training paths are traced too (rays and vertices below include them).
    const uint64_t trainingPaths =
        uint64_t(guidingStats.trainingPasses) * uint64_t(width) * uint64_t(height);
    stats.rays = total.rays;
    stats.averagePathLength = stats.paths + trainingPaths > 0
                                  ? double(total.vertices) / double(stats.paths + trainingPaths)
                                  : 0.0;
    stats.threads = threadCount;
    stats.nonFiniteSamples = total.nonFiniteSamples;
    return result;
}

}  // namespace pg
