// One von Mises-Fisher lobe in the common subset of C++ and GLSL (common_subset.h): the float
// formulas the shaders and the CPU side of the consistency tests evaluate, mirroring the
// library's float reference (guiding/vmf_lobe.cpp, guiding/sphere_utils.cpp) operation for
// operation where that is possible:
//   - evaluation in the stable form of Eq. 6 (kappa clamp to kPgVmfMaxKappa, 1 - mu.w formed
//     as |w - mu|^2 / 2, exponents below kPgVmfMinPdfExponent flushed to 0, kappa -> 0
//     giving 1/(4 pi));
//   - Jakob's (2012) sampling (sampleVMFOneMinusCosine / sampleVMF) in Duff et al.'s frame;
//   - the float product of two lobes (Eq. 38-40 as vmfWeightedProductFloat);
//   - mean cosine <-> kappa (Eq. 43) and its exact inverse, in float (the library works in
//     double there): series where the closed forms cancel, Newton steps for the inverse.
// No function here calls exp or log on an argument where a GPU's absolute-error bound for
// them (log: 2^-21 absolute on [0.5, 2] in the Vulkan spec) would destroy relative precision
// that the library keeps; where the library does so itself (sampling, k >= 1), it is mirrored.
//
// Units: directions are unit vectors; densities are per steradian.
#ifndef PG_SHADERS_SHARED_VMF_SHARED_H
#define PG_SHADERS_SHARED_VMF_SHARED_H

#include "shaders/shared/common_subset.h"

// Marks a loop over lobes as not to be unrolled (GLSL [[dont_unroll]],
// GL_EXT_control_flow_attributes; nothing in C++). NIR unrolls loops whose trip count it can
// bound, and it bounds every loop over mixture.lobes[k] by the array length (32): on lavapipe
// the unrolled copies of even a 5-line lobe loop took ~1 s to compile, with the attribute
// 0.06 s. The loops run lobeCount times, a number known only at run time, so unrolling buys
// nothing on any device.
#ifdef __cplusplus
#define PG_NO_UNROLL
#else
#extension GL_EXT_control_flow_attributes : require
#define PG_NO_UNROLL [[dont_unroll]]
#endif

PG_SHARED_BEGIN

// guiding::kMaxKappa, guiding::kMinPdfExponent, guiding::kClampedCosineKappa.
const float kPgVmfMaxKappa = 1.0e7f;
const float kPgVmfMinPdfExponent = -87.3f;
const float kPgClampedCosineKappa = 2.18853f;

// A weighted lobe with the parallax distance of the mixture lobe it belongs to.
struct PgVmfLobe {
    vec3 mean;       // mu, unit
    float kappa;     // >= 0
    float weight;    // pi (or amplitude), >= 0
    float distance;  // d of Eq. 34; +inf: no parallax
};

PG_FN PgVmfLobe pgMakeVmfLobe(vec3 mean, float kappa, float weight, float distance) {
    PgVmfLobe lobe;
    lobe.mean = mean;
    lobe.kappa = kappa;
    lobe.weight = weight;
    lobe.distance = distance;
    return lobe;
}

// The padding lane of guiding::VMFMixture: weight 0, kappa 0, mean (0,0,1), distance +inf.
PG_FN PgVmfLobe pgPaddingVmfLobe() {
    return pgMakeVmfLobe(vec3(0.0f, 0.0f, 1.0f), 0.0f, 0.0f, kPgInfinity);
}

// (kappa > 0) ? min(kappa, max) : 0; NaN -> 0, +inf -> max.
PG_FN float pgClampKappa(float kappa) { return kappa > 0.0f ? min(kappa, kPgVmfMaxKappa) : 0.0f; }

// (w > 0 and finite) ? w : 0.
PG_FN float pgSanitizedWeight(float weight) {
    const bool positiveFinite = weight > 0.0f && weight <= kPgFloatMax;  // NaN fails both
    return positiveFinite ? weight : 0.0f;
}

// ---- Spherical helpers (guiding/sphere_utils.cpp) ------------------------------------------

// v / |v| with v first scaled by its largest component; `fallback` for zero or non-finite v.
PG_FN vec3 pgSafeNormalize(vec3 v, vec3 fallback) {
    const float largest = max(abs(v.x), max(abs(v.y), abs(v.z)));
    const bool usable = largest > 0.0f && largest <= kPgFloatMax;  // NaN fails both
    const vec3 scaled = v / (usable ? largest : 1.0f);
    const vec3 normalized =
        scaled / sqrt(scaled.x * scaled.x + scaled.y * scaled.y + scaled.z * scaled.z);
    return usable ? normalized : fallback;
}

