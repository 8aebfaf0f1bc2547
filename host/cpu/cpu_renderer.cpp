// renderScene (cpu_renderer.h): pass loop over the film. One pass = one sample in every pixel,
// rows handed out to the threads; a pass is merged into the film only when complete, so a
// cancelled render returns whole passes only.
#include "host/cpu/cpu_renderer.h"

#include <chrono>
#include <climits>
#include <stdexcept>
#include <string>

#include "host/cpu/camera_ray.h"
#include "host/cpu/embree_scene.h"
#include "host/cpu/film.h"
#include "host/cpu/parallel_for.h"
#include "host/cpu/path_tracer.h"
#include "host/cpu/rng.h"
#include "host/lights/light_set.h"

namespace pg {
namespace {

struct alignas(64) ThreadCounters {
    PathCounters counters;
};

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

    const EmbreeScene embree(scene);
    const LightSet lights(scene, embree.bounds().center(), embree.bounds().radius());
    const PathTracer tracer(scene, embree, lights, settings);
    const CameraRayGenerator camera(scene.camera, width, height);
    const FilterSampler filter(scene.film);
    const int threadCount = resolveThreadCount(options.threads);

    FilmAccumulator film(width, height, options.computeVariance, options.computeAlbedo,
                         options.computeNormal);
    FilmPass pass = film.makePass();
    std::vector<ThreadCounters> threadCounters(static_cast<size_t>(threadCount));
    PathCounters total;
    std::vector<RayRecorder> rowRays;  // pass 0, one per row (row order = deterministic)

    RenderResult result;
    auto elapsedSeconds = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    auto cancelled = [&] { return options.cancel != nullptr && options.cancel->load(); };

    for (int passIndex = 0; passIndex < samplesPerPixel; ++passIndex) {
        if (cancelled()) {
            result.stats.cancelled = true;
            break;
        }
        const bool recordThisPass = passIndex == 0 && options.recordedRays != nullptr;
        if (recordThisPass) {
            rowRays.assign(size_t(height), RayRecorder{});
            for (RayRecorder& row : rowRays) row.limit = options.maxRecordedRays / size_t(height);
        }
        for (ThreadCounters& counters : threadCounters) counters.counters = PathCounters{};

        const bool complete = parallelFor(
            height, threadCount,
            [&](int64_t row, int threadIndex) {
                PathCounters& counters = threadCounters[size_t(threadIndex)].counters;
                RayRecorder* recorder = recordThisPass ? &rowRays[size_t(row)] : nullptr;
                for (int x = 0; x < width; ++x) {
                    const uint32_t pixelIndex = uint32_t(row) * uint32_t(width) + uint32_t(x);
                    const SampleRng rng(seed, pixelIndex, uint32_t(passIndex));
                    const glm::vec2 offset =
                        filter.sampleOffset(rng.get2D(PathDimensions::kCameraFilter));
                    const glm::vec2 filmPosition(float(x) + 0.5f + offset.x,
                                                 float(row) + 0.5f + offset.y);
                    const PathResult path =
                        tracer.trace(camera.generate(filmPosition), rng, &counters, recorder);
                    pass.color[pixelIndex] = path.radiance;
                    if (!pass.albedo.empty()) pass.albedo[pixelIndex] = path.albedo;
                    if (!pass.normal.empty()) pass.normal[pixelIndex] = path.normal;
                }
            },
            cancelled);
        if (!complete) {
            result.stats.cancelled = true;
            break;
        }
        film.addPass(pass);
        for (const ThreadCounters& counters : threadCounters) {
            total.rays += counters.counters.rays;
            total.vertices += counters.counters.vertices;
            total.nonFiniteSamples += counters.counters.nonFiniteSamples;
        }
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
            progress.elapsedSeconds = elapsedSeconds();
            progress.timeLimitSeconds = options.timeLimitSeconds;
            options.onProgress(progress);
        }
        if (options.timeLimitSeconds > 0.0 && elapsedSeconds() >= options.timeLimitSeconds) break;
    }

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
    stats.rays = total.rays;
    stats.averagePathLength = stats.paths > 0 ? double(total.vertices) / double(stats.paths) : 0.0;
    stats.threads = threadCount;
    stats.nonFiniteSamples = total.nonFiniteSamples;
    return result;
}

}  // namespace pg
