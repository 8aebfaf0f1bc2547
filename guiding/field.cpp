#include "guiding/field.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "guiding/fit_estep.h"
#include "guiding/seed_hash.h"
#include "guiding/spatial_splatting.h"
#include "guiding/thread_pool.h"

namespace guiding {

namespace {

constexpr size_t kSampleGrain = 8192;  // samples per parallel work item

// Seeds of the random decisions of one iteration, separated by purpose.
uint64_t splattingSeed(uint64_t seed, uint32_t iteration) {
    return combineSeed(combineSeed(seed, 0x5B1A7ull), iteration);
}
uint64_t regionFitSeed(uint64_t seed, uint32_t iteration, uint32_t region) {
    return combineSeed(combineSeed(combineSeed(seed, 0xF17ull), iteration), region);
}

// Box passed to the fit for the merge-check points (Sec. 5): where the region's samples were
// seen; the cell (clipped to the scene) when no sample was seen yet.
RegionBounds fitBoundsOf(const FieldRegion& region) {
    const PositionBounds& box = region.positions.bounds().empty() ? region.cell
                                                                  : region.positions.bounds();
    return RegionBounds{box.lower, box.upper};
}

// Stable counting sort of sample indices by region: the samples of region r are
// order[offsets[r] .. offsets[r+1]) in increasing index order.
void groupByRegion(const std::vector<uint32_t>& regionOfSample, size_t regionCount,
                   std::vector<uint32_t>& offsets, std::vector<uint32_t>& order) {
    offsets.assign(regionCount + 1, 0);
    for (uint32_t region : regionOfSample) ++offsets[region + 1];
    for (size_t r = 0; r < regionCount; ++r) offsets[r + 1] += offsets[r];
    order.resize(regionOfSample.size());
    std::vector<uint32_t> cursor(offsets.begin(), offsets.end() - 1);
    for (size_t i = 0; i < regionOfSample.size(); ++i)
        order[cursor[regionOfSample[i]]++] = static_cast<uint32_t>(i);
}

std::vector<uint32_t> regionsWithSamples(const std::vector<uint32_t>& offsets) {
    std::vector<uint32_t> touched;
    for (size_t r = 0; r + 1 < offsets.size(); ++r)
        if (offsets[r + 1] > offsets[r]) touched.push_back(static_cast<uint32_t>(r));
    return touched;
}

void addPositions(FieldRegion& region, std::span<const TrainingSample> samples,
                  std::span<const uint32_t> indices) {
    std::vector<glm::vec3> positions;
    positions.reserve(indices.size());
    uint64_t nonZero = 0;
    for (uint32_t index : indices) {
        positions.push_back(samples[index].position);
        nonZero += samples[index].radiance > 0.0f ? 1 : 0;
    }
    region.positions.addBatch(positions);
    region.nonZeroSampleCount += nonZero;
}

bool finiteBounds(const PositionBounds& bounds) {
    for (int axis = 0; axis < 3; ++axis)
        if (!std::isfinite(bounds.lower[axis]) || !std::isfinite(bounds.upper[axis]) ||
            bounds.lower[axis] > bounds.upper[axis])
            return false;
    return true;
}

}  // namespace

std::string validateFieldConfig(const FieldConfig& config) {
    if (config.splitSampleThreshold < 1) return "splitSampleThreshold must be >= 1";
    if (config.maxTreeDepth > 128)
        return "maxTreeDepth " + std::to_string(config.maxTreeDepth) + " exceeds 128";
    if (!std::isfinite(config.splattingRelativeSize) || config.splattingRelativeSize < 0.0f)
        return "splattingRelativeSize " + std::to_string(config.splattingRelativeSize) +
               " must be finite and >= 0";
    if (config.scheme != TrainingScheme::Incremental &&
        config.scheme != TrainingScheme::Exponential)
        return "unknown training scheme " + std::to_string(static_cast<uint32_t>(config.scheme));
    if (config.threads < 0) return "threads " + std::to_string(config.threads) + " must be >= 0";
    const FitConfig& fit = config.fit;
    if (fit.maxLobes < 1 || fit.maxLobes > kMaxLobes)
        return "fit.maxLobes " + std::to_string(fit.maxLobes) + " outside [1, " +
               std::to_string(kMaxLobes) + "]";
    if (fit.initialLobes < 1 || fit.initialLobes > fit.maxLobes)
        return "fit.initialLobes " + std::to_string(fit.initialLobes) + " outside [1, maxLobes]";
    if (!(fit.subdivisionDecay >= 0.0f && fit.subdivisionDecay <= 1.0f))
        return "fit.subdivisionDecay " + std::to_string(fit.subdivisionDecay) +
               " outside [0, 1]";
    if (!(fit.weightPrior >= 0.0f && fit.weightPrior <= 1.0f))
        return "fit.weightPrior " + std::to_string(fit.weightPrior) + " outside [0, 1]";
    if (!std::isfinite(fit.splitSignificance) || fit.splitSignificance < 0.0f)
        return "fit.splitSignificance " + std::to_string(fit.splitSignificance) +
               " must be finite and >= 0";
    return {};
}

// ---------------------------------------------------------------------------------------------
void GuidingDistribution::applyCosineProduct(const glm::vec3& normal) {
    if (kernels_ == MixtureKernels::ScalarReference) {
        mixture_ = productWithCosineScalar(mixture_, normal);
        return;
    }
    ensureNormalizations();
    productWithCosineInto(mixture_, normalizations_, normal, mixture_, normalizations_);
}

void GuidingDistribution::applyBsdfProduct(const BsdfApproximation& bsdf) {
    if (kernels_ == MixtureKernels::ScalarReference) {
        mixture_ = productWithBsdfApproximationScalar(mixture_, bsdf);
        return;
    }
    ensureNormalizations();
    // Each lobe gives two product lobes: not formed in place.
    const VMFMixture factor = mixture_;
    const LobeNormalizations factorNormalizations = normalizations_;
    productWithBsdfApproximationInto(factor, factorNormalizations, bsdf, mixture_,
                                     normalizations_);
}

glm::vec3 GuidingDistribution::sample(const glm::vec3& u) const {
    return sampleMixture(mixture_, u);
}

float GuidingDistribution::pdf(const glm::vec3& direction) const {
    if (kernels_ == MixtureKernels::ScalarReference) return mixturePdfScalar(mixture_, direction);
    ensureNormalizations();
    return mixturePdf(mixture_, normalizations_, direction);
}

void GuidingDistribution::ensureNormalizations() const {
    if (hasNormalizations_) return;
    mixtureNormalizations(mixture_, normalizations_);
    hasNormalizations_ = true;
}

// ---------------------------------------------------------------------------------------------
Field::Field(const PositionBounds& sceneBounds, const FieldConfig& config)
    : config_(config), sceneBounds_(sceneBounds) {
    const std::string problem = validateFieldConfig(config);
    if (!problem.empty()) throw std::invalid_argument("FieldConfig: " + problem);
    if (!finiteBounds(sceneBounds))
        throw std::invalid_argument("Field: scene bounds must be finite with lower <= upper");
    FieldRegion root;
    root.cell = sceneBounds;
    regions_.push_back(std::move(root));
    leafNodeOfRegion_.push_back(0);
    refreshRegionNormalizations();
    nextRefitSampleCount_ = 0;
    pool_ = std::make_unique<ThreadPool>(config.threads);
}

Field::~Field() = default;
Field::Field(Field&&) noexcept = default;
Field& Field::operator=(Field&&) noexcept = default;

void Field::addSamples(std::span<const TrainingSample> samples) {
    queued_.reserve(queued_.size() + samples.size());
    for (const TrainingSample& sample : samples) {
        const SampleRejection reason = classifyTrainingSample(sample);
        if (reason == SampleRejection::None) {
            queued_.push_back(sample);
        } else {
            pendingRejected_.add(reason);
            totalRejected_.add(reason);
        }
    }
}

FieldUpdateReport Field::update() {
    FieldUpdateReport report;
    report.iteration = ++iteration_;
    report.rejected = pendingRejected_;
    pendingRejected_ = {};
    std::vector<TrainingSample> batch;
    batch.swap(queued_);
    report.samplesUsed = batch.size();

    std::vector<uint32_t> regionOfSample;
    accumulateAndSubdivide(batch, regionOfSample, report);

    if (config_.scheme == TrainingScheme::Incremental) {
        fitRegions(batch, regionOfSample, splattingSeed(config_.seed, iteration_), false, report);
    } else {
        kept_.insert(kept_.end(), batch.begin(), batch.end());
        if (!kept_.empty() && kept_.size() >= nextRefitSampleCount_) {
            std::vector<uint32_t> regionOfKept(kept_.size());
            pool_->parallelForRanges(kept_.size(), kSampleGrain, [&](size_t begin, size_t end) {
                for (size_t i = begin; i < end; ++i)
                    regionOfKept[i] = tree_.findRegion(kept_[i].position);
            });
            fitRegions(kept_, regionOfKept, splattingSeed(config_.seed, iteration_), true,
                       report);
            report.refitted = true;
            nextRefitSampleCount_ = 2 * static_cast<uint64_t>(kept_.size());
            std::vector<TrainingSample>().swap(kept_);
        }
        report.keptSamples = kept_.size();
    }

    refreshRegionNormalizations();
    report.regionCount = regions_.size();
    uint64_t lobeSum = 0;
    for (const FieldRegion& region : regions_) {
        if (!region.fit.valid) continue;
        ++report.validRegionCount;
        lobeSum += static_cast<uint64_t>(region.fit.mixture.lobeCount);
    }
    report.averageLobeCount =
        report.validRegionCount ? double(lobeSum) / double(report.validRegionCount) : 0.0;
    return report;
}

void Field::accumulateAndSubdivide(std::span<const TrainingSample> samples,
                                   std::vector<uint32_t>& regionOfSample,
                                   FieldUpdateReport& report) {
    // 1. Partition the batch into the current leaves.
    regionOfSample.resize(samples.size());
    pool_->parallelForRanges(samples.size(), kSampleGrain, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i)
            regionOfSample[i] = tree_.findRegion(samples[i].position);
    });
    std::vector<uint32_t> offsets, order;
    groupByRegion(regionOfSample, regions_.size(), offsets, order);
    const std::vector<uint32_t> touched = regionsWithSamples(offsets);

    // 2. Position statistics of every touched leaf (Sec. 5); a region seen for the first time
    //    gets its reference point p (Eq. 31-33) at the mean of its samples.
    pool_->parallelFor(touched.size(), [&](size_t t) {
        FieldRegion& region = regions_[touched[t]];
        const std::span<const uint32_t> indices(order.data() + offsets[touched[t]],
                                                offsets[touched[t] + 1] - offsets[touched[t]]);
        addPositions(region, samples, indices);
        if (region.fit.mixture.lobeCount == 0)
            initializeRegion(region.fit, config_.fit, glm::vec3(region.positions.mean()));
    });

    // 3. Subdivide, sequentially in region order so that region ids do not depend on threads.
    for (uint32_t region : touched) {
        std::vector<uint32_t> indices(order.begin() + offsets[region],
                                      order.begin() + offsets[region + 1]);
        subdivideRecursively(region, indices, samples, regionOfSample, report);
    }
}

