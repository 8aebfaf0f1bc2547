#include "guiding/vmm_math.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>

#include "guiding/sphere_utils.h"
#include "guiding/vmm_simd.h"
#include "guiding/vmm_simd_level.h"

namespace guiding {

// Defined below, with the products (the dispatch table names them).
template <int Width>
void productWithCosineSimdInto(const VMFMixture&, const float*, glm::vec3, VMFMixture&, float*);
template <int Width>
void productWithBsdfApproximationSimdInto(const VMFMixture&, const float*,
                                          const BsdfApproximation&, VMFMixture&, float*);

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

int clampedLobeCount(const VMFMixture& mixture) {
    return std::clamp<int>(mixture.lobeCount, 0, kMaxLobes);
}

float sanitizedWeight(float weight) {
    return (weight > 0.0f && std::isfinite(weight)) ? weight : 0.0f;
}

// A product lobe together with the parallax distance of the mixture lobe it came from.
struct ProductLobe {
    VMFLobe lobe;
    float distance;
};

// At most two BSDF lobes (Sec. 5) times kMaxLobes mixture lobes, kept on the stack.
struct ProductLobes {
    std::array<ProductLobe, 2 * kMaxLobes> entries;
    int count = 0;
    void add(const VMFLobe& lobe, float distance) { entries[count++] = ProductLobe{lobe, distance}; }
};

// Writes the product lobes into a fresh mixture: keeps all of them if they fit, otherwise the
// kMaxLobes - 1 heaviest plus one moment-preserving merge (A.3) of all the others; then
// normalises the weights. Returns false if every weight is 0.
bool buildNormalizedMixture(ProductLobes& lobes, VMFMixture& out) {
    out = VMFMixture();
    double total = 0.0;
    for (int index = 0; index < lobes.count; ++index) total += lobes.entries[index].lobe.weight;
    if (!(total > 0.0)) return false;
    if (lobes.count > kMaxLobes) {
        const auto begin = lobes.entries.begin();
        std::stable_sort(begin, begin + lobes.count, [](const ProductLobe& a, const ProductLobe& b) {
            return a.lobe.weight > b.lobe.weight;
        });
        std::array<VMFLobe, 2 * kMaxLobes> rest;
        int restCount = 0;
        for (int index = kMaxLobes - 1; index < lobes.count; ++index) {
            rest[restCount++] = lobes.entries[index].lobe;
        }
        lobes.count = kMaxLobes - 1;
        lobes.add(mergeLobes(std::span<const VMFLobe>(rest.data(), restCount)), kInfinity);
    }
    out.lobeCount = lobes.count;
    for (int index = 0; index < lobes.count; ++index) {
        setLobe(out, index, lobes.entries[index].lobe, lobes.entries[index].distance);
    }
    normalizeWeights(out);
    return true;
}

using LobePdfsFunction = float (*)(const VMFMixture&, glm::vec3, float*);
using PdfFunction = float (*)(const VMFMixture&, glm::vec3);
using PdfWithNormalizationsFunction = float (*)(const VMFMixture&, const float*, glm::vec3);
using NormalizationsFunction = void (*)(const VMFMixture&, float*);
using WarpFunction = void (*)(const VMFMixture&, glm::vec3, glm::vec3, VMFMixture&);
using CosineProductFunction = void (*)(const VMFMixture&, const float*, glm::vec3, VMFMixture&,
                                       float*);
using BsdfProductFunction = void (*)(const VMFMixture&, const float*, const BsdfApproximation&,
                                     VMFMixture&, float*);

struct SimdDispatch {
    LobePdfsFunction lobePdfs;
    PdfFunction pdf;
    PdfWithNormalizationsFunction pdfWithNormalizations;
    NormalizationsFunction normalizations;
    WarpFunction warp;
    CosineProductFunction cosineProduct;
    BsdfProductFunction bsdfProduct;
};

// The scalar references in the forms of the SIMD dispatch. At the scalar level the cached
// normalisations are not used: the pdf is mixturePdfScalar's, so it equals mixturePdf there too.
void warpMixtureScalarInto(const VMFMixture& mixture, glm::vec3 referencePoint,
                           glm::vec3 queryPoint, VMFMixture& warped) {
    warped = warpMixtureScalar(mixture, referencePoint, queryPoint);
}

void mixtureNormalizationsScalar(const VMFMixture& mixture, float* normalization) {
    const int count = clampedLobeCount(mixture);
    for (int lane = 0; lane < kMaxLobes; ++lane) {
        // vmfNormalization clamps kappa as the evaluation does (NaN / negative: 0).
        normalization[lane] = lane < count ? vmfNormalization(mixture.kappa[lane]) : 0.0f;
    }
}

float mixturePdfWithNormalizationsScalar(const VMFMixture& mixture, const float*,
                                         glm::vec3 direction) {
    return mixturePdfScalar(mixture, direction);
}

void productWithCosineScalarInto(const VMFMixture& mixture, const float*, glm::vec3 normal,
                                 VMFMixture& product, float* normalization) {
    product = productWithCosineScalar(mixture, normal);
    if (normalization != nullptr) mixtureNormalizationsScalar(product, normalization);
}

void productWithBsdfApproximationScalarInto(const VMFMixture& mixture, const float*,
                                            const BsdfApproximation& bsdf, VMFMixture& product,
                                            float* normalization) {
    product = productWithBsdfApproximationScalar(mixture, bsdf);
    if (normalization != nullptr) mixtureNormalizationsScalar(product, normalization);
}

// The kernels of the active SIMD level (vmm_simd_level.h); Scalar is the *Scalar references.
// Avx2 is only ever active on a CPU with AVX2 and FMA (setSimdLevel refuses it otherwise).
template <int Width>
SimdDispatch simdDispatchOfWidth() {
    return SimdDispatch{&mixtureLobePdfsSimd<Width>,
                        &mixturePdfSimd<Width>,
                        &mixturePdfWithNormalizationsSimd<Width>,
                        &mixtureNormalizationsSimd<Width>,
                        &warpMixtureSimd<Width>,
                        &productWithCosineSimdInto<Width>,
                        &productWithBsdfApproximationSimdInto<Width>};
}

const SimdDispatch& simdDispatch() {
    static const SimdDispatch scalar{&mixtureLobePdfsScalar,
                                     &mixturePdfScalar,
                                     &mixturePdfWithNormalizationsScalar,
                                     &mixtureNormalizationsScalar,
                                     &warpMixtureScalarInto,
                                     &productWithCosineScalarInto,
                                     &productWithBsdfApproximationScalarInto};
    static const SimdDispatch sse = simdDispatchOfWidth<4>();
    static const SimdDispatch avx2 = simdDispatchOfWidth<8>();
    switch (activeSimdLevel()) {
        case SimdLevel::Scalar: return scalar;
        case SimdLevel::Avx2: return avx2;
        case SimdLevel::Sse4: break;
    }
    return sse;
}

// The clamped-cosine lobe around `normal` (renormalised), weight 1 or `weight`.
VMFLobe cosineLobe(glm::vec3 normal, float weight = 1.0f) {
    return VMFLobe{safeNormalize(normal), kClampedCosineKappa, weight};
}

// The BSDF approximation's lobes with positive finite weight (at most 2, Sec. 5).
struct BsdfLobes {
    std::array<VMFLobe, 2> lobes;
    int count = 0;
    std::span<const VMFLobe> active() const { return {lobes.data(), size_t(count)}; }
};

BsdfLobes activeBsdfLobes(const BsdfApproximation& bsdf) {
    BsdfLobes result;
    if (sanitizedWeight(bsdf.diffuseWeight) > 0.0f) {
        result.lobes[result.count++] = cosineLobe(bsdf.normal, bsdf.diffuseWeight);
    }
    if (sanitizedWeight(bsdf.glossy.weight) > 0.0f) {
        result.lobes[result.count++] =
            VMFLobe{safeNormalize(bsdf.glossy.mean), bsdf.glossy.kappa, bsdf.glossy.weight};
    }
    return result;
}

// M = 0 (no BSDF lobe): the input mixture, normalised.
VMFMixture normalizedCopy(const VMFMixture& mixture) {
    VMFMixture result = mixture;
    resetPadding(result);
    normalizeWeights(result);
    return result;
}

// Fallback when every product weight underflows: the factor lobes themselves, normalised.
VMFMixture mixtureOfLobes(std::span<const VMFLobe> lobes) {
    VMFMixture result;
    makeMixture(lobes, result);
    normalizeWeights(result);
    return result;
}

// A factor lobe of the SIMD products with the kappa sanitising of vmfWeightedProductFloat.
ProductFactor makeProductFactor(const VMFLobe& lobe) {
    ProductFactor factor;
    factor.meanX = lobe.mean.x;
    factor.meanY = lobe.mean.y;
    factor.meanZ = lobe.mean.z;
    factor.kappa = (lobe.kappa > 0.0f) ? std::min(lobe.kappa, kMaxKappa) : 0.0f;
    factor.weight = lobe.weight;
    // The clamped-cosine lobe's constant is formed once (the scalar expm1 is slow).
    static const float cosineNormalization = vmfNormalization(kClampedCosineKappa);
    factor.normalization = (factor.kappa == kClampedCosineKappa) ? cosineNormalization
                                                                 : vmfNormalization(factor.kappa);
    return factor;
}

}  // namespace

