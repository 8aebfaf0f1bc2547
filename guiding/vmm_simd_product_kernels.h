// Lane-width-generic kernels of the mixture products (Eq. 5 with Eq. 38-40; vmm_math.h
// productWithCosine / productWithBsdfApproximation), templated on an Ops struct
// (vmm_simd_ops_sse.h, vmm_simd_ops_avx2.h). Include only from the per-ISA translation units,
// after their Ops header and vmm_simd_kernels.h: everything has internal linkage.
//
// Each lane mirrors vmfWeightedProductFloat (vmf_lobe.cpp) operation for operation, with plain
// multiplies and adds (no FMA), so the product mean, kappa and exponent are bit-identical to
// the scalar reference; only the Eq. 6 normalisations (vectorVmfNormalization) and exp
// (vectorExp) differ, by ~1e-6 relative.
#pragma once

#include "guiding/vmf_lobe.h"
#include "guiding/vmm.h"
#include "guiding/vmm_simd.h"

namespace guiding {
namespace {

// Mixture lanes [first, first + Width) prepared for the products with every factor: the Eq. 6
// normalisation of the lobe kappa is shared by all factors.
template <class Ops>
struct ProductInputLanes {
    typename Ops::Float valid;  // lane < lobeCount
    typename Ops::Float weight, kappa, meanX, meanY, meanZ, normalization, distance;
};

// inputNormalization: null, or C(kappa) of the mixture's lanes as mixtureNormalizationsKernel
// writes them (the same values this computes).
template <class Ops>
ProductInputLanes<Ops> loadProductInput(const VMFMixture& mixture, int first, int lobeCount,
                                        const float* inputNormalization = nullptr) {
    using F = typename Ops::Float;
    ProductInputLanes<Ops> lanes;
    lanes.valid = Ops::lessThan(Ops::load(kLaneIndex + first), Ops::set1(float(lobeCount)));
    // Sanitised weight: (w > 0 and finite) ? w : 0; padding lanes count as 0.
    const F weight = Ops::load(mixture.weight + first);
    const F positiveFinite =
        Ops::maskAnd(Ops::greaterThan(weight, Ops::set1(0.0f)),
                     Ops::lessThan(weight, Ops::set1(__builtin_inff())));
    lanes.weight = Ops::maskAnd(Ops::maskAnd(lanes.valid, positiveFinite), weight);
    // (k > 0) ? min(k, kMaxKappa) : 0 (max first so that NaN becomes 0).
    lanes.kappa = Ops::min(Ops::max(Ops::load(mixture.kappa + first), Ops::set1(0.0f)),
                           Ops::set1(kMaxKappa));
    lanes.meanX = Ops::load(mixture.meanX + first);
    lanes.meanY = Ops::load(mixture.meanY + first);
    lanes.meanZ = Ops::load(mixture.meanZ + first);
    lanes.normalization = inputNormalization != nullptr
                              ? Ops::load(inputNormalization + first)
                              : vectorVmfNormalization<Ops>(lanes.kappa);
    lanes.distance = Ops::load(mixture.distance + first);
    return lanes;
}

// Product lobes of Width mixture lanes with one factor; invalid lanes are padding (weight 0,
// kappa 0, mean (0,0,1), distance +inf).
template <class Ops>
struct ProductOutputLanes {
    typename Ops::Float weight, kappa, meanX, meanY, meanZ, distance;
    typename Ops::Float normalization;  // C(kappa) of Eq. 6 (0 on padding lanes)
};

// Eq. 38-40 per lane: a = mixture lane, b = factor, as vmfWeightedProductFloat.
template <class Ops>
ProductOutputLanes<Ops> weightedProductLanes(const ProductInputLanes<Ops>& a,
                                             const ProductFactor& b) {
    using F = typename Ops::Float;
    const F zero = Ops::set1(0.0f);
    const F kappaB = Ops::set1(b.kappa);
    const F meanBX = Ops::set1(b.meanX);
    const F meanBY = Ops::set1(b.meanY);
    const F meanBZ = Ops::set1(b.meanZ);
    // Eq. 39: eta = k_a mu_a + k_b mu_b, kappa_ab = |eta|, mu_ab = eta / kappa_ab (or mu_a).
    const F etaX = Ops::add(Ops::mul(a.kappa, a.meanX), Ops::mul(kappaB, meanBX));
    const F etaY = Ops::add(Ops::mul(a.kappa, a.meanY), Ops::mul(kappaB, meanBY));
    const F etaZ = Ops::add(Ops::mul(a.kappa, a.meanZ), Ops::mul(kappaB, meanBZ));
    const F kappaAB = Ops::sqrt(Ops::add(
        Ops::add(Ops::mul(etaX, etaX), Ops::mul(etaY, etaY)), Ops::mul(etaZ, etaZ)));
    const F hasKappa = Ops::greaterThan(kappaAB, zero);
    const F divisor = Ops::select(hasKappa, kappaAB, Ops::set1(1.0f));
    const F meanX = Ops::select(hasKappa, Ops::div(etaX, divisor), a.meanX);
    const F meanY = Ops::select(hasKappa, Ops::div(etaY, divisor), a.meanY);
    const F meanZ = Ops::select(hasKappa, Ops::div(etaZ, divisor), a.meanZ);
    // Eq. 40: exponent k_ab - k_a - k_b = -k_a k_b |mu_a - mu_b|^2 / (k_ab + k_a + k_b).
    const F differenceX = Ops::sub(a.meanX, meanBX);
    const F differenceY = Ops::sub(a.meanY, meanBY);
    const F differenceZ = Ops::sub(a.meanZ, meanBZ);
    const F differenceSquared =
        Ops::add(Ops::add(Ops::mul(differenceX, differenceX), Ops::mul(differenceY, differenceY)),
                 Ops::mul(differenceZ, differenceZ));
    const F kappaSum = Ops::add(Ops::add(a.kappa, kappaB), kappaAB);
    const F hasExponent = Ops::greaterThan(kappaSum, zero);
    const F exponent = Ops::maskAnd(
        hasExponent,
        Ops::div(Ops::mul(Ops::sub(zero, Ops::mul(a.kappa, kappaB)), differenceSquared),
                 Ops::select(hasExponent, kappaSum, Ops::set1(1.0f))));
    // C(kappa_ab) with kappa_ab sanitised as vmfNormalization does (NaN -> 0, cap). Padding
    // lanes, whose results are masked out below, take kappa 100 so that a block of
    // concentrated lobes takes vectorVmfNormalization's path without the exp.
    const F normalizationAB = vectorVmfNormalization<Ops>(Ops::select(
        a.valid, Ops::min(Ops::max(kappaAB, zero), Ops::set1(kMaxKappa)), Ops::set1(100.0f)));
    // s = C_a C_b / C_ab exp(exponent); weight = (w_a w_b) s.
    const F scale = Ops::mul(
        Ops::div(Ops::mul(a.normalization, Ops::set1(b.normalization)), normalizationAB),
        vectorExp<Ops>(exponent));
    const F weight = Ops::mul(Ops::mul(a.weight, Ops::set1(b.weight)), scale);
    // Overflow -> FLT_MAX, NaN -> 0 (as !(weight <= FLT_MAX) in the scalar).
    const F largest = Ops::set1(3.40282347e38f);
    const F finite = Ops::lessThan(weight, Ops::set1(__builtin_inff()));  // weight <= FLT_MAX
    const F saturated = Ops::maskAnd(Ops::greaterThan(weight, zero), largest);
    const F cleanWeight = Ops::select(finite, weight, saturated);

    ProductOutputLanes<Ops> out;
    out.weight = Ops::maskAnd(a.valid, cleanWeight);
    // std::min(kappa_ab, kMaxKappa) keeps a NaN, as min(kMaxKappa, kappa_ab) does in SIMD.
    out.kappa = Ops::maskAnd(a.valid, Ops::min(Ops::set1(kMaxKappa), kappaAB));
    out.meanX = Ops::maskAnd(a.valid, meanX);
    out.meanY = Ops::maskAnd(a.valid, meanY);
    out.meanZ = Ops::select(a.valid, meanZ, Ops::set1(1.0f));
    out.distance = Ops::select(a.valid, a.distance, Ops::set1(__builtin_inff()));
    // The sanitised kappa above is the one mixturePdf evaluates: C(kappa) for reuse.
    out.normalization = Ops::maskAnd(a.valid, normalizationAB);
    return out;
}

template <class Ops>
void storeProductLanes(VMFMixture& product, float* normalization, int first,
                       const ProductOutputLanes<Ops>& lanes) {
    if (normalization != nullptr) Ops::store(normalization + first, lanes.normalization);
    Ops::store(product.weight + first, lanes.weight);
    Ops::store(product.kappa + first, lanes.kappa);
    Ops::store(product.meanX + first, lanes.meanX);
    Ops::store(product.meanY + first, lanes.meanY);
    Ops::store(product.meanZ + first, lanes.meanZ);
    Ops::store(product.distance + first, lanes.distance);
}

// Output lanes 2i, 2i + 1 = (a_i, b_i): the scalar order k * 2 + m for two factors.
template <class Ops>
void storeInterleavedProductLanes(VMFMixture& product, float* normalization, int first,
                                  const ProductOutputLanes<Ops>& a,
                                  const ProductOutputLanes<Ops>& b) {
    constexpr int kWidth = Ops::kWidth;
    auto store = [&](float* target, typename Ops::Float x, typename Ops::Float y) {
        Ops::store(target + first, Ops::interleaveLow(x, y));
        Ops::store(target + first + kWidth, Ops::interleaveHigh(x, y));
    };
    if (normalization != nullptr) store(normalization, a.normalization, b.normalization);
    store(product.weight, a.weight, b.weight);
    store(product.kappa, a.kappa, b.kappa);
    store(product.meanX, a.meanX, b.meanX);
    store(product.meanY, a.meanY, b.meanY);
    store(product.meanZ, a.meanZ, b.meanZ);
    store(product.distance, a.distance, b.distance);
}

int clampedProductLobeCount(const VMFMixture& mixture) {
    const int count = mixture.lobeCount;
    return count < 0 ? 0 : (count > kMaxLobes ? kMaxLobes : count);
}

// See normalizedProductSimd (vmm_simd.h). factorCount is 1 or 2 and lobeCount * factorCount
// <= kMaxLobes. With one factor, output lane k depends on input lane k alone and each block is
// loaded before it is stored, so `product` may alias `mixture` (and `normalization`
// `inputNormalization`).
template <class Ops>
bool normalizedProductKernel(const VMFMixture& mixture, const float* inputNormalization,
                             const ProductFactor* factors, int factorCount, VMFMixture& product,
                             float* normalization) {
    constexpr int kWidth = Ops::kWidth;
    const int lobeCount = clampedProductLobeCount(mixture);
    const int inputLanes = (lobeCount + kWidth - 1) / kWidth * kWidth;
    const int outputLanes = inputLanes * factorCount;
    typename Ops::Double total = Ops::zeroDouble();
    for (int first = 0; first < inputLanes; first += kWidth) {
        const ProductInputLanes<Ops> input =
            loadProductInput<Ops>(mixture, first, lobeCount, inputNormalization);
        const ProductOutputLanes<Ops> withFirst = weightedProductLanes<Ops>(input, factors[0]);
        total = Ops::addAsDouble(total, withFirst.weight);
        if (factorCount == 1) {
            storeProductLanes<Ops>(product, normalization, first, withFirst);
        } else {
            const ProductOutputLanes<Ops> withSecond = weightedProductLanes<Ops>(input, factors[1]);
            total = Ops::addAsDouble(total, withSecond.weight);
            storeInterleavedProductLanes<Ops>(product, normalization, 2 * first, withFirst,
                                              withSecond);
        }
    }
    for (int first = outputLanes; first < kMaxLobes; first += kWidth) {
        storePaddingLanes<Ops>(product, normalization, first);
    }
    product.lobeCount = lobeCount * factorCount;
    const double sum = Ops::horizontalSumDouble(total);
    if (!(sum > 0.0)) return false;
    // As normalizeWeights: float(double(w) / sum), here as a product with 1 / sum in double.
    const double inverseSum = 1.0 / sum;
    for (int first = 0; first < outputLanes; first += kWidth) {
        Ops::store(product.weight + first,
                   Ops::scaleAsDouble(Ops::load(product.weight + first), inverseSum));
    }
    return true;
}

// See productLanesSimd (vmm_simd.h).
template <class Ops>
void productLanesKernel(const VMFMixture& mixture, const ProductFactor& factor,
                        ProductLanes& lanes) {
    constexpr int kWidth = Ops::kWidth;
    const int lobeCount = clampedProductLobeCount(mixture);
    for (int first = 0; first < kMaxLobes; first += kWidth) {
        const ProductInputLanes<Ops> input = loadProductInput<Ops>(mixture, first, lobeCount);
        const ProductOutputLanes<Ops> out = weightedProductLanes<Ops>(input, factor);
        Ops::store(lanes.weight + first, out.weight);
        Ops::store(lanes.kappa + first, out.kappa);
        Ops::store(lanes.meanX + first, out.meanX);
        Ops::store(lanes.meanY + first, out.meanY);
        Ops::store(lanes.meanZ + first, out.meanZ);
    }
}

}  // namespace
}  // namespace guiding
