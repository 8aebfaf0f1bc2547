// Products of a guiding mixture with the clamped cosine and with the two-lobe BSDF
// approximation of Sec. 5 (Eq. 4 right, Eq. 5 with Eq. 38-40), and the moment-preserving merge
// (Appendix A.3) that keeps the BSDF product within PG_MIXTURE_CAPACITY lobes: the common subset
// of C++ and GLSL, with the semantics of guiding::productWithCosineScalar,
// productWithBsdfApproximationScalar and mergeLobes (guiding/vmm_math.h, vmf_lobe.h). Both
// products replace the mixture in place (vmm_shared.h: the mixture is the GLSL global
// pgMixture, a reference in C++).
//
// The library merges in double; this merge is float only (GPUs need not have float64), formed
// so that nothing cancels: 1 - rbar of the merged lobe is summed from per-lobe terms that are
// each small and exact to a few ulps (see pgMergeProductLobes), and the inverse of Eq. 43 is
// pgMeanCosineToKappaExact.
//
// The capacity C (vmm_shared.h) is GUIDING_MAX_LOBES (the library's kMaxLobes) in C++ and by
// default in shaders, where the semantics are the library's. A shader specialised to a smaller
// C must guarantee that no product needs more: C >= (the field's most lobes per region) x
// (BSDF lobes: 2 for the BSDF product); then K * M <= C always and the merge never runs, so the
// result is still the library's.
#ifndef PG_SHADERS_SHARED_VMM_PRODUCT_SHARED_H
#define PG_SHADERS_SHARED_VMM_PRODUCT_SHARED_H

#include "shaders/shared/common_subset.h"
#include "shaders/shared/guiding_layout.h"
#include "shaders/shared/vmf_shared.h"
#include "shaders/shared/vmm_shared.h"

// Product lobes before keep-heaviest-and-merge: K mixture lobes times at most 2 BSDF lobes.
#define PG_MAX_PRODUCT_LOBES (2 * PG_MIXTURE_CAPACITY)

PG_SHARED_BEGIN

// guiding::BsdfApproximation: f(w) ~ diffuseWeight v(w | normal, kPgClampedCosineKappa)
// + glossyWeight v(w | glossyMean, glossyKappa); a part with weight <= 0 (or not finite) is
// left out.
struct PgBsdfApproximation {
    vec3 normal;          // unit, on the side being sampled
    float diffuseWeight;  // >= 0
    vec3 glossyMean;      // typically the mirrored outgoing direction
    float glossyKappa;    // >= 0
    float glossyWeight;   // >= 0; 0: no glossy part
};

// The 2K product lobes of the BSDF product when they exceed PG_MIXTURE_CAPACITY, ranked.
struct PgProductLobes {
    PgVmfLobe lobes[PG_MAX_PRODUCT_LOBES];
    float weights[PG_MAX_PRODUCT_LOBES];  // lobes[i].weight, for the ranking
    uint order[PG_MAX_PRODUCT_LOBES];     // order[r]: index of the lobe of rank r (heaviest first)
    uint count;
};

PG_SHARED_END

// The product scratch, like the mixture a GLSL global (no copies) and a C++ reference.
#ifdef __cplusplus
#define PG_PRODUCTS_IN const PgProductLobes &pgProducts,
#define PG_PRODUCTS_INOUT PgProductLobes &pgProducts,
#define PG_PRODUCTS pgProducts,
#else
PgProductLobes pgProducts;
#define PG_PRODUCTS_IN
#define PG_PRODUCTS_INOUT
#define PG_PRODUCTS
#endif

PG_SHARED_BEGIN

// The clamped-cosine lobe around `normal` (renormalised) with the given weight, distance +inf.
PG_FN PgVmfLobe pgCosineLobe(vec3 normal, float weight) {
    return pgMakeVmfLobe(pgSafeNormalize(normal, vec3(0.0f, 0.0f, 1.0f)), kPgClampedCosineKappa,
                         weight, kPgInfinity);
}

