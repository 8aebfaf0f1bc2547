// Pruning of lobes the data does not hold up (added by this project; the paper has no such
// step). The MAP weight prior of Eq. 37 keeps every lobe near pi_prior of the weight whatever
// its data, so a lobe that once caught a few samples stays in the mixture with about pi_prior of
// the density, where the target may have none: on bench_guiding's 5-lobe target a sixth, broad
// lobe holding 0.36% of the samples keeps 1.3% of the weight, and that weight is most of the
// fit's chi-square divergence (Eq. 19). Such lobes are what a region's first fit leaves of its
// 16-lobe initialisation where no data lies; region_fit.cpp prunes them there (FitConfig::
// pruneShare), not in later updates, where low-share lobes on path-traced data still help.
#pragma once

#include "guiding/sufficient_statistics.h"
#include "guiding/vmm.h"

namespace guiding {

// Removes every lobe whose share of the statistics' total weight (W_k / sum_j W_j: over the
// earlier batches and this one, Eq. 29) is below `share`, together with its statistics (the last
// lobe moves into a removed slot, as merging does). The weights are left for the caller's M-step
// to renormalise. Keeps at least one lobe (the one with the most weight); share <= 0 or a total
// weight that is not positive and finite removes nothing. Returns the number removed.
int pruneLobesWithoutData(VMFMixture& mixture, SufficientStatistics& statistics, float share);

}  // namespace guiding
