// The roughness of a microfacet BSDF in the local shading frame: alphaX along x, alphaY along y,
// and which normal distribution it parameterises (PG_MICROFACET_GGX or PG_MICROFACET_BECKMANN,
// bsdf_params.h), in the common subset of C++ and GLSL. microfacet.h dispatches on the
// distribution; microfacet_ggx.h and microfacet_beckmann.h read only the alphas.
#ifndef PG_SHADERS_SHARED_BSDF_MICROFACET_ROUGHNESS_H
#define PG_SHADERS_SHARED_BSDF_MICROFACET_ROUGHNESS_H

#include "shaders/shared/bsdf_params.h"
#include "shaders/shared/common_subset.h"

// Range of roughness the rough BSDFs use (either distribution): smaller alphas (and NaN) become
// PG_MIN_GGX_ALPHA, larger ones PG_MAX_GGX_ALPHA.
#define PG_MIN_GGX_ALPHA 1e-4f
#define PG_MAX_GGX_ALPHA 1e4f

PG_SHARED_BEGIN

struct MicrofacetRoughness {
    float alphaX;  // > 0 (the BSDFs clamp to >= PG_MIN_GGX_ALPHA)
    float alphaY;
    uint distribution;  // PG_MICROFACET_* (0, GGX, when a C++ aggregate leaves it out)
};

PG_FN MicrofacetRoughness pgMakeMicrofacetRoughness(float alphaX, float alphaY, uint distribution) {
    MicrofacetRoughness roughness;
    roughness.alphaX = alphaX;
    roughness.alphaY = alphaY;
    roughness.distribution = distribution;
    return roughness;
}

// alpha clamped to [PG_MIN_GGX_ALPHA, PG_MAX_GGX_ALPHA]; NaN gives PG_MIN_GGX_ALPHA.
PG_FN float pgClampGgxAlpha(float alpha) {
    if (!(alpha >= PG_MIN_GGX_ALPHA)) return PG_MIN_GGX_ALPHA;  // also NaN
    return min(alpha, PG_MAX_GGX_ALPHA);
}

// Roughness of the rough materials: alphaU along x, alphaV along y, each clamped, and the
// material's distribution (anything but Beckmann is GGX).
PG_FN MicrofacetRoughness pgBsdfRoughness(PG_IN(BsdfParams) p) {
    const uint distribution =
        p.distribution == PG_MICROFACET_BECKMANN ? PG_MICROFACET_BECKMANN : PG_MICROFACET_GGX;
    return pgMakeMicrofacetRoughness(pgClampGgxAlpha(p.alphaU), pgClampGgxAlpha(p.alphaV),
                                     distribution);
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_MICROFACET_ROUGHNESS_H