// The active lobes of a BSDF approximation, diffuse first (activeBsdfLobes of vmm_math.cpp).
//   returns their count (0, 1 or 2); first, second: the active lobes in order (unspecified
//   beyond the count).
PG_FN uint pgActiveBsdfLobes(PgBsdfApproximation bsdf, PG_OUT(PgVmfLobe) first,
                             PG_OUT(PgVmfLobe) second) {
    const PgVmfLobe glossy =
        pgMakeVmfLobe(pgSafeNormalize(bsdf.glossyMean, vec3(0.0f, 0.0f, 1.0f)), bsdf.glossyKappa,
                      bsdf.glossyWeight, kPgInfinity);
    const bool hasGlossy = pgSanitizedWeight(bsdf.glossyWeight) > 0.0f;
    const bool hasDiffuse = pgSanitizedWeight(bsdf.diffuseWeight) > 0.0f;
    first = hasDiffuse ? pgCosineLobe(bsdf.normal, bsdf.diffuseWeight) : glossy;
    second = glossy;
    return (hasDiffuse ? 1u : 0u) + (hasGlossy ? 1u : 0u);
}

// Replaces the mixture by the BSDF lobes themselves, normalised (the product's fallback).
PG_FN void pgSetBsdfLobeMixture(PG_MIXTURE_INOUT PgVmfLobe first, PgVmfLobe second, uint count) {
    pgMixture.lobeCount = count;
    pgMixture.lobes[0] = first;
    if (count > 1u) pgMixture.lobes[1] = second;
    pgNormalizeWeights(PG_MIXTURE_ONLY);
}

// ---- Moment-preserving merge (A.3) -----------------------------------------------------------

// Merges lobes[order[first]] .. lobes[order[count - 1]] of the product scratch into one
// (guiding::mergeLobes, in that order): weight W = sum w_i, first moment
// r = sum w_i rbar_i mu_i (Eq. 42-43), mean r / |r|, kappa the exact inverse of Eq. 43 of
// rbar = |r| / W. In float,
//   1 - rbar = sum w_i (e_i + c_i (1 - e_i)) / W,  e_i = 1 - rbar_i,  c_i = |mu_i - mu|^2 / 2,
// which is exact algebra (|r| = sum w_i rbar_i (mu_i . mu)) without the cancellation of
// 1 - |r| / W, and insensitive to first order to rounding in mu (|r| is stationary there).
// Weights are scaled by the largest first (no overflow, no loss to denormals). Degenerate
// cases as the library: no positive weight -> the sharpest lobe with weight 0; |r| = 0 -> the
// heaviest lobe's mean with kappa 0. The result's distance is +inf.
PG_FN PgVmfLobe pgMergeProductLobes(PG_PRODUCTS_IN uint first) {
    const uint count = min(pgProducts.count, uint(PG_MAX_PRODUCT_LOBES));
    if (first >= count) return pgMakeVmfLobe(vec3(0.0f, 0.0f, 1.0f), 0.0f, 0.0f, kPgInfinity);
    // Eq. 42-43 with weights relative to the largest; the heaviest and the sharpest lobe (the
    // first in rank order of equal ones) for the degenerate cases.
    const PgVmfLobe heaviest = pgProducts.lobes[pgProducts.order[first]];
    const float largest = pgSanitizedWeight(heaviest.weight);
    PgVmfLobe sharpest = heaviest;
    float totalWeight = 0.0f;
    vec3 firstMoment = vec3(0.0f, 0.0f, 0.0f);
    PG_NO_UNROLL for (uint r = first; r < count; ++r) {
        const PgVmfLobe lobe = pgProducts.lobes[pgProducts.order[r]];
        if (pgClampKappa(lobe.kappa) > pgClampKappa(sharpest.kappa)) sharpest = lobe;
        const float weight = largest > 0.0f ? pgSanitizedWeight(lobe.weight) / largest : 0.0f;
        totalWeight += weight;
        firstMoment += lobe.mean * (weight * pgKappaToMeanCosine(lobe.kappa));
    }
    if (!(largest > 0.0f)) {
        return pgMakeVmfLobe(sharpest.mean, pgClampKappa(sharpest.kappa), 0.0f, kPgInfinity);
    }
    const float mergedWeight = min(totalWeight * largest, kPgFloatMax);
    const float firstMomentLength =
        sqrt(firstMoment.x * firstMoment.x + firstMoment.y * firstMoment.y +
             firstMoment.z * firstMoment.z);
    if (!(firstMomentLength > 0.0f)) {
        return pgMakeVmfLobe(heaviest.mean, 0.0f, mergedWeight, kPgInfinity);
    }
    const vec3 mean = firstMoment / firstMomentLength;
    float oneMinusMeanCosine = 0.0f;
    PG_NO_UNROLL for (uint r = first; r < count; ++r) {
        const PgVmfLobe lobe = pgProducts.lobes[pgProducts.order[r]];
        const float weight = pgSanitizedWeight(lobe.weight) / largest;
        const float e = pgKappaToOneMinusMeanCosine(lobe.kappa);
        const vec3 chord = lobe.mean - mean;
        const float c = min(2.0f, 0.5f * (chord.x * chord.x + chord.y * chord.y + chord.z * chord.z));
        oneMinusMeanCosine += weight * (e + c * (1.0f - e));  // 1 - rbar_i (mu_i . mu)
    }
    oneMinusMeanCosine = oneMinusMeanCosine / totalWeight;
    const float meanCosine = min(firstMomentLength / totalWeight, 1.0f);
    return pgMakeVmfLobe(mean, pgMeanCosineToKappaExact(meanCosine, oneMinusMeanCosine),
                         mergedWeight, kPgInfinity);
}

