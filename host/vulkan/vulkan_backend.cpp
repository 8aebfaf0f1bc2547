#include "host/vulkan/vulkan_backend.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdio>
#include <exception>
#include <optional>
#include <stdexcept>
#include <thread>

#include "guiding/field_export.h"
#include "host/bsdf/rough_coating_tables.h"
#include "host/rng.h"
#include "host/vulkan/command_stream.h"
#include "host/vulkan/compute_pipeline.h"
#include "host/vulkan/descriptor_set.h"
#include "host/vulkan/device_bvh.h"
#include "host/vulkan/device_bvh_buffers.h"
#include "host/vulkan/device_film.h"
#include "host/vulkan/device_scene.h"
#include "host/vulkan/device_scene_buffers.h"
#include "host/vulkan/guiding_field_buffers.h"
#include "host/vulkan/training_records.h"
#include "host/vulkan/vulkan_buffer.h"
#include "host/vulkan/vulkan_context.h"
#include "scenes/instances.h"
#include "shaders/shared/bsdf_layout.h"
#include "shaders/shared/bsdf_params.h"
#include "shaders/shared/path_tracer_layout.h"

namespace pg::vk {
namespace {

using path_tracer_layout::FrameCounters;
using path_tracer_layout::FrameParams;
using path_tracer_layout::PathTracePush;
using path_tracer_layout::TrainingSampleRecord;

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

uint64_t wide(uint32_t low, uint32_t high) { return (uint64_t(high) << 32) | uint64_t(low); }

// Head room on the measured records per path when sizing the buffer of the next frame.
constexpr double kRecordHeadroom = 1.5;

}  // namespace

std::vector<double> deviceIdleBeforeFrames(const std::vector<VulkanFrameTiming>& timings) {
    std::vector<double> idle(timings.size(), 0.0);
    for (size_t i = 1; i < timings.size(); ++i) {
        const double previousEnd = timings[i - 1].submittedAtSeconds + timings[i - 1].deviceSeconds;
        idle[i] = std::max(0.0, timings[i].submittedAtSeconds - previousEnd);
    }
    return idle;
}

VulkanRenderBackend::VulkanRenderBackend(const Scene& scene, const IntegratorSettings& settings,
                                         const VulkanBackendOptions& options)
    : scene_(scene), settings_(settings), options_(options) {
    // (The kernel's media variant has no direct estimator: path_trace.comp.)
    if (scene.hasVolumetrics() && usesDirectEstimator(settings.maxDepth,
                                                      settings.directEmitterSamples,
                                                      settings.directBsdfSamples)) {
        throw VulkanUnsupportedScene(
            "Mitsuba's direct integrator with emitter_samples " +
            std::to_string(settings.directEmitterSamples) + " and bsdf_samples " +
            std::to_string(settings.directBsdfSamples) + " in a scene with " +
            scene.describeVolumetrics());
    }
    if (options.maxLobes < 1 || options.maxLobes > GUIDING_MAX_LOBES) {
        throw std::invalid_argument("Vulkan backend: maxLobes must be in 1.." +
                                    std::to_string(GUIDING_MAX_LOBES) + ", got " +
                                    std::to_string(options.maxLobes));
    }
    const uint32_t bsdfLobes = options.product == GuidingProduct::Bsdf ? 2u : 1u;
    mixtureCapacity_ = std::min<uint32_t>(GUIDING_MAX_LOBES, uint32_t(options.maxLobes) * bsdfLobes);
    if (options.context != nullptr) {
        context_ = options.context;
    } else {
        VulkanContextOptions contextOptions;
        contextOptions.device = options.device;
        contextOptions.validation = options.validation;
        ownedContext_ = std::make_unique<VulkanContext>(contextOptions);
        context_ = ownedContext_.get();
    }

    // The device does not instance yet: a scene with instances is uploaded as its world-space
    // copies (flattenInstances), made only once a device exists and dropped after the upload.
    auto start = std::chrono::steady_clock::now();
    std::optional<Scene> flattened;
    if (!scene.instances.empty()) {
        flattened.emplace(flattenInstances(scene));
        const MeshDataSize held = meshDataSize(scene), written = meshDataSize(*flattened);
        char text[320];
        std::snprintf(text, sizeof text,
                      "the Vulkan path writes the %zu instance(s) out: %zu triangles, %.1f MiB of "
                      "mesh data, where the scene holds %zu triangles, %.1f MiB (--backend cpu "
                      "keeps them instanced)",
                      scene.instances.size(), written.triangles,
                      double(written.bytes) / double(1u << 20), held.triangles,
                      double(held.bytes) / double(1u << 20));
        sceneNotice_ = text;
    }
    const Scene& world = flattened ? *flattened : scene;
    sceneBuffers_ = std::make_unique<DeviceSceneBuffers>(
        *context_, flattenScene(world, settings.width, settings.height));
    // The rough-coating tables are integrated on first use (about a second of CPU): only rough
    // plastics and coatings read them, so other scenes get a placeholder the kernel never reads.
    const pg_shared::SceneFeatures& features = sceneBuffers_->features();
    const bool readsCoatingTable =
        (features.materialTypes & (1u << PG_MATERIAL_ROUGH_PLASTIC)) != 0u ||
        (features.flags & PG_SCENE_FEATURE_COATINGS) != 0u;
    const float placeholder = 0.0f;
    const std::span<const float> coating =
        readsCoatingTable ? roughCoatingTableData() : std::span<const float>(&placeholder, 1);
    coatingTable_ = std::make_unique<VulkanBuffer>(*context_, coating.size_bytes(),
                                                   VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                                   VulkanMemoryKind::DeviceLocal);
    coatingTable_->uploadValues(coating);
    sceneUploadSeconds_ = secondsSince(start);

    start = std::chrono::steady_clock::now();
    bvhBuffers_ = std::make_unique<DeviceBvhBuffers>(*context_, buildDeviceBvh(world));
    bvhSeconds_ = secondsSince(start);

    film_ = std::make_unique<DeviceFilm>(*context_, settings.width, settings.height,
                                         settings.computeVariance, settings.computeAlbedo,
                                         settings.computeNormal);
    frameParams_ = std::make_unique<VulkanBuffer>(*context_, sizeof(FrameParams),
                                                  VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                                  VulkanMemoryKind::HostUpload);
    counters_ = std::make_unique<VulkanBuffer>(*context_, sizeof(FrameCounters),
                                               VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                               VulkanMemoryKind::HostReadback);
    ensureTrainingCapacity(1);
    fields_[0] = std::make_unique<GuidingFieldBuffers>(*context_);
    fields_[1] = std::make_unique<GuidingFieldBuffers>(*context_);
    stream_ = std::make_unique<CommandStream>(*context_, 8);

    start = std::chrono::steady_clock::now();
    createPipelines();
    pipelineSeconds_ = secondsSince(start);
}

VulkanRenderBackend::~VulkanRenderBackend() {
    if (pending_.active) {
        try {
            stream_->wait();
        } catch (...) {
            // Destruction must not throw; the context waits for the device below anyway.
        }
    }
    if (context_ != nullptr) context_->waitIdle();
}

std::string VulkanRenderBackend::deviceDescription() const {
    return context_->deviceName();
}

size_t VulkanRenderBackend::roughCoatingTableBytes() const {
    return size_t(coatingTable_->size());
}

size_t VulkanRenderBackend::deviceBytes() const {
    return sceneBuffers_->byteSize() + size_t(coatingTable_->size()) + bvhBuffers_->byteSize() +
           film_->deviceBytes() + size_t(trainingRecords_->size()) +
           fields_[0]->capacityBytes() + fields_[1]->capacityBytes();
}

void VulkanRenderBackend::createPipelines() {
    std::vector<PipelineBinding> bindings = DeviceSceneBuffers::pipelineBindings();
    bindings.push_back({PG_BINDING_ROUGH_COATING_TABLE, DescriptorKind::StorageBuffer});
    for (const PipelineBinding& binding : DeviceBvhBuffers::pipelineBindings())
        bindings.push_back(binding);
    for (const PipelineBinding& binding : GuidingFieldBuffers::pipelineBindings())
        bindings.push_back(binding);
    bindings.push_back({PG_BINDING_FRAME_PARAMS, DescriptorKind::UniformBuffer});
    for (uint32_t binding :
         {PG_BINDING_FILM_COLOR, PG_BINDING_FILM_COLOR_G, PG_BINDING_FILM_COLOR_B,
          PG_BINDING_FILM_SQUARES, PG_BINDING_FILM_SQUARES_G, PG_BINDING_FILM_SQUARES_B,
          PG_BINDING_FILM_ALBEDO, PG_BINDING_FILM_ALBEDO_G, PG_BINDING_FILM_ALBEDO_B,
          PG_BINDING_FILM_NORMAL, PG_BINDING_FILM_NORMAL_G, PG_BINDING_FILM_NORMAL_B})
        bindings.push_back({binding, DescriptorKind::StorageBuffer});
    bindings.push_back({PG_BINDING_TRAINING_SAMPLES, DescriptorKind::StorageBuffer});
    bindings.push_back({PG_BINDING_FRAME_COUNTERS, DescriptorKind::StorageBuffer});

    const std::vector<SpecializationConstant> sceneConstants =
        options_.specializeToScene ? sceneSpecializationConstants(sceneBuffers_->features())
                                   : std::vector<SpecializationConstant>{};
    // Mitsuba's direct estimator with its sample counts, and participating media with null
    // interfaces, are build-time variants of the kernel (path_trace.comp explains why).
    const bool directEstimator = usesDirectEstimator(
        settings_.maxDepth, settings_.directEmitterSamples, settings_.directBsdfSamples);
    const char* const shader = scene_.hasVolumetrics() ? "path_trace.comp:media"
                               : directEstimator       ? "path_trace.comp:direct"
                                                       : "path_trace.comp";
    std::array<std::optional<ComputePipelineDescription>, kVariantCount> descriptions;
    for (int v = 0; v < kVariantCount; ++v) {
        const Variant variant = Variant(v);
        if (variant != kUnguided && !options_.guiding) continue;
        ComputePipelineDescription description;
        description.shader = shader;
        description.bindings = bindings;
        description.pushConstantSize = sizeof(PathTracePush);
        description.specialization = sceneConstants;
        description.specialization.push_back(
            {PG_PATH_TRACE_WORKGROUP_SIZE_ID, PG_PATH_TRACE_WORKGROUP_SIZE});
        description.specialization.push_back(
            {PG_PATH_TRACE_GUIDED_ID, variant != kUnguided ? 1u : 0u});
        description.specialization.push_back(
            {PG_PATH_TRACE_TRAINING_ID, variant == kGuidedTraining ? 1u : 0u});
        description.specialization.push_back(
            {PG_PATH_TRACE_FILM_LAYERS_ID,
             (settings_.computeVariance ? PG_FILM_LAYER_VARIANCE : 0u) |
                 (settings_.computeAlbedo ? PG_FILM_LAYER_ALBEDO : 0u) |
                 (settings_.computeNormal ? PG_FILM_LAYER_NORMAL : 0u)});
        // (The unguided kernel keeps the defaults: one pipeline, cached, for every backend.)
        if (variant != kUnguided) {
            description.specialization.push_back(
                {PG_PATH_TRACE_PRODUCT_ID, uint32_t(options_.product)});
            description.specialization.push_back(
                {PG_PATH_TRACE_MIXTURE_CAPACITY_ID, mixtureCapacity_});
        }
        description.maxDescriptorSets = 2;
        descriptions[size_t(v)] = std::move(description);
    }
    // The variants compile side by side, one thread each (up to the cores): lavapipe and other
    // drivers compile in vkCreateComputePipelines, in the calling thread, and it may be called
    // concurrently (the pipeline cache is internally synchronized).
    std::vector<int> wanted;
    for (int v = 0; v < kVariantCount; ++v)
        if (descriptions[size_t(v)]) wanted.push_back(v);
    const size_t workers =
        std::clamp<size_t>(std::thread::hardware_concurrency(), 1, wanted.size());
    std::array<std::exception_ptr, kVariantCount> failures;
    std::atomic<size_t> next{0};
    auto compileNext = [&]() {
        for (size_t i = next++; i < wanted.size(); i = next++) {
            const size_t v = size_t(wanted[i]);
            try {
                pipelines_[v] = std::make_unique<ComputePipeline>(*context_, *descriptions[v]);
            } catch (...) {
                failures[v] = std::current_exception();
            }
        }
    };
    {
        std::vector<std::jthread> threads;
        for (size_t t = 1; t < workers; ++t) threads.emplace_back(compileNext);
        compileNext();
    }
    for (const std::exception_ptr& failure : failures)
        if (failure) std::rethrow_exception(failure);
    for (int v : wanted)
        for (int f = 0; f < 2; ++f) descriptorSet(Variant(v), f);
    // Warm-up: lavapipe compiles a pipeline at its first dispatch (~0.4 s); an empty dispatch
    // of every variant moves that cost here.
    FrameParams params{};
    params.width = uint32_t(settings_.width);
    params.height = uint32_t(settings_.height);
    frameParams_->uploadValues(std::span<const FrameParams>(&params, 1));
    for (int v = 0; v < kVariantCount; ++v) {
        if (!pipelines_[size_t(v)]) continue;
        const PathTracePush push{0u, 0u};
        stream_->dispatch(*pipelines_[size_t(v)], descriptorSet(Variant(v), 0), push, 1);
    }
    stream_->submitAndWait();
}

ComputePipeline& VulkanRenderBackend::pipeline(Variant variant) {
    if (!pipelines_[size_t(variant)]) {
        throw std::logic_error("Vulkan backend: the guided pipelines were not created (the "
                               "backend was made with guiding off)");
    }
    return *pipelines_[size_t(variant)];
}

DescriptorSet& VulkanRenderBackend::descriptorSet(Variant variant, int fieldIndex) {
    std::unique_ptr<DescriptorSet>& set = sets_[size_t(variant)][size_t(fieldIndex)];
    if (!set) {
        set = std::make_unique<DescriptorSet>(pipeline(variant));
        sceneBuffers_->bind(*set);
        set->bindBuffer(PG_BINDING_ROUGH_COATING_TABLE, *coatingTable_);
        bvhBuffers_->bind(*set);
        fields_[size_t(fieldIndex)]->bind(*set);
        set->bindBuffer(PG_BINDING_FRAME_PARAMS, *frameParams_);
        film_->bind(*set);
        set->bindBuffer(PG_BINDING_TRAINING_SAMPLES, *trainingRecords_);
        set->bindBuffer(PG_BINDING_FRAME_COUNTERS, *counters_);
    }
    return *set;
}

size_t VulkanRenderBackend::maxTrainingCapacity() const {
    size_t limit =
        size_t(context_->limits().maxStorageBufferRange) / sizeof(TrainingSampleRecord);
    if (options_.maxTrainingRecords > 0) limit = std::min(limit, options_.maxTrainingRecords);
    return limit;
}

void VulkanRenderBackend::ensureTrainingCapacity(size_t records) {
    const size_t limit = maxTrainingCapacity();
    if (trainingRecords_ && (records <= trainingCapacity_ || trainingCapacity_ == limit)) return;
    const size_t capacity =
        std::min(std::max(records, trainingCapacity_ + trainingCapacity_ / 2), limit);
    trainingRecords_ = std::make_unique<VulkanBuffer>(
        *context_, capacity * sizeof(TrainingSampleRecord), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
        VulkanMemoryKind::HostReadback);
    trainingCapacity_ = capacity;
    for (auto& variantSets : sets_) {
        for (auto& set : variantSets) {
            if (set) set->bindBuffer(PG_BINDING_TRAINING_SAMPLES, *trainingRecords_);
        }
    }
}

int VulkanRenderBackend::maxPassesPerFrame(bool training) const {
    const double pixels = double(settings_.width) * double(settings_.height);
    const int cap = training ? 64 : options_.maxRenderPassesPerFrame;
    if (!(secondsPerPassPixel_ > 0.0)) return training ? cap : 1;  // measure first
    const double passes = options_.targetFrameSeconds / (secondsPerPassPixel_ * pixels);
    return int(std::clamp(passes, 1.0, double(cap)));  // (clamped as a double: may be huge)
}

void VulkanRenderBackend::setGuiding(const GuidingSetup& setup) {
    guiding_ = setup;
    if (setup.field == nullptr) return;
    const guiding::FieldExport exported = guiding::exportField(*setup.field);
    // The kernels' mixtures hold mixtureCapacity_ lobes; a product of a region's K lobes with
    // M BSDF lobes must fit unless the capacity is the library's (then the merge keeps 32).
    if (mixtureCapacity_ < GUIDING_MAX_LOBES) {
        const uint32_t bsdfLobes = setup.product == GuidingProduct::Bsdf ? 2u : 1u;
        for (size_t r = 0; r < exported.regions.size(); ++r) {
            const uint32_t lobes = exported.regions[r].lobeCount;
            if (lobes * bsdfLobes > mixtureCapacity_) {
                throw std::runtime_error(
                    "Vulkan backend: region " + std::to_string(r) + " of the guiding field has " +
                    std::to_string(lobes) + " lobes, more than the " +
                    std::to_string(options_.maxLobes) +
                    " the guided kernels were made for (VulkanBackendOptions::maxLobes, "
                    "the fit's maxLobes)");
            }
        }
    }
    // Upload into the copy the frame in flight (if any) does not read.
    const int target = pending_.active ? 1 - pending_.fieldIndex : nextField_;
    if (fields_[size_t(target)]->upload(exported)) {
        for (auto& variantSets : sets_) {
            if (variantSets[size_t(target)]) fields_[size_t(target)]->bind(*variantSets[size_t(target)]);
        }
    }
    nextField_ = target;
}

void VulkanRenderBackend::recordDispatches(Variant variant, int fieldIndex) {
    ComputePipeline& kernel = pipeline(variant);
    DescriptorSet& set = descriptorSet(variant, fieldIndex);
    const uint64_t pixels = uint64_t(settings_.width) * uint64_t(settings_.height);
    const uint64_t maxGroups = context_->limits().maxComputeWorkGroupCount[0];
    const uint64_t pixelsPerDispatch = maxGroups * PG_PATH_TRACE_WORKGROUP_SIZE;
    stream_->fillBuffer(*counters_, 0u);
    stream_->transferToComputeBarrier();
    stream_->writeTimestamp("start");
    for (uint64_t first = 0; first < pixels; first += pixelsPerDispatch) {
        const uint64_t count = std::min(pixelsPerDispatch, pixels - first);
        const PathTracePush push{uint32_t(first), uint32_t(count)};
        const uint32_t groups =
            uint32_t((count + PG_PATH_TRACE_WORKGROUP_SIZE - 1) / PG_PATH_TRACE_WORKGROUP_SIZE);
        stream_->dispatch(kernel, set, push, groups);
        // Dispatches of one frame write disjoint pixels; the counters and the training buffer
        // are appended with atomics, so no barrier is needed between them.
    }
    stream_->writeTimestamp("end");
    stream_->computeToHostBarrier();
}

void VulkanRenderBackend::beginFrame(const FrameRequest& request, const std::atomic<bool>*) {
    if (pending_.active) throw std::logic_error("Vulkan backend: beginFrame while a frame runs");
    const auto start = std::chrono::steady_clock::now();
    const bool guided = request.guided && guiding_.field != nullptr;
    Variant variant = kUnguided;
    if (guided) variant = request.training ? kGuidedTraining : kGuidedRender;
    if (request.training && !guided) {
        throw std::logic_error("Vulkan backend: a training frame needs the guiding field");
    }
    const uint64_t paths =
        uint64_t(settings_.width) * uint64_t(settings_.height) * uint64_t(request.passCount);
    if (request.training) {
        ensureTrainingCapacity(size_t(double(paths) * recordsPerPath_ * kRecordHeadroom) + 1);
    }

    FrameParams params{};
    params.width = uint32_t(settings_.width);
    params.height = uint32_t(settings_.height);
    params.seedWord = foldSeed(settings_.seed);
    params.firstSampleIndex = request.firstSampleIndex;
    params.passCount = uint32_t(request.passCount);
    params.maxDepth = settings_.maxDepth;
    params.directEmitterSamples = uint32_t(std::max(settings_.directEmitterSamples, 0));
    params.directBsdfSamples = uint32_t(std::max(settings_.directBsdfSamples, 0));
    params.russianRouletteDepth = uint32_t(std::max(settings_.russianRouletteDepth, 0));
    params.flags = (request.training ? PG_FRAME_TRAINING : 0u) | (guided ? PG_FRAME_GUIDED : 0u) |
                   (settings_.russianRoulette ? PG_FRAME_RUSSIAN_ROULETTE : 0u) |
                   (settings_.hideEmitters ? PG_FRAME_HIDE_EMITTERS : 0u) |
                   (settings_.nullInterfacesCountDepth ? PG_FRAME_NULL_INTERFACES_COUNT_DEPTH : 0u);
    params.strategy = uint32_t(settings_.strategy);
    params.misWeightedFromSampleIndex = request.misWeightedDirectLightFromSampleIndex;
    params.trainingCapacity = uint32_t(std::min<size_t>(trainingCapacity_, UINT32_MAX));
    params.bsdfSelectionProbability = guiding_.bsdfSelectionProbability;
    params.guidingProduct = uint32_t(guiding_.product);
    frameParams_->uploadValues(std::span<const FrameParams>(&params, 1));

    recordDispatches(variant, nextField_);
    stream_->submit();
    pending_.active = true;
    pending_.request = request;
    pending_.variant = variant;
    pending_.fieldIndex = nextField_;
    pending_.submitted = std::chrono::steady_clock::now();
    pending_.timing = VulkanFrameTiming{};
    pending_.timing.training = request.training;
    pending_.timing.passes = request.passCount;
    pending_.timing.recordSeconds = secondsSince(start);
    pending_.timing.submittedAtSeconds =
        std::chrono::duration<double>(pending_.submitted - created_).count();
}

FrameResult VulkanRenderBackend::finishFrame() {
    if (!pending_.active) throw std::logic_error("Vulkan backend: finishFrame without a frame");
    auto start = std::chrono::steady_clock::now();
    stream_->wait();
    pending_.active = false;
    VulkanFrameTiming timing = pending_.timing;
    timing.waitSeconds = secondsSince(start);
    const std::optional<double> device = stream_->secondsBetween("start", "end");
    timing.deviceSeconds = device.value_or(secondsSince(pending_.submitted));

    start = std::chrono::steady_clock::now();
    const FrameRequest& request = pending_.request;
    const FrameCounters counters = counters_->downloadValues<FrameCounters>(1)[0];
    FrameResult result;
    result.passesCompleted = request.passCount;
    result.deviceSeconds = timing.deviceSeconds;
    result.counters.rays = wide(counters.raysLow, counters.raysHigh);
    result.counters.vertices = wide(counters.verticesLow, counters.verticesHigh);
    result.counters.nonFiniteSamples = counters.nonFiniteSamples;
    result.counters.guidableVertices =
        wide(counters.guidableVerticesLow, counters.guidableVerticesHigh);
    result.counters.guidedVertices = wide(counters.guidedVerticesLow, counters.guidedVerticesHigh);
    const uint64_t paths =
        uint64_t(settings_.width) * uint64_t(settings_.height) * uint64_t(request.passCount);
    if (request.training) {
        const size_t kept = std::min<size_t>(counters.trainingSamples, trainingCapacity_);
        const std::vector<TrainingSampleRecord> records =
            trainingRecords_->downloadValues<TrainingSampleRecord>(kept);
        result.trainingSamples = takeTrainingSampleBuffer();
        appendOrderedTrainingSamples(records, result.trainingSamples);
        result.droppedTrainingSamples =
            uint64_t(counters.trainingSamples - kept) + counters.trainingVerticesDropped;
        // Size the next training frame's buffer from what this one produced.
        recordsPerPath_ = std::max(
            double(counters.trainingSamples) / double(std::max<uint64_t>(paths, 1)), 0.5);
    } else {
        film_->addPasses(request.passCount);
    }
    if (paths > 0 && timing.deviceSeconds > 0.0 && !request.training) {
        secondsPerPassPixel_ = timing.deviceSeconds / double(paths);
    } else if (paths > 0 && timing.deviceSeconds > 0.0 && !(secondsPerPassPixel_ > 0.0)) {
        secondsPerPassPixel_ = timing.deviceSeconds / double(paths);
    }
    timing.readbackSeconds = secondsSince(start);
    timings_.push_back(timing);
    return result;
}

FrameResult VulkanRenderBackend::renderFrame(const FrameRequest& request,
                                             const std::atomic<bool>* cancel) {
    beginFrame(request, cancel);
    return finishFrame();
}

FilmSums VulkanRenderBackend::readFilm() { return film_->read(); }

}  // namespace pg::vk