// Duff et al. 2017 (Listing 3) frame around unit n: tangent t, bitangent b, t x b = n. The sign
// is copysign(1, n.z), so -0 gives -1 exactly as std::copysign.
PG_FN void pgBuildOrthonormalBasis(vec3 n, PG_OUT(vec3) tangent, PG_OUT(vec3) bitangent) {
    const float sign = (floatBitsToUint(n.z) & 0x80000000u) != 0u ? -1.0f : 1.0f;
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    tangent = vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
    bitangent = vec3(b, sign + n.y * n.y * a, -n.y);
}

// ---- Mean cosine (Eq. 43) --------------------------------------------------------------------

// rbar(kappa) for kappa < 1 as the series of coth k - 1/k (terms up to k^15; the first
// omitted one is < 1e-8 relative at k = 1), where the closed form cancels in float.
PG_FN float pgMeanCosineSeries(float kappa) {
    const float k2 = kappa * kappa;
    float s = -2.2214608789979678e-08f;
    s = s * k2 + 2.1925947851873778e-07f;
    s = s * k2 - 2.1644042808063972e-06f;
    s = s * k2 + 2.1377799155576935e-05f;
    s = s * k2 - 2.1164021164021165e-04f;
    s = s * k2 + 2.1164021164021165e-03f;
    s = s * k2 - 2.2222222222222223e-02f;
    s = s * k2 + 3.3333333333333333e-01f;
    return s * kappa;
}

// d rbar / d kappa for kappa < 1: the derivative of the series above.
PG_FN float pgMeanCosineDerivativeSeries(float kappa) {
    const float k2 = kappa * kappa;
    float s = 15.0f * -2.2214608789979678e-08f;
    s = s * k2 + 13.0f * 2.1925947851873778e-07f;
    s = s * k2 + 11.0f * -2.1644042808063972e-06f;
    s = s * k2 + 9.0f * 2.1377799155576935e-05f;
    s = s * k2 + 7.0f * -2.1164021164021165e-04f;
    s = s * k2 + 5.0f * 2.1164021164021165e-03f;
    s = s * k2 + 3.0f * -2.2222222222222223e-02f;
    s = s * k2 + 3.3333333333333333e-01f;
    return s;
}

// Eq. 43: rbar(kappa) = coth(kappa) - 1/kappa in [0, 1); relative error a few ulps
// (kappa >= 1: (1 - 1/k) + 2 / (exp(2k) - 1), no cancellation).
PG_FN float pgKappaToMeanCosine(float kappa) {
    kappa = pgClampKappa(kappa);
    const float series = pgMeanCosineSeries(kappa);
    const float e = exp(-2.0f * kappa);  // exp(2k) - 1 = (1 - e) / e
    const float closed = (1.0f - 1.0f / kappa) + 2.0f * e / (1.0f - e);
    return kappa < 1.0f ? series : closed;
}

// 1 - rbar(kappa), with full relative precision for large kappa (~ 1/kappa).
PG_FN float pgKappaToOneMinusMeanCosine(float kappa) {
    kappa = pgClampKappa(kappa);
    const float series = 1.0f - pgMeanCosineSeries(kappa);
    const float e = exp(-2.0f * kappa);
    const float closed = 1.0f / kappa - 2.0f * e / (1.0f - e);
    return kappa < 1.0f ? series : closed;
}

// d rbar / d kappa = 1/k^2 - 1/sinh^2(k) (1/sinh^2 k = 4 e / (1 - e)^2 with e = exp(-2k)).
PG_FN float pgMeanCosineDerivative(float kappa) {
    const float series = pgMeanCosineDerivativeSeries(kappa);
    const float e = exp(-2.0f * kappa);
    const float closed = 1.0f / (kappa * kappa) - 4.0f * e / ((1.0f - e) * (1.0f - e));
    return kappa < 1.0f ? series : closed;
}