// ---- Lobe access ------------------------------------------------------------------------------

void setLobe(VMFMixture& mixture, int index, const VMFLobe& lobe, float distance) {
    mixture.weight[index] = lobe.weight;
    mixture.kappa[index] = lobe.kappa;
    mixture.meanX[index] = lobe.mean.x;
    mixture.meanY[index] = lobe.mean.y;
    mixture.meanZ[index] = lobe.mean.z;
    mixture.distance[index] = distance;
}

void resetPadding(VMFMixture& mixture) {
    for (int lane = clampedLobeCount(mixture); lane < kMaxLobes; ++lane) {
        setLobe(mixture, lane, VMFLobe{{0.0f, 0.0f, 1.0f}, 0.0f, 0.0f}, kInfinity);
    }
}

bool makeMixture(std::span<const VMFLobe> lobes, VMFMixture& out,
                 std::span<const float> distances) {
    out = VMFMixture();
    if (lobes.size() > size_t(kMaxLobes)) return false;
    const bool withDistances = distances.size() == lobes.size();
    out.lobeCount = int(lobes.size());
    for (size_t index = 0; index < lobes.size(); ++index) {
        setLobe(out, int(index), lobes[index], withDistances ? distances[index] : kInfinity);
    }
    return true;
}

bool normalizeWeights(VMFMixture& mixture) {
    const int count = clampedLobeCount(mixture);
    double total = 0.0;
    for (int lane = 0; lane < count; ++lane) {
        mixture.weight[lane] = sanitizedWeight(mixture.weight[lane]);
        total += mixture.weight[lane];
    }
    resetPadding(mixture);
    if (count == 0) return false;
    if (!(total > 0.0) || !std::isfinite(total)) {
        for (int lane = 0; lane < count; ++lane) mixture.weight[lane] = 1.0f / float(count);
        return false;
    }
    for (int lane = 0; lane < count; ++lane) {
        mixture.weight[lane] = float(double(mixture.weight[lane]) / total);
    }
    return true;
}