void Field::subdivideRecursively(uint32_t regionIndex, std::vector<uint32_t>& sampleIndices,
                                 std::span<const TrainingSample> samples,
                                 std::vector<uint32_t>& regionOfSample,
                                 FieldUpdateReport& report) {
    const FieldRegion& parent = regions_[regionIndex];
    if (parent.nonZeroSampleCount < config_.splitSampleThreshold) return;
    if (parent.depth >= config_.maxTreeDepth) return;
    // Sec. 5: split at the mean position along the axis of largest variance.
    const std::optional<SplitPlane> plane = chooseSplitPlane(parent.positions);
    if (!plane) return;

    // Children inherit the parent's mixture with decayed statistics (Eq. 30).
    FieldRegion left, right;
    left.depth = right.depth = parent.depth + 1;
    // Cells split at the plane, clamped to the parent's cell (samples outside the scene bounds
    // can put the plane outside it; the cells then stay valid, one of them flat).
    left.cell = right.cell = parent.cell;
    const float cut = std::clamp(plane->position, parent.cell.lower[plane->axis],
                                 parent.cell.upper[plane->axis]);
    left.cell.upper[plane->axis] = cut;
    right.cell.lower[plane->axis] = cut;
    left.fit = parent.fit;
    decayRegionStatistics(left.fit, config_.fit.subdivisionDecay);
    right.fit = left.fit;

    // The batch's samples of the parent start the children's position statistics.
    std::vector<uint32_t> leftIndices, rightIndices;
    for (uint32_t index : sampleIndices) {
        const bool goesLeft = samples[index].position[plane->axis] < plane->position;
        (goesLeft ? leftIndices : rightIndices).push_back(index);
    }
    std::vector<uint32_t>().swap(sampleIndices);
    addPositions(left, samples, leftIndices);
    addPositions(right, samples, rightIndices);
    // Each child's reference point moves to the mean of its samples (lobes warped, Eq. 32).
    if (left.positions.count() > 0)
        moveReferencePoint(left.fit, glm::vec3(left.positions.mean()));
    if (right.positions.count() > 0)
        moveReferencePoint(right.fit, glm::vec3(right.positions.mean()));

    const auto rightIndex = static_cast<uint32_t>(regions_.size());
    const uint32_t leftNode =
        tree_.splitLeaf(leafNodeOfRegion_[regionIndex], *plane, regionIndex, rightIndex);
    regions_[regionIndex] = std::move(left);
    regions_.push_back(std::move(right));
    leafNodeOfRegion_[regionIndex] = leftNode;
    leafNodeOfRegion_.push_back(leftNode + 1);
    for (uint32_t index : rightIndices) regionOfSample[index] = rightIndex;
    ++report.regionsSplit;

    subdivideRecursively(regionIndex, leftIndices, samples, regionOfSample, report);
    subdivideRecursively(rightIndex, rightIndices, samples, regionOfSample, report);
}