// ---- Products --------------------------------------------------------------------------------

// Replaces the mixture by its normalised product with the clamped-cosine lobe around `normal`
// (productWithCosineScalar): lobe k becomes pi_k s_k v(w | mu_k', kappa_k') (Eq. 38-40), the
// weights are renormalised; distances are kept (the result lives at the query point). If every
// product weight is 0 the result is the cosine lobe alone (weight 1).
PG_FN void pgApplyCosineProduct(PG_MIXTURE_INOUT vec3 normal) {
    const PgVmfLobe cosine = pgCosineLobe(normal, 1.0f);
    const uint count = pgLobeCount(PG_MIXTURE_ONLY);
    pgMixture.lobeCount = count;
    PG_NO_UNROLL for (uint k = 0u; k < count; ++k) {
        PgVmfLobe lobe = pgMixture.lobes[k];
        lobe.weight = pgSanitizedWeight(lobe.weight);
        pgMixture.lobes[k] = pgVmfWeightedProduct(lobe, cosine);
    }
    if (!pgNormalizeWeights(PG_MIXTURE_ONLY)) {
        pgMixture.lobeCount = 1u;
        pgMixture.lobes[0] = cosine;
    }
}

// The heaviest PG_MIXTURE_CAPACITY - 1 of the 2K products of the mixture with two BSDF lobes,
// heaviest first (ties in product order, as std::stable_sort), and the merge of the others
// (pgMergeProductLobes), into the mixture. Returns false (mixture untouched) if every product
// weight is 0. `pgProducts` is the scratch (in C++ the caller's).
PG_FN bool pgMergedBsdfProduct(PG_MIXTURE_INOUT PG_PRODUCTS_INOUT PgVmfLobe bsdfFirst,
                               PgVmfLobe bsdfSecond) {
    const uint count = pgLobeCount(PG_MIXTURE_ONLY);
    pgProducts.count = 2u * count;
    bool anyPositive = false;
    PG_NO_UNROLL for (uint k = 0u; k < count; ++k) {
        PgVmfLobe lobe = pgMixture.lobes[k];
        lobe.weight = pgSanitizedWeight(lobe.weight);
        const PgVmfLobe withFirst = pgVmfWeightedProduct(lobe, bsdfFirst);
        const PgVmfLobe withSecond = pgVmfWeightedProduct(lobe, bsdfSecond);
        pgProducts.lobes[2u * k] = withFirst;
        pgProducts.lobes[2u * k + 1u] = withSecond;
        pgProducts.weights[2u * k] = withFirst.weight;
        pgProducts.weights[2u * k + 1u] = withSecond.weight;
        anyPositive = anyPositive || withFirst.weight > 0.0f || withSecond.weight > 0.0f;
    }
    if (!anyPositive) return false;
    // Rank = heavier lobes + equally heavy lobes before it (a stable descending sort; product
    // weights are finite and >= 0, so this is a strict weak order).
    PG_NO_UNROLL for (uint i = 0u; i < pgProducts.count; ++i) {
        const float weight = pgProducts.weights[i];
        uint rank = 0u;
        PG_NO_UNROLL for (uint j = 0u; j < pgProducts.count; ++j) {
            const float other = pgProducts.weights[j];
            rank += (other > weight || (other == weight && j < i)) ? 1u : 0u;
        }
        pgProducts.order[rank] = i;
    }
    const uint kept = uint(PG_MIXTURE_CAPACITY) - 1u;
    pgMixture.lobeCount = uint(PG_MIXTURE_CAPACITY);
    PG_NO_UNROLL for (uint r = 0u; r < kept; ++r) pgMixture.lobes[r] = pgProducts.lobes[pgProducts.order[r]];
    pgMixture.lobes[kept] = pgMergeProductLobes(PG_PRODUCTS kept);
    return true;
}