// ---- Evaluation and sampling ----------------------------------------------------------------------

float mixtureLobePdfsScalar(const VMFMixture& mixture, glm::vec3 direction,
                            float* weightedLobePdf) {
    const int count = clampedLobeCount(mixture);
    float sum = 0.0f;
    for (int lane = 0; lane < kMaxLobes; ++lane) {
        weightedLobePdf[lane] = (lane < count) ? vmfEvaluate(getLobe(mixture, lane), direction) : 0.0f;
        sum += weightedLobePdf[lane];
    }
    return sum;
}

float mixturePdfScalar(const VMFMixture& mixture, glm::vec3 direction) {
    const int count = clampedLobeCount(mixture);
    if (count == 0) return kInvFourPi;
    float sum = 0.0f;
    for (int lane = 0; lane < count; ++lane) sum += vmfEvaluate(getLobe(mixture, lane), direction);
    return sum;
}

float mixtureLobePdfs(const VMFMixture& mixture, glm::vec3 direction, float* weightedLobePdf) {
    return simdDispatch().lobePdfs(mixture, direction, weightedLobePdf);
}

float mixturePdf(const VMFMixture& mixture, glm::vec3 direction) {
    if (clampedLobeCount(mixture) == 0) return kInvFourPi;
    return simdDispatch().pdf(mixture, direction);
}