void Field::fitRegions(std::span<const TrainingSample> samples,
                       const std::vector<uint32_t>& regionOfSample, uint64_t splatSeed,
                       bool fromScratch, FieldUpdateReport& report) {
    // Spatial splatting (Sec. 5): each sample moves within the ellipsoid of the region it was
    // taken in and is fitted by the region it lands in.
    std::vector<uint32_t> fitRegionOfSample(samples.size());
    std::vector<glm::vec3> fitPosition(samples.size());
    const bool splat = config_.spatialSplatting && config_.splattingRelativeSize > 0.0f;
    // A splatted sample that stays in the box its region receives needs no tree walk (most
    // do: the ellipsoid is a fraction of the region's extent); the box test is exact.
    const std::vector<RoutingBox> routingBoxes =
        splat ? tree_.regionRoutingBoxes() : std::vector<RoutingBox>{};
    pool_->parallelForRanges(samples.size(), kSampleGrain, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            if (!splat) {
                fitPosition[i] = samples[i].position;
                fitRegionOfSample[i] = regionOfSample[i];
                continue;
            }
            const uint32_t region = regionOfSample[i];
            const glm::vec3 semiAxes =
                splattingSemiAxes(regions_[region].positions.bounds(), config_.splattingRelativeSize);
            fitPosition[i] = splatPosition(samples[i].position, semiAxes, splatSeed, i);
            fitRegionOfSample[i] = routingBoxes[region].contains(fitPosition[i])
                                       ? region
                                       : tree_.findRegion(fitPosition[i]);
        }
    });
    std::vector<uint32_t> offsets, order;
    groupByRegion(fitRegionOfSample, regions_.size(), offsets, order);
    std::vector<uint32_t>().swap(fitRegionOfSample);
    std::vector<TrainingSample> sorted(samples.size());
    pool_->parallelForRanges(samples.size(), kSampleGrain, [&](size_t begin, size_t end) {
        for (size_t slot = begin; slot < end; ++slot) {
            sorted[slot] = samples[order[slot]];
            sorted[slot].position = fitPosition[order[slot]];
        }
    });
    std::vector<glm::vec3>().swap(fitPosition);

    // Fit every touched region; each fit is keyed by (seed, iteration, region). Regions are
    // fitted in parallel, except those holding a large share of the samples: they would leave
    // the other threads idle (the first update has one region), so they are fitted one after
    // another with their E-steps' sample chunks spread over the pool. Both give the same
    // result (the E-step splits its work the same way on any number of threads).
    const std::vector<uint32_t> touched = regionsWithSamples(offsets);
    std::vector<uint8_t> updated(touched.size(), 0);
    auto fitTouched = [&](size_t t, const ChunkParallelFor& parallelFor) {
        const uint32_t regionIndex = touched[t];
        FieldRegion& region = regions_[regionIndex];
        const std::span<const TrainingSample> regionSamples(
            sorted.data() + offsets[regionIndex], offsets[regionIndex + 1] - offsets[regionIndex]);
        const RegionBounds bounds = fitBoundsOf(region);
        const uint64_t seed = regionFitSeed(config_.seed, iteration_, regionIndex);
        if (region.fit.mixture.lobeCount == 0) {
            // A region that received only splatted samples so far.
            const glm::vec3 center = 0.5f * (bounds.lower + bounds.upper);
            initializeRegion(region.fit, config_.fit, center);
        }
        const FitReport fitReport =
            fromScratch ? fitRegionBatch(region.fit, regionSamples, bounds, config_.fit, seed,
                                         parallelFor)
                        : updateRegionIncremental(region.fit, regionSamples, bounds, config_.fit,
                                                  seed, parallelFor);
        updated[t] = fitReport.updated ? 1 : 0;
    };
    const int threads = pool_->threadCount();
    std::vector<size_t> alone, together;
    for (size_t t = 0; t < touched.size(); ++t) {
        const size_t count = offsets[touched[t] + 1] - offsets[touched[t]];
        const bool large = threads > 1 && count >= 2 * kEStepChunkSize &&
                           count * 2 * static_cast<size_t>(threads) > samples.size();
        (large ? alone : together).push_back(t);
    }
    const ChunkParallelFor poolFor = [this](size_t count,
                                            const std::function<void(size_t)>& body) {
        pool_->parallelFor(count, body);
    };
    for (size_t t : alone) fitTouched(t, poolFor);
    pool_->parallelFor(together.size(), [&](size_t i) { fitTouched(together[i], {}); });
    report.regionsFitted += static_cast<uint32_t>(touched.size());
    for (uint8_t flag : updated) report.regionsUpdated += flag;
}

