// A parallax-aware von Mises-Fisher mixture (Sec. 3.1, 4.3) in the common subset of C++ and
// GLSL: evaluation (Eq. 7), lobe selection and sampling, weight normalisation and the parallax
// warp (Eq. 31-32), with the semantics of the library's scalar references (guiding/vmm_math.h:
// mixturePdfScalar, selectLobe, sampleMixture, normalizeWeights, warpMixtureScalar). The
// products with the clamped cosine and the BSDF approximation are in vmm_product_shared.h.
//
// The shaders build a mixture from the exported field (shaders/include/guiding_field.glsl);
// the C++ side converts to and from guiding::VMFMixture (guiding/field_export.h) and the
// consistency tests (tests/vulkan/guiding_consistency_test.cpp) hold both to the library.
//
// A PgVmfMixture holds lobes [0, lobeCount); lanes at or beyond lobeCount are unspecified
// (functions here neither read nor write them).
//
// One mixture per shader invocation. Passing a PgVmfMixture to a GLSL function copies its 32
// lobes (in, out and inout parameters and return values alike), and on lavapipe every such copy
// added ~1.7 s to the pipeline's compile time (measured: a pdf loop inline 0.09 s, the same loop
// in a function taking the mixture by value 1.9 s, called twice 3.4 s; a Private global 0.11 s).
// So in GLSL the mixture is the global `pgMixture` (one per invocation) and the functions below
// work on it in place; in C++ it is a reference parameter. The macros hide the difference:
//   declaration  PG_FN float pgMixturePdf(PG_MIXTURE_IN vec3 direction)
//     C++:  float pgMixturePdf(const PgVmfMixture& pgMixture, vec3 direction)
//     GLSL: float pgMixturePdf(vec3 direction)          (reads the global pgMixture)
//   call         pgMixturePdf(PG_MIXTURE direction)   (C++ callers pass the mixture: pgMixturePdf(m, d))
// PG_MIXTURE_INOUT marks functions that change the mixture; the _ONLY forms have no further
// parameter. Code here also reads a lobe into a local PgVmfLobe and writes it back whole, at
// most once each per loop iteration (each dynamically indexed access to the array is costly to
// compile: a warp that updated mixture.lobes[k].mean and .distance in place took 8-13 s, the
// same warp on whole lobes 0.3 s).
#ifndef PG_SHADERS_SHARED_VMM_SHARED_H
#define PG_SHADERS_SHARED_VMM_SHARED_H

#include "shaders/shared/common_subset.h"
#include "shaders/shared/guiding_layout.h"
#include "shaders/shared/vmf_shared.h"

// Lobes a PgVmfMixture can hold. C++: GUIDING_MAX_LOBES. A shader may define it before the
// include as a specialization constant (path_trace.comp sizes the arrays to the field's maximum:
// fewer registers or less local memory per invocation on a GPU); products and the merge then
// keep within it (vmm_product_shared.h).
#ifndef PG_MIXTURE_CAPACITY
#define PG_MIXTURE_CAPACITY GUIDING_MAX_LOBES
#endif

PG_SHARED_BEGIN

struct PgVmfMixture {
    PgVmfLobe lobes[PG_MIXTURE_CAPACITY];
    uint lobeCount;  // 0 .. PG_MIXTURE_CAPACITY; 0: the uniform distribution 1/(4 pi)
};

PG_SHARED_END

#ifdef __cplusplus
#define PG_MIXTURE_IN const PgVmfMixture &pgMixture,
#define PG_MIXTURE_IN_ONLY const PgVmfMixture &pgMixture
#define PG_MIXTURE_INOUT PgVmfMixture &pgMixture,
#define PG_MIXTURE_INOUT_ONLY PgVmfMixture &pgMixture
#define PG_MIXTURE pgMixture,
#define PG_MIXTURE_ONLY pgMixture
#else
// The invocation's guiding mixture (Private storage: no copies between functions).
PgVmfMixture pgMixture;
#define PG_MIXTURE_IN
#define PG_MIXTURE_IN_ONLY
#define PG_MIXTURE_INOUT
#define PG_MIXTURE_INOUT_ONLY
#define PG_MIXTURE
#define PG_MIXTURE_ONLY
#endif

PG_SHARED_BEGIN

// lobeCount clamped to PG_MIXTURE_CAPACITY (a corrupted count must not index out of range).
PG_FN uint pgLobeCount(PG_MIXTURE_IN_ONLY) {
    return min(pgMixture.lobeCount, uint(PG_MIXTURE_CAPACITY));
}