int selectLobe(const VMFMixture& mixture, float uLobe) {
    // The CDF of the sanitised weights, summed in lane order (adding a zero weight changes no
    // bit, so cdf[count - 1] is the plain sum of the positive weights, the total).
    const int count = clampedLobeCount(mixture);
    alignas(64) float cdf[kMaxLobes];
    float cumulative = 0.0f;
    int lastPositive = 0;
    for (int lane = 0; lane < count; ++lane) {
        const float weight = sanitizedWeight(mixture.weight[lane]);
        cumulative += weight;
        cdf[lane] = cumulative;
        lastPositive = weight > 0.0f ? lane : lastPositive;
    }
    if (!(cumulative > 0.0f)) return 0;
    const float target = std::clamp(uLobe, 0.0f, 1.0f) * cumulative;
    // The first lane with target < cdf is the number of lanes before it, as the CDF does not
    // decrease: counted without a branch per lane (the early exit of a search mispredicts once
    // per call). That lane has a positive weight: a zero weight repeats the lane before it
    // (or 0 <= target for lane 0). No lane (u = 1, rounding at the end of the CDF, NaN u): the
    // last positive lobe.
    int below = 0;
    for (int lane = 0; lane < count; ++lane) below += !(target < cdf[lane]) ? 1 : 0;
    return below < count ? below : lastPositive;
}

glm::vec3 sampleMixture(const VMFMixture& mixture, float uLobe, glm::vec2 u2) {
    if (clampedLobeCount(mixture) == 0) return sampleVMF(glm::vec3(0.0f, 0.0f, 1.0f), 0.0f, u2);
    const VMFLobe lobe = getLobe(mixture, selectLobe(mixture, uLobe));
    return sampleVMF(lobe.mean, lobe.kappa, u2);
}

glm::vec3 sampleMixture(const VMFMixture& mixture, glm::vec3 u) {
    return sampleMixture(mixture, u.x, glm::vec2(u.y, u.z));
}

// ---- Parallax ------------------------------------------------------------------------------------

VMFMixture warpMixtureScalar(const VMFMixture& mixture, glm::vec3 referencePoint,
                             glm::vec3 queryPoint) {
    // Same operations, in the same order, as warpMixtureKernel (vmm_simd_kernels.h).
    const WarpOffset offset = makeWarpOffset(referencePoint, queryPoint);
    VMFMixture warped;  // every lane padding
    warped.lobeCount = clampedLobeCount(mixture);
    for (int lane = 0; lane < warped.lobeCount; ++lane) {
        warped.weight[lane] = mixture.weight[lane];
        warped.kappa[lane] = mixture.kappa[lane];
        warped.meanX[lane] = mixture.meanX[lane];
        warped.meanY[lane] = mixture.meanY[lane];
        warped.meanZ[lane] = mixture.meanZ[lane];
        const float distance = mixture.distance[lane];
        const bool valid = distance < kInfinity && distance > 1e-30f;
        if (!valid) continue;  // keeps mu_k, distance +inf
        // Eq. 32: o_k - x = (p - x) + mu_k d_k, scaled by s = 1 / max(d_k, |p - x|_inf).
        const float scale = 1.0f / std::max(distance, offset.maxAbs);
        const float scaledDistance = distance * scale;
        const glm::vec3 mean = glm::vec3(mixture.meanX[lane], mixture.meanY[lane],
                                         mixture.meanZ[lane]);
        const float toOriginX = offset.x * scale + mean.x * scaledDistance;
        const float toOriginY = offset.y * scale + mean.y * scaledDistance;
        const float toOriginZ = offset.z * scale + mean.z * scaledDistance;
        const float length = std::sqrt(toOriginX * toOriginX + toOriginY * toOriginY +
                                       toOriginZ * toOriginZ);
        if (length > 1e-6f * scaledDistance) {
            const float inverseLength = 1.0f / length;
            warped.meanX[lane] = toOriginX * inverseLength;
            warped.meanY[lane] = toOriginY * inverseLength;
            warped.meanZ[lane] = toOriginZ * inverseLength;
        }
        warped.distance[lane] = std::min(length / scale, FLT_MAX);
    }
    return warped;
}