// Exact inverse of Eq. 43 (guiding::meanCosineToKappaExact) from the mean cosine given twice,
// as rbar and as oneMinusRbar = 1 - rbar, each with its own relative precision (the caller
// forms both without cancellation). The same branches as the library: rbar < 1e-3 a series
// start and Newton; 1 - rbar < 0.05 (kappa > 20) kappa = 1 / (1 - rbar); else Newton from
// Banerjee's estimate (Eq. 15). The Newton residual is taken on whichever of rbar and 1 - rbar
// is smaller, so that float keeps it relative. Returns kappa in [0, kPgVmfMaxKappa].
PG_FN float pgMeanCosineToKappaExact(float rbar, float oneMinusRbar) {
    if (!(rbar > 0.0f)) return 0.0f;
    if (!(oneMinusRbar > 0.0f)) return kPgVmfMaxKappa;
    if (rbar < 1e-3f) {
        float kappa = 3.0f * rbar * (1.0f + 0.6f * rbar * rbar);
        for (int iteration = 0; iteration < 3; ++iteration) {
            kappa -= (pgMeanCosineSeries(kappa) - rbar) / pgMeanCosineDerivativeSeries(kappa);
        }
        return max(kappa, 0.0f);
    }
    if (oneMinusRbar < 0.05f) return min(1.0f / oneMinusRbar, kPgVmfMaxKappa);
    // Eq. 15 with 1 - rbar^2 = (1 - rbar)(2 - (1 - rbar)); then Newton (rbar(k) is increasing
    // and concave: after one step the iterates approach the root from below).
    float kappa = rbar * (3.0f - rbar * rbar) / (oneMinusRbar * (2.0f - oneMinusRbar));
    for (int iteration = 0; iteration < 6; ++iteration) {
        const float residual = rbar < 0.5f ? pgKappaToMeanCosine(kappa) - rbar
                                           : oneMinusRbar - pgKappaToOneMinusMeanCosine(kappa);
        kappa = max(kappa - residual / pgMeanCosineDerivative(kappa), 0.5f * kappa);
    }
    return min(kappa, kPgVmfMaxKappa);
}

// ---- Evaluation (Eq. 6) ----------------------------------------------------------------------

// C(kappa) = kappa / (2 pi (1 - exp(-2 kappa))), -> 1/(4 pi) as kappa -> 0 (as the library's
// vmfNormalization(float): 1/(4 pi) (1 + kappa) below 1e-6). For kappa < 1 the identity
// 2k / (1 - exp(-2k)) = 1 + k (1 + rbar(k)) avoids expm1.
PG_FN float pgVmfNormalization(float kappa) {
    const bool positive = kappa > 0.0f;  // NaN: uniform
    kappa = positive ? min(kappa, kPgVmfMaxKappa) : 0.0f;
    const float tiny = kPgInv4Pi * (1.0f + kappa);
    const float series = kPgInv4Pi * (1.0f + kappa * (1.0f + pgMeanCosineSeries(kappa)));
    const float closed = kappa / (2.0f * kPgPi * (1.0f - exp(-2.0f * kappa)));
    const float value = kappa < 1e-6f ? tiny : (kappa < 1.0f ? series : closed);
    return positive ? value : kPgInv4Pi;
}

// v(direction | mean, kappa) (weight ignored), as guiding::vmfPdf(const VMFLobe&, vec3).
PG_FN float pgVmfPdf(vec3 mean, float kappa, vec3 direction) {
    kappa = pgClampKappa(kappa);
    const vec3 difference = direction - mean;
    const float oneMinusCos =
        min(2.0f, 0.5f * (difference.x * difference.x + difference.y * difference.y +
                          difference.z * difference.z));
    const float exponent = -(kappa * oneMinusCos);
    const float density = pgVmfNormalization(kappa) * exp(exponent);
    return exponent > kPgVmfMinPdfExponent ? density : 0.0f;
}

// ---- Sampling (Jakob 2012) -------------------------------------------------------------------

// log(1 + x) for x > -1, accurate to a few ulps without relying on log near 1: for
// |x| <= 0.5 the series 2 atanh(s), s = x / (2 + x) (|s| <= 1/3, terms to s^17); else log.
PG_FN float pgVmfLog1p(float x) {
    const float s = x / (2.0f + x);
    const float s2 = s * s;
    float series = 1.0f / 17.0f;
    series = series * s2 + 1.0f / 15.0f;
    series = series * s2 + 1.0f / 13.0f;
    series = series * s2 + 1.0f / 11.0f;
    series = series * s2 + 1.0f / 9.0f;
    series = series * s2 + 1.0f / 7.0f;
    series = series * s2 + 1.0f / 5.0f;
    series = series * s2 + 1.0f / 3.0f;
    series = series * s2 + 1.0f;
    const float direct = log(1.0f + x);
    return abs(x) <= 0.5f ? 2.0f * s * series : direct;
}

// 1 - w of a sample of v(. | mu, kappa) for uniform u in [0, 1) (Jakob 2012 with u -> 1 - u,
// so u = 0 maps to the mean): the library's sampleVMFOneMinusCosine. For kappa < 1,
// w - 1 = log1p(u expm1(-2k)) / k with expm1(-2k) = -2k / (1 + k (1 + rbar(k)))); otherwise
// log((1 - u) + u exp(-2k)) / k, the library's form. In [0, 2].
PG_FN float pgSampleVmfOneMinusCosine(float kappa, float u) {
    u = clamp(u, 0.0f, 1.0f);
    const bool positive = kappa > 0.0f;
    kappa = positive ? min(kappa, kPgVmfMaxKappa) : 1.0f;
    const float expm1MinusTwoKappa =
        -2.0f * kappa / (1.0f + kappa * (1.0f + pgMeanCosineSeries(kappa)));
    const float wMinusOneSmall = pgVmfLog1p(u * expm1MinusTwoKappa) / kappa;
    const float argument = (1.0f - u) + u * exp(-2.0f * kappa);
    const float logArgument = log(max(argument, 1e-45f));  // GLSL log(0) is undefined
    const float wMinusOneLarge = argument > 0.0f ? logArgument / kappa : -2.0f;
    float wMinusOne = kappa < 1.0f ? wMinusOneSmall : wMinusOneLarge;
    wMinusOne = wMinusOne >= -2.0f ? wMinusOne : -2.0f;  // also NaN
    return positive ? min(2.0f, max(0.0f, -wMinusOne)) : 2.0f * u;
}

