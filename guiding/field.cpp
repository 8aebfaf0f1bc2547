#include "guiding/field.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "guiding/fit_batch.h"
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

// Stable counting sort of sample indices by region: sample i sits at slotOfSample[i], the
// samples of region r at the slots offsets[r] .. offsets[r+1] in increasing index order, and
// (when `order` is given) order[slotOfSample[i]] == i.
void groupByRegion(const std::vector<uint32_t>& regionOfSample, size_t regionCount,
                   std::vector<uint32_t>& offsets, std::vector<uint32_t>& slotOfSample,
                   std::vector<uint32_t>* order) {
    offsets.assign(regionCount + 1, 0);
    for (uint32_t region : regionOfSample) ++offsets[region + 1];
    for (size_t r = 0; r < regionCount; ++r) offsets[r + 1] += offsets[r];
    slotOfSample.resize(regionOfSample.size());
    if (order) order->resize(regionOfSample.size());
    std::vector<uint32_t> cursor(offsets.begin(), offsets.end() - 1);
    for (size_t i = 0; i < regionOfSample.size(); ++i) {
        const uint32_t slot = cursor[regionOfSample[i]]++;
        slotOfSample[i] = slot;
        if (order) (*order)[slot] = static_cast<uint32_t>(i);
    }
}

std::vector<uint32_t> regionsWithSamples(const std::vector<uint32_t>& offsets) {
    std::vector<uint32_t> touched;
    for (size_t r = 0; r + 1 < offsets.size(); ++r)
        if (offsets[r + 1] > offsets[r]) touched.push_back(static_cast<uint32_t>(r));
    return touched;
}

// The batch's positions of a region (and whether each sample's radiance is non-zero) join its
// position statistics.
void addPositions(FieldRegion& region, std::span<const glm::vec3> positions,
                  std::span<const uint8_t> nonZero) {
    region.positions.addBatch(positions);
    uint64_t nonZeroCount = 0;
    for (uint8_t flag : nonZero) nonZeroCount += flag;
    region.nonZeroSampleCount += nonZeroCount;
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
    if (fit.incrementalEmSteps < 0 || fit.incrementalEmSteps > fit.maxEmIterations)
        return "fit.incrementalEmSteps " + std::to_string(fit.incrementalEmSteps) +
               " outside [0, maxEmIterations]";
    if (!(fit.pruneShare >= 0.0f && fit.pruneShare < 1.0f))
        return "fit.pruneShare " + std::to_string(fit.pruneShare) + " outside [0, 1)";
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
    // Classified in parallel, chunk by chunk, then the valid samples of each chunk are copied
    // to the chunk's prefix offset: the same queue, in input order, on any number of threads.
    const size_t chunkCount = (samples.size() + kSampleGrain - 1) / kSampleGrain;
    if (!scratch_) scratch_ = std::make_unique<UpdateScratch>();
    std::vector<SampleRejectionCounts> chunkRejected(chunkCount);
    std::vector<uint8_t>& accepted = scratch_->accepted;
    accepted.resize(samples.size());
    pool_->parallelFor(chunkCount, [&](size_t chunk) {
        const size_t end = std::min(samples.size(), (chunk + 1) * kSampleGrain);
        for (size_t i = chunk * kSampleGrain; i < end; ++i) {
            const SampleRejection reason = classifyTrainingSample(samples[i]);
            accepted[i] = reason == SampleRejection::None ? 1 : 0;
            chunkRejected[chunk].add(reason);
        }
    });
    std::vector<size_t> chunkOffset(chunkCount + 1, queued_.size());
    for (size_t chunk = 0; chunk < chunkCount; ++chunk) {
        const size_t rejected = chunkRejected[chunk].total();
        const size_t size = std::min(samples.size(), (chunk + 1) * kSampleGrain) - chunk * kSampleGrain;
        chunkOffset[chunk + 1] = chunkOffset[chunk] + (size - rejected);
        pendingRejected_.add(chunkRejected[chunk]);
        totalRejected_.add(chunkRejected[chunk]);
    }
    queued_.resize(chunkOffset[chunkCount]);
    pool_->parallelFor(chunkCount, [&](size_t chunk) {
        const size_t end = std::min(samples.size(), (chunk + 1) * kSampleGrain);
        size_t slot = chunkOffset[chunk];
        for (size_t i = chunk * kSampleGrain; i < end; ++i)
            if (accepted[i]) queued_[slot++] = samples[i];
    });
}

