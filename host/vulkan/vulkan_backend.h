// The Vulkan compute path as a render backend (render_backend.h): the scene, its BVH and the BSDF
// tables uploaded once, the path-tracing megakernel (shaders/path_trace.comp) dispatched once per
// frame over the film, the film accumulated on the device (device_film.h), training samples
// appended by the device and read back in the CPU path's order (training_records.h), and the
// guiding field exported and uploaded after every update (guiding_field_buffers.h), double
// buffered so that a frame in flight keeps the field it started with while the next one is
// uploaded (the overlapped training schedule of render_session.h).
//
// Pipeline variants (specialization constants): unguided, guided render, guided training, each
// also specialised to the scene's material/light/texture features and to the guiding product;
// all are created and run once on an empty dispatch at construction, so the first frame does not
// pay the driver's shader compilation (lavapipe compiles at the first dispatch).
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "host/render_backend.h"
#include "shaders/shared/guiding_layout.h"
#include "scenes/scene.h"

namespace pg::vk {

class CommandStream;
class ComputePipeline;
class DescriptorSet;
class DeviceBvhBuffers;
class DeviceFilm;
class DeviceSceneBuffers;
class GuidingFieldBuffers;
class VulkanBuffer;
class VulkanContext;

struct VulkanBackendOptions {
    // "" / "auto", an index, or a part of the device name (vulkan_context.h).
    std::string device;
    // Khronos validation layer (also on with PG_VULKAN_VALIDATION=1).
    bool validation = false;
    // Render on this context instead of creating one (tests share one validated context);
    // it must outlive the backend. `device` and `validation` are then ignored.
    VulkanContext* context = nullptr;
    // Pipelines to prepare: guiding on (the guided variants) and its product.
    bool guiding = false;
    GuidingProduct product = GuidingProduct::Cosine;
    // Most lobes per region the fit may produce (guiding::FitConfig::maxLobes, 1..32): the
    // guided kernels' mixture arrays hold this many times the product's BSDF lobes (at most
    // GUIDING_MAX_LOBES), and a field with more lobes in a region is refused by setGuiding.
    int maxLobes = GUIDING_MAX_LOBES;
    // Frames aim at this much device time (passes per frame adapt to it), so that progress,
    // SIGINT and the time limit respond within about this long.
    double targetFrameSeconds = 0.25;
    // Most passes of one render frame.
    int maxRenderPassesPerFrame = 64;
    // Specialise the megakernel to what the scene uses (material and light types, textures,
    // vertex attributes, envmap, filter). Off: the generic kernel that handles every scene (for
    // measuring what the specialisation saves).
    bool specializeToScene = true;
    // Most training records a frame may keep (0: as many as one storage buffer can hold,
    // maxStorageBufferRange / 48 bytes); the rest are counted as dropped. For tests.
    size_t maxTrainingRecords = 0;
};

// Time spent on one frame, for the benchmark's breakdown.
struct VulkanFrameTiming {
    bool training = false;
    int passes = 0;
    double deviceSeconds = 0.0;    // between the timestamps around the dispatches
    double recordSeconds = 0.0;    // host: parameters, recording, submit
    double waitSeconds = 0.0;      // host: finishFrame's wait for the fence
    double readbackSeconds = 0.0;  // host: counters and training samples read and ordered
    double submittedAtSeconds = 0.0;  // when it was submitted, since the backend was made
};

// Device idle time before each frame but the first: from the previous frame's end on the
// device (its submission + its device time) to this frame's submission, 0 where it was
// submitted while the previous one still ran. Index i: the idle time before frame i.
std::vector<double> deviceIdleBeforeFrames(const std::vector<VulkanFrameTiming>& timings);

class VulkanRenderBackend : public RenderBackend {
public:
    // Creates the context (throws VulkanUnavailable when no Vulkan device exists), uploads the
    // scene (its instances flattened) and builds the pipelines. `scene` must outlive the backend.
    VulkanRenderBackend(const Scene& scene, const IntegratorSettings& settings,
                        const VulkanBackendOptions& options);
    ~VulkanRenderBackend() override;

