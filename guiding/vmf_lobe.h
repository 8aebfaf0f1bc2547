// One von Mises-Fisher lobe on the unit sphere S^2 (paper Sec. 3.1 and Appendix A): evaluation in
// the numerically stable form of Eq. 6, Jakob's (2012) stable sampling, mean cosine <-> kappa
// (Eq. 15 and Eq. 43), product (Eq. 38-40), multiplicative inverse (Eq. 41), moment-preserving
// merge (A.3) and split (A.4), and the closed-form chi-square merge cost (Eq. 24-27).
//
// Conventions used throughout:
//  - v(w | mu, kappa) is the normalised vMF pdf over solid angle (integrates to 1 over S^2).
//  - A VMFLobe carries a weight (pi_k in a mixture); functions named *Pdf ignore the weight,
//    functions named *Evaluate multiply by it.
//  - kappa is clamped to [0, kMaxKappa] wherever it is produced; kappa = 0 is the uniform
//    distribution 1/(4 pi). Every function returns finite values for finite inputs.
#pragma once

#include <span>

#include <glm/glm.hpp>

namespace guiding {

// Largest concentration any function here produces. With float mean cosines the Banerjee
// estimate (Eq. 15) reaches ~1.7e7 for the largest float below 1, so 1e7 is the practical limit
// of float precision (a lobe of angular width ~3e-4 rad); mean cosines >= 1 map to this cap.
constexpr float kMaxKappa = 1.0e7f;

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvFourPi = 0.07957747154594766788f;  // pdf of the uniform sphere (kappa = 0)

// Float evaluation flushes exp(kappa (cos - 1)) to 0 when the exponent is below this (where exp
// would leave the normal float range, ln(FLT_MIN) = -87.34): the density is then < 1.3e-38 C,
// far below anything a sum of pdfs can resolve, and the scalar and SIMD kernels avoid the
// very slow denormal arithmetic. The double-precision functions do not flush.
constexpr float kMinPdfExponent = -87.3f;

struct VMFLobe {
    glm::vec3 mean{0.0f, 0.0f, 1.0f};  // mu, unit length
    float kappa = 0.0f;                // concentration, >= 0
    float weight = 1.0f;               // mixture weight pi (or amplitude), >= 0
};

// A lobe times a positive scalar, with the scalar also given as its natural logarithm so that
// factors too large or small for float (e.g. the inverse of a kappa = 1e4 lobe) stay usable.
//   scale * v(w | mean, kappa)   represents the function; scale = min(exp(logScale), FLT_MAX).
struct ScaledVMFLobe {
    glm::vec3 mean{0.0f, 0.0f, 1.0f};
    float kappa = 0.0f;
    float scale = 1.0f;
    double logScale = 0.0;
};

// ---- Evaluation (Eq. 6) ---------------------------------------------------------------------

// Normalisation constant C(kappa) = kappa / (2 pi (1 - exp(-2 kappa))) of Eq. 6, computed with
// expm1 so that C -> 1/(4 pi) smoothly as kappa -> 0.
//   kappa: concentration (negative or non-finite values are treated as 0 / kMaxKappa).
//   returns C(kappa) in [1/(4 pi), ~kappa/(2 pi)].
float vmfNormalization(float kappa);
double vmfNormalization(double kappa);

// Natural log of C(kappa), finite for every kappa >= 0 (used by the log-domain helpers).
double vmfLogNormalization(double kappa);

// vMF pdf as a function of the cosine to the mean, Eq. 6: C(kappa) exp(kappa (cosTheta - 1)).
//   kappa: concentration >= 0.  cosTheta: clamped to [-1, 1].
//   returns the density per steradian (>= 0, finite).
float vmfPdf(float kappa, float cosTheta);
double vmfPdf(double kappa, double cosTheta);

// vMF pdf at a direction. Uses 1 - mu.w = |w - mu|^2 / 2, which keeps full relative precision
// near the mean (important for kappa >= 1e4). Ignores lobe.weight.
//   direction: unit vector.  returns v(direction | lobe.mean, lobe.kappa).
float vmfPdf(const VMFLobe& lobe, glm::vec3 direction);

// lobe.weight * vmfPdf(lobe, direction).
float vmfEvaluate(const VMFLobe& lobe, glm::vec3 direction);

// ---- Sampling (Jakob 2012) -------------------------------------------------------------------

// Cosine to the mean of a sample (Jakob 2012, with u replaced by 1 - u so that u = 0 maps to
// the mean and never to a point of zero density): w = 1 + log(1 - u + u exp(-2 kappa)) / kappa,
// evaluated as 1 + log1p(u expm1(-2 kappa)) / kappa for kappa < 1; kappa = 0 gives w = 1 - 2u.
//   u: uniform in [0, 1).  returns w in [-1, 1].
float sampleVMFCosine(float kappa, float u);

// 1 - w of the same sample, kept at full relative precision (w itself is quantised to 6e-8
// near 1 in float, which would be most of 1 - w for kappa >= 1e5). In [0, 2].
float sampleVMFOneMinusCosine(float kappa, float u);

// Draws a direction from v(. | mean, kappa).
//   mean: mean direction (renormalised with safeNormalize).  kappa >= 0.
//   u: two independent uniforms in [0, 1).
//   returns a unit direction; its pdf is vmfPdf(kappa, dot(mean, result)).
glm::vec3 sampleVMF(glm::vec3 mean, float kappa, glm::vec2 u);

// ---- Mean cosine <-> concentration ----------------------------------------------------------

// Banerjee et al. (2005) estimate of kappa from the mean cosine rbar (Eq. 15):
//   kappa = (3 rbar - rbar^3) / (1 - rbar^2), with 1 - rbar^2 formed as (1 - rbar)(1 + rbar).
//   rbar: mean resultant length; values <= 0 (or NaN) give 0, values >= 1 give kMaxKappa.
//   returns kappa in [0, kMaxKappa]. Relative error vs the exact inverse of Eq. 43 is < 5 %
//   (largest, 4.9 %, near kappa = 5; exact in both limits kappa -> 0 and kappa -> inf).
float meanCosineToKappa(float rbar);
double meanCosineToKappa(double rbar);

// Same estimate from oneMinusRbar = 1 - rbar, for callers that hold it with more precision
// than rbar itself (large kappa). oneMinusRbar <= 0 gives kMaxKappa, >= 1 gives 0.
double oneMinusMeanCosineToKappa(double oneMinusRbar);

// Mean cosine of a vMF lobe, Eq. 43: rbar(kappa) = coth(kappa) - 1/kappa, evaluated with a
// series k/3 - k^3/45 + 2k^5/945 for small kappa and 2/expm1(2k) for the coth excess.
//   kappa >= 0.  returns rbar in [0, 1).
float kappaToMeanCosine(float kappa);
double kappaToMeanCosine(double kappa);

// 1 - rbar(kappa), precise also for large kappa (~ 1/kappa).
double kappaToOneMinusMeanCosine(double kappa);

// Exact inverse of Eq. 43 (Newton iterations started from the Banerjee estimate; for
// 1 - rbar < 0.05, i.e. kappa > 20, kappa = 1 / (1 - rbar) to double precision). Used by the
// moment-preserving merge and split so that they preserve r = pi rbar mu exactly.
//   returns kappa in [0, kMaxKappa]; relative error < 1e-12 below the cap.
double meanCosineToKappaExact(double rbar);
double oneMinusMeanCosineToKappaExact(double oneMinusRbar);

// Weighted second moment E[w w^T] of v(. | mean, kappa), times lobe.weight:
//   weight * ( (rbar/kappa) (I - mu mu^T) + (1 - 2 rbar/kappa) mu mu^T ),  rbar/kappa -> 1/3.
// Useful as the input of splitLobe for an ideal lobe and in tests.
glm::mat3 vmfDirectionSecondMoment(const VMFLobe& lobe);

// ---- Product and inverse (Appendix A.1, A.2) -----------------------------------------------

// Product of two normalised lobes (weights ignored), Eq. 38-40:
//   v(w | a) v(w | b) = s_ab v(w | mu_ab, kappa_ab),  kappa_ab = |k_a mu_a + k_b mu_b|,
//   mu_ab = (k_a mu_a + k_b mu_b) / kappa_ab,  s_ab = integral of the product (Eq. 40, last
//   line, evaluated in log space). kappa_ab = 0 (both uniform or exactly opposite equal lobes)
//   gives mean = a.mean. kappa_ab is clamped to kMaxKappa.
//   returns {mu_ab, kappa_ab, s_ab, log s_ab}.
ScaledVMFLobe vmfProduct(const VMFLobe& a, const VMFLobe& b);

// Weighted product: a.weight v_a(w) * b.weight v_b(w) = result.weight * v(w | result).
//   returns the product lobe with weight = a.weight * b.weight * s_ab (0 on underflow).
VMFLobe vmfWeightedProduct(const VMFLobe& a, const VMFLobe& b);

// Float fast path of vmfWeightedProduct for per-query use (productWithCosine / Bsdf): the same
// Eq. 38-40, with the exponent k_ab - k_a - k_b formed as -k_a k_b |mu_a - mu_b|^2 /
// (k_ab + k_a + k_b) so that it does not cancel for large kappas. Agrees with the double
// version within ~1e-5 relative (tested). Means are assumed unit: a deviation e from unit
// length shifts the exponent by ~ k_a k_b / (k_a + k_b) * e (negligible unless both lobes are
// sharp).
VMFLobe vmfWeightedProductFloat(const VMFLobe& a, const VMFLobe& b);

// Integral over S^2 of v_a v_b (weights ignored), i.e. s_ab of Eq. 40 / the "⊗" of Eq. 25.
float vmfProductIntegral(const VMFLobe& a, const VMFLobe& b);

// Multiplicative inverse, Eq. 41: 1 / v(w | mu, kappa) = S v(w | -mu, kappa) with
//   S = (4 pi sinh(kappa) / kappa)^2 = 4 pi^2 (1 - exp(-2k))^2 / (k^2 exp(-2k)).
// Weight ignored. S overflows float for kappa > ~40: use logScale then.
//   returns {-mu, kappa, min(S, FLT_MAX), log S}.
ScaledVMFLobe vmfInverse(const VMFLobe& lobe);

// Natural log of  integral over S^2 of  v_a(w) v_b(w) / v_c(w) dw  (weights ignored), in closed
// form: log( C_a C_b / C_c * 4 pi sinh|eta| / |eta| ),  eta = k_a mu_a + k_b mu_b - k_c mu_c,
// with C(k) = k / (4 pi sinh k). This is the building block of Eq. 27. Finite for all inputs.
double vmfLogProductRatioIntegral(const VMFLobe& a, const VMFLobe& b, const VMFLobe& c);

// ---- Merge and split (Appendix A.3, A.4; chi-square merge cost Eq. 24-27) -------------------

// Moment-preserving merge (A.3, Eq. 42-43): weight = w_a + w_b,
//   r = w_a rbar_a mu_a + w_b rbar_b mu_b,  mean = r / |r|,  rbar = |r| / weight,
//   kappa = meanCosineToKappaExact(rbar) (computed in double so large kappas survive), so that
//   weight * rbar(kappa) * mean = r (moments preserved; the fitter's own M-step may use Eq. 15).
// Degenerate cases: total weight 0 -> the lobe of larger kappa with weight 0; |r| = 0 (e.g.
// opposite equal lobes) -> mean of the heavier lobe, kappa 0.
VMFLobe mergeLobes(const VMFLobe& a, const VMFLobe& b);

// Moment-preserving merge of any number of lobes (same rules as the pairwise version; an empty
// span gives a zero-weight uniform lobe).
VMFLobe mergeLobes(std::span<const VMFLobe> lobes);

// Closed-form upper bound of the chi-square divergence caused by replacing lobes a and b by
// `merged` (Eq. 24 solved by Eq. 27 with Eq. 25, 26):
//   C = (w_a^2 s_aa I_aa + 2 w_a w_b s_ab I_ab + w_b^2 s_bb I_bb) / w_m - w_m,
//   where s_xy I_xy = integral v_x v_y / v_m (vmfLogProductRatioIntegral) and w_m = merged.weight.
// Computed in double / log space; clamped to [0, FLT_MAX] (rounding can make the exact 0 of
// identical lobes slightly negative). A merged weight of 0 returns 0.
float chiSquareMergeCost(const VMFLobe& a, const VMFLobe& b, const VMFLobe& merged);

// Convenience: chiSquareMergeCost(a, b, mergeLobes(a, b)).
float chiSquareMergeCost(const VMFLobe& a, const VMFLobe& b);

// Input of the PCA split (A.4): the weighted second moment of the sample directions assigned
// to the lobe, in world space,
//   secondMoment = sum_n w_n gamma_k(w_n) w_n w_n^T / sum_n w_n gamma_k(w_n),
// a symmetric 3x3 matrix with trace 1 (it is additive over batches, so the incremental fitter
// can keep it as a running sum and divide by the weight sum). splitLobe projects it onto the
// tangent plane of the lobe's mean: the tangent covariance
//   Sigma_t = T^T M T - (T^T m)(T^T m)^T  (T = [t b], the frame of buildOrthonormalBasis(mu),
// m = the samples' first moment) is evaluated as T^T M T, i.e. assuming m is parallel to mu,
// which holds after an M-step (mu = r / |r|, Eq. 15).
struct LobeDirectionStatistics {
    glm::mat3 secondMoment{1.0f / 3.0f};  // E[w w^T] (glm::mat3 is column-major, symmetric)
};

struct SplitLobes {
    VMFLobe first;
    VMFLobe second;
};

// Moment-preserving PCA split (A.4, Eq. 44-46). The principal eigenvector v1 (eigenvalue
// lambda1) of the tangent covariance sets the offset: mu_i = normalize(mu + v1 sqrt(lambda1)/2),
// mu_j = 2 mu (mu . mu_i) - mu_i (Eq. 45), weights w/2 each, rbar_i = rbar_j =
// rbar / (mu . mu_i) (Eq. 46), kappa from meanCosineToKappaExact. So
// w_i rbar_i mu_i + w_j rbar_j mu_j = w rbar mu. If the offset is too wide for the lobe's mean
// cosine (rbar / (mu . mu_i) >= 1) it is shortened so that 1 - mu . mu_i = (1 - rbar) / 2,
// which keeps the moments preserved.
// If the tangent covariance is degenerate (lambda1 <= ~1e-12, e.g. all samples on the mean)
// the lobe's own tangent variance rbar/kappa (see vmfDirectionSecondMoment) along the frame's
// tangent is used instead, so the split is always defined.
//   lobe: the component k to split.  statistics: its direction moments (see above).
//   returns the two new lobes.
SplitLobes splitLobe(const VMFLobe& lobe, const LobeDirectionStatistics& statistics);

}  // namespace guiding
