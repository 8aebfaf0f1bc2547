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

// Splits the statistics of lobe k into slots k and appended (Eq. 44-46 on the sums).
void splitStatistics(SufficientStatistics& statistics, int k, int appended,
                     const VMFLobe& parent, const VMFLobe& first, const VMFLobe& second) {
    statistics.lobeCount = std::max(statistics.lobeCount, appended + 1);
    const double weight = statistics.weightSum[k];
    const double resultantLength = glm::length(directionSum(statistics, k));
    copyLobeStatistics(statistics, k, statistics, appended);
    scaleLobeStatistics(statistics, k, 0.5);
    scaleLobeStatistics(statistics, appended, 0.5);
    // Eq. 46 on the raw statistics: rbar_i = rbar_k / (mu_k . mu_i), so r_i + r_j = r_k.
    const double cosine = std::max(1e-6, static_cast<double>(glm::dot(parent.mean, first.mean)));
    const double halfResultant = 0.5 * resultantLength / cosine;
    const glm::dvec3 firstSum = glm::dvec3(first.mean) * halfResultant;
    const glm::dvec3 secondSum = glm::dvec3(second.mean) * halfResultant;
    statistics.directionSumX[k] = firstSum.x;
    statistics.directionSumY[k] = firstSum.y;
    statistics.directionSumZ[k] = firstSum.z;
    statistics.directionSumX[appended] = secondSum.x;
    statistics.directionSumY[appended] = secondSum.y;
    statistics.directionSumZ[appended] = secondSum.z;
    // Second moments of the new lobes' own shapes (what a fresh E-step would assign them).
    VMFLobe unitFirst = first, unitSecond = second;
    unitFirst.weight = 1.0f;
    unitSecond.weight = 1.0f;
    setSecondMoment(statistics, k, vmfDirectionSecondMoment(unitFirst), 0.5 * weight);
    setSecondMoment(statistics, appended, vmfDirectionSecondMoment(unitSecond), 0.5 * weight);
}

}  // namespace

void splitCriteria(const VMFMixture& mixture, const EStepResult& current,
                   std::span<float> criteria) {
    const double sampleCount = current.weightSum;
    for (int k = 0; k < mixture.lobeCount && k < static_cast<int>(criteria.size()); ++k) {
        criteria[k] = sampleCount > 0.0
                          ? static_cast<float>(current.splitSum[k] / sampleCount -
                                               static_cast<double>(mixture.weight[k]))
                          : 0.0f;
    }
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
    splitStatistics(priorStatistics, lobe, appended, parent, halves.first, halves.second);
    splitStatistics(batchStatistics, lobe, appended, parent, halves.first, halves.second);
    return appended;
}

int splitLobesIteratively(VMFMixture& mixture, SufficientStatistics& priorStatistics,
                          double sampleCount, const PreparedBatch& batch,
                          const FitConfig& config, EStepResult& current,
                          int& partialIterations) {
    const int lobeLimit = std::clamp(config.maxLobes, 1, kMaxLobes);
    int splits = 0;
    float criteria[kMaxLobes];
    std::vector<int> candidates;
    std::vector<int> newLobes;
    for (int round = 0; round < config.maxSplitRounds; ++round) {
        if (mixture.lobeCount >= lobeLimit) break;
        splitCriteria(mixture, current, criteria);
        candidates.clear();
        for (int k = 0; k < mixture.lobeCount; ++k) {
            if (criteria[k] > config.splitThreshold) candidates.push_back(k);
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
        // Partial wEM on the new lobes, all others fixed; ends with an E-step of the result.
        partialIterations += runWeightedEm(mixture, priorStatistics, sampleCount, batch, config,
                                           newLobes, config.maxPartialEmIterations, current);
    }
    return splits;
}

}  // namespace guiding