// Replaces the mixture by its normalised product with the BSDF approximation
// (productWithBsdfApproximationScalar): every mixture lobe k times every BSDF lobe m (Eq. 5,
// 38-40) becomes lobe k * M + m. If K * M <= PG_MIXTURE_CAPACITY all are kept; otherwise the
// PG_MIXTURE_CAPACITY - 1 heaviest are kept and the rest merged into the last lobe
// (pgMergedBsdfProduct, distance +inf). Weights renormalised. Fallbacks: no BSDF lobe -> the
// mixture with normalised weights; every product weight 0 -> the BSDF lobes, normalised.
PG_FN void pgApplyBsdfProduct(PG_MIXTURE_INOUT PgBsdfApproximation bsdf) {
    PgVmfLobe bsdfFirst;
    PgVmfLobe bsdfSecond;
    const uint bsdfCount = pgActiveBsdfLobes(bsdf, bsdfFirst, bsdfSecond);
    const uint count = pgLobeCount(PG_MIXTURE_ONLY);
    bool productsPositive = true;
    if (bsdfCount > 0u && count * bsdfCount <= uint(PG_MIXTURE_CAPACITY)) {
        // In place from the last lobe down: lobe k only overwrites lanes >= k.
        PG_NO_UNROLL for (uint i = count; i > 0u; --i) {
            const uint k = i - 1u;
            PgVmfLobe lobe = pgMixture.lobes[k];
            lobe.weight = pgSanitizedWeight(lobe.weight);
            if (bsdfCount > 1u) pgMixture.lobes[2u * k + 1u] = pgVmfWeightedProduct(lobe, bsdfSecond);
            pgMixture.lobes[k * bsdfCount] = pgVmfWeightedProduct(lobe, bsdfFirst);
        }
        pgMixture.lobeCount = count * bsdfCount;
        productsPositive = pgNormalizeWeights(PG_MIXTURE_ONLY);
    } else if (bsdfCount > 0u) {
#ifdef __cplusplus
        PgProductLobes pgProducts;
#endif
        productsPositive = pgMergedBsdfProduct(PG_MIXTURE PG_PRODUCTS bsdfFirst, bsdfSecond);
        if (productsPositive) pgNormalizeWeights(PG_MIXTURE_ONLY);
    } else {
        pgNormalizeWeights(PG_MIXTURE_ONLY);
    }
    if (!productsPositive) pgSetBsdfLobeMixture(PG_MIXTURE bsdfFirst, bsdfSecond, bsdfCount);
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_VMM_PRODUCT_SHARED_H