// A lobe from the two vec4 of a guiding_layout GuidingLobe (meanAndKappa, weightAndDistance).
PG_FN PgVmfLobe pgUnpackGuidingLobe(vec4 meanAndKappa, vec4 weightAndDistance) {
    return pgMakeVmfLobe(vec3(meanAndKappa.x, meanAndKappa.y, meanAndKappa.z), meanAndKappa.w,
                         weightAndDistance.x, weightAndDistance.y);
}

// ---- Evaluation (Eq. 7) ----------------------------------------------------------------------

// sum_k pi_k v(w | mu_k, kappa_k), summed in lobe order as mixturePdfScalar; an empty mixture
// is the uniform density 1/(4 pi). direction: unit.
PG_FN float pgMixturePdf(PG_MIXTURE_IN vec3 direction) {
    const uint count = pgLobeCount(PG_MIXTURE_ONLY);
    float sum = 0.0f;
    PG_NO_UNROLL for (uint k = 0u; k < count; ++k) {
        const PgVmfLobe lobe = pgMixture.lobes[k];
        sum += lobe.weight * pgVmfPdf(lobe.mean, lobe.kappa, direction);
    }
    return count == 0u ? kPgInv4Pi : sum;
}

// ---- Weights ---------------------------------------------------------------------------------

// guiding::normalizeWeights in float: negative or non-finite weights become 0, then the
// weights are divided by their sum (rescaled by the largest first where the float sum would
// overflow or lose the denormal range). No positive weight: uniform 1/lobeCount.
//   returns false if the weights had to be replaced (or lobeCount is 0), else true.
PG_FN bool pgNormalizeWeights(PG_MIXTURE_INOUT_ONLY) {
    const uint count = pgLobeCount(PG_MIXTURE_ONLY);
    pgMixture.lobeCount = count;
    float total = 0.0f;
    float largest = 0.0f;
    PG_NO_UNROLL for (uint k = 0u; k < count; ++k) {
        const float weight = pgSanitizedWeight(pgMixture.lobes[k].weight);
        total += weight;
        largest = max(largest, weight);
    }
    // Weights are divided by `scale` first: 1 (exact) normally, the largest weight where the
    // plain float sum overflows or sits in the denormal range.
    float scale = 1.0f;
    if (largest > 0.0f && !(total >= 1e-30f && total <= kPgFloatMax)) {
        scale = largest;
        total = 0.0f;
        PG_NO_UNROLL for (uint k = 0u; k < count; ++k) {
            total += pgSanitizedWeight(pgMixture.lobes[k].weight) / scale;
        }
    }
    PG_NO_UNROLL for (uint k = 0u; k < count; ++k) {
        PgVmfLobe lobe = pgMixture.lobes[k];
        lobe.weight = largest > 0.0f ? (pgSanitizedWeight(lobe.weight) / scale) / total
                                     : 1.0f / float(count);
        pgMixture.lobes[k] = lobe;
    }
    return largest > 0.0f;
}

// ---- Sampling --------------------------------------------------------------------------------

// Index of the lobe uLobe in [0, 1) selects from the weight CDF (guiding::selectLobe): weights
// need not be normalised, zero-weight lobes are never chosen unless all weights are 0 (then 0).
PG_FN uint pgSelectLobe(PG_MIXTURE_IN float uLobe) {
    const uint count = pgLobeCount(PG_MIXTURE_ONLY);
    float total = 0.0f;
    PG_NO_UNROLL for (uint k = 0u; k < count; ++k) total += pgSanitizedWeight(pgMixture.lobes[k].weight);
    const float target = clamp(uLobe, 0.0f, 1.0f) * total;
    float cumulative = 0.0f;
    uint lastPositive = 0u;
    uint selected = count;  // none yet
    PG_NO_UNROLL for (uint k = 0u; k < count && selected == count; ++k) {
        const float weight = pgSanitizedWeight(pgMixture.lobes[k].weight);
        if (weight > 0.0f) {
            cumulative += weight;
            lastPositive = k;
            if (target < cumulative) selected = k;
        }
    }
    // u = 1 or rounding at the end of the CDF: the last positive lobe; no positive weight: 0.
    return selected < count ? selected : lastPositive;
}

