// Operations on a whole von Mises-Fisher mixture (VMFMixture of vmm.h): evaluation (Eq. 7),
// sampling, weight normalisation, parallax warping to a query point (Eq. 31-32) and the
// product with a clamped-cosine / BSDF approximation (Eq. 4 right, Eq. 5, Sec. 5) that yields a
// new normalised mixture ready to sample.
//
// Each hot kernel has a scalar reference (suffix Scalar, used by the tests) and a SIMD version
// (vmm_simd.h: SSE4.1 with 4 lobes per register, AVX2+FMA with 8, chosen at run time). The
// unsuffixed functions dispatch to the widest SIMD version the CPU supports.
//
// All functions treat lanes >= lobeCount as padding and write padding (weight 0, kappa 0,
// mean (0,0,1), distance +inf) into every lane >= lobeCount of the mixtures they return.
#pragma once

#include <span>

#include <glm/glm.hpp>

#include "guiding/vmf_lobe.h"
#include "guiding/vmm.h"

namespace guiding {

// ---- Lobe access --------------------------------------------------------------------------

// Lobe `index` (0 <= index < kMaxLobes) of the mixture as a VMFLobe (distance not included).
inline VMFLobe getLobe(const VMFMixture& mixture, int index) {
    return VMFLobe{glm::vec3(mixture.meanX[index], mixture.meanY[index], mixture.meanZ[index]),
                   mixture.kappa[index], mixture.weight[index]};
}

// Writes lobe `index` (weight, kappa, mean) and its parallax distance (+inf: none).
void setLobe(VMFMixture& mixture, int index, const VMFLobe& lobe,
             float distance = std::numeric_limits<float>::infinity());

// Resets every lane >= mixture.lobeCount to padding (weight 0, kappa 0, mean (0,0,1), +inf).
void resetPadding(VMFMixture& mixture);

// Builds a mixture from up to kMaxLobes lobes (extra lobes are an error: returns false and
// leaves `out` empty). Distances are +inf unless `distances` has one entry per lobe.
// Weights are copied as given (call normalizeWeights if they should sum to 1).
bool makeMixture(std::span<const VMFLobe> lobes, VMFMixture& out,
                 std::span<const float> distances = {});

// Scales the weights of the active lobes so they sum to 1. Negative or non-finite weights are
// set to 0 first. If the sum is 0 (or lobeCount is 0) the weights become uniform 1/lobeCount.
//   returns false if the weights had to be replaced (no positive finite weight), else true.
bool normalizeWeights(VMFMixture& mixture);

// ---- Evaluation and sampling (Eq. 7) -------------------------------------------------------

// V(w | Theta) = sum_k pi_k v(w | mu_k, kappa_k) over the active lobes (Eq. 7); lobeCount 0
// gives the uniform 1/(4 pi) (see sampleMixture). kappa is clamped to [0, kMaxKappa].
// SIMD and scalar agree within 1e-6 relative (the SIMD exp is a degree-7 polynomial).
//   direction: unit vector.  returns the density per steradian (>= 0, finite).
float mixturePdf(const VMFMixture& mixture, glm::vec3 direction);        // SIMD (dispatch)
float mixturePdfScalar(const VMFMixture& mixture, glm::vec3 direction);  // reference

// Per-lobe weighted densities pi_k v(w | Theta_k) for every lane (padding lanes get 0), as the
// E-step needs them (gamma_k = weightedLobePdf[k] / returned sum, Eq. 13).
//   weightedLobePdf: array of kMaxLobes floats, written.  returns their sum = mixturePdf.
float mixtureLobePdfs(const VMFMixture& mixture, glm::vec3 direction,
                      float* weightedLobePdf);                          // SIMD (dispatch)
float mixtureLobePdfsScalar(const VMFMixture& mixture, glm::vec3 direction,
                            float* weightedLobePdf);                    // reference

// The Eq. 6 normalisation C(kappa_k) of every lane of one mixture (0 on padding lanes), kept
// next to a mixture that is evaluated more than once (a guided vertex evaluates its
// distribution for the light sample and the sampled direction): each evaluation then costs one
// exp per lane instead of two and a division.
struct alignas(64) LobeNormalizations {
    float value[kMaxLobes];
};
// C(kappa_k) for every lane of `mixture`, as the dispatched mixturePdf computes them.
void mixtureNormalizations(const VMFMixture& mixture, LobeNormalizations& normalizations);
// mixturePdf(mixture, direction), bit for bit, given the normalisations that
// mixtureNormalizations or the *Into products below wrote for this mixture at the same SIMD
// level (at the scalar level they are not read: the result is mixturePdfScalar's).
float mixturePdf(const VMFMixture& mixture, const LobeNormalizations& normalizations,
                 glm::vec3 direction);

// Index of the lobe selected by uLobe in [0, 1) from the weight CDF (weights need not be
// normalised; zero-weight lobes are never chosen unless all weights are 0, then lobe 0).
int selectLobe(const VMFMixture& mixture, float uLobe);

// Draws a direction: picks a lobe with uLobe (selectLobe), then samples it with u2 (sampleVMF).
//   returns a unit direction whose density is mixturePdf(mixture, result) (for normalised
//   weights). A mixture with lobeCount 0 returns a uniformly distributed direction (and
//   mixturePdf of such a mixture is 1/(4 pi), so the pair stays consistent).
glm::vec3 sampleMixture(const VMFMixture& mixture, float uLobe, glm::vec2 u2);
// Same with three uniforms: u.x selects the lobe, (u.y, u.z) sample it.
glm::vec3 sampleMixture(const VMFMixture& mixture, glm::vec3 u);

// ---- Parallax (Sec. 4.3) ---------------------------------------------------------------------

// Warps a parallax-aware mixture fitted at referencePoint p to queryPoint x (Eq. 31-32):
//   o_k = p + mu_k d_k,  mu_x,k = (o_k - x) / |o_k - x|, formed as s ((p - x) + mu_k d_k) with
//   s = 1 / max(d_k, |p - x|_inf) so that large scene coordinates neither cancel nor overflow.
//   Lobes with a distance that is +inf, NaN or below 1e-30 keep mu_k. If x coincides with o_k
//   (|o_k - x| <= 1e-6 d_k) the lobe keeps mu_k (no NaN).
//   Weights and kappas are unchanged; result.distance[k] = |o_k - x| (so the result can be
//   warped again from x), or +inf where the input was +inf.
VMFMixture warpMixture(const VMFMixture& mixture, glm::vec3 referencePoint,
                       glm::vec3 queryPoint);                           // SIMD (dispatch)
VMFMixture warpMixtureScalar(const VMFMixture& mixture, glm::vec3 referencePoint,
                             glm::vec3 queryPoint);                     // reference
// warpMixture written into `warped` (not aliasing `mixture`), without a temporary.
void warpMixtureInto(const VMFMixture& mixture, glm::vec3 referencePoint, glm::vec3 queryPoint,
                     VMFMixture& warped);                               // SIMD (dispatch)

// ---- Products for cosine and BSDF guiding (Eq. 4 right, Eq. 5, Sec. 5) ----------------------

// Concentration of the single vMF lobe around the normal that approximates the clamped cosine
// max(0, n.w) (Herholz et al. 2016 fit): max(0, n.w) ~ A * v(w | n, 2.18853), A = pi. Only the
// lobe shape matters for the normalised product (the amplitude cancels); A = pi makes the
// integral match (integral of max(0, n.w) = pi).
constexpr float kClampedCosineKappa = 2.18853f;
constexpr float kClampedCosineAmplitude = kPi;

// Normalised product of the mixture with the clamped-cosine lobe around `normal`:
//   V'(w) ∝ V(w) * v(w | n, kClampedCosineKappa), lobe k -> pi_k s_k v(w | mu_k', kappa_k')
//   (Eq. 38-40, float path vmfWeightedProductFloat), then weights renormalised. Same lobe
//   count; distances are copied from the input lobes (the result lives at the query point: do
//   not warp it again). If every product weight underflows, the cosine lobe itself is returned
//   as a 1-lobe mixture. The cosine lobe is positive below the horizon too, so the product
//   keeps some probability there (sampler and pdf agree, so estimators stay unbiased; the
//   tests measure an L1 distance of ~0.2-0.4 to the true normalised clamped-cosine product).
//   normal: unit surface normal oriented to the side being sampled (renormalised).
//   SIMD and scalar agree within 1e-5 relative in every weight (measured <= 5e-7; weights in
//   the float denormal range within a few ulps); kappa, mean and distance are the same bit for
//   bit (only the SIMD exp and Eq. 6 normalisation differ, by ~1e-6).
VMFMixture productWithCosine(const VMFMixture& mixture, glm::vec3 normal);        // SIMD (dispatch)
VMFMixture productWithCosineScalar(const VMFMixture& mixture, glm::vec3 normal);  // reference
// productWithCosine written into `product`, given the normalisations of `mixture`'s lanes (as
// mixtureNormalizations writes them: not recomputed) and writing those of the result's lanes
// (for mixturePdf with LobeNormalizations). product and productNormalizations may be the
// inputs themselves (the product is formed lane by lane).
void productWithCosineInto(const VMFMixture& mixture, const LobeNormalizations& normalizations,
                           glm::vec3 normal, VMFMixture& product,
                           LobeNormalizations& productNormalizations);  // SIMD (dispatch)

// Rough BSDF-times-cosine approximation of Sec. 5 (one lobe for the diffuse part, one for the
// glossy part), as a function of the incident direction w:
//   f(w) ~ diffuseWeight * v(w | normal, kClampedCosineKappa) + glossy.weight * v(w | glossy)
// diffuseWeight and glossy.weight are the integrals of the two parts (e.g. the diffuse and
// glossy albedos, or the BSDF's component selection probabilities); glossy.mean is typically
// the mirrored outgoing direction and glossy.kappa its roughness-derived concentration.
// A part with weight <= 0 is left out.
struct BsdfApproximation {
    glm::vec3 normal{0.0f, 0.0f, 1.0f};  // unit, on the side being sampled
    float diffuseWeight = 1.0f;          // >= 0
    VMFLobe glossy{{0.0f, 0.0f, 1.0f}, 0.0f, 0.0f};  // weight 0: no glossy part
};

// Normalised product V(w) * f(w) of the mixture with the BSDF approximation (Eq. 5): each of
// the K mixture lobes times each of the M <= 2 BSDF lobes (Eq. 38-40), weights renormalised.
// If K*M <= kMaxLobes all K*M product lobes are kept. Otherwise the kMaxLobes - 1 heaviest
// product lobes are kept and all the others are merged (moment-preserving, A.3) into the last
// lobe, which keeps the total weight and the first moment of what was dropped. Distances are
// copied from the mixture lobe of each product (+inf for the merged lobe). If every product
// weight underflows (or M = 0), the result is the BSDF approximation itself (or the input
// mixture, normalised, when M = 0). SIMD and scalar agree as for productWithCosine; when
// lobes are merged, product lobes whose weights tie within that ~1e-6 may be kept in the
// other order (or, at the boundary, the other one merged); the first moment is preserved.
VMFMixture productWithBsdfApproximation(const VMFMixture& mixture,
                                        const BsdfApproximation& bsdf);        // SIMD (dispatch)
VMFMixture productWithBsdfApproximationScalar(const VMFMixture& mixture,
                                              const BsdfApproximation& bsdf);  // reference
// productWithBsdfApproximation in the form of productWithCosineInto; here the outputs must not
// alias the inputs (each mixture lobe gives two product lobes).
void productWithBsdfApproximationInto(const VMFMixture& mixture,
                                      const LobeNormalizations& normalizations,
                                      const BsdfApproximation& bsdf, VMFMixture& product,
                                      LobeNormalizations& productNormalizations);  // SIMD

}  // namespace guiding