VMFMixture warpMixture(const VMFMixture& mixture, glm::vec3 referencePoint,
                       glm::vec3 queryPoint) {
    VMFMixture warped;
    simdDispatch().warp(mixture, referencePoint, queryPoint, warped);
    return warped;
}

void warpMixtureInto(const VMFMixture& mixture, glm::vec3 referencePoint, glm::vec3 queryPoint,
                     VMFMixture& warped) {
    simdDispatch().warp(mixture, referencePoint, queryPoint, warped);
}

// ---- Products ------------------------------------------------------------------------------------

VMFMixture productWithCosineScalar(const VMFMixture& mixture, glm::vec3 normal) {
    const VMFLobe lobe = cosineLobe(normal);
    const int count = clampedLobeCount(mixture);
    ProductLobes products;
    for (int lane = 0; lane < count; ++lane) {
        VMFLobe mixtureLobe = getLobe(mixture, lane);
        mixtureLobe.weight = sanitizedWeight(mixtureLobe.weight);
        products.add(vmfWeightedProductFloat(mixtureLobe, lobe), mixture.distance[lane]);
    }
    VMFMixture result;
    if (!buildNormalizedMixture(products, result)) {
        const VMFLobe only[1] = {lobe};
        makeMixture(only, result);
    }
    return result;
}

VMFMixture productWithBsdfApproximationScalar(const VMFMixture& mixture,
                                              const BsdfApproximation& bsdf) {
    const BsdfLobes bsdfLobes = activeBsdfLobes(bsdf);
    if (bsdfLobes.count == 0) return normalizedCopy(mixture);
    // Eq. 5 with Eq. 38-40: every mixture lobe times every BSDF lobe.
    const int count = clampedLobeCount(mixture);
    ProductLobes products;
    for (int lane = 0; lane < count; ++lane) {
        VMFLobe mixtureLobe = getLobe(mixture, lane);
        mixtureLobe.weight = sanitizedWeight(mixtureLobe.weight);
        for (const VMFLobe& bsdfLobe : bsdfLobes.active()) {
            products.add(vmfWeightedProductFloat(mixtureLobe, bsdfLobe), mixture.distance[lane]);
        }
    }
    VMFMixture result;
    if (!buildNormalizedMixture(products, result)) return mixtureOfLobes(bsdfLobes.active());
    return result;
}

// inputNormalization: null, or C(kappa) of `mixture`'s lanes; normalization: null, or receives
// those of the product (as below). One factor: product and normalization may alias the inputs.
template <int Width>
void productWithCosineSimdInto(const VMFMixture& mixture, const float* inputNormalization,
                               glm::vec3 normal, VMFMixture& product, float* normalization) {
    const VMFLobe lobe = cosineLobe(normal);
    const ProductFactor factor = makeProductFactor(lobe);
    if (!normalizedProductSimd<Width>(mixture, &factor, 1, product, inputNormalization,
                                      normalization)) {
        const VMFLobe only[1] = {lobe};
        product = VMFMixture();
        makeMixture(only, product);
        if (normalization != nullptr) mixtureNormalizationsSimd<Width>(product, normalization);
    }
}

template <int Width>
VMFMixture productWithCosineSimd(const VMFMixture& mixture, glm::vec3 normal) {
    VMFMixture result;
    productWithCosineSimdInto<Width>(mixture, nullptr, normal, result, nullptr);
    return result;
}

