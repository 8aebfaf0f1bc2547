#include "host/cpu/cpu_backend.h"

#include "host/parallel_for.h"
#include "host/rng.h"

namespace pg {
namespace {

PathTracerSettings tracerSettings(const IntegratorSettings& settings) {
    PathTracerSettings tracer;
    tracer.maxDepth = settings.maxDepth;
    tracer.russianRoulette = settings.russianRoulette;
    tracer.russianRouletteDepth = settings.russianRouletteDepth;
    tracer.nullInterfacesCountDepth = settings.nullInterfacesCountDepth;
    tracer.hideEmitters = settings.hideEmitters;
    tracer.directEmitterSamples = settings.directEmitterSamples;
    tracer.directBsdfSamples = settings.directBsdfSamples;
    tracer.strategy = settings.strategy;
    return tracer;
}

}  // namespace

CpuRenderBackend::CpuRenderBackend(const Scene& scene, const IntegratorSettings& settings,
                                   int threads)
    : scene_(scene),
      settings_(settings),
      threadCount_(resolveThreadCount(threads)),
      embree_(scene),
      lights_(scene, embree_.bounds().center(), embree_.bounds().radius()),
      tracer_(scene, embree_, lights_, tracerSettings(settings)),
      camera_(scene.camera, settings.width, settings.height),
      filter_(scene.film),
      film_(settings.width, settings.height, settings.computeVariance, settings.computeAlbedo,
            settings.computeNormal),
      pass_(film_.makePass()),
      threadStates_(size_t(threadCount_)) {}

std::string CpuRenderBackend::deviceDescription() const {
    return std::to_string(threadCount_) + (threadCount_ == 1 ? " thread" : " threads");
}

void CpuRenderBackend::setGuiding(const GuidingSetup& setup) {
    guiding_ = PathGuiding{};
    guiding_.field = setup.field;
    guiding_.product = setup.product;
    guiding_.bsdfSelectionProbability = setup.bsdfSelectionProbability;
}

bool CpuRenderBackend::renderPass(uint32_t sampleIndex, const PathGuiding* guiding, bool training,
                                  std::vector<RecordedRay>* recordedRays, size_t maxRecordedRays,
                                  const std::atomic<bool>* cancel, FrameCounters* counters) {
    const int width = settings_.width, height = settings_.height;
    const bool recordRays = recordedRays != nullptr;
    if (recordRays) {
        rowRays_.assign(size_t(height), RayRecorder{});
        for (RayRecorder& row : rowRays_) row.limit = maxRecordedRays / size_t(height);
    }
    for (ThreadState& state : threadStates_) state.counters = PathCounters{};
    if (training) {
        rowSamples_.resize(size_t(height));
        for (auto& row : rowSamples_) row.clear();
    }
    auto cancelled = [&] { return cancel != nullptr && cancel->load(); };
    const bool complete = parallelFor(
        height, threadCount_,
        [&](int64_t row, int threadIndex) {
            ThreadState& thread = threadStates_[size_t(threadIndex)];
            PathCounters& threadCounters = thread.counters;
            RayRecorder* recorder = recordRays ? &rowRays_[size_t(row)] : nullptr;
            PathGuiding rowGuiding;
            if (guiding != nullptr) {
                rowGuiding = *guiding;
                if (training) {
                    rowGuiding.recorder = &thread.recorder;
                    rowGuiding.trainingSamples = &rowSamples_[size_t(row)];
                }
            }
            for (int x = 0; x < width; ++x) {
                const uint32_t pixelIndex = uint32_t(row) * uint32_t(width) + uint32_t(x);
                const SampleRng rng(settings_.seed, pixelIndex, sampleIndex);
                const glm::vec2 offset =
                    filter_.sampleOffset(rng.get2D(PathDimensions::kCameraFilter));
                const glm::vec2 filmPosition(float(x) + 0.5f + offset.x,
                                             float(row) + 0.5f + offset.y);
                const PathResult path =
                    tracer_.trace(camera_.generate(filmPosition), rng, &threadCounters, recorder,
                                  guiding != nullptr ? &rowGuiding : nullptr);
                pass_.color[pixelIndex] = path.radiance;
                if (!pass_.albedo.empty()) pass_.albedo[pixelIndex] = path.albedo;
                if (!pass_.normal.empty()) pass_.normal[pixelIndex] = path.normal;
            }
        },
        cancelled);
    if (!complete) return false;
    for (const ThreadState& state : threadStates_) {
        counters->rays += state.counters.rays;
        counters->vertices += state.counters.vertices;
        counters->nonFiniteSamples += state.counters.nonFiniteSamples;
        counters->guidableVertices += state.counters.guidableVertices;
        counters->guidedVertices += state.counters.guidedVertices;
    }
    if (recordRays) {
        recordedRays->clear();
        for (const RayRecorder& row : rowRays_)
            recordedRays->insert(recordedRays->end(), row.rays.begin(), row.rays.end());
        rowRays_.clear();
    }
    return true;
}

FrameResult CpuRenderBackend::renderFrame(const FrameRequest& request,
                                          const std::atomic<bool>* cancel) {
    FrameResult result;
    if (request.training) result.trainingSamples = takeTrainingSampleBuffer();
    const bool guided = request.guided && guiding_.field != nullptr;
    for (int p = 0; p < request.passCount; ++p) {
        if (cancel != nullptr && cancel->load()) break;
        const uint32_t sampleIndex = request.firstSampleIndex + uint32_t(p);
        PathGuiding passGuiding = guiding_;
        passGuiding.misWeightedDirectLight =
            request.training && sampleIndex >= request.misWeightedDirectLightFromSampleIndex;
        if (!renderPass(sampleIndex, guided ? &passGuiding : nullptr, request.training,
                        p == 0 ? request.recordedRays : nullptr, request.maxRecordedRays, cancel,
                        &result.counters))
            break;
        ++result.passesCompleted;
        if (request.training) {
            size_t passSamples = 0;
            for (const auto& row : rowSamples_) passSamples += row.size();
            result.trainingSamples.reserve(result.trainingSamples.size() + passSamples);
            for (const auto& row : rowSamples_)
                result.trainingSamples.insert(result.trainingSamples.end(), row.begin(),
                                              row.end());
        } else {
            film_.addPass(pass_);
        }
    }
    return result;
}

FilmSums CpuRenderBackend::readFilm() { return film_.sums(); }

}  // namespace pg
