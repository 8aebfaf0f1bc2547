#include "guiding/lobe_merging.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <vector>

#include "guiding/parallax.h"
#include "guiding/vmm_math.h"

namespace guiding {
namespace {

VMFLobe warpedLobe(const VMFLobe& lobe, float distance, glm::vec3 referencePoint,
                   glm::vec3 point) {
    VMFLobe warped = lobe;
    warped.mean = warpLobeMean(lobe.mean, distance, referencePoint, point).mean;
    return warped;
}

float inverseOrZero(float distance) {
    return (std::isfinite(distance) && distance > 0.0f) ? 1.0f / distance : 0.0f;
}

}  // namespace

void removeMixtureLobe(VMFMixture& mixture, int index) {
    const int last = mixture.lobeCount - 1;
    if (index < 0 || index > last) return;
    if (index != last) {
        setLobe(mixture, index, getLobe(mixture, last), mixture.distance[last]);
    }
    mixture.lobeCount = last;
    resetPadding(mixture);
}

MergedLobe mergedLobe(const VMFMixture& mixture, int i, int j,
                      const SufficientStatistics& statistics) {
    MergedLobe merged;
    merged.lobe = mergeLobes(getLobe(mixture, i), getLobe(mixture, j));  // A.3
    const double distanceWeight =
        statistics.distanceWeightSum[i] + statistics.distanceWeightSum[j];
    const double inverseDistance =
        statistics.inverseDistanceSum[i] + statistics.inverseDistanceSum[j];
    double inverse = 0.0;
    if (distanceWeight > 0.0 && std::isfinite(distanceWeight)) {
        inverse = inverseDistance / distanceWeight;  // Eq. 34 on the summed sums
    } else {
        const double wi = mixture.weight[i], wj = mixture.weight[j];
        inverse = (wi + wj) > 0.0 ? (wi * inverseOrZero(mixture.distance[i]) +
                                     wj * inverseOrZero(mixture.distance[j])) /
                                        (wi + wj)
                                  : 0.0;
    }
    const double distance = inverse > 0.0 ? 1.0 / inverse : HUGE_VAL;
    merged.distance = distance < static_cast<double>(FLT_MAX)
                          ? static_cast<float>(distance)
                          : std::numeric_limits<float>::infinity();
    return merged;
}

float parallaxAwareMergeCost(const VMFMixture& mixture, int i, int j, const MergedLobe& merged,
                             glm::vec3 referencePoint, std::span<const glm::vec3> checkPoints) {
    const VMFLobe lobeI = getLobe(mixture, i);
    const VMFLobe lobeJ = getLobe(mixture, j);
    // Eq. 27 at the reference point p.
    float cost = chiSquareMergeCost(lobeI, lobeJ, merged.lobe);
    // Sec. 5: and at the random points of the region, all three lobes warped there (Eq. 32).
    for (glm::vec3 point : checkPoints) {
        const VMFLobe warpedI = warpedLobe(lobeI, mixture.distance[i], referencePoint, point);
        const VMFLobe warpedJ = warpedLobe(lobeJ, mixture.distance[j], referencePoint, point);
        const VMFLobe warpedMerged =
            warpedLobe(merged.lobe, merged.distance, referencePoint, point);
        cost = std::max(cost, chiSquareMergeCost(warpedI, warpedJ, warpedMerged));
    }
    return std::isfinite(cost) ? cost : FLT_MAX;
}

int mergeLobesIteratively(VMFMixture& mixture, SufficientStatistics& priorStatistics,
                          SufficientStatistics& batchStatistics, glm::vec3 referencePoint,
                          std::span<const glm::vec3> checkPoints, const FitConfig& config) {
    const float threshold = config.mergeThreshold;
    // Costs of all pairs (i < j), kept up to date after each merge.
    std::vector<float> cost(static_cast<size_t>(kMaxLobes) * kMaxLobes, FLT_MAX);
    SufficientStatistics combined;
    auto combine = [&]() {
        combined = priorStatistics;
        addStatistics(combined, batchStatistics);
    };
    auto pairCost = [&](int i, int j) {
        const MergedLobe merged = mergedLobe(mixture, i, j, combined);
        return parallaxAwareMergeCost(mixture, i, j, merged, referencePoint, checkPoints);
    };
    auto at = [&](int i, int j) -> float& {
        return cost[static_cast<size_t>(std::min(i, j)) * kMaxLobes + std::max(i, j)];
    };
    combine();
    for (int i = 0; i < mixture.lobeCount; ++i) {
        for (int j = i + 1; j < mixture.lobeCount; ++j) at(i, j) = pairCost(i, j);
    }
    int merges = 0;
    while (mixture.lobeCount > 1) {
        // Cheapest pair first.
        int bestI = -1, bestJ = -1;
        float bestCost = threshold;
        for (int i = 0; i < mixture.lobeCount; ++i) {
            for (int j = i + 1; j < mixture.lobeCount; ++j) {
                if (at(i, j) < bestCost) {
                    bestCost = at(i, j);
                    bestI = i;
                    bestJ = j;
                }
            }
        }
        if (bestI < 0) break;
        const MergedLobe merged = mergedLobe(mixture, bestI, bestJ, combined);
        setLobe(mixture, bestI, merged.lobe, merged.distance);
        const int last = mixture.lobeCount - 1;
        removeMixtureLobe(mixture, bestJ);  // the last lobe moves into slot bestJ
        mergeLobeStatistics(priorStatistics, bestI, bestJ);
        mergeLobeStatistics(batchStatistics, bestI, bestJ);
        ++merges;
        combine();
        // Pairs of the moved lobe keep their costs under its new index; pairs of the merged
        // lobe are recomputed.
        if (bestJ != last) {
            for (int other = 0; other < mixture.lobeCount; ++other) {
                if (other != bestJ) at(other, bestJ) = at(other, last);
            }
        }
        for (int other = 0; other < mixture.lobeCount; ++other) {
            if (other != bestI) at(other, bestI) = pairCost(bestI, other);
        }
    }
    return merges;
}

}  // namespace guiding
