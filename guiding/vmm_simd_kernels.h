// Lane-width-generic mixture kernels (evaluation, Eq. 6-7, and parallax warp, Eq. 31-32),
// templated on an Ops struct (vmm_simd_ops_sse.h, vmm_simd_ops_avx2.h). Include only from the
// per-ISA translation units, after their Ops header: everything has internal linkage.
// The formulas mirror the scalar references in vmf_lobe.cpp / vmm_math.cpp line for line; only
// exp is replaced by vectorExp below.
#pragma once

#include <algorithm>

#include "guiding/vmf_lobe.h"
#include "guiding/vmm.h"

namespace guiding {
namespace {

// exp(x) for float lanes: Cody-Waite reduction x = n ln2 + r, |r| <= ln2/2, degree-7 Taylor
// polynomial of e^r (truncation error r^8/8! < 6e-9 relative), then scaling by 2^n as two
// factors 2^(n/2) 2^(n - n/2) so that results in the denormal range (x down to -103.9) are
// formed correctly. Inputs are clamped to [-104, 88.7]; exp(-104) rounds to 0 like std::exp.
template <class Ops>
typename Ops::Float vectorExp(typename Ops::Float x) {
    using F = typename Ops::Float;
    constexpr float kLog2e = 1.44269504088896341f;
    constexpr float kLn2High = 0.693359375f;         // few mantissa bits: n * kLn2High is exact
    constexpr float kLn2Low = -2.12194440054690583e-4f;  // ln 2 - kLn2High
    x = Ops::min(Ops::max(x, Ops::set1(-104.0f)), Ops::set1(88.7f));
    const F n = Ops::roundNearest(Ops::mul(x, Ops::set1(kLog2e)));
    F r = Ops::sub(x, Ops::mul(n, Ops::set1(kLn2High)));
    r = Ops::sub(r, Ops::mul(n, Ops::set1(kLn2Low)));
    F p = Ops::set1(1.0f / 5040.0f);
    p = Ops::mulAdd(p, r, Ops::set1(1.0f / 720.0f));
    p = Ops::mulAdd(p, r, Ops::set1(1.0f / 120.0f));
    p = Ops::mulAdd(p, r, Ops::set1(1.0f / 24.0f));
    p = Ops::mulAdd(p, r, Ops::set1(1.0f / 6.0f));
    p = Ops::mulAdd(p, r, Ops::set1(0.5f));
    p = Ops::mulAdd(p, r, Ops::set1(1.0f));
    p = Ops::mulAdd(p, r, Ops::set1(1.0f));
    const auto exponent = Ops::toInt(n);
    const auto exponentHalf = Ops::halveTowardMinusInfinity(exponent);
    const auto exponentRest = Ops::intSub(exponent, exponentHalf);
    return Ops::mul(Ops::mul(p, Ops::powerOfTwo(exponentHalf)), Ops::powerOfTwo(exponentRest));
}

// Eq. 6 normalisation k / (2 pi (1 - exp(-2k))) = (1/(4 pi)) g(2k) with g(x) = x/(1 - e^-x).
// For x < 0.5 the Bernoulli series 1 + x/2 + x^2/12 - x^4/720 + x^6/30240 - x^8/1209600
// (error < 3e-11) replaces the cancelling 1 - e^-x.
template <class Ops>
typename Ops::Float vectorVmfNormalization(typename Ops::Float kappa) {
    using F = typename Ops::Float;
    const F x = Ops::add(kappa, kappa);
    // For x > 18, e^-x < 1.6e-8 is below half an ulp of 1 (2^-25): 1 - e^-x rounds to 1 and
    // the general form below gives kappa / (2 pi) exactly. Concentrated lobes skip the exp.
    if (Ops::allGreaterThan(x, Ops::set1(18.0f))) return Ops::div(kappa, Ops::set1(2.0f * kPi));
    const F x2 = Ops::mul(x, x);
    F series = Ops::set1(-1.0f / 1209600.0f);
    series = Ops::mulAdd(series, x2, Ops::set1(1.0f / 30240.0f));
    series = Ops::mulAdd(series, x2, Ops::set1(-1.0f / 720.0f));
    series = Ops::mulAdd(series, x2, Ops::set1(1.0f / 12.0f));
    series = Ops::mulAdd(series, x2, Ops::set1(1.0f));
    series = Ops::mulAdd(x, Ops::set1(0.5f), series);
    series = Ops::mul(series, Ops::set1(kInvFourPi));
    // exp(-x) for x > 80 is < 2e-35: irrelevant next to 1, and clamping keeps it normal.
    const F oneMinusExp = Ops::sub(
        Ops::set1(1.0f), vectorExp<Ops>(Ops::sub(Ops::set1(0.0f), Ops::min(x, Ops::set1(80.0f)))));
    const F direct = Ops::div(kappa, Ops::mul(Ops::set1(2.0f * kPi), oneMinusExp));
    return Ops::select(Ops::lessThan(x, Ops::set1(0.5f)), series, direct);
}

// kappa as every evaluation uses it: clamped to [0, kMaxKappa] (max first: NaN becomes 0).
template <class Ops>
typename Ops::Float sanitizedKappaLanes(const VMFMixture& mixture, int first) {
    return Ops::min(Ops::max(Ops::load(mixture.kappa + first), Ops::set1(0.0f)),
                    Ops::set1(kMaxKappa));
}

// pi_k v(w | mu_k, kappa_k) for lanes [first, first + Width), Eq. 6 with 1 - mu.w = |w-mu|^2/2,
// given the lanes' Eq. 6 normalisations C(kappa_k).
template <class Ops>
typename Ops::Float weightedLobePdfLanesWithNormalization(const VMFMixture& mixture, int first,
                                                          typename Ops::Float kappa,
                                                          typename Ops::Float normalization,
                                                          float directionX, float directionY,
                                                          float directionZ) {
    using F = typename Ops::Float;
    const F differenceX = Ops::sub(Ops::set1(directionX), Ops::load(mixture.meanX + first));
    const F differenceY = Ops::sub(Ops::set1(directionY), Ops::load(mixture.meanY + first));
    const F differenceZ = Ops::sub(Ops::set1(directionZ), Ops::load(mixture.meanZ + first));
    F distanceSquared = Ops::mul(differenceX, differenceX);
    distanceSquared = Ops::add(distanceSquared, Ops::mul(differenceY, differenceY));
    distanceSquared = Ops::add(distanceSquared, Ops::mul(differenceZ, differenceZ));
    const F oneMinusCos = Ops::min(Ops::set1(2.0f), Ops::mul(Ops::set1(0.5f), distanceSquared));
    // Exponents below kMinPdfExponent give 0 (as in vmfPdf); clamping first keeps every
    // intermediate in the normal float range (denormal arithmetic is ~100x slower).
    const F exponent = Ops::sub(Ops::set1(0.0f), Ops::mul(kappa, oneMinusCos));
    const F inRange = Ops::greaterThan(exponent, Ops::set1(kMinPdfExponent));
    const F exponential = Ops::maskAnd(
        inRange, vectorExp<Ops>(Ops::max(exponent, Ops::set1(kMinPdfExponent))));
    const F pdf = Ops::mul(normalization, exponential);
    return Ops::mul(Ops::load(mixture.weight + first), pdf);
}

// The same, computing C(kappa_k) on the way.
template <class Ops>
typename Ops::Float weightedLobePdfLanes(const VMFMixture& mixture, int first, float directionX,
                                         float directionY, float directionZ) {
    const typename Ops::Float kappa = sanitizedKappaLanes<Ops>(mixture, first);
    return weightedLobePdfLanesWithNormalization<Ops>(mixture, first, kappa,
                                                      vectorVmfNormalization<Ops>(kappa),
                                                      directionX, directionY, directionZ);
}

// Lane indices as floats, for the mask lane < lobeCount.
alignas(64) constexpr float kLaneIndex[kMaxLobes] = {
    0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12, 13, 14, 15,
    16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31};

// Number of lanes to process: lobeCount rounded up to the width (padding lanes give 0).
template <class Ops>
int activeLaneCount(const VMFMixture& mixture) {
    int count = mixture.lobeCount;
    if (count < 0) count = 0;
    if (count > kMaxLobes) count = kMaxLobes;
    return (count + Ops::kWidth - 1) / Ops::kWidth * Ops::kWidth;
}

template <class Ops>
float mixturePdfKernel(const VMFMixture& mixture, float x, float y, float z) {
    typename Ops::Float sum = Ops::set1(0.0f);
    const int lanes = activeLaneCount<Ops>(mixture);
    for (int first = 0; first < lanes; first += Ops::kWidth) {
        sum = Ops::add(sum, weightedLobePdfLanes<Ops>(mixture, first, x, y, z));
    }
    return Ops::horizontalSum(sum);
}

// mixturePdfKernel with the lanes' normalisations given (mixtureNormalizationsKernel): the
// same operations on the same values, so the same result bit for bit.
template <class Ops>
float mixturePdfWithNormalizationsKernel(const VMFMixture& mixture, const float* normalization,
                                         float x, float y, float z) {
    typename Ops::Float sum = Ops::set1(0.0f);
    const int lanes = activeLaneCount<Ops>(mixture);
    for (int first = 0; first < lanes; first += Ops::kWidth) {
        sum = Ops::add(sum, weightedLobePdfLanesWithNormalization<Ops>(
                                mixture, first, sanitizedKappaLanes<Ops>(mixture, first),
                                Ops::load(normalization + first), x, y, z));
    }
    return Ops::horizontalSum(sum);
}

// C(kappa_k) of Eq. 6 for every lane (kappa sanitised as the evaluation does; 0 on lanes >=
// lobeCount).
template <class Ops>
void mixtureNormalizationsKernel(const VMFMixture& mixture, float* normalization) {
    const int count = std::clamp(mixture.lobeCount, 0, kMaxLobes);
    const typename Ops::Float lobeCount = Ops::set1(float(count));
    for (int first = 0; first < kMaxLobes; first += Ops::kWidth) {
        const typename Ops::Float active =
            Ops::lessThan(Ops::load(kLaneIndex + first), lobeCount);
        Ops::store(normalization + first,
                   Ops::maskAnd(active, vectorVmfNormalization<Ops>(
                                            sanitizedKappaLanes<Ops>(mixture, first))));
    }
}

template <class Ops>
float mixtureLobePdfsKernel(const VMFMixture& mixture, float x, float y, float z,
                            float* weightedLobePdf) {
    alignas(64) float lanesOut[kMaxLobes];
    typename Ops::Float sum = Ops::set1(0.0f);
    const int lanes = activeLaneCount<Ops>(mixture);
    for (int first = 0; first < lanes; first += Ops::kWidth) {
        const typename Ops::Float value = weightedLobePdfLanes<Ops>(mixture, first, x, y, z);
        sum = Ops::add(sum, value);
        Ops::store(lanesOut + first, value);
    }
    for (int lane = lanes; lane < kMaxLobes; ++lane) lanesOut[lane] = 0.0f;
    for (int lane = 0; lane < kMaxLobes; ++lane) weightedLobePdf[lane] = lanesOut[lane];
    return Ops::horizontalSum(sum);
}

// Lanes [first, first + Width) of `mixture` as padding (weight 0, kappa 0, mean (0,0,1),
// distance +inf), and of `normalization` (if given) as 0.
template <class Ops>
void storePaddingLanes(VMFMixture& mixture, float* normalization, int first) {
    if (normalization != nullptr) Ops::store(normalization + first, Ops::set1(0.0f));
    Ops::store(mixture.weight + first, Ops::set1(0.0f));
    Ops::store(mixture.kappa + first, Ops::set1(0.0f));
    Ops::store(mixture.meanX + first, Ops::set1(0.0f));
    Ops::store(mixture.meanY + first, Ops::set1(0.0f));
    Ops::store(mixture.meanZ + first, Ops::set1(1.0f));
    Ops::store(mixture.distance + first, Ops::set1(__builtin_inff()));
}

// Eq. 31-32 per lane; see warpMixtureScalar (vmm_math.cpp) for the scalar twin. Only the blocks
// holding lanes < lobeCount are computed; lanes >= lobeCount are written as padding.
template <class Ops>
void warpMixtureKernel(const VMFMixture& mixture, float offsetX, float offsetY, float offsetZ,
                       float offsetMaxAbs, VMFMixture& warped) {
    using F = typename Ops::Float;
    const float infinity = __builtin_inff();
    const F offsetXs = Ops::set1(offsetX);
    const F offsetYs = Ops::set1(offsetY);
    const F offsetZs = Ops::set1(offsetZ);
    const int count = std::clamp(mixture.lobeCount, 0, kMaxLobes);
    const int lanes = activeLaneCount<Ops>(mixture);
    const F lobeCount = Ops::set1(float(count));
    for (int first = 0; first < lanes; first += Ops::kWidth) {
        const F active = Ops::lessThan(Ops::load(kLaneIndex + first), lobeCount);
        const F distance = Ops::load(mixture.distance + first);
        const F meanX = Ops::load(mixture.meanX + first);
        const F meanY = Ops::load(mixture.meanY + first);
        const F meanZ = Ops::load(mixture.meanZ + first);
        // Valid parallax distance: 1e-30 <= d < inf (NaN compares false).
        const F valid = Ops::maskAnd(Ops::lessThan(distance, Ops::set1(infinity)),
                                     Ops::greaterThan(distance, Ops::set1(1e-30f)));
        const F safeDistance = Ops::select(valid, distance, Ops::set1(1.0f));
        // s = 1 / max(d, |p - x|_inf); v = s (p - x) + mu (d s): components stay O(1).
        const F scale = Ops::div(Ops::set1(1.0f), Ops::max(safeDistance, Ops::set1(offsetMaxAbs)));
        const F scaledDistance = Ops::mul(safeDistance, scale);
        const F toOriginX = Ops::add(Ops::mul(offsetXs, scale), Ops::mul(meanX, scaledDistance));
        const F toOriginY = Ops::add(Ops::mul(offsetYs, scale), Ops::mul(meanY, scaledDistance));
        const F toOriginZ = Ops::add(Ops::mul(offsetZs, scale), Ops::mul(meanZ, scaledDistance));
        F lengthSquared = Ops::mul(toOriginX, toOriginX);
        lengthSquared = Ops::add(lengthSquared, Ops::mul(toOriginY, toOriginY));
        lengthSquared = Ops::add(lengthSquared, Ops::mul(toOriginZ, toOriginZ));
        const F length = Ops::sqrt(lengthSquared);
        // x == o_k (within 1e-6 d_k): keep mu.
        const F moves = Ops::maskAnd(
            valid, Ops::greaterThan(length, Ops::mul(Ops::set1(1e-6f), scaledDistance)));
        const F inverseLength = Ops::div(Ops::set1(1.0f), Ops::select(moves, length, Ops::set1(1.0f)));
        const F newMeanX = Ops::select(moves, Ops::mul(toOriginX, inverseLength), meanX);
        const F newMeanY = Ops::select(moves, Ops::mul(toOriginY, inverseLength), meanY);
        const F newMeanZ = Ops::select(moves, Ops::mul(toOriginZ, inverseLength), meanZ);
        const F newDistance = Ops::min(Ops::div(length, scale), Ops::set1(3.40282347e38f));
        Ops::store(warped.meanX + first, Ops::maskAnd(active, newMeanX));
        Ops::store(warped.meanY + first, Ops::maskAnd(active, newMeanY));
        Ops::store(warped.meanZ + first, Ops::select(active, newMeanZ, Ops::set1(1.0f)));
        Ops::store(warped.distance + first,
                   Ops::select(Ops::maskAnd(active, valid), newDistance, Ops::set1(infinity)));
        Ops::store(warped.weight + first, Ops::maskAnd(active, Ops::load(mixture.weight + first)));
        Ops::store(warped.kappa + first, Ops::maskAnd(active, Ops::load(mixture.kappa + first)));
    }
    for (int first = lanes; first < kMaxLobes; first += Ops::kWidth) {
        storePaddingLanes<Ops>(warped, nullptr, first);
    }
    warped.lobeCount = count;
}

}  // namespace
}  // namespace guiding
