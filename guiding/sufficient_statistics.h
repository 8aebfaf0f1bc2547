// Per-lobe sufficient statistics of the weighted EM (Eq. 14, 16, 34) and of the PCA split
// (App. A.4), kept in double so that weights spanning many orders of magnitude and many
// incremental batches (Eq. 28-29) accumulate without loss. Everything here is a plain sum over
// samples of w_n * gamma_k(omega_n) * (something): adding two statistics is Eq. 29, scaling
// them is the decay of Eq. 30, adding two lobes' statistics is the moment-preserving merge of
// App. A.3 (Eq. 42).
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "guiding/vmm.h"

namespace guiding {

// Index of the six independent entries of the symmetric second-moment matrix sum w*gamma*w w^T.
enum SecondMomentEntry : int { kXX = 0, kYY, kZZ, kXY, kXZ, kYZ, kSecondMomentEntries };

struct SufficientStatistics {
    // sum_n w_n gamma_k(omega_n): the soft sample weight of lobe k (Eq. 14 denominator, Eq. 16).
    double weightSum[kMaxLobes];
    // r_k = sum_n w_n gamma_k(omega_n) omega_n (Eq. 14), per component.
    double directionSumX[kMaxLobes];
    double directionSumY[kMaxLobes];
    double directionSumZ[kMaxLobes];
    // sum_n w_n gamma_k omega_n omega_n^T (6 unique entries): the covariance the PCA split of
    // App. A.4 projects into the lobe's tangent plane.
    double secondMoment[kSecondMomentEntries][kMaxLobes];
    // Eq. 34: numerator sum w gamma v(omega|Theta_k) / d'_n and denominator sum w gamma v.
    double inverseDistanceSum[kMaxLobes];
    double distanceWeightSum[kMaxLobes];
    int32_t lobeCount = 0;
};

// All sums of all lobes set to zero; lobeCount set to `lobeCount` (0..kMaxLobes).
void clearStatistics(SufficientStatistics& statistics, int lobeCount);

// Eq. 29: accumulated += batch (lobe by lobe; both must have the same lobeCount).
void addStatistics(SufficientStatistics& accumulated, const SufficientStatistics& batch);

// Eq. 30: every sum multiplied by `factor` (alpha = 0.25 on a spatial split), factor >= 0.
void scaleStatistics(SufficientStatistics& statistics, double factor);

// Sum of weightSum over the active lobes.
double totalWeight(const SufficientStatistics& statistics);

// r_k of lobe `lobe` as a vector.
glm::dvec3 directionSum(const SufficientStatistics& statistics, int lobe);

// App. A.3 / Eq. 42: statistics of lobe `removed` added into lobe `kept`, then lobe `removed`
// deleted by moving the last lobe into its slot (the same compaction as removeLobe).
void mergeLobeStatistics(SufficientStatistics& statistics, int kept, int removed);

// Deletes lobe `lobe` by moving the last active lobe into its slot; lobeCount decreases by one.
void removeLobeStatistics(SufficientStatistics& statistics, int lobe);

// Copies lobe `source` of `from` into lobe `target` of `to` (all sums).
void copyLobeStatistics(const SufficientStatistics& from, int source, SufficientStatistics& to,
                        int target);

// Multiplies all sums of one lobe by `factor`.
void scaleLobeStatistics(SufficientStatistics& statistics, int lobe, double factor);

// True when every sum of every active lobe is finite and every weight sum is >= 0.
bool statisticsAreFinite(const SufficientStatistics& statistics);

}  // namespace guiding