// (cos, sin) of 2 pi u for u in [0, 1], with the angle reduced to [-pi, pi] where GPUs bound
// the error of sin and cos (the library evaluates cos(2 pi u) directly; the two agree to a
// few ulps of 2 pi).
PG_FN vec2 pgCosSinTwoPi(float u) {
    u = clamp(u, 0.0f, 1.0f);
    const float phi = 2.0f * kPgPi * (u >= 0.5f ? u - 1.0f : u);
    return vec2(cos(phi), sin(phi));
}

// A direction drawn from v(. | mean, kappa) with two uniforms (guiding::sampleVMF): mean is
// renormalised with pgSafeNormalize; the result is unit.
PG_FN vec3 pgSampleVmf(vec3 mean, float kappa, vec2 u) {
    const float oneMinusCos = pgSampleVmfOneMinusCosine(kappa, u.x);
    const float sinTheta = pgSafeSqrt(oneMinusCos * (2.0f - oneMinusCos));
    const float cosTheta = 1.0f - oneMinusCos;
    const vec2 cosSinPhi = pgCosSinTwoPi(u.y);
    const vec3 normal = pgSafeNormalize(mean, vec3(0.0f, 0.0f, 1.0f));
    vec3 tangent;
    vec3 bitangent;
    pgBuildOrthonormalBasis(normal, tangent, bitangent);
    return tangent * (sinTheta * cosSinPhi.x) + bitangent * (sinTheta * cosSinPhi.y) +
           normal * cosTheta;
}

// ---- Product (Appendix A.1) ------------------------------------------------------------------

// a.weight v_a(w) * b.weight v_b(w) = result.weight v(w | result), Eq. 38-40, with the float
// formulation of guiding::vmfWeightedProductFloat: the exponent k_ab - k_a - k_b is formed as
// -k_a k_b |mu_a - mu_b|^2 / (k_ab + k_a + k_b) so that it does not cancel. Weight overflow
// gives FLT_MAX, NaN gives 0. The result's distance is a.distance (the mixture lobe's).
PG_FN PgVmfLobe pgVmfWeightedProduct(PgVmfLobe a, PgVmfLobe b) {
    const float kappaA = pgClampKappa(a.kappa);
    const float kappaB = pgClampKappa(b.kappa);
    const vec3 eta = a.mean * kappaA + b.mean * kappaB;  // Eq. 39
    const float kappaAB = sqrt(eta.x * eta.x + eta.y * eta.y + eta.z * eta.z);
    const vec3 meanAB = kappaAB > 0.0f ? eta / kappaAB : a.mean;
    const vec3 meanDifference = a.mean - b.mean;
    const float kappaSum = kappaA + kappaB + kappaAB;
    const float exponent =
        kappaSum > 0.0f
            ? -(kappaA * kappaB) *
                  (meanDifference.x * meanDifference.x + meanDifference.y * meanDifference.y +
                   meanDifference.z * meanDifference.z) /
                  kappaSum
            : 0.0f;
    // Eq. 40. Where exp(exponent) alone would be a float denormal (below e^-87.3) it is folded
    // into one exp with the normalisation: devices may flush denormal intermediates to zero
    // (lavapipe does; Vulkan allows it), which would lose product weights that are normal
    // floats once multiplied by C_a C_b / C_ab (the library keeps the denormal: same result).
    const float normalization =
        pgVmfNormalization(kappaA) * pgVmfNormalization(kappaB) / pgVmfNormalization(kappaAB);
    const float scale = exponent > kPgVmfMinPdfExponent ? normalization * exp(exponent)
                                                        : exp(exponent + log(normalization));
    const float weight = a.weight * b.weight * scale;
    const float overflowed = weight > 0.0f ? kPgFloatMax : 0.0f;  // +inf or NaN
    return pgMakeVmfLobe(meanAB, min(kappaAB, kPgVmfMaxKappa),
                         weight <= kPgFloatMax ? weight : overflowed, a.distance);
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_VMF_SHARED_H
