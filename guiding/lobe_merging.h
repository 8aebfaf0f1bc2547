// Merging of mixture components (Sec. 4.1 "Merging", Eq. 23-27, App. A.3) made parallax-aware
// (Sec. 5): the chi-square merge cost of a pair is evaluated in closed form (Eq. 27 with the
// product integral Eq. 25 and the inverse Eq. 26, see chiSquareMergeCost in vmf_lobe.h) at the
// reference point and at random points of the region with all three lobes warped there
// (Eq. 32); a pair is merged only if the largest of these costs is below t_merge. The
// cheapest pair is merged first, and merging repeats until no pair qualifies.
#pragma once

#include <span>

#include <glm/glm.hpp>

#include "guiding/region_fit.h"
#include "guiding/sufficient_statistics.h"
#include "guiding/vmf_lobe.h"
#include "guiding/vmm.h"

namespace guiding {

// The lobe that replaces lobes i and j: moment-preserving merge (A.3, vmf_lobe.h mergeLobes)
// and the merged harmonic-mean distance (Eq. 34 on the summed statistics when they carry
// distance weight, else the pi-weighted harmonic mean of d_i and d_j).
struct MergedLobe {
    VMFLobe lobe;
    float distance = 0.0f;
};
MergedLobe mergedLobe(const VMFMixture& mixture, int i, int j,
                      const SufficientStatistics& statistics);

// max over {p} U checkPoints of C_merge(i, j) (Eq. 27) with lobes i, j and `merged` warped to
// the point (Eq. 32). Without check points (or with parallax off) only p is used.
//   returns a value >= 0 (FLT_MAX for pairs that must never merge).
float parallaxAwareMergeCost(const VMFMixture& mixture, int i, int j, const MergedLobe& merged,
                             glm::vec3 referencePoint, std::span<const glm::vec3> checkPoints);

// Repeatedly merges the cheapest pair whose parallax-aware cost is below
// config.mergeThreshold, until none is left or one lobe remains. The statistics in
// `priorStatistics` and `batchStatistics` (both with mixture.lobeCount lobes) are merged
// alongside (Eq. 42: sums add); the removed lobe's slot is filled by the last lobe.
//   checkPoints: the random points of the region (empty when parallax is off).
//   returns the number of merges performed.
int mergeLobesIteratively(VMFMixture& mixture, SufficientStatistics& priorStatistics,
                          SufficientStatistics& batchStatistics, glm::vec3 referencePoint,
                          std::span<const glm::vec3> checkPoints, const FitConfig& config);

// Removes lobe `index` from the mixture (the last lobe moves into its slot, padding written,
// weights not renormalised).
void removeMixtureLobe(VMFMixture& mixture, int index);

}  // namespace guiding
