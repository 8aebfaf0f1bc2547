// SIMD kernels of the mixture math (vmm_math.h), with the lane width as a template parameter
// (STYLE.md 5): Width 4 is SSE4.1 (the build baseline, vmm_simd_sse.cpp), Width 8 is AVX2+FMA
// (vmm_simd_avx2.cpp, compiled for that ISA by a target pragma and only to be called when
// cpuSupportsAvx2() is true). The scalar references are the *Scalar functions of vmm_math.h;
// the tests hold the two together within 1e-6 relative (products: 1e-5, see
// tests/vmf/vmm_product_simd_test.cpp).
#pragma once

#include <glm/glm.hpp>

#include "guiding/vmm.h"

namespace guiding {

struct BsdfApproximation;  // vmm_math.h

// Per-lobe pi_k v(w | Theta_k) for all kMaxLobes lanes (0 on padding lanes).
//   weightedLobePdf: kMaxLobes floats, written.  returns their sum.
template <int Width>
float mixtureLobePdfsSimd(const VMFMixture& mixture, glm::vec3 direction,
                          float* weightedLobePdf);

// Sum over lobes of pi_k v(w | Theta_k) (no per-lobe output; lobeCount 0 gives 0 here, the
// dispatching mixturePdf handles the empty mixture).
template <int Width>
float mixturePdfSimd(const VMFMixture& mixture, glm::vec3 direction);

// mixturePdfSimd with each lane's Eq. 6 normalisation C(kappa_k) given (as
// mixtureNormalizationsSimd of the same width writes them): the same result bit for bit.
template <int Width>
float mixturePdfWithNormalizationsSimd(const VMFMixture& mixture, const float* normalization,
                                       glm::vec3 direction);

// C(kappa_k) of Eq. 6 for every lane, kappa clamped to [0, kMaxKappa] as the evaluation does;
// 0 on lanes >= lobeCount.  normalization: kMaxLobes floats, 64-byte aligned, written.
template <int Width>
void mixtureNormalizationsSimd(const VMFMixture& mixture, float* normalization);

// Eq. 31-32 for the lanes < lobeCount, with the semantics of warpMixtureScalar (vmm_math.h);
// lanes >= lobeCount are written as padding. `warped` must be a distinct mixture.
template <int Width>
void warpMixtureSimd(const VMFMixture& mixture, glm::vec3 referencePoint, glm::vec3 queryPoint,
                     VMFMixture& warped);

template <> float mixtureLobePdfsSimd<4>(const VMFMixture&, glm::vec3, float*);
template <> float mixturePdfSimd<4>(const VMFMixture&, glm::vec3);
template <> void warpMixtureSimd<4>(const VMFMixture&, glm::vec3, glm::vec3, VMFMixture&);
template <> float mixturePdfWithNormalizationsSimd<4>(const VMFMixture&, const float*, glm::vec3);
template <> void mixtureNormalizationsSimd<4>(const VMFMixture&, float*);
template <> float mixtureLobePdfsSimd<8>(const VMFMixture&, glm::vec3, float*);
template <> float mixturePdfSimd<8>(const VMFMixture&, glm::vec3);
template <> void warpMixtureSimd<8>(const VMFMixture&, glm::vec3, glm::vec3, VMFMixture&);
template <> float mixturePdfWithNormalizationsSimd<8>(const VMFMixture&, const float*, glm::vec3);
template <> void mixtureNormalizationsSimd<8>(const VMFMixture&, float*);

// ---- Products (Eq. 5 with Eq. 38-40) ----------------------------------------------------------

// One lobe b of a product  v(w | mu_k, kappa_k) * b.weight v(w | b.mean, b.kappa), prepared once
// per product from a VMFLobe by makeProductFactor (vmm_math.cpp): kappa sanitised as
// vmfWeightedProductFloat does ((k > 0) ? min(k, kMaxKappa) : 0) and its Eq. 6 normalisation
// computed with the scalar vmfNormalization. The mean is used as given (the callers normalise).
struct ProductFactor {
    float meanX = 0.0f, meanY = 0.0f, meanZ = 1.0f;
    float kappa = 0.0f;          // in [0, kMaxKappa]
    float weight = 1.0f;         // > 0 and finite
    float normalization = 0.0f;  // vmfNormalization(kappa)
};

// Normalised product of the mixture with factorCount (1 or 2) factor lobes, for
// K * factorCount <= kMaxLobes (K = lobeCount clamped to [0, kMaxLobes]): output lane
// k * factorCount + m is mixture lobe k times factors[m] by Eq. 38-40 with the semantics of
// vmfWeightedProductFloat (input weights sanitised: negative / non-finite -> 0; product weight
// overflow -> FLT_MAX, NaN -> 0), distance copied from lobe k; then the weights are divided by
// their sum (in double, as normalizeWeights). Lanes >= K * factorCount are padding and
// product.lobeCount = K * factorCount. `product` may alias `mixture` for one factor only.
//   inputNormalization: null, or C(kappa) of the mixture's lanes as mixtureNormalizationsSimd
//   writes them (then not recomputed; the result is the same).
//   normalization: null, or kMaxLobes floats (64-byte aligned) that receive C(kappa) of every
//   product lane as mixturePdfWithNormalizationsSimd reads them (0 on padding lanes); it may
//   alias inputNormalization where `product` may alias `mixture`.
//   returns false if every product weight is 0 (product's weights are then unnormalised zeros;
//   the caller substitutes its fallback), else true.
template <int Width>
bool normalizedProductSimd(const VMFMixture& mixture, const ProductFactor* factors,
                           int factorCount, VMFMixture& product,
                           const float* inputNormalization = nullptr,
                           float* normalization = nullptr);

// Unnormalised product lobes of every lane with one factor, for the case that K * factorCount
// exceeds kMaxLobes and the caller keeps the heaviest and merges the rest: lane k of `lanes`
// is mixture lobe k times `factor` (same semantics as above); lanes >= K are padding.
struct ProductLanes {
    alignas(64) float weight[kMaxLobes];
    alignas(64) float kappa[kMaxLobes];
    alignas(64) float meanX[kMaxLobes];
    alignas(64) float meanY[kMaxLobes];
    alignas(64) float meanZ[kMaxLobes];
};
template <int Width>
void productLanesSimd(const VMFMixture& mixture, const ProductFactor& factor, ProductLanes& lanes);

template <> bool normalizedProductSimd<4>(const VMFMixture&, const ProductFactor*, int, VMFMixture&,
                                          const float*, float*);
template <> bool normalizedProductSimd<8>(const VMFMixture&, const ProductFactor*, int, VMFMixture&,
                                          const float*, float*);
template <> void productLanesSimd<4>(const VMFMixture&, const ProductFactor&, ProductLanes&);
template <> void productLanesSimd<8>(const VMFMixture&, const ProductFactor&, ProductLanes&);

// The complete products of vmm_math.h (productWithCosine, productWithBsdfApproximation: the
// same semantics and fallbacks) with the lane kernels of one width; defined in vmm_math.cpp,
// which dispatches to the active SIMD level (vmm_simd_level.h). Width 8 only if
// cpuSupportsAvx2().
template <int Width>
VMFMixture productWithCosineSimd(const VMFMixture& mixture, glm::vec3 normal);
template <int Width>
VMFMixture productWithBsdfApproximationSimd(const VMFMixture& mixture,
                                            const BsdfApproximation& bsdf);
extern template VMFMixture productWithCosineSimd<4>(const VMFMixture&, glm::vec3);
extern template VMFMixture productWithCosineSimd<8>(const VMFMixture&, glm::vec3);
extern template VMFMixture productWithBsdfApproximationSimd<4>(const VMFMixture&,
                                                               const BsdfApproximation&);
extern template VMFMixture productWithBsdfApproximationSimd<8>(const VMFMixture&,
                                                               const BsdfApproximation&);

// p - x of Eq. 32 (reference point minus query point) with each component clamped to
// [-FLT_MAX, FLT_MAX], and its largest absolute component: the common input of the scalar and
// SIMD warps (inline for the warp kernels; only subtractions and comparisons, so every ISA
// computes the same values: vmm_simd_avx2.cpp includes this header before its target pragma).
struct WarpOffset {
    float x, y, z;
    float maxAbs;
};
inline WarpOffset makeWarpOffset(glm::vec3 referencePoint, glm::vec3 queryPoint) {
    constexpr float kLargest = 3.40282347e38f;
    auto clampedDifference = [](float a, float b) {
        const float difference = a - b;
        return difference > kLargest ? kLargest : (difference < -kLargest ? -kLargest : difference);
    };
    WarpOffset offset;
    offset.x = clampedDifference(referencePoint.x, queryPoint.x);
    offset.y = clampedDifference(referencePoint.y, queryPoint.y);
    offset.z = clampedDifference(referencePoint.z, queryPoint.z);
    const float absX = offset.x < 0.0f ? -offset.x : offset.x;
    const float absY = offset.y < 0.0f ? -offset.y : offset.y;
    const float absZ = offset.z < 0.0f ? -offset.z : offset.z;
    offset.maxAbs = absX > absY ? (absX > absZ ? absX : absZ) : (absY > absZ ? absY : absZ);
    if (!(offset.maxAbs == offset.maxAbs)) offset.maxAbs = 0.0f;  // NaN input
    return offset;
}

// True if the running CPU has AVX2 and FMA (checked once with __builtin_cpu_supports).
bool cpuSupportsAvx2();

// Widest lane count usable on this CPU: 8 with AVX2+FMA, else 4.
int preferredSimdWidth();

}  // namespace guiding
