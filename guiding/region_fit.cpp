// The fit of one region (region_fit.h): the order of operations of Sec. 4.1 / Fig. 2 applied
// to each batch as in Sec. 4.2 -- wEM on the batch with the earlier statistics as prior, then
// merging, then splitting with partial wEM -- and the bookkeeping of the region state.
#include "guiding/region_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "guiding/fit_batch.h"
#include "guiding/fit_estep.h"
#include "guiding/lobe_merging.h"
#include "guiding/lobe_pruning.h"
#include "guiding/lobe_splitting.h"
#include "guiding/parallax.h"
#include "guiding/sphere_utils.h"
#include "guiding/vmm_math.h"
#include "guiding/weighted_em.h"

namespace guiding {
namespace {

constexpr int kMaxMergeCheckPoints = 16;  // upper clamp of FitConfig::mergeCheckPoints

bool mixtureIsUsable(const VMFMixture& mixture) {
    if (mixture.lobeCount < 1 || mixture.lobeCount > kMaxLobes) return false;
    double weightSum = 0.0;
    for (int k = 0; k < mixture.lobeCount; ++k) {
        const bool finite = std::isfinite(mixture.weight[k]) && std::isfinite(mixture.kappa[k]) &&
                            std::isfinite(mixture.meanX[k]) && std::isfinite(mixture.meanY[k]) &&
                            std::isfinite(mixture.meanZ[k]) && !std::isnan(mixture.distance[k]);
        if (!finite || mixture.weight[k] < 0.0f || mixture.kappa[k] < 0.0f) return false;
        weightSum += mixture.weight[k];
    }
    return std::fabs(weightSum - 1.0) < 1e-3;
}

// Rotation taking unit vector `from` onto unit vector `to` (Rodrigues), in double.
glm::dmat3 rotationBetween(const glm::dvec3& from, const glm::dvec3& to) {
    const double cosine = glm::dot(from, to);
    if (cosine > 1.0 - 1e-15) return glm::dmat3(1.0);
    if (cosine < -1.0 + 1e-12) {
        // Half turn about any axis perpendicular to `from`.
        const OrthonormalBasis basis = buildOrthonormalBasis(glm::vec3(from));
        const glm::dvec3 axis(basis.tangent);
        return 2.0 * glm::outerProduct(axis, axis) - glm::dmat3(1.0);
    }
    const glm::dvec3 axis = glm::cross(from, to);
    const glm::dmat3 skew(glm::dvec3(0.0, axis.z, -axis.y), glm::dvec3(-axis.z, 0.0, axis.x),
                          glm::dvec3(axis.y, -axis.x, 0.0));
    return glm::dmat3(1.0) + skew + skew * skew * (1.0 / (1.0 + cosine));
}

// The fit proper, on a batch that has at least one stored sample.
FitReport fitPreparedBatch(RegionFitState& state, const PreparedBatch& batch,
                           const RegionBounds& bounds, const FitConfig& config, uint64_t seed,
                           FitReport report) {
    VMFMixture mixture = state.mixture;
    SufficientStatistics prior = state.statistics;
    prior.lobeCount = mixture.lobeCount;
    const double sampleCount = state.sampleCount + static_cast<double>(batch.validSampleCount);
    EStepResult current;
    // Sec. 4.1 / 4.2: wEM on this batch, M-steps on prior + batch statistics (Eq. 28-29): a
    // first fit iterates to convergence, an update of a fitted region takes
    // config.incrementalEmSteps steps (0: iterates too).
    if (state.valid && config.incrementalEmSteps > 0) {
        report.emIterations = runIncrementalEmSteps(mixture, prior, sampleCount, batch, config,
                                                    config.incrementalEmSteps, current);
    } else {
        report.emIterations = runWeightedEm(mixture, prior, sampleCount, batch, config, {},
                                            std::max(1, config.maxEmIterations), current);
    }
    if (config.splitAndMerge) {
        // Merging (parallax-aware, Sec. 5), then splitting with partial wEM (Sec. 4.1).
        glm::vec3 checkPoints[kMaxMergeCheckPoints];
        const int checkCount =
            config.parallax ? std::clamp(config.mergeCheckPoints, 0, kMaxMergeCheckPoints) : 0;
        std::span<glm::vec3> points(checkPoints, static_cast<size_t>(checkCount));
        drawRegionCheckPoints(bounds, state.referencePoint, seed, points);
        report.merges = mergeLobesIteratively(mixture, prior, current.statistics,
                                              state.referencePoint, points, config);
        if (report.merges > 0) expectationStep(mixture, batch, current);
        report.splits = splitLobesIteratively(mixture, prior, sampleCount, batch, config,
                                              current, report.partialEmIterations);
    }
    SufficientStatistics accumulated = prior;
    accumulated.lobeCount = mixture.lobeCount;
    addStatistics(accumulated, current.statistics);
    // A first fit drops what its initialisation left where the data is not (region_fit.h).
    if (config.splitAndMerge && !state.valid)
        report.prunes = pruneLobesWithoutData(mixture, accumulated, config.pruneShare);
    if (report.merges > 0 || report.splits > 0 || report.prunes > 0) {
        // The weights (Eq. 16, 37 with the new K) and shapes re-estimated once from the
        // merged / split / pruned statistics, so mixture and stored statistics agree.
        maximizationStep(accumulated, sampleCount, config, mixture);
    }
    if (!mixtureIsUsable(mixture) || !statisticsAreFinite(accumulated)) {
        report.lobeCount = state.mixture.lobeCount;  // defensive: keep the previous state
        return report;
    }
    normalizeWeights(mixture);
    resetPadding(mixture);
    state.mixture = mixture;
    state.statistics = accumulated;
    state.sampleCount = sampleCount;
    state.valid = true;
    ++state.updateCount;
    report.updated = true;
    report.lobeCount = mixture.lobeCount;
    report.logLikelihood =
        current.weightSum > 0.0 ? current.logLikelihood / current.weightSum : 0.0;
    return report;
}

}  // namespace

void initializeRegion(RegionFitState& state, const FitConfig& config, glm::vec3 referencePoint) {
    const int lobeLimit = std::clamp(config.maxLobes, 1, kMaxLobes);
    const int lobeCount = std::clamp(config.initialLobes, 1, lobeLimit);
    state.mixture = VMFMixture{};
    state.mixture.lobeCount = lobeCount;
    const float kappa = std::clamp(config.initialKappa, 0.0f, kMaxKappa);
    for (int k = 0; k < lobeCount; ++k) {
        // Sec. 5: spherical Fibonacci set covering the sphere uniformly.
        const glm::vec3 mean = sphericalFibonacciPoint(static_cast<uint32_t>(k),
                                                       static_cast<uint32_t>(lobeCount));
        setLobe(state.mixture, k, VMFLobe{mean, kappa, 1.0f / static_cast<float>(lobeCount)});
    }
    clearStatistics(state.statistics, lobeCount);
    state.referencePoint = referencePoint;
    state.sampleCount = 0.0;
    state.updateCount = 0;
    state.valid = false;
}

FitReport updateRegionIncremental(RegionFitState& state, std::span<const TrainingSample> batch,
                                  const RegionBounds& bounds, const FitConfig& config,
                                  uint64_t seed, const ChunkParallelFor& parallelFor,
                                  PreparedBatch* scratch) {
    if (state.mixture.lobeCount <= 0) initializeRegion(state, config, state.referencePoint);
    FitReport report;
    PreparedBatch local;
    PreparedBatch& prepared = scratch ? *scratch : local;
    prepareBatch(batch, state.referencePoint, config.parallax, prepared, report, parallelFor);
    report.lobeCount = state.mixture.lobeCount;
    if (prepared.size() == 0) return report;  // nothing to learn: keep the distribution
    return fitPreparedBatch(state, prepared, bounds, config, seed, report);
}

FitReport fitRegionBatch(RegionFitState& state, std::span<const TrainingSample> samples,
                         const RegionBounds& bounds, const FitConfig& config, uint64_t seed,
                         const ChunkParallelFor& parallelFor, PreparedBatch* scratch) {
    FitReport report;
    PreparedBatch local;
    PreparedBatch& prepared = scratch ? *scratch : local;
    prepareBatch(samples, state.referencePoint, config.parallax, prepared, report, parallelFor);
    report.lobeCount = state.mixture.lobeCount;
    if (prepared.size() == 0) return report;  // nothing to learn: keep the distribution
    initializeRegion(state, config, state.referencePoint);
    return fitPreparedBatch(state, prepared, bounds, config, seed, report);
}

void decayRegionStatistics(RegionFitState& state, float alpha) {
    // Eq. 30 on r_k (and every other per-lobe sum); N of the priors is not decayed (Sec. 5).
    const double factor = std::clamp(static_cast<double>(alpha), 0.0, 1.0);
    scaleStatistics(state.statistics, factor);
}

void moveReferencePoint(RegionFitState& state, glm::vec3 newReferencePoint) {
    VMFMixture& mixture = state.mixture;
    SufficientStatistics& statistics = state.statistics;
    for (int k = 0; k < mixture.lobeCount; ++k) {
        const glm::vec3 mean(mixture.meanX[k], mixture.meanY[k], mixture.meanZ[k]);
        const WarpedLobeMean warped =
            warpLobeMean(mean, mixture.distance[k], state.referencePoint, newReferencePoint);
        if (!std::isfinite(warped.distance)) continue;  // no parallax: direction kept
        mixture.meanX[k] = warped.mean.x;
        mixture.meanY[k] = warped.mean.y;
        mixture.meanZ[k] = warped.mean.z;
        mixture.distance[k] = warped.distance;
        if (k >= statistics.lobeCount) continue;
        // Rotate the direction statistics with the lobe (mean cosine and spread are kept).
        const glm::dmat3 rotation = rotationBetween(glm::dvec3(mean), glm::dvec3(warped.mean));
        const glm::dvec3 resultant = rotation * directionSum(statistics, k);
        statistics.directionSumX[k] = resultant.x;
        statistics.directionSumY[k] = resultant.y;
        statistics.directionSumZ[k] = resultant.z;
        const double xx = statistics.secondMoment[kXX][k], yy = statistics.secondMoment[kYY][k];
        const double zz = statistics.secondMoment[kZZ][k], xy = statistics.secondMoment[kXY][k];
        const double xz = statistics.secondMoment[kXZ][k], yz = statistics.secondMoment[kYZ][k];
        const glm::dmat3 moment(glm::dvec3(xx, xy, xz), glm::dvec3(xy, yy, yz),
                                glm::dvec3(xz, yz, zz));
        const glm::dmat3 rotated = rotation * moment * glm::transpose(rotation);
        statistics.secondMoment[kXX][k] = rotated[0][0];
        statistics.secondMoment[kYY][k] = rotated[1][1];
        statistics.secondMoment[kZZ][k] = rotated[2][2];
        statistics.secondMoment[kXY][k] = rotated[0][1];
        statistics.secondMoment[kXZ][k] = rotated[0][2];
        statistics.secondMoment[kYZ][k] = rotated[1][2];
        // Eq. 34 sums re-expressed for the new distance (same weight, new harmonic mean).
        statistics.inverseDistanceSum[k] =
            statistics.distanceWeightSum[k] / static_cast<double>(warped.distance);
    }
    state.referencePoint = newReferencePoint;
}

}  // namespace guiding