FieldUpdateReport Field::update() {
    FieldUpdateReport report;
    report.iteration = ++iteration_;
    report.rejected = pendingRejected_;
    pendingRejected_ = {};
    if (!scratch_) scratch_ = std::make_unique<UpdateScratch>();
    std::vector<TrainingSample> batch;
    batch.swap(queued_);
    report.samplesUsed = batch.size();

    std::vector<uint32_t>& regionOfSample = scratch_->regionOfSample;
    accumulateAndSubdivide(batch, regionOfSample, report);

    if (config_.scheme == TrainingScheme::Incremental) {
        fitRegions(batch, regionOfSample, splattingSeed(config_.seed, iteration_), false, report);
    } else {
        kept_.insert(kept_.end(), batch.begin(), batch.end());
        if (!kept_.empty() && kept_.size() >= nextRefitSampleCount_) {
            std::vector<uint32_t> regionOfKept(kept_.size());
            pool_->parallelForRanges(kept_.size(), kSampleGrain, [&](size_t begin, size_t end) {
                tree_.findRegions(
                    end - begin, [&](size_t i) { return kept_[begin + i].position; },
                    regionOfKept.data() + begin);
            });
            fitRegions(kept_, regionOfKept, splattingSeed(config_.seed, iteration_), true,
                       report);
            report.refitted = true;
            nextRefitSampleCount_ = 2 * static_cast<uint64_t>(kept_.size());
            std::vector<TrainingSample>().swap(kept_);
        }
        report.keptSamples = kept_.size();
    }
    // The queue keeps its capacity for the next iteration's samples.
    batch.clear();
    queued_.swap(batch);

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
        tree_.findRegions(
            end - begin, [&](size_t i) { return samples[begin + i].position; },
            regionOfSample.data() + begin);
    });
    std::vector<uint32_t>& offsets = scratch_->offsets;
    std::vector<uint32_t>& order = scratch_->order;
    std::vector<uint32_t>& slotOfSample = scratch_->slotOfSample;
    groupByRegion(regionOfSample, regions_.size(), offsets, slotOfSample, &order);
    const std::vector<uint32_t> touched = regionsWithSamples(offsets);
    // The positions and non-zero flags in region order, written by a scatter (sequential
    // reads): each region's are one contiguous range, in sample order.
    std::vector<glm::vec3>& sortedPositions = scratch_->positions;
    std::vector<uint8_t>& sortedNonZero = scratch_->nonZero;
    sortedPositions.resize(samples.size());
    sortedNonZero.resize(samples.size());
    pool_->parallelForRanges(samples.size(), kSampleGrain, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            sortedPositions[slotOfSample[i]] = samples[i].position;
            sortedNonZero[slotOfSample[i]] = samples[i].radiance > 0.0f ? 1 : 0;
        }
    });

    // 2. Position statistics of every touched leaf (Sec. 5); a region seen for the first time
    //    gets its reference point p (Eq. 31-33) at the mean of its samples.
    pool_->parallelFor(touched.size(), [&](size_t t) {
        const uint32_t r = touched[t];
        FieldRegion& region = regions_[r];
        const size_t count = offsets[r + 1] - offsets[r];
        addPositions(region, std::span(sortedPositions).subspan(offsets[r], count),
                     std::span(sortedNonZero).subspan(offsets[r], count));
        if (region.fit.mixture.lobeCount == 0)
            initializeRegion(region.fit, config_.fit, glm::vec3(region.positions.mean()));
    });

    // 3. Subdivide (Sec. 5). Each leaf that gathered enough samples is planned on its own, in
    //    parallel (its splits and their children, the planes from its statistics alone); the
    //    plans are applied sequentially in region order, each split in depth-first order, so
    //    the region ids and tree nodes do not depend on the number of threads.
    std::vector<uint32_t> candidates;
    for (uint32_t region : touched)
        if (regions_[region].nonZeroSampleCount >= config_.splitSampleThreshold)
            candidates.push_back(region);
    std::vector<SubdivisionPlan> plans(candidates.size());
    const SortedBatchPositions sorted{sortedPositions, sortedNonZero};
    pool_->parallelFor(candidates.size(), [&](size_t c) {
        const uint32_t region = candidates[c];
        std::vector<uint32_t> slots(offsets[region + 1] - offsets[region]);
        std::iota(slots.begin(), slots.end(), offsets[region]);
        plans[c].nodeCount = 1;
        planSubdivision(regions_[region], 0, slots, sorted, plans[c]);
    });
    for (size_t c = 0; c < candidates.size(); ++c)
        applySubdivision(candidates[c], plans[c], order, regionOfSample, report);
}

