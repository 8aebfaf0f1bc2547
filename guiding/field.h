// The guiding field (Sec. 5): a kd-tree over the scene whose leaves are regions, each holding a
// parallax-aware VMM fitted to the training samples that fell into it. This is the API the
// renderers use:
//
//   Field field(sceneBounds, config);
//   field.addSamples(samples);            // any number of times per iteration
//   FieldUpdateReport report = field.update();   // one training iteration
//   GuidingDistribution distribution;
//   if (field.findDistribution(x, distribution)) {   // leaf + warp to x (Eq. 31-32)
//       distribution.applyCosineProduct(normal);        // optional (Eq. 4 right)
//       glm::vec3 w = distribution.sample(u);
//       float pdf = distribution.pdf(w);
//   }
//
// update() partitions the samples into leaves, accumulates the leaves' position statistics,
// subdivides leaves that gathered enough non-zero samples (children inherit the parent's
// mixture with statistics decayed by Eq. 30), splats the samples (Sec. 5) and fits all touched
// leaves in parallel. Results are bit-identical for any thread count: every random decision is
// keyed by (seed, iteration, region id or sample index), every reduction runs in a fixed order.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "guiding/kdtree.h"
#include "guiding/position_statistics.h"
#include "guiding/region_fit.h"
#include "guiding/sample_rejection_counts.h"
#include "guiding/training_sample.h"
#include "guiding/vmm.h"
#include "guiding/vmm_math.h"
#include "guiding/vmm_simd_level.h"

namespace guiding {

struct PreparedBatch;  // fit_batch.h

class ThreadPool;

enum class TrainingScheme : uint32_t {
    // The paper's scheme (Sec. 4.2): every update() folds the new batch into each touched
    // region's sufficient statistics (Eq. 28-29); samples are not kept.
    Incremental = 0,
    // Baseline (Mueller et al. 2017, Table 1): samples are kept and every region is re-fitted from
    // scratch (fitRegionBatch) once the kept samples reach twice the count of the previous refit
    // (the first refit happens on the first update); the buffer is then emptied.
    Exponential = 1,
};

struct FieldConfig {
    // A leaf is split once it has gathered at least this many samples with non-zero radiance
    // since it was created (Sec. 5: 32k).
    uint64_t splitSampleThreshold = 32768;
    // Leaves at this depth are never split (guards against degenerate data).
    uint32_t maxTreeDepth = 40;
    // Directional fitting of each region (region_fit.h; includes alpha of Eq. 30).
    FitConfig fit;
    // Spatial splatting (Sec. 5): samples are moved uniformly within an axis-aligned ellipsoid
    // around their position whose semi-axes are splattingRelativeSize times the extent of the
    // bounding box of the samples seen so far in their region.
    bool spatialSplatting = true;
    float splattingRelativeSize = 0.1f;
    TrainingScheme scheme = TrainingScheme::Incremental;
    // Seeds all random decisions (splatting, merge-check points of the fits).
    uint64_t seed = 0x5EEDull;
    // Worker threads for update() (0: all hardware threads). Does not change any result.
    int threads = 0;
};

// One leaf of the kd-tree: its cell, what it learned about sample positions, and its fit.
struct FieldRegion {
    PositionBounds cell;           // the kd-tree cell (root: the scene bounds)
    PositionStatistics positions;  // positions of the samples that fell into the cell since it
                                   // was created (split plane, splatting size, fit bounds)
    uint64_t nonZeroSampleCount = 0;  // samples with radiance > 0 since creation (split rule)
    uint32_t depth = 0;               // depth of the leaf in the kd-tree (root 0)
    RegionFitState fit;               // mixture, sufficient statistics, reference point
};

struct FieldUpdateReport {
    uint32_t iteration = 0;            // 1 for the first update
    uint64_t samplesUsed = 0;          // valid samples that entered this update
    SampleRejectionCounts rejected;    // samples refused by addSamples since the last update
    uint32_t regionsSplit = 0;         // leaves split in this update
    uint32_t regionsFitted = 0;        // regions whose fit ran (incremental: touched regions)
    uint32_t regionsUpdated = 0;       // fits that changed a mixture (FitReport::updated)
    bool refitted = false;             // exponential scheme: a refit from scratch happened
    uint64_t keptSamples = 0;          // exponential scheme: samples kept for the next refit
    size_t regionCount = 0;            // leaves after the update
    size_t validRegionCount = 0;       // leaves with a fitted mixture
    double averageLobeCount = 0.0;     // mean lobe count over the valid leaves
};

// Which implementation of the mixture kernels (warp, cosine/BSDF products, pdf) a query uses
// (results agree within 1e-6 rel.): Simd = the dispatching kernels of vmm_math.h, i.e. those of
// activeSimdLevel() (vmm_simd_level.h; SimdLevel::Scalar makes them the scalar references);
// ScalarReference = always the *Scalar functions.
enum class MixtureKernels { Simd, ScalarReference };

// The guiding distribution at one point: the region's mixture warped to the point (Eq. 31-32),
// optionally multiplied by a clamped cosine or a BSDF approximation (Eq. 4 right, Eq. 5).
// A small value object (one VMFMixture and its lobes' normalisations), cheap to keep per path
// vertex.
class GuidingDistribution {
public:
    // The current mixture (normalised weights, lobes at the query point).
    const VMFMixture& mixture() const { return mixture_; }
    uint32_t regionIndex() const { return regionIndex_; }