// A direction from the mixture with three uniforms (guiding::sampleMixture): u.x selects the
// lobe, (u.y, u.z) sample it; an empty mixture samples the uniform sphere. The density of the
// result is pgMixturePdf (for normalised weights).
PG_FN vec3 pgSampleMixture(PG_MIXTURE_IN vec3 u) {
    const bool empty = pgLobeCount(PG_MIXTURE_ONLY) == 0u;
    const PgVmfLobe lobe = empty ? pgPaddingVmfLobe() : pgMixture.lobes[pgSelectLobe(PG_MIXTURE u.x)];
    return pgSampleVmf(lobe.mean, empty ? 0.0f : lobe.kappa, vec2(u.y, u.z));
}

// ---- Parallax (Eq. 31-32) --------------------------------------------------------------------

// p - x clamped per component to [-FLT_MAX, FLT_MAX] (xyz) and its largest absolute component
// (w; 0 for NaN input), as guiding::makeWarpOffset.
PG_FN vec4 pgMakeWarpOffset(vec3 referencePoint, vec3 queryPoint) {
    vec3 offset = referencePoint - queryPoint;
    offset.x = offset.x > kPgFloatMax ? kPgFloatMax : (offset.x < -kPgFloatMax ? -kPgFloatMax : offset.x);
    offset.y = offset.y > kPgFloatMax ? kPgFloatMax : (offset.y < -kPgFloatMax ? -kPgFloatMax : offset.y);
    offset.z = offset.z > kPgFloatMax ? kPgFloatMax : (offset.z < -kPgFloatMax ? -kPgFloatMax : offset.z);
    const float absX = offset.x < 0.0f ? -offset.x : offset.x;
    const float absY = offset.y < 0.0f ? -offset.y : offset.y;
    const float absZ = offset.z < 0.0f ? -offset.z : offset.z;
    const float maxAbs = absX > absY ? (absX > absZ ? absX : absZ) : (absY > absZ ? absY : absZ);
    return vec4(offset.x, offset.y, offset.z, isnan(maxAbs) ? 0.0f : maxAbs);
}

// One lobe of a mixture fitted at reference point p warped to query point x (warpMixtureScalar,
// per lane), given offset = pgMakeWarpOffset(p, x): for a finite distance d > 1e-30,
// mu_x = (o - x) / |o - x| with o = p + mu d (Eq. 32), formed as s ((p - x) + mu d) with
// s = 1 / max(d, |p - x|_inf); the lobe keeps mu where |o - x| <= 1e-6 d. The new distance is
// |o - x| (capped at FLT_MAX), +inf where d was not valid. Weight and kappa are unchanged.
PG_FN PgVmfLobe pgWarpLobe(PgVmfLobe lobe, vec4 offset) {
    const float distance = lobe.distance;
    if (!(distance < kPgInfinity && distance > 1e-30f)) {
        lobe.distance = kPgInfinity;
        return lobe;
    }
    const float scale = 1.0f / max(distance, offset.w);
    const float scaledDistance = distance * scale;
    const vec3 mean = lobe.mean;
    const float toOriginX = offset.x * scale + mean.x * scaledDistance;
    const float toOriginY = offset.y * scale + mean.y * scaledDistance;
    const float toOriginZ = offset.z * scale + mean.z * scaledDistance;
    const float toOriginLength =
        sqrt(toOriginX * toOriginX + toOriginY * toOriginY + toOriginZ * toOriginZ);
    if (toOriginLength > 1e-6f * scaledDistance) {
        const float inverseLength = 1.0f / toOriginLength;
        lobe.mean = vec3(toOriginX * inverseLength, toOriginY * inverseLength, toOriginZ * inverseLength);
    }
    lobe.distance = min(toOriginLength / scale, kPgFloatMax);
    return lobe;
}

// Warps the mixture, fitted at referencePoint, to queryPoint in place (Eq. 31-32: pgWarpLobe
// per lobe).
PG_FN void pgWarpMixture(PG_MIXTURE_INOUT vec3 referencePoint, vec3 queryPoint) {
    const vec4 offset = pgMakeWarpOffset(referencePoint, queryPoint);
    const uint count = pgLobeCount(PG_MIXTURE_ONLY);
    pgMixture.lobeCount = count;
    PG_NO_UNROLL for (uint k = 0u; k < count; ++k) pgMixture.lobes[k] = pgWarpLobe(pgMixture.lobes[k], offset);
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_VMM_SHARED_H
