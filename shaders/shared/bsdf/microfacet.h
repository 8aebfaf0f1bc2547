// The microfacet functions the rough BSDFs call, dispatched on MicrofacetRoughness::distribution
// to GGX (microfacet_ggx.h) or Beckmann (microfacet_beckmann.h), in the common subset of C++
// and GLSL. The GGX branch calls the GGX functions unchanged (same bits as before Beckmann
// existed).
//
// Distributions a kernel does not need are not paid for: each side provides
//     bool pgMicrofacetDistributionEnabled(uint distribution);   // PG_MICROFACET_*
//  - C++: defined here (always true);
//  - GLSL: the including shader defines it (a function, or a macro defined before this header),
//    from a specialization constant (scene_access.glsl:
//    the distributions the scene's materials use) or as true (the BSDF test kernel); a
//    distribution it reports unused is compiled out, and a material naming one is evaluated
//    with the other.
#ifndef PG_SHADERS_SHARED_BSDF_MICROFACET_H
#define PG_SHADERS_SHARED_BSDF_MICROFACET_H

#include "shaders/shared/bsdf/microfacet_beckmann.h"
#include "shaders/shared/bsdf/microfacet_ggx.h"
#include "shaders/shared/bsdf/microfacet_roughness.h"

PG_SHARED_BEGIN

#ifdef __cplusplus
PG_FN bool pgMicrofacetDistributionEnabled(uint) { return true; }
#elif !defined(pgMicrofacetDistributionEnabled)
bool pgMicrofacetDistributionEnabled(uint distribution);
#endif

// Whether this roughness is evaluated as Beckmann (else GGX); a constant where the kernel's
// enabled distributions decide it.
PG_FN bool pgIsBeckmann(MicrofacetRoughness roughness) {
    if (!pgMicrofacetDistributionEnabled(PG_MICROFACET_BECKMANN)) return false;
    if (!pgMicrofacetDistributionEnabled(PG_MICROFACET_GGX)) return true;
    return roughness.distribution == PG_MICROFACET_BECKMANN;
}

// Normal distribution D(wm); 0 for wm.z <= 0.
PG_FN float pgMicrofacetDistribution(vec3 wm, MicrofacetRoughness roughness) {
    if (pgIsBeckmann(roughness)) return pgBeckmannDistribution(wm, roughness);
    return pgGgxDistribution(wm, roughness);
}

// Smith Lambda(w) (uses |w.z|); 1e30 for w.z == 0.
PG_FN float pgMicrofacetLambda(vec3 w, MicrofacetRoughness roughness) {
    if (pgIsBeckmann(roughness)) return pgBeckmannLambda(w, roughness);
    return pgGgxLambda(w, roughness);
}

// The exact Smith masking G1(w) = 1 / (1 + Lambda(w)) in [0, 1], that of the visible normals
// (pgMicrofacetVisibleNormalPdf); 0 at w.z == 0.
PG_FN float pgMicrofacetMasking(vec3 w, MicrofacetRoughness roughness) {
    if (pgIsBeckmann(roughness)) return pgBeckmannMasking(w, roughness);
    return pgGgxMasking(w, roughness);
}

// Mitsuba's smith_g1(w, wm), the G1 of the BSDFs' masking-shadowing: GGX's exact G1, Beckmann's
// rational fit of it (microfacet_beckmann.h); 0 when w is grazing or sees the back of wm.
PG_FN float pgMicrofacetSmithG1(vec3 w, vec3 wm, MicrofacetRoughness roughness) {
    if (pgIsBeckmann(roughness)) return pgBeckmannRationalMasking(w, wm, roughness);
    if (!pgSeesMicrofacetFront(w, wm)) return 0.0f;
    return pgGgxMasking(w, roughness);
}

// Smith's separable masking-shadowing G(wo, wi, wm) = G1(wo, wm) G1(wi, wm) of Mitsuba 0.6 and 3
// (pgMicrofacetSmithG1's G1), the G of the rough conductor, dielectric and plastic; symmetric
// in wo, wi.
PG_FN float pgMicrofacetMaskingShadowing(vec3 wo, vec3 wi, vec3 wm, MicrofacetRoughness roughness) {
    if (pgIsBeckmann(roughness)) return pgBeckmannMaskingShadowing(wo, wi, wm, roughness);
    return pgGgxMaskingShadowing(wo, wi, wm, roughness);
}

// A microfacet normal (wm.z >= 0) from the normals visible from w (from -w for w.z < 0).
PG_FN vec3 pgMicrofacetSampleVisibleNormal(vec3 w, vec2 u, MicrofacetRoughness roughness) {
    if (pgIsBeckmann(roughness)) return pgBeckmannSampleVisibleNormal(w, u, roughness);
    return pgGgxSampleVisibleNormal(w, u, roughness);
}

// Density G1(w) |w . wm| D(wm) / |w.z| of pgMicrofacetSampleVisibleNormal; 0 if wm faces away.
PG_FN float pgMicrofacetVisibleNormalPdf(vec3 w, vec3 wm, MicrofacetRoughness roughness) {
    if (pgIsBeckmann(roughness)) return pgBeckmannVisibleNormalPdf(w, wm, roughness);
    return pgGgxVisibleNormalPdf(w, wm, roughness);
}

// The terms a microfacet BSDF's value and density share at (wo, wi, wm), computed once by the
// fused eval + pdf functions (pgBsdfEvalPdf): D(wm), wo's masking term of the visible-normal
// density (GGX: the stretched length, Beckmann: the masking length L) and the masking-shadowing
// G(wo, wi, wm), each with the same arithmetic as the separate functions (the same bits).
struct MicrofacetTerms {
    float distribution;
    float maskingO;
    float maskingShadowing;
};

PG_FN MicrofacetTerms pgMicrofacetTerms(vec3 wo, vec3 wi, vec3 wm, MicrofacetRoughness roughness) {
    MicrofacetTerms terms;
    if (pgIsBeckmann(roughness)) {
        const float slopeO = pgBeckmannSlopeLength(wo, roughness);
        terms.distribution = pgBeckmannDistribution(wm, roughness);
        terms.maskingO = pgBeckmannMaskingLengthFromSlope(wo, slopeO);
        terms.maskingShadowing = pgBeckmannMaskingShadowingFromSlopes(
            wo, wi, wm, slopeO, pgBeckmannSlopeLength(wi, roughness));
    } else {
        terms.distribution = pgGgxDistribution(wm, roughness);
        terms.maskingO = pgGgxStretchedLength(wo, roughness);
        terms.maskingShadowing = pgGgxMaskingShadowingFromLengths(
            wo, wi, wm, terms.maskingO, pgGgxStretchedLength(wi, roughness));
    }
    return terms;
}

// pgMicrofacetVisibleNormalPdf(wo, wm) from the terms.
PG_FN float pgMicrofacetVisibleNormalPdfFromTerms(vec3 wo, vec3 wm, MicrofacetTerms terms,
                                                  MicrofacetRoughness roughness) {
    if (pgIsBeckmann(roughness))
        return pgBeckmannVisibleNormalPdfFromTerms(wo, wm, terms.maskingO, terms.distribution);
    return pgGgxVisibleNormalPdfFromTerms(wo, wm, terms.maskingO, terms.distribution);
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_MICROFACET_H
