// The microfacet functions the rough BSDFs call, dispatched on MicrofacetRoughness::distribution
// to GGX (microfacet_ggx.h) or Beckmann (microfacet_beckmann.h), in the common subset of C++
// and GLSL. The GGX branch calls the GGX functions unchanged (same bits as before Beckmann
// existed).
//
// Distributions a kernel does not need are not paid for: each side provides
//     bool pgMicrofacetDistributionEnabled(uint distribution);   // PG_MICROFACET_*
//  - C++: defined here (always true);
//  - GLSL: the including shader defines it, from a specialization constant (scene_access.glsl:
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
#else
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

// Smith masking G1(w) in [0, 1]; 0 at w.z == 0.
PG_FN float pgMicrofacetMasking(vec3 w, MicrofacetRoughness roughness) {
    if (pgIsBeckmann(roughness)) return pgBeckmannMasking(w, roughness);
    return pgGgxMasking(w, roughness);
}

// Height-correlated G2(wo, wi) = 1 / (1 + Lambda(wo) + Lambda(wi)) in [0, 1].
PG_FN float pgMicrofacetMaskingShadowing(vec3 wo, vec3 wi, MicrofacetRoughness roughness) {
    if (pgIsBeckmann(roughness)) return pgBeckmannMaskingShadowing(wo, wi, roughness);
    return pgGgxMaskingShadowing(wo, wi, roughness);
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
// fused eval + pdf functions (pgBsdfEvalPdf): D(wm) and one masking term per direction (GGX:
// the stretched length, Beckmann: the masking length L).
struct MicrofacetTerms {
    float distribution;
    float maskingO;
    float maskingI;
};

PG_FN MicrofacetTerms pgMicrofacetTerms(vec3 wo, vec3 wi, vec3 wm, MicrofacetRoughness roughness) {
    MicrofacetTerms terms;
    if (pgIsBeckmann(roughness)) {
        terms.distribution = pgBeckmannDistribution(wm, roughness);
        terms.maskingO = pgBeckmannMaskingLength(wo, roughness);
        terms.maskingI = pgBeckmannMaskingLength(wi, roughness);
    } else {
        terms.distribution = pgGgxDistribution(wm, roughness);
        terms.maskingO = pgGgxStretchedLength(wo, roughness);
        terms.maskingI = pgGgxStretchedLength(wi, roughness);
    }
    return terms;
}

// pgMicrofacetMaskingShadowing(wo, wi) from the terms.
PG_FN float pgMicrofacetMaskingShadowingFromTerms(vec3 wo, vec3 wi, MicrofacetTerms terms,
                                                  MicrofacetRoughness roughness) {
    if (pgIsBeckmann(roughness))
        return pgBeckmannMaskingShadowingFromLengths(wo, wi, terms.maskingO, terms.maskingI);
    return pgGgxMaskingShadowingFromLengths(wo, wi, terms.maskingO, terms.maskingI);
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
