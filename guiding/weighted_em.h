// Weighted EM for a VMM (Sec. 4.1, Eq. 12-18) with the MAP estimators of Sec. 5 (Eq. 37) and
// the incremental formulation of Sec. 4.2 (Eq. 28-29): the M-step works on the sum of the
// statistics gathered from earlier batches ("prior") and those of the current batch, so each
// EM iteration touches only the new batch. A batch fit from scratch is the special case of
// empty prior statistics.
#pragma once

#include <span>

#include "guiding/fit_batch.h"
#include "guiding/fit_estep.h"
#include "guiding/region_fit.h"
#include "guiding/sufficient_statistics.h"
#include "guiding/vmm.h"

namespace guiding {

// MAP M-step of all lobes from `combined` statistics (prior + batch):
//   Eq. 16 pi_k = W_k / sum W, then Eq. 37 pi'_k = (pi_k + pi_prior) / (1 + K pi_prior);
//   Eq. 14 rbar_k = |r_k| / W_k, Eq. 37 rbar'_k = (rbar_k pi'_k N + rbar_prior N_prior) /
//   (pi'_k N + N_prior), formed on 1 - rbar in double; Eq. 15 mu_k = r_k / |r_k|, kappa_k from
//   rbar'_k (Banerjee); Eq. 34 d_k = sum w gamma v / sum w gamma v / d' (harmonic mean).
//   sampleCount: N of Eq. 37 (all valid samples so far, never decayed).
//   parallax: false keeps every distance at +inf.
// Lobes without any statistics keep their mean and distance; weights always sum to 1. If the
// total weight is 0 the mixture is left unchanged.
void maximizationStep(const SufficientStatistics& combined, double sampleCount,
                      const FitConfig& config, VMFMixture& mixture);

// Partial M-step (Sec. 4.1, split): only the lobes listed in `lobes` are re-estimated, the
// others stay fixed; the listed lobes share the total weight they had before, in proportion
// to their W_k. Same estimators as above otherwise.
void partialMaximizationStep(const SufficientStatistics& combined, double sampleCount,
                             const FitConfig& config, std::span<const int> lobes,
                             VMFMixture& mixture);

// True when the mean log-likelihood changed by at most config.relativeLogLikelihoodThreshold
// relative to max(|previous|, 1) (the guard keeps the test meaningful near 0).
bool logLikelihoodConverged(double previous, double current, const FitConfig& config);

// `steps` (>= 1) rounds of E-step -> M-step on prior + batch statistics (Sec. 4.2, Neal &
// Hinton's incremental EM with steps = 1). No convergence test and no closing E-step:
//   current: on return holds the last E-step, made with the mixture before the last M-step
//   (its statistics are those the M-step used; its lobeWeight that mixture's weights).
//   returns steps.
int runIncrementalEmSteps(VMFMixture& mixture, const SufficientStatistics& prior,
                          double sampleCount, const PreparedBatch& batch, const FitConfig& config,
                          int steps, EStepResult& current);

// Runs wEM on `batch` until logLikelihoodConverged or `maxIterations` M-steps:
//   E-step (fit_estep.h) -> M-step on prior + batch statistics -> E-step -> test -> ...
//   partialLobes: empty: full M-step; else only these lobes are updated (partial wEM), and
//                 the log-likelihood change is taken relative to the share of the batch weight
//                 these lobes hold (the rest of the mixture is fixed, so only their samples
//                 change their likelihood).
//   current: on return holds the E-step of the final mixture (statistics, Eq. 22 sums, LL).
//   returns the number of M-steps performed.
int runWeightedEm(VMFMixture& mixture, const SufficientStatistics& prior, double sampleCount,
                  const PreparedBatch& batch, const FitConfig& config,
                  std::span<const int> partialLobes, int maxIterations, EStepResult& current);

}  // namespace guiding
