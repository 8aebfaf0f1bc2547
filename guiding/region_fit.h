// Fitting the parallax-aware VMM of one spatial region (Sec. 4.1-4.3, Sec. 5): weighted EM with
// MAP priors, chi-square split and merge, incremental updates on sufficient statistics, sample
// reprojection to the reference point. The field (kd-tree) calls only what is declared here.
// This is the contract between the fitting code and the field; members and functions may be
// added, but what is declared here keeps its meaning.
//
// Threading: every function here is pure with respect to global state (no statics, no global
// random generator); different regions may be fitted concurrently from different threads.
// Determinism: results depend only on the inputs and the `seed` argument.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "guiding/sufficient_statistics.h"
#include "guiding/training_sample.h"
#include "guiding/vmm.h"

namespace guiding {

struct PreparedBatch;  // fit_batch.h

// Runs body(i) for every i in [0, count), possibly on several threads, and returns when all
// have finished (Field passes its thread pool's parallelFor). An empty one runs them in order.
// A fit given one computes exactly what it computes without (the work is split the same way).
using ChunkParallelFor =
    std::function<void(size_t count, const std::function<void(size_t item)>& body)>;

// body(i) for every i in [0, count): through parallelFor when it is set, else in order.
inline void runChunkItems(const ChunkParallelFor& parallelFor, size_t count,
                          const std::function<void(size_t item)>& body) {
    if (parallelFor) {
        parallelFor(count, body);
    } else {
        for (size_t item = 0; item < count; ++item) body(item);
    }
}

struct FitConfig {
    int initialLobes = 16;            // spherical Fibonacci initialisation (Sec. 5)
    int maxLobes = kMaxLobes;         // split never exceeds this
    float splitThreshold = 0.5f;      // t_split (Sec. 4.1)
    // A lobe splits only when its Eq. 22 estimate exceeds t_split by this many standard errors
    // of the estimate (lobe_splitting.h): on path-traced samples the estimate of a lobe that
    // holds a few dozen noisy samples is mostly their noise. 0: the paper's plain test.
    float splitSignificance = 2.0f;
    float mergeThreshold = 0.025f;    // t_merge (Sec. 4.1)
    bool splitAndMerge = true;        // off: plain weighted EM (the baseline of Fig. 2)
    bool parallax = true;             // Sec. 4.3 reprojection + warping
    float weightPrior = 0.01f;        // pi_prior (Eq. 37)
    float meanCosinePrior = 0.0f;     // rbar_prior (Eq. 37)
    float priorSampleCount = 0.2f;    // N_prior (Eq. 37)
    float relativeLogLikelihoodThreshold = 0.005f;  // EM stopping criterion
    int maxEmIterations = 100;
    // E+M steps on a batch for a region whose mixture is already fitted (Sec. 4.2): 1 is Neal &
    // Hinton's incremental EM that Eq. 28-29 follow, one E-step of the batch under the previous
    // mixture, its statistics added to those of the earlier batches, one M-step; the split
    // test then reads that E-step. 0: iterate to convergence (relativeLogLikelihoodThreshold,
    // maxEmIterations) as a region's first fit does, which costs one more E-step of the batch
    // at least (usually two). First fits always iterate.
    int incrementalEmSteps = 1;
    float subdivisionDecay = 0.25f;   // alpha of Eq. 30
    // --- added by the fitting code -------------------------------------------------------
    float initialKappa = 5.0f;        // concentration of the 16 initial Fibonacci lobes
    int maxSplitRounds = 8;           // split -> partial wEM -> re-check rounds (Sec. 4.1)
    int maxPartialEmIterations = 20;  // cap of each partial wEM on freshly split lobes
    int mergeCheckPoints = 3;         // random points of the region where C_merge is also
                                      // checked with warped lobes (Sec. 5), besides p (0..16)
    // A region's first fit removes the lobes holding less than this share of its sample weight
    // (lobe_pruning.h): leftovers of the 16-lobe initialisation where no data lies, which the
    // weight prior would keep at ~pi_prior. Later updates keep every lobe (pruning them too
    // raised relMSE on glossy_small_lights by 12%). 0: never.
    float pruneShare = 0.005f;
};

// Everything a region keeps between iterations: the mixture, the per-lobe sufficient
// statistics of the incremental scheme (Eq. 28-29) and what parallax needs.
struct RegionFitState {
    // The fitted mixture, means and distances relative to `referencePoint` (Eq. 31-32). Before
    // the first successful fit it is the Fibonacci initialisation (or a parent's mixture).
    VMFMixture mixture{};
    // Statistics accumulated over all previous batches (Eq. 29), decayed on spatial split
    // (Eq. 30); statistics.lobeCount == mixture.lobeCount.
    SufficientStatistics statistics{};
    // p of Eq. 31-33: samples are reprojected to it and lobes warped from it.
    glm::vec3 referencePoint{0.0f};
    // N of Eq. 37: number of valid samples seen so far, never decayed (Sec. 5).
    double sampleCount = 0.0;
    // Number of successful fits (batches that changed the mixture).
    uint64_t updateCount = 0;
    // True once a batch with at least one valid, non-zero sample has been fitted; while false
    // the mixture is only an initial guess.
    bool valid = false;
};

// Bounds of the region in world space (used to draw the 3 random merge-check points, Sec. 5).
struct RegionBounds {
    glm::vec3 lower{0.0f};
    glm::vec3 upper{0.0f};
};

// Number of values of SampleRejection (None included): rejectedSamples is indexed by it.
constexpr int kSampleRejectionKinds = 6;

// What one fit did (all counts are for the batch passed in).
struct FitReport {
    int emIterations = 0;           // full wEM iterations (E+M) run on the batch
    int partialEmIterations = 0;    // partial wEM iterations on split lobes, all rounds
    double logLikelihood = 0.0;     // Eq. 12 on the batch with the mixture of the last E-step
                                    // (after incrementalEmSteps: the one before the last
                                    // M-step), divided by the batch weight sum (mean log-pdf
                                    // per unit weight)
    int splits = 0;
    int merges = 0;
    int prunes = 0;                 // lobes removed for lack of data (FitConfig::pruneShare)
    int lobeCount = 0;              // lobes after the fit
    uint64_t validSamples = 0;      // accepted samples (zero-radiance ones included)
    uint64_t zeroValuedSamples = 0; // accepted samples with radiance == 0
    std::array<uint64_t, kSampleRejectionKinds> rejectedSamples{};  // by SampleRejection
    bool updated = false;           // false: no valid non-zero sample, mixture kept unchanged
};

// Resets `state`: config.initialLobes lobes (clamped to 1..maxLobes) on a spherical Fibonacci
// set with kappa = config.initialKappa and equal weights, infinite distances, zero statistics,
// sampleCount 0, valid false. `referencePoint` becomes p of Eq. 31-33.
void initializeRegion(RegionFitState& state, const FitConfig& config, glm::vec3 referencePoint);

// One incremental update (Sec. 4.2): rejects and counts invalid samples, normalises the batch
// weights (Eq. 16-17, in double), reprojects the samples to state.referencePoint (Eq. 33, when
// config.parallax), runs wEM on the batch alone whose M-step uses state.statistics + the batch
// statistics with the MAP priors (Eq. 28-29, 37), then merge and split (Sec. 4.1) with the
// parallax-aware merge check inside `bounds` (Sec. 5). The batch statistics are then added to
// state.statistics and the batch's valid count to state.sampleCount.
//   state  : region to update; if state.mixture.lobeCount == 0 it is initialised first
//            (initializeRegion with the current referencePoint).
//   batch  : samples of this region for this iteration (any may be invalid).
//   bounds : the region's box, for the random merge-check points.
//   seed   : seeds the merge-check points; same inputs + seed -> same result.
//   parallelFor: runs the E-steps' sample chunks (fit_estep.h), e.g. on a thread pool.
//   scratch: where the prepared batch goes (fit_batch.h); a caller fitting many regions
//            hands in one per thread so that their arrays are reused (null: a local one).
// Returns what happened; when no valid sample with non-zero weight exists the state is left
// unchanged (report.updated == false).
FitReport updateRegionIncremental(RegionFitState& state, std::span<const TrainingSample> batch,
                                  const RegionBounds& bounds, const FitConfig& config,
                                  uint64_t seed, const ChunkParallelFor& parallelFor = {},
                                  PreparedBatch* scratch = nullptr);

// Batch fit from scratch (Sec. 4.1; the exponential baseline scheme and the tests): the state
// is re-initialised (keeping state.referencePoint), then wEM on all samples, merge, split.
// Afterwards state.statistics hold the statistics of `samples` and state.sampleCount their
// valid count, so incremental updates can follow. Parameters and return as above.
FitReport fitRegionBatch(RegionFitState& state, std::span<const TrainingSample> samples,
                         const RegionBounds& bounds, const FitConfig& config, uint64_t seed,
                         const ChunkParallelFor& parallelFor = {},
                         PreparedBatch* scratch = nullptr);

// Eq. 30: statistics scaled by alpha (0 <= alpha <= 1) when the region is split and its state
// passed to the children. sampleCount (the N of the priors) is not decayed (Sec. 5); the
// mixture is unchanged.
void decayRegionStatistics(RegionFitState& state, float alpha);

// Moves p (e.g. to a child region's sample mean after a spatial split): every lobe is warped
// to the new point (Eq. 32: mu' = normalize(o_k - p'), d' = |o_k - p'|, o_k = p + mu d), the
// per-lobe direction statistics are rotated with their lobe so that mean cosines are kept.
// Lobes with infinite distance keep their direction.
void moveReferencePoint(RegionFitState& state, glm::vec3 newReferencePoint);

// Appends an exact binary image of `state` (versioned, little-endian as in memory) to `out`.
void serializeRegionState(const RegionFitState& state, std::vector<uint8_t>& out);

// Reads a state written by serializeRegionState starting at bytes[offset]; advances `offset`.
// Throws std::runtime_error naming the offset and the problem on truncated data, a wrong tag
// or version, or out-of-range values (lobe counts, non-finite parameters).
void deserializeRegionState(std::span<const uint8_t> bytes, size_t& offset,
                            RegionFitState& state);

}  // namespace guiding