    // Replaces the mixture by its normalised product with the clamped-cosine lobe around
    // `normal` (unit, on the sampled side).
    void applyCosineProduct(const glm::vec3& normal);
    // Replaces the mixture by its normalised product with the two-lobe BSDF approximation.
    void applyBsdfProduct(const BsdfApproximation& bsdf);

    // Draws a direction; u: three uniforms in [0, 1). Returns a unit vector whose density is
    // pdf(result).
    glm::vec3 sample(const glm::vec3& u) const;
    // Density per steradian of `direction` (unit) under the current mixture.
    float pdf(const glm::vec3& direction) const;

private:
    friend class Field;
    void ensureNormalizations() const;
    VMFMixture mixture_{};
    // C(kappa_k) of mixture_'s lanes for the products and pdf() (SIMD kernels only): the
    // region's (findDistribution), then the product's.
    mutable LobeNormalizations normalizations_;
    mutable bool hasNormalizations_ = false;
    uint32_t regionIndex_ = 0;
    MixtureKernels kernels_ = MixtureKernels::Simd;
};

class Field {
public:
    // sceneBounds: box of the scene (the root cell; samples outside still go to the nearest
    // leaf). config: all knobs; throws std::invalid_argument on invalid values (naming them).
    Field(const PositionBounds& sceneBounds, const FieldConfig& config);
    ~Field();
    Field(Field&&) noexcept;
    Field& operator=(Field&&) noexcept;

    // Queues a batch for the next update(). Invalid samples (classifyTrainingSample) are
    // counted per reason and dropped here; they never reach a fit.
    void addSamples(std::span<const TrainingSample> samples);

    // Frees the buffers updates keep between iterations (the queue's capacity and the work
    // arrays; the next update allocates them again): for a renderer when training has ended.
    void releaseWorkBuffers();

    // One training iteration on everything queued since the last update (see the file comment).
    // With no queued sample it only advances the iteration counter.
    FieldUpdateReport update();

    // Finds the region containing `position` and writes its mixture warped to `position` into
    // `distribution`. Returns false (distribution untouched) when that region has no fitted
    // mixture yet; the caller should then sample the BSDF only.
    bool findDistribution(const glm::vec3& position, GuidingDistribution& distribution,
                          MixtureKernels kernels = MixtureKernels::Simd) const;

    // pdf of the plain warped mixture at (position, direction); 0 where no mixture is fitted.
    float pdf(const glm::vec3& position, const glm::vec3& direction) const;

    const FieldConfig& config() const { return config_; }
    const PositionBounds& sceneBounds() const { return sceneBounds_; }
    const KdTree& tree() const { return tree_; }
    const std::vector<FieldRegion>& regions() const { return regions_; }
    uint32_t iteration() const { return iteration_; }
    // Samples refused by addSamples over the field's lifetime, per reason.
    const SampleRejectionCounts& totalRejected() const { return totalRejected_; }

    // Bytes held by the tree and the regions (mixtures, statistics).
    size_t fieldMemoryBytes() const;
    // Bytes held by sample buffers (the queued samples, the exponential scheme's kept samples).
    size_t sampleBufferBytes() const;
    // Bytes the updates keep between iterations for their work: the queue's capacity beyond
    // its samples and the work arrays (bounded by what the largest batch needed; freed by
    // releaseWorkBuffers).
    size_t workBufferBytes() const;

