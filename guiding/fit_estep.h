// The expectation step of the weighted EM (Eq. 12-14) fused with the accumulation of every sum
// the M-step (Eq. 14-16, 34), the PCA split (A.4) and the split criterion (Eq. 22) need. The
// soft assignments are formed in the log domain (log-sum-exp over the lobes), so a sample far
// from every concentrated lobe still gets finite responsibilities instead of 0/0.
//
// Three implementations of the same arithmetic: a scalar reference (std::exp), an SSE4.1
// kernel processing 4 lobes per register and an AVX2 kernel processing 8 (polynomial exp,
// < 2 ulp; no FMA contraction). Per-sample sums are accumulated in float over blocks of
// kEStepBlockSize samples and flushed to double, in the same order in all versions.
#pragma once

#include "guiding/fit_batch.h"
#include "guiding/sufficient_statistics.h"
#include "guiding/vmm.h"

namespace guiding {

constexpr int kEStepBlockSize = 64;
// Eq. 22 terms are clamped to this before squaring, so that a block of float squares stays
// finite (64 x 1e36 < FLT_MAX); a term this large makes the estimate insignificant anyway.
constexpr float kSplitTermLimit = 1.0e18f;
// The batch is processed in chunks of this many samples, each summed on its own and the chunk
// sums added in chunk order, so that a big region's E-step can run on several threads
// (PreparedBatch::parallelFor) with the same result as on one.
constexpr size_t kEStepChunkSize = 16384;
static_assert(kEStepChunkSize % kEStepBlockSize == 0, "chunks are whole blocks");

struct EStepResult {
    // Sums over the batch with gamma_k from the mixture passed in (Eq. 14, 34, A.4).
    SufficientStatistics statistics{};
    // Eq. 22 numerator per lobe: sum_n gamma_k(omega_n) w_n^2 p_n / V(omega_n). With
    // sum w = N, C_split(k) = splitSum[k] / N - pi_k.
    double splitSum[kMaxLobes]{};
    // The squares of the same terms (each term clamped to kSplitTermLimit first), for the
    // standard error of the estimate of Eq. 22: the split test of lobe_splitting.h.
    double splitSquareSum[kMaxLobes]{};
    // pi_k of the mixture the E-step ran with (the split test compares Eq. 22 with these).
    float lobeWeight[kMaxLobes]{};
    double logLikelihood = 0.0;  // Eq. 12: sum_n w_n log V(omega_n | Theta)
    double weightSum = 0.0;      // sum_n w_n over the batch
};

// Scalar reference. `mixture` must have lobeCount >= 1 and padding lanes of weight 0.
//   result: overwritten.
void expectationStepScalar(const VMFMixture& mixture, const PreparedBatch& batch,
                           EStepResult& result);

// SSE4.1 version of the same computation (results equal to the reference within ~1e-6 rel.).
void expectationStepSse(const VMFMixture& mixture, const PreparedBatch& batch,
                        EStepResult& result);

// AVX2 version (8 lobes per register). Only call when cpuSupportsAvx2() (vmm_simd.h).
void expectationStepAvx2(const VMFMixture& mixture, const PreparedBatch& batch,
                         EStepResult& result);

// The kernel the fit uses: that of activeSimdLevel() (vmm_simd_level.h: by default AVX2 when
// the CPU has it, else SSE4.1; SimdLevel::Scalar calls expectationStepScalar).
void expectationStep(const VMFMixture& mixture, const PreparedBatch& batch,
                     EStepResult& result);

}  // namespace guiding
