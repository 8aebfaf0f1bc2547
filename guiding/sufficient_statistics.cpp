#include "guiding/sufficient_statistics.h"

#include <cmath>

namespace guiding {
namespace {

// Applies `operation(array)` to every per-lobe array of the statistics.
// (Statistics is SufficientStatistics or const SufficientStatistics.)
template <typename Statistics, typename Operation>
void forEachLobeArray(Statistics& statistics, Operation operation) {
    operation(statistics.weightSum);
    operation(statistics.directionSumX);
    operation(statistics.directionSumY);
    operation(statistics.directionSumZ);
    for (auto& entry : statistics.secondMoment) operation(entry);
    operation(statistics.inverseDistanceSum);
    operation(statistics.distanceWeightSum);
}

// Same over two statistics in lockstep: operation(arrayOfFirst, arrayOfSecond).
template <typename Operation>
void forEachLobeArrayPair(SufficientStatistics& first, const SufficientStatistics& second,
                          Operation operation) {
    operation(first.weightSum, second.weightSum);
    operation(first.directionSumX, second.directionSumX);
    operation(first.directionSumY, second.directionSumY);
    operation(first.directionSumZ, second.directionSumZ);
    for (int entry = 0; entry < kSecondMomentEntries; ++entry) {
        operation(first.secondMoment[entry], second.secondMoment[entry]);
    }
    operation(first.inverseDistanceSum, second.inverseDistanceSum);
    operation(first.distanceWeightSum, second.distanceWeightSum);
}

}  // namespace

void clearStatistics(SufficientStatistics& statistics, int lobeCount) {
    forEachLobeArray(statistics, [](double* values) {
        for (int lobe = 0; lobe < kMaxLobes; ++lobe) values[lobe] = 0.0;
    });
    statistics.lobeCount = lobeCount < 0 ? 0 : (lobeCount > kMaxLobes ? kMaxLobes : lobeCount);
}

void addStatistics(SufficientStatistics& accumulated, const SufficientStatistics& batch) {
    const int count = accumulated.lobeCount;
    forEachLobeArrayPair(accumulated, batch, [count](double* sum, const double* added) {
        for (int lobe = 0; lobe < count; ++lobe) sum[lobe] += added[lobe];
    });
}

void scaleStatistics(SufficientStatistics& statistics, double factor) {
    const int count = statistics.lobeCount;
    forEachLobeArray(statistics, [count, factor](double* values) {
        for (int lobe = 0; lobe < count; ++lobe) values[lobe] *= factor;
    });
}

double totalWeight(const SufficientStatistics& statistics) {
    double sum = 0.0;
    for (int lobe = 0; lobe < statistics.lobeCount; ++lobe) sum += statistics.weightSum[lobe];
    return sum;
}

glm::dvec3 directionSum(const SufficientStatistics& statistics, int lobe) {
    return {statistics.directionSumX[lobe], statistics.directionSumY[lobe],
            statistics.directionSumZ[lobe]};
}

void copyLobeStatistics(const SufficientStatistics& from, int source, SufficientStatistics& to,
                        int target) {
    forEachLobeArrayPair(to, from, [source, target](double* destination, const double* origin) {
        destination[target] = origin[source];
    });
}

void scaleLobeStatistics(SufficientStatistics& statistics, int lobe, double factor) {
    forEachLobeArray(statistics, [lobe, factor](double* values) { values[lobe] *= factor; });
}

void removeLobeStatistics(SufficientStatistics& statistics, int lobe) {
    const int last = statistics.lobeCount - 1;
    if (lobe < 0 || lobe > last) return;
    forEachLobeArray(statistics, [lobe, last](double* values) {
        values[lobe] = values[last];
        values[last] = 0.0;
    });
    statistics.lobeCount = last;
}

void mergeLobeStatistics(SufficientStatistics& statistics, int kept, int removed) {
    if (kept == removed) return;
    forEachLobeArray(statistics,
                     [kept, removed](double* values) { values[kept] += values[removed]; });
    removeLobeStatistics(statistics, removed);
}

bool statisticsAreFinite(const SufficientStatistics& statistics) {
    bool finite = true;
    const int count = statistics.lobeCount;
    forEachLobeArray(statistics, [&finite, count](const double* values) {
        for (int lobe = 0; lobe < count; ++lobe) finite = finite && std::isfinite(values[lobe]);
    });
    for (int lobe = 0; lobe < count; ++lobe) finite = finite && statistics.weightSum[lobe] >= 0.0;
    return finite;
}

}  // namespace guiding