    // State for save/load (field_io.h): everything that determines future results.
    struct PersistentState {
        uint32_t iteration = 0;
        uint64_t nextRefitSampleCount = 0;        // exponential scheme
        std::vector<TrainingSample> keptSamples;  // exponential scheme
        std::vector<TrainingSample> queuedSamples;
        SampleRejectionCounts pendingRejected;
        SampleRejectionCounts totalRejected;
    };
    PersistentState persistentState() const;
    // Rebuilds a field from saved parts. Throws std::invalid_argument if they are inconsistent.
    static Field fromParts(const PositionBounds& sceneBounds, const FieldConfig& config,
                           std::vector<KdNode> nodes, std::vector<FieldRegion> regions,
                           PersistentState state);

private:
    void refreshRegionNormalizations();
    void accumulateAndSubdivide(std::span<const TrainingSample> samples,
                                std::vector<uint32_t>& regionOfSample, FieldUpdateReport& report);
    // A leaf's subdivision in one update, planned apart from the field (in parallel with the
    // other leaves') and applied in order: nodes are numbered within the plan (0: the leaf).
    struct PlannedSplit {
        uint32_t node = 0;  // the node split
        SplitPlane plane;
        uint32_t leftNode = 0, rightNode = 0;
        FieldRegion left, right;  // the children as the split leaves them
    };
    struct SubdivisionPlan {
        uint32_t nodeCount = 0;
        std::vector<PlannedSplit> splits;  // depth first: a split before its children's
        std::vector<std::pair<uint32_t, std::vector<uint32_t>>> leaves;  // node, its slots
    };
    // The batch's positions in region order (a region's samples are one range of slots).
    struct SortedBatchPositions {
        std::span<const glm::vec3> positions;
        std::span<const uint8_t> nonZero;  // 1: the sample's radiance is > 0
    };
    void planSubdivision(const FieldRegion& parent, uint32_t node, std::vector<uint32_t>& slots,
                         const SortedBatchPositions& batch, SubdivisionPlan& plan) const;
    // order[slot]: the batch index of the sample in `slot`.
    void applySubdivision(uint32_t region, SubdivisionPlan& plan,
                          const std::vector<uint32_t>& order,
                          std::vector<uint32_t>& regionOfSample, FieldUpdateReport& report);
    // update()'s work arrays, kept from one update to the next so that an update of a batch
    // no larger than an earlier one allocates nothing (fresh pages cost page faults, which
    // serialise the threads: 40% of a one-region update). No content outlives an update.
    struct UpdateScratch {
        std::vector<uint32_t> regionOfSample, offsets, order, slotOfSample, fitRegionOfSample;
        std::vector<glm::vec3> positions;  // region-ordered positions, then splatted ones
        std::vector<uint8_t> nonZero, accepted;
        std::vector<TrainingSample> sorted;
        // One prepared batch per fit running at a time (fit_batch.h).
        std::mutex mutex;
        std::vector<std::unique_ptr<PreparedBatch>> preparedBatches;
        std::unique_ptr<PreparedBatch> acquirePreparedBatch();
        void releasePreparedBatch(std::unique_ptr<PreparedBatch> batch);
    };

    void fitRegions(std::span<const TrainingSample> samples,
                    const std::vector<uint32_t>& regionOfSample, uint64_t splatSeed,
                    bool fromScratch, FieldUpdateReport& report);

    FieldConfig config_;
    PositionBounds sceneBounds_;
    KdTree tree_;
    std::vector<FieldRegion> regions_;
    std::vector<uint32_t> leafNodeOfRegion_;  // kd-tree leaf node of every region
    // C(kappa_k) of every region's mixture (findDistribution hands them on: the warp keeps
    // kappa), computed after each update with the SIMD level recorded here.
    std::vector<LobeNormalizations> regionNormalizations_;
    SimdLevel normalizationsLevel_ = SimdLevel::Scalar;
    uint32_t iteration_ = 0;
    std::vector<TrainingSample> queued_;  // keeps its capacity between updates
    std::unique_ptr<UpdateScratch> scratch_;
    std::vector<TrainingSample> kept_;  // exponential scheme
    uint64_t nextRefitSampleCount_ = 0;
    SampleRejectionCounts pendingRejected_;
    SampleRejectionCounts totalRejected_;
    std::unique_ptr<ThreadPool> pool_;
};

// Checks a configuration; returns an empty string when valid, otherwise what is wrong.
std::string validateFieldConfig(const FieldConfig& config);

}  // namespace guiding