// ---------------------------------------------------------------------------------------------
bool Field::findDistribution(const glm::vec3& position, GuidingDistribution& distribution,
                             MixtureKernels kernels) const {
    const uint32_t regionIndex = tree_.findRegion(position);
    const RegionFitState& fit = regions_[regionIndex].fit;
    if (!fit.valid) return false;
    // Eq. 31-32: lobes fitted at the reference point, warped to the query point.
    if (!config_.fit.parallax) {
        distribution.mixture_ = fit.mixture;
    } else if (kernels == MixtureKernels::Simd) {
        warpMixtureInto(fit.mixture, fit.referencePoint, position, distribution.mixture_);
    } else {
        distribution.mixture_ = warpMixtureScalar(fit.mixture, fit.referencePoint, position);
    }
    // The warp leaves every kappa as it is: the region's C(kappa_k), where they were computed
    // with the kernels now active.
    distribution.hasNormalizations_ =
        kernels == MixtureKernels::Simd && normalizationsLevel_ == activeSimdLevel();
    if (distribution.hasNormalizations_)
        distribution.normalizations_ = regionNormalizations_[regionIndex];
    distribution.regionIndex_ = regionIndex;
    distribution.kernels_ = kernels;
    return true;
}

float Field::pdf(const glm::vec3& position, const glm::vec3& direction) const {
    GuidingDistribution distribution;
    if (!findDistribution(position, distribution)) return 0.0f;
    return distribution.pdf(direction);
}

