// Splitting of mixture components (Sec. 4.1 "Splitting", Eq. 20-22, App. A.4): a lobe whose
// weighted chi-square divergence to the data it represents, estimated from the batch
// (Eq. 22), exceeds t_split is replaced by two lobes placed by PCA of its directional
// statistics; the new lobes then go through a partial wEM with all other lobes fixed, and the
// criterion is evaluated again.
#pragma once

#include <span>

#include "guiding/fit_batch.h"
#include "guiding/fit_estep.h"
#include "guiding/region_fit.h"
#include "guiding/sufficient_statistics.h"
#include "guiding/vmm.h"

namespace guiding {

// Eq. 22 for every lobe from an E-step:
//   C_split(k) = pi_k ( 1/(N Phi^2) sum v_k L^2 / (V^2 p) - 1 ) = splitSum_k / N - pi_k,
// using the normalised weights (sum w = N = current.weightSum) and the pi_k the E-step ran
// with (current.lobeWeight): after an incremental EM step (FitConfig::incrementalEmSteps) the
// mixture's own weights are already those of the M-step that followed. The lobes of `mixture`
// must be those of the E-step (same count and order).
//   criteria: receives mixture.lobeCount values (0 when the batch is empty).
void splitCriteria(const VMFMixture& mixture, const EStepResult& current,
                   std::span<float> criteria);

// The standard error of each estimate of splitCriteria: the estimate is the mean of N terms
// X_n = gamma_k(omega_n) w_n^2 p_n / V(omega_n) (zero for zero-valued samples), so its error
// is sqrt((mean(X^2) - mean(X)^2) / N) (current.splitSquareSum holds sum X^2).
//   errors: receives mixture.lobeCount values (0 when the batch is empty).
void splitStandardErrors(const VMFMixture& mixture, const EStepResult& current,
                         std::span<float> errors);

// The split test: C_split(k) - config.splitSignificance * error(k) > config.splitThreshold.
bool lobeShouldSplit(float criterion, float standardError, const FitConfig& config);

// Replaces lobe `lobe` by two lobes (A.4, splitLobe of vmf_lobe.h): the PCA input is the
// second moment of the summed statistics (prior + batch) of the lobe; the first new lobe takes
// slot `lobe`, the second is appended. Both statistics are split alongside: weight sums and
// the statistics are divided along the split axis by a normal model of their directions (mass,
// conditional mean and variance of each side), so that weights, r_i + r_j = r_k and second
// moments add up to the parent's (the statistics counterpart of Eq. 44-46). Requires mixture.lobeCount < kMaxLobes.
//   returns the index of the appended lobe.
int splitLobeWithStatistics(VMFMixture& mixture, int lobe, SufficientStatistics& priorStatistics,
                            SufficientStatistics& batchStatistics);

// The split loop of Sec. 4.1: up to config.maxSplitRounds rounds of
//   criteria (Eq. 22) -> split every lobe that passes lobeShouldSplit (largest first, while fewer than
//   config.maxLobes lobes) -> partial wEM on the new lobes (others fixed) -> re-check.
//   current: E-step of the current mixture on `batch` on entry; kept current on return.
//   partialIterations: incremented by the partial M-steps performed.
//   returns the number of splits.
int splitLobesIteratively(VMFMixture& mixture, SufficientStatistics& priorStatistics,
                          double sampleCount, const PreparedBatch& batch,
                          const FitConfig& config, EStepResult& current,
                          int& partialIterations);

}  // namespace guiding