// The product of productWithBsdfApproximationSimd into `product`; nothing may alias.
template <int Width>
void productWithBsdfApproximationSimdInto(const VMFMixture& mixture,
                                          const float* inputNormalization,
                                          const BsdfApproximation& bsdf, VMFMixture& product,
                                          float* normalization) {
    const BsdfLobes bsdfLobes = activeBsdfLobes(bsdf);
    std::array<ProductFactor, 2> factors;
    for (int index = 0; index < bsdfLobes.count; ++index) {
        factors[index] = makeProductFactor(bsdfLobes.lobes[index]);
    }
    const int count = clampedLobeCount(mixture);
    if (bsdfLobes.count == 0) {
        product = normalizedCopy(mixture);
    } else if (count * bsdfLobes.count <= kMaxLobes) {
        // All K * M product lobes fit: computed, interleaved and normalised in SIMD.
        if (normalizedProductSimd<Width>(mixture, factors.data(), bsdfLobes.count, product,
                                         inputNormalization, normalization)) {
            return;
        }
        product = mixtureOfLobes(bsdfLobes.active());
    } else {
        // More than kMaxLobes: SIMD products, then the scalar keep-heaviest + merge (A.3), with
        // the lobes in the order of the scalar reference (mixture lobe k, BSDF lobe m).
        std::array<ProductLanes, 2> lanes;
        for (int index = 0; index < bsdfLobes.count; ++index) {
            productLanesSimd<Width>(mixture, factors[index], lanes[index]);
        }
        ProductLobes products;
        for (int lane = 0; lane < count; ++lane) {
            for (int index = 0; index < bsdfLobes.count; ++index) {
                const ProductLanes& factorLanes = lanes[index];
                const VMFLobe lobe{glm::vec3(factorLanes.meanX[lane], factorLanes.meanY[lane],
                                             factorLanes.meanZ[lane]),
                                   factorLanes.kappa[lane], factorLanes.weight[lane]};
                products.add(lobe, mixture.distance[lane]);
            }
        }
        if (!buildNormalizedMixture(products, product)) {
            product = mixtureOfLobes(bsdfLobes.active());
        }
    }
    if (normalization != nullptr) mixtureNormalizationsSimd<Width>(product, normalization);
}

template <int Width>
VMFMixture productWithBsdfApproximationSimd(const VMFMixture& mixture,
                                            const BsdfApproximation& bsdf) {
    VMFMixture result;
    productWithBsdfApproximationSimdInto<Width>(mixture, nullptr, bsdf, result, nullptr);
    return result;
}

template VMFMixture productWithCosineSimd<4>(const VMFMixture&, glm::vec3);
template VMFMixture productWithCosineSimd<8>(const VMFMixture&, glm::vec3);
template VMFMixture productWithBsdfApproximationSimd<4>(const VMFMixture&,
                                                        const BsdfApproximation&);
template VMFMixture productWithBsdfApproximationSimd<8>(const VMFMixture&,
                                                        const BsdfApproximation&);

VMFMixture productWithCosine(const VMFMixture& mixture, glm::vec3 normal) {
    VMFMixture result;
    simdDispatch().cosineProduct(mixture, nullptr, normal, result, nullptr);
    return result;
}

VMFMixture productWithBsdfApproximation(const VMFMixture& mixture,
                                        const BsdfApproximation& bsdf) {
    VMFMixture result;
    simdDispatch().bsdfProduct(mixture, nullptr, bsdf, result, nullptr);
    return result;
}

void productWithCosineInto(const VMFMixture& mixture, const LobeNormalizations& normalizations,
                           glm::vec3 normal, VMFMixture& product,
                           LobeNormalizations& productNormalizations) {
    simdDispatch().cosineProduct(mixture, normalizations.value, normal, product,
                                 productNormalizations.value);
}

void productWithBsdfApproximationInto(const VMFMixture& mixture,
                                      const LobeNormalizations& normalizations,
                                      const BsdfApproximation& bsdf, VMFMixture& product,
                                      LobeNormalizations& productNormalizations) {
    simdDispatch().bsdfProduct(mixture, normalizations.value, bsdf, product,
                               productNormalizations.value);
}

void mixtureNormalizations(const VMFMixture& mixture, LobeNormalizations& normalizations) {
    simdDispatch().normalizations(mixture, normalizations.value);
}

float mixturePdf(const VMFMixture& mixture, const LobeNormalizations& normalizations,
                 glm::vec3 direction) {
    if (clampedLobeCount(mixture) == 0) return kInvFourPi;
    return simdDispatch().pdfWithNormalizations(mixture, normalizations.value, direction);
}

}  // namespace guiding