void Field::planSubdivision(const FieldRegion& parent, uint32_t node,
                            std::vector<uint32_t>& slots, const SortedBatchPositions& batch,
                            SubdivisionPlan& plan) const {
    std::optional<SplitPlane> plane;
    if (parent.nonZeroSampleCount >= config_.splitSampleThreshold &&
        parent.depth < config_.maxTreeDepth) {
        // Sec. 5: split at the mean position along the axis of largest variance.
        plane = chooseSplitPlane(parent.positions);
    }
    if (!plane) {
        plan.leaves.push_back({node, std::move(slots)});
        return;
    }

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
    // Sized first (one counting pass), so that the copies are not grown by doubling: a first
    // iteration splits the root's million samples level by level, and the grown vectors'
    // fresh pages cost more than the copying.
    auto goesLeft = [&](uint32_t slot) {
        return batch.positions[slot][plane->axis] < plane->position;
    };
    size_t leftCount = 0;
    for (uint32_t slot : slots) leftCount += goesLeft(slot) ? 1 : 0;
    const size_t rightCount = slots.size() - leftCount;
    std::vector<uint32_t> leftSlots, rightSlots;
    std::vector<glm::vec3> leftPositions, rightPositions;
    std::vector<uint8_t> leftNonZero, rightNonZero;
    leftSlots.reserve(leftCount);
    leftPositions.reserve(leftCount);
    leftNonZero.reserve(leftCount);
    rightSlots.reserve(rightCount);
    rightPositions.reserve(rightCount);
    rightNonZero.reserve(rightCount);
    for (uint32_t slot : slots) {
        const bool toLeft = goesLeft(slot);
        (toLeft ? leftSlots : rightSlots).push_back(slot);
        (toLeft ? leftPositions : rightPositions).push_back(batch.positions[slot]);
        (toLeft ? leftNonZero : rightNonZero).push_back(batch.nonZero[slot]);
    }
    std::vector<uint32_t>().swap(slots);
    addPositions(left, leftPositions, leftNonZero);
    addPositions(right, rightPositions, rightNonZero);
    std::vector<glm::vec3>().swap(leftPositions);
    std::vector<glm::vec3>().swap(rightPositions);
    // Each child's reference point moves to the mean of its samples (lobes warped, Eq. 32).
    if (left.positions.count() > 0)
        moveReferencePoint(left.fit, glm::vec3(left.positions.mean()));
    if (right.positions.count() > 0)
        moveReferencePoint(right.fit, glm::vec3(right.positions.mean()));

    // Depth first: this split, then the left child's, then the right child's.
    const size_t slot = plan.splits.size();
    plan.splits.emplace_back();
    const uint32_t leftNode = plan.nodeCount++, rightNode = plan.nodeCount++;
    planSubdivision(left, leftNode, leftSlots, batch, plan);
    planSubdivision(right, rightNode, rightSlots, batch, plan);
    PlannedSplit& split = plan.splits[slot];
    split.node = node;
    split.plane = *plane;
    split.leftNode = leftNode;
    split.rightNode = rightNode;
    split.left = std::move(left);
    split.right = std::move(right);
}

void Field::applySubdivision(uint32_t regionIndex, SubdivisionPlan& plan,
                             const std::vector<uint32_t>& order,
                             std::vector<uint32_t>& regionOfSample, FieldUpdateReport& report) {
    // The plan's nodes as region ids: a left child keeps its parent's id, a right child gets
    // the next new one (the order a depth-first split of the region would give them).
    std::vector<uint32_t> regionOfNode(plan.nodeCount, regionIndex);
    for (PlannedSplit& split : plan.splits) {
        const uint32_t region = regionOfNode[split.node];
        const auto rightIndex = static_cast<uint32_t>(regions_.size());
        const uint32_t leftNode =
            tree_.splitLeaf(leafNodeOfRegion_[region], split.plane, region, rightIndex);
        regions_[region] = std::move(split.left);
        regions_.push_back(std::move(split.right));
        leafNodeOfRegion_[region] = leftNode;
        leafNodeOfRegion_.push_back(leftNode + 1);
        regionOfNode[split.leftNode] = region;
        regionOfNode[split.rightNode] = rightIndex;
        ++report.regionsSplit;
    }
    for (const auto& [node, slots] : plan.leaves) {
        const uint32_t region = regionOfNode[node];
        if (region == regionIndex) continue;
        for (uint32_t slot : slots) regionOfSample[order[slot]] = region;
    }
}