size_t Field::fieldMemoryBytes() const {
    return sizeof(Field) + tree_.nodes().capacity() * sizeof(KdNode) +
           regions_.capacity() * sizeof(FieldRegion) +
           regionNormalizations_.capacity() * sizeof(LobeNormalizations) +
           leafNodeOfRegion_.capacity() * sizeof(uint32_t);
}

size_t Field::sampleBufferBytes() const {
    return (queued_.capacity() + kept_.capacity()) * sizeof(TrainingSample);
}

Field::PersistentState Field::persistentState() const {
    PersistentState state;
    state.iteration = iteration_;
    state.nextRefitSampleCount = nextRefitSampleCount_;
    state.keptSamples = kept_;
    state.queuedSamples = queued_;
    state.pendingRejected = pendingRejected_;
    state.totalRejected = totalRejected_;
    return state;
}

Field Field::fromParts(const PositionBounds& sceneBounds, const FieldConfig& config,
                       std::vector<KdNode> nodes, std::vector<FieldRegion> regions,
                       PersistentState state) {
    Field field(sceneBounds, config);
    if (regions.empty()) throw std::invalid_argument("field: no regions");
    field.tree_.setNodes(std::move(nodes), static_cast<uint32_t>(regions.size()));
    field.regions_ = std::move(regions);
    field.leafNodeOfRegion_.assign(field.regions_.size(), 0);
    const std::vector<KdNode>& treeNodes = field.tree_.nodes();
    for (size_t node = 0; node < treeNodes.size(); ++node)
        if (treeNodes[node].isLeaf())
            field.leafNodeOfRegion_[treeNodes[node].payload] = static_cast<uint32_t>(node);
    field.iteration_ = state.iteration;
    field.nextRefitSampleCount_ = state.nextRefitSampleCount;
    field.kept_ = std::move(state.keptSamples);
    field.queued_ = std::move(state.queuedSamples);
    field.pendingRejected_ = state.pendingRejected;
    field.totalRejected_ = state.totalRejected;
    field.refreshRegionNormalizations();
    return field;
}

void Field::refreshRegionNormalizations() {
    regionNormalizations_.resize(regions_.size());
    for (size_t region = 0; region < regions_.size(); ++region)
        mixtureNormalizations(regions_[region].fit.mixture, regionNormalizations_[region]);
    normalizationsLevel_ = activeSimdLevel();
}

}  // namespace guiding