    std::string kind() const override { return "vulkan"; }
    std::string deviceDescription() const override;
    // For a scene with instances: that they were written out, and what that holds.
    std::string sceneNotice() const override { return sceneNotice_; }
    int cpuThreads() const override { return 0; }
    int maxPassesPerFrame(bool training) const override;
    // Lobes the guided kernels' mixture arrays hold (PG_MIXTURE_CAPACITY): maxLobes times the
    // product's BSDF lobes, at most GUIDING_MAX_LOBES.
    uint32_t mixtureCapacity() const { return mixtureCapacity_; }
    void setGuiding(const GuidingSetup& setup) override;
    FrameResult renderFrame(const FrameRequest& request,
                            const std::atomic<bool>* cancel) override;
    bool supportsAsyncFrames() const override { return true; }
    void beginFrame(const FrameRequest& request, const std::atomic<bool>* cancel) override;
    FrameResult finishFrame() override;
    FilmSums readFilm() override;

    VulkanContext& context() { return *context_; }
    const std::vector<VulkanFrameTiming>& frameTimings() const { return timings_; }
    // Seconds spent in the constructor: scene flattening + upload, BVH build + upload, pipeline
    // creation and warm-up.
    double sceneUploadSeconds() const { return sceneUploadSeconds_; }
    double bvhSeconds() const { return bvhSeconds_; }
    double pipelineSeconds() const { return pipelineSeconds_; }
    // Device bytes of the scene, BVH, film, training buffer and both guiding field copies.
    size_t deviceBytes() const;
    // Bytes of the rough-coating table on the device: the whole table for a scene with rough
    // plastics or coatings, else a 4-byte placeholder that the kernel never reads.
    size_t roughCoatingTableBytes() const;

private:
    enum Variant { kUnguided = 0, kGuidedRender = 1, kGuidedTraining = 2, kVariantCount = 3 };
    struct PendingFrame {
        bool active = false;
        FrameRequest request;
        Variant variant = kUnguided;
        int fieldIndex = 0;  // the field copy the frame reads
        std::chrono::steady_clock::time_point submitted;
        VulkanFrameTiming timing;
    };

    void createPipelines();
    ComputePipeline& pipeline(Variant variant);
    DescriptorSet& descriptorSet(Variant variant, int fieldIndex);
    void ensureTrainingCapacity(size_t records);
    size_t maxTrainingCapacity() const;
    void recordDispatches(Variant variant, int fieldIndex);

    const Scene& scene_;
    std::string sceneNotice_;
    IntegratorSettings settings_;
    VulkanBackendOptions options_;
    uint32_t mixtureCapacity_ = GUIDING_MAX_LOBES;
    std::unique_ptr<VulkanContext> ownedContext_;
    VulkanContext* context_ = nullptr;
    std::unique_ptr<DeviceSceneBuffers> sceneBuffers_;
    std::unique_ptr<VulkanBuffer> coatingTable_;
    std::unique_ptr<DeviceBvhBuffers> bvhBuffers_;
    std::unique_ptr<DeviceFilm> film_;
    std::unique_ptr<VulkanBuffer> frameParams_;
    std::unique_ptr<VulkanBuffer> counters_;
    std::unique_ptr<VulkanBuffer> trainingRecords_;
    size_t trainingCapacity_ = 0;  // records
    std::array<std::unique_ptr<GuidingFieldBuffers>, 2> fields_;
    int nextField_ = 0;  // the field copy the next frame uses
    GuidingSetup guiding_;
    std::array<std::unique_ptr<ComputePipeline>, kVariantCount> pipelines_;
    // [variant][field copy]
    std::array<std::array<std::unique_ptr<DescriptorSet>, 2>, kVariantCount> sets_;
    std::unique_ptr<CommandStream> stream_;
    PendingFrame pending_;
    double secondsPerPassPixel_ = 0.0;  // measured device time per path, for the frame size
    double recordsPerPath_ = 4.0;       // training records per path (measured after a frame)
    std::vector<VulkanFrameTiming> timings_;
    double sceneUploadSeconds_ = 0.0, bvhSeconds_ = 0.0, pipelineSeconds_ = 0.0;
    std::chrono::steady_clock::time_point created_ = std::chrono::steady_clock::now();
};

}  // namespace pg::vk