void Field::fitRegions(std::span<const TrainingSample> samples,
                       const std::vector<uint32_t>& regionOfSample, uint64_t splatSeed,
                       bool fromScratch, FieldUpdateReport& report) {
    // Spatial splatting (Sec. 5): each sample moves within the ellipsoid of the region it was
    // taken in and is fitted by the region it lands in.
    std::vector<uint32_t>& fitRegionOfSample = scratch_->fitRegionOfSample;
    std::vector<glm::vec3>& fitPosition = scratch_->positions;
    fitRegionOfSample.resize(samples.size());
    fitPosition.resize(samples.size());
    const bool splat = config_.spatialSplatting && config_.splattingRelativeSize > 0.0f;
    // A splatted sample that stays in the box its region receives needs no tree walk (most
    // do: the ellipsoid is a fraction of the region's extent); the box test is exact.
    const std::vector<RoutingBox> routingBoxes =
        splat ? tree_.regionRoutingBoxes() : std::vector<RoutingBox>{};
    // The ellipsoids' semi-axes per region, in one small array (a region is kilobytes).
    std::vector<glm::vec3> semiAxesOfRegion(splat ? regions_.size() : 0);
    for (size_t r = 0; r < semiAxesOfRegion.size(); ++r)
        semiAxesOfRegion[r] =
            splattingSemiAxes(regions_[r].positions.bounds(), config_.splattingRelativeSize);
    pool_->parallelForRanges(samples.size(), kSampleGrain, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            if (!splat) {
                fitPosition[i] = samples[i].position;
                fitRegionOfSample[i] = regionOfSample[i];
                continue;
            }
            const uint32_t region = regionOfSample[i];
            fitPosition[i] =
                splatPosition(samples[i].position, semiAxesOfRegion[region], splatSeed, i);
            fitRegionOfSample[i] = routingBoxes[region].contains(fitPosition[i])
                                       ? region
                                       : tree_.findRegion(fitPosition[i]);
        }
    });
    // Each region's samples in input order, written by a scatter: the reads stay sequential.
    std::vector<uint32_t>& offsets = scratch_->offsets;
    std::vector<uint32_t>& slotOfSample = scratch_->slotOfSample;
    groupByRegion(fitRegionOfSample, regions_.size(), offsets, slotOfSample, nullptr);
    std::vector<TrainingSample>& sorted = scratch_->sorted;
    sorted.resize(samples.size());
    pool_->parallelForRanges(samples.size(), kSampleGrain, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            TrainingSample& slot = sorted[slotOfSample[i]];
            slot = samples[i];
            slot.position = fitPosition[i];
        }
    });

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
        std::unique_ptr<PreparedBatch> prepared = scratch_->acquirePreparedBatch();
        const FitReport fitReport =
            fromScratch ? fitRegionBatch(region.fit, regionSamples, bounds, config_.fit, seed,
                                         parallelFor, prepared.get())
                        : updateRegionIncremental(region.fit, regionSamples, bounds, config_.fit,
                                                  seed, parallelFor, prepared.get());
        scratch_->releasePreparedBatch(std::move(prepared));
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

void Field::releaseWorkBuffers() {
    scratch_.reset();
    if (queued_.empty()) std::vector<TrainingSample>().swap(queued_);
}

std::unique_ptr<PreparedBatch> Field::UpdateScratch::acquirePreparedBatch() {
    std::lock_guard<std::mutex> lock(mutex);
    if (preparedBatches.empty()) return std::make_unique<PreparedBatch>();
    std::unique_ptr<PreparedBatch> batch = std::move(preparedBatches.back());
    preparedBatches.pop_back();
    return batch;
}

void Field::UpdateScratch::releasePreparedBatch(std::unique_ptr<PreparedBatch> batch) {
    std::lock_guard<std::mutex> lock(mutex);
    preparedBatches.push_back(std::move(batch));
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
    return (queued_.size() + kept_.capacity()) * sizeof(TrainingSample);
}

size_t Field::workBufferBytes() const {
    size_t bytes = (queued_.capacity() - queued_.size()) * sizeof(TrainingSample);
    if (!scratch_) return bytes;
    const UpdateScratch& s = *scratch_;
    for (const std::vector<uint32_t>* array : {&s.regionOfSample, &s.offsets, &s.order,
                                               &s.slotOfSample, &s.fitRegionOfSample})
        bytes += array->capacity() * sizeof(uint32_t);
    bytes += s.positions.capacity() * sizeof(glm::vec3);
    bytes += (s.nonZero.capacity() + s.accepted.capacity()) * sizeof(uint8_t);
    bytes += s.sorted.capacity() * sizeof(TrainingSample);
    for (const std::unique_ptr<PreparedBatch>& batch : s.preparedBatches) {
        for (const std::vector<float>* column :
             {&batch->directionX, &batch->directionY, &batch->directionZ, &batch->weight,
              &batch->weightTimesPdf, &batch->inverseDistance})
            bytes += column->capacity() * sizeof(float);
        bytes += batch->workIndices.capacity() * sizeof(uint32_t) +
                 batch->workRatios.capacity() * sizeof(double);
    }
    return bytes;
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
