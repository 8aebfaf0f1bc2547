#include "guiding/lobe_splitting.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "guiding/vmf_lobe.h"
#include "guiding/vmm_math.h"
#include "guiding/weighted_em.h"

namespace guiding {
namespace {

// Second moment E[w w^T] of lobe k's statistics as a glm matrix (column-major, symmetric).
glm::mat3 secondMomentMatrix(const SufficientStatistics& statistics, int k, double scale) {
    const double xx = statistics.secondMoment[kXX][k] * scale;
    const double yy = statistics.secondMoment[kYY][k] * scale;
    const double zz = statistics.secondMoment[kZZ][k] * scale;
    const double xy = statistics.secondMoment[kXY][k] * scale;
    const double xz = statistics.secondMoment[kXZ][k] * scale;
    const double yz = statistics.secondMoment[kYZ][k] * scale;
    return glm::mat3(glm::vec3(xx, xy, xz), glm::vec3(xy, yy, yz), glm::vec3(xz, yz, zz));
}

void setSecondMoment(SufficientStatistics& statistics, int k, const glm::mat3& moment,
                     double scale) {
    statistics.secondMoment[kXX][k] = moment[0][0] * scale;
    statistics.secondMoment[kYY][k] = moment[1][1] * scale;
    statistics.secondMoment[kZZ][k] = moment[2][2] * scale;
    statistics.secondMoment[kXY][k] = moment[0][1] * scale;
    statistics.secondMoment[kXZ][k] = moment[0][2] * scale;
    statistics.secondMoment[kYZ][k] = moment[1][2] * scale;
}

// One side of a normal distribution N(mean, sd^2) cut at 0: probability, conditional mean
// and conditional variance (truncated normal). sign +1: x > 0, -1: x < 0.
struct HalfNormal {
    double probability;
    double mean;
    double variance;
};
HalfNormal halfOfNormal(double mean, double sd, double sign) {
    const double z = sign * mean / sd;  // standardised distance of the mean into this side
    const double probability = 0.5 * std::erfc(-z / std::sqrt(2.0));
    if (probability < 1e-12) return {0.0, 0.0, 0.0};
    const double density = std::exp(-0.5 * z * z) / std::sqrt(2.0 * 3.14159265358979323846);
    const double ratio = density / probability;  // inverse Mills ratio
    return {probability, mean + sign * sd * ratio,
            sd * sd * std::max(0.0, 1.0 - z * ratio - ratio * ratio)};
}

// Splits the statistics of lobe k into slots k (side of `first`) and appended (side of
// `second`). Along the split axis a (from the second to the first new mean, perpendicular to
// the parent mean) the directions behind the statistics are taken as normally distributed with
// their own mean m.a and spread s^2 = a^T Cov a (m = r/W, Cov = M/W - m m^T), cut at the
// parent's mean. Each side receives its probability mass, conditional mean and conditional
// variance, so the two halves add up exactly to the parent's W, r and M (law of total
// variance), and data lying entirely on one side (e.g. older batches that only saw one of the
// two modes) goes entirely to the lobe on that side.
void splitStatistics(SufficientStatistics& statistics, int k, int appended, const VMFLobe& first,
                     const VMFLobe& second) {
    statistics.lobeCount = std::max(statistics.lobeCount, appended + 1);
    copyLobeStatistics(statistics, k, statistics, appended);
    const double weight = statistics.weightSum[k];
    glm::dvec3 axis = glm::dvec3(first.mean) - glm::dvec3(second.mean);
    const double axisLength = glm::length(axis);
    if (!(weight > 0.0) || !std::isfinite(weight) || !(axisLength > 0.0)) {
        scaleLobeStatistics(statistics, k, 0.5);
        scaleLobeStatistics(statistics, appended, 0.5);
        return;
    }
    axis /= axisLength;
    const glm::dvec3 mean = directionSum(statistics, k) / weight;
    const glm::dmat3 moment = glm::dmat3(secondMomentMatrix(statistics, k, 1.0 / weight));
    const glm::dmat3 covariance = moment - glm::outerProduct(mean, mean);
    const double spread = std::sqrt(std::max(0.0, glm::dot(axis, covariance * axis)));
    const double offset = glm::dot(axis, mean);
    const glm::dmat3 within = covariance - glm::outerProduct(axis, axis) * (spread * spread);
    HalfNormal halves[2];
    if (spread > 1e-9) {
        halves[0] = halfOfNormal(offset, spread, 1.0);
        halves[1] = halfOfNormal(offset, spread, -1.0);
        const double total = halves[0].probability + halves[1].probability;
        halves[0].probability /= total;
        halves[1].probability /= total;
    } else {  // no spread along the axis: everything on the side of the mean
        const double firstShare = offset > 0.0 ? 1.0 : (offset < 0.0 ? 0.0 : 0.5);
        halves[0] = {firstShare, offset, 0.0};
        halves[1] = {1.0 - firstShare, offset, 0.0};
    }
    const double inverseDistanceSum = statistics.inverseDistanceSum[k];
    const double distanceWeightSum = statistics.distanceWeightSum[k];
    const int slots[2] = {k, appended};
    for (int half = 0; half < 2; ++half) {
        const int slot = slots[half];
        const double share = halves[half].probability * weight;
        const glm::dvec3 center = mean + axis * (halves[half].mean - offset);
        statistics.weightSum[slot] = share;
        statistics.directionSumX[slot] = share * center.x;
        statistics.directionSumY[slot] = share * center.y;
        statistics.directionSumZ[slot] = share * center.z;
        const glm::dmat3 halfMoment = glm::outerProduct(center, center) + within +
                                      glm::outerProduct(axis, axis) * halves[half].variance;
        setSecondMoment(statistics, slot, glm::mat3(halfMoment), share);
        statistics.inverseDistanceSum[slot] = halves[half].probability * inverseDistanceSum;
        statistics.distanceWeightSum[slot] = halves[half].probability * distanceWeightSum;
    }
}

}  // namespace

void splitCriteria(const VMFMixture& mixture, const EStepResult& current,
                   std::span<float> criteria) {
    const double sampleCount = current.weightSum;
    for (int k = 0; k < mixture.lobeCount && k < static_cast<int>(criteria.size()); ++k) {
        criteria[k] = sampleCount > 0.0
                          ? static_cast<float>(current.splitSum[k] / sampleCount -
                                               static_cast<double>(current.lobeWeight[k]))
                          : 0.0f;
    }
}

void splitStandardErrors(const VMFMixture& mixture, const EStepResult& current,
                         std::span<float> errors) {
    const double sampleCount = current.weightSum;
    for (int k = 0; k < mixture.lobeCount && k < static_cast<int>(errors.size()); ++k) {
        if (!(sampleCount > 0.0)) {
            errors[k] = 0.0f;
            continue;
        }
        const double mean = current.splitSum[k] / sampleCount;
        const double meanSquare = current.splitSquareSum[k] / sampleCount;
        const double variance = std::max(0.0, meanSquare - mean * mean);
        errors[k] = static_cast<float>(std::sqrt(variance / sampleCount));
    }
}

bool lobeShouldSplit(float criterion, float standardError, const FitConfig& config) {
    const float significance = std::max(config.splitSignificance, 0.0f);
    // Written so that a NaN or infinite error never splits (with significance 0 it is unused).
    if (!(criterion > config.splitThreshold)) return false;
    if (significance == 0.0f) return true;
    return criterion - significance * standardError > config.splitThreshold;
}

int splitLobeWithStatistics(VMFMixture& mixture, int lobe, SufficientStatistics& priorStatistics,
                            SufficientStatistics& batchStatistics) {
    const int appended = mixture.lobeCount;
    const VMFLobe parent = getLobe(mixture, lobe);
    const float distance = mixture.distance[lobe];
    // A.4: PCA of the tangent-plane covariance of the directions assigned to the lobe.
    LobeDirectionStatistics directions;
    const double weight = priorStatistics.weightSum[lobe] + batchStatistics.weightSum[lobe];
    if (weight > 0.0 && std::isfinite(weight)) {
        SufficientStatistics combined = priorStatistics;
        addStatistics(combined, batchStatistics);
        directions.secondMoment = secondMomentMatrix(combined, lobe, 1.0 / weight);
    } else {
        VMFLobe unit = parent;
        unit.weight = 1.0f;
        directions.secondMoment = vmfDirectionSecondMoment(unit);
    }
    const SplitLobes halves = splitLobe(parent, directions);
    mixture.lobeCount = appended + 1;
    setLobe(mixture, lobe, halves.first, distance);
    setLobe(mixture, appended, halves.second, distance);
    splitStatistics(priorStatistics, lobe, appended, halves.first, halves.second);
    splitStatistics(batchStatistics, lobe, appended, halves.first, halves.second);
    return appended;
}

int splitLobesIteratively(VMFMixture& mixture, SufficientStatistics& priorStatistics,
                          double sampleCount, const PreparedBatch& batch,
                          const FitConfig& config, EStepResult& current,
                          int& partialIterations) {
    const int lobeLimit = std::clamp(config.maxLobes, 1, kMaxLobes);
    int splits = 0;
    float criteria[kMaxLobes];
    float errors[kMaxLobes];
    std::vector<int> candidates;
    std::vector<int> newLobes;
    for (int round = 0; round < config.maxSplitRounds; ++round) {
        if (mixture.lobeCount >= lobeLimit) break;
        splitCriteria(mixture, current, criteria);
        splitStandardErrors(mixture, current, errors);
        candidates.clear();
        for (int k = 0; k < mixture.lobeCount; ++k) {
            if (lobeShouldSplit(criteria[k], errors[k], config)) candidates.push_back(k);
        }
        if (candidates.empty()) break;
        std::stable_sort(candidates.begin(), candidates.end(),
                         [&](int a, int b) { return criteria[a] > criteria[b]; });
        newLobes.clear();
        for (int k : candidates) {
            if (mixture.lobeCount >= lobeLimit) break;
            const int appended =
                splitLobeWithStatistics(mixture, k, priorStatistics, current.statistics);
            newLobes.push_back(k);
            newLobes.push_back(appended);
            ++splits;
        }
        // Start the partial wEM from the split statistics (an M-step on them moves each new
        // lobe to the centre of its side of the data), then iterate with the others fixed;
        // it ends with an E-step of the result.
        SufficientStatistics combined = priorStatistics;
        addStatistics(combined, current.statistics);
        partialMaximizationStep(combined, sampleCount, config, newLobes, mixture);
        const int iterations = runWeightedEm(mixture, priorStatistics, sampleCount, batch, config,
                                           newLobes, config.maxPartialEmIterations, current);
        partialIterations += iterations;
    }
    return splits;
}

}  // namespace guiding
