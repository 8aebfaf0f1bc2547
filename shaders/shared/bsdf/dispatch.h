// The BSDFs of the renderer, written once in the common subset of C++ and GLSL
// (shaders/shared/common_subset.h) and used by both backends: the CPU path calls them through
// host/bsdf/bsdf.h, the compute shaders directly. Include this header to get all of them.
//
// Conventions (host/bsdf/bsdf.h): all directions are in the local shading frame (z = shading
// normal) and point away from the surface: wo towards the viewer, wi towards the light.
// Transport is radiance (camera paths): refraction includes the 1/eta^2 radiance scaling. A
// path's throughput is multiplied by f |cos(wi)| / pdf (pbrt-v4):
//  - pgBsdfEval returns f(wo, wi) of the non-delta components only (no cosine);
//  - pgBsdfPdf returns the solid-angle pdf with which pgBsdfSample produces wi through its
//    non-delta components (including the probability of choosing that component);
//  - pgBsdfSample may return a delta component: then its flags have PG_BSDF_SPECULAR, f is the
//    delta weight divided by |cos(wi)|, and pdf is the discrete probability of that choice.
// One-sided materials (twoSided false, non-dielectric) are black for wo.z <= 0, except that a
// coated one reflects off its layer there (coating.h, pgCoatedBack*); two-sided ones mirror wo
// and wi to the upper side. Non-finite directions give 0 / false.
//
// The rough plastic reads the rough-coating tables through pgRoughCoatingTable (see
// rough_coating.h for what each side must provide).
#ifndef PG_SHADERS_SHARED_BSDF_DISPATCH_H
#define PG_SHADERS_SHARED_BSDF_DISPATCH_H

#include "shaders/shared/bsdf/coating.h"
#include "shaders/shared/bsdf/material_dispatch.h"
#include "shaders/shared/bsdf_params.h"

PG_SHARED_BEGIN

// The dielectrics model an interface between two media and handle both sides themselves.
PG_FN bool pgBsdfIsInterface(uint type) {
    return type == PG_MATERIAL_DIELECTRIC || type == PG_MATERIAL_THIN_DIELECTRIC ||
           type == PG_MATERIAL_ROUGH_DIELECTRIC;
}

// A rough dielectric with matched indices (|eta - 1| < 1e-4) is an invisible interface: light
// passes straight through, a delta event the microfacet formulas cannot express (wm = wi + wo
// = 0). It is handled as the smooth dielectric (all transmission, Specular).
PG_FN bool pgBsdfIsIndexMatchedRoughDielectric(PG_IN(BsdfParams) p) {
    return p.type == PG_MATERIAL_ROUGH_DIELECTRIC && pgBsdfAbs(p.eta1 - 1.0f) < 1e-4f;
}

// The materials that handle both sides themselves: the interfaces, the diffuse transmitter and
// the thin principled sheet.
PG_FN bool pgBsdfHandlesBothSides(uint type) {
    return pgBsdfIsInterface(type) || type == PG_MATERIAL_DIFFUSE_TRANSMITTER ||
           type == PG_MATERIAL_PRINCIPLED_THIN;
}

// The principled BSDF answers its back side itself (its transmission lobe; black without one),
// unless `twosided` mirrors it as any one-sided material.
PG_FN bool pgBsdfHandlesBothSidesFor(PG_IN(BsdfParams) p) {
    return pgBsdfHandlesBothSides(p.type) || (p.type == PG_MATERIAL_PRINCIPLED && !p.twoSided);
}

// True for a one-sided coated surface seen from below: only its layer's reflection is left
// (coating.h, pgCoatedBack*).
PG_FN bool pgBsdfCoatedBackSide(PG_IN(BsdfParams) p, vec3 wo) {
    if (!pgBsdfCoatingsEnabled()) return false;
    return p.coating != PG_COATING_NONE && !p.twoSided && !pgBsdfHandlesBothSidesFor(p) &&
           wo.z < 0.0f;
}

// The guards below test a scene hook (pgBsdfCoatingsEnabled, pgBsdfMaterialEnabled: constants
// of the specialized kernel) in a branch or a store of its own, never as one operand of `&&`
// with a run-time value: the specializer (host/vulkan/spirv_specialization.cpp) removes a
// branch on a constant and forwards a local stored once, but does not fold a logical and, so a
// `hook && value` guard kept the code it guards (the coated BSDF, the rough dielectric) in the
// kernel of a scene without it. The forms:
//   if (hook) { if (value) ... }                               (a guarded return)
//   bool flag = false; if (hook) flag = value; ... if (flag)   (a guard read more than once)

// Maps (wo, wi) of a one-sided material to its upper side. Returns false when the material is
// black for this wo (one-sided and not wo.z > 0 unless twoSided or coated with wo.z < 0).
// mirrored tells whether z was negated.
PG_FN bool pgBsdfToUpperSide(PG_IN(BsdfParams) p, PG_INOUT(vec3) wo, PG_INOUT(vec3) wi,
                             PG_OUT(bool) mirrored) {
    mirrored = false;
    if (pgBsdfHandlesBothSidesFor(p)) return true;
    if (wo.z > 0.0f) return true;
    if (!(p.twoSided || pgBsdfCoatedBackSide(p, wo)) || !(wo.z < 0.0f)) return false;
    wo.z = -wo.z;
    wi.z = -wi.z;
    mirrored = true;
    return true;
}

// Union of the PG_BSDF_* flags of all components the material has.
PG_FN uint pgBsdfFlags(PG_IN(BsdfParams) p) {
    if (pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_DIELECTRIC)) {
        if (pgBsdfIsIndexMatchedRoughDielectric(p))
            return PG_BSDF_REFLECTION | PG_BSDF_TRANSMISSION | PG_BSDF_SPECULAR;
    }
    if (pgBsdfCoatingsEnabled()) {
        if (p.coating != PG_COATING_NONE) return pgCoatedFlags(p);
    }
    return pgMaterialFlags(p);
}

// The start eval and pdf share: false when (wo, wi) has no non-delta value or density (a
// non-finite direction, a one-sided material seen from below, an index-matched rough
// dielectric, which is delta only); otherwise wo and wi are mapped to the upper side.
PG_FN bool pgBsdfEvaluable(PG_IN(BsdfParams) p, PG_INOUT(vec3) wo, PG_INOUT(vec3) wi) {
    if (!pgIsFiniteVec3(wo) || !pgIsFiniteVec3(wi)) return false;
    bool mirrored;
    if (!pgBsdfToUpperSide(p, wo, wi, mirrored)) return false;
    if (pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_DIELECTRIC)) {
        if (pgBsdfIsIndexMatchedRoughDielectric(p)) return false;
    }
    return true;
}

// f(wo, wi) of the non-delta components, without the cosine.
PG_FN vec3 pgBsdfEval(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    bool coatedBack = false;
    if (pgBsdfCoatingsEnabled()) coatedBack = pgBsdfCoatedBackSide(p, wo);
    if (!pgBsdfEvaluable(p, wo, wi)) return vec3(0.0f);
    if (coatedBack) {
        float unusedPdf;
        return pgCoatedBackEvalPdf(p, wo, wi, unusedPdf);
    }
    if (pgBsdfCoatingsEnabled()) {
        if (p.coating != PG_COATING_NONE) return pgCoatedEval(p, wo, wi);
    }
    return pgMaterialEval(p, wo, wi);
}

// Solid-angle pdf of pgBsdfSample producing wi through a non-delta component.
PG_FN float pgBsdfPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    bool coatedBack = false;
    if (pgBsdfCoatingsEnabled()) coatedBack = pgBsdfCoatedBackSide(p, wo);
    if (!pgBsdfEvaluable(p, wo, wi)) return 0.0f;
    if (coatedBack) {
        float pdf;
        pgCoatedBackEvalPdf(p, wo, wi, pdf);
        return pdf;
    }
    if (pgBsdfCoatingsEnabled()) {
        if (p.coating != PG_COATING_NONE) return pgCoatedPdf(p, wo, wi);
    }
    return pgMaterialPdf(p, wo, wi);
}

// pgBsdfEval(p, wo, wi), and pgBsdfPdf(p, wo, wi) into pdf, bit for bit, in one call (as
// Mitsuba 3's eval_pdf): the microfacet terms the two share are computed once. For NEE and for
// the MIS density of a direction that was not sampled from the BSDF.
PG_FN vec3 pgBsdfEvalPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, PG_OUT(float) pdf) {
    pdf = 0.0f;
    bool coatedBack = false;
    if (pgBsdfCoatingsEnabled()) coatedBack = pgBsdfCoatedBackSide(p, wo);
    if (!pgBsdfEvaluable(p, wo, wi)) return vec3(0.0f);
    if (coatedBack) return pgCoatedBackEvalPdf(p, wo, wi, pdf);
    if (pgBsdfCoatingsEnabled()) {
        if (p.coating != PG_COATING_NONE) return pgCoatedEvalPdf(p, wo, wi, pdf);
    }
    return pgMaterialEvalPdf(p, wo, wi, pdf);
}

// Samples a direction: uComponent in [0,1) picks the component, u in [0,1)^2 samples within
// it. Returns false (s unspecified) when no direction can be produced (e.g. a one-sided
// material seen from below) and never hands out a non-finite f or wi or a pdf that is not > 0.
PG_FN bool pgBsdfSample(PG_IN(BsdfParams) p, vec3 wo, float uComponent, vec2 u, PG_OUT(BsdfSample) s) {
    if (!pgIsFiniteVec3(wo)) return false;
    bool coatedBack = false;
    if (pgBsdfCoatingsEnabled()) coatedBack = pgBsdfCoatedBackSide(p, wo);
    vec3 unusedWi = vec3(0.0f);
    bool mirrored;
    if (!pgBsdfToUpperSide(p, wo, unusedWi, mirrored)) return false;
    bool indexMatched = false;
    if (pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_DIELECTRIC))
        indexMatched = pgBsdfIsIndexMatchedRoughDielectric(p);
    bool coated = false;
    if (pgBsdfCoatingsEnabled()) coated = p.coating != PG_COATING_NONE;
    bool produced = false;
    if (coatedBack) {
        produced = pgCoatedBackSample(p, wo, u, s);
    } else if (indexMatched) {
        produced = pgDielectricSample(p, wo, uComponent, s);
    } else if (coated) {
        produced = pgCoatedSample(p, wo, uComponent, u, s);
    } else {
        produced = pgMaterialSample(p, wo, uComponent, u, s);
    }
    if (!produced) return false;
    // Never hand the integrator a NaN/Inf weight or an unusable pdf.
    if (!(s.pdf > 0.0f) || !pgIsFinite(s.pdf) || !pgIsFiniteVec3(s.f) || !pgIsFiniteVec3(s.wi))
        return false;
    if (mirrored) s.wi.z = -s.wi.z;
    return true;
}

// Probability with which pgBsdfSample(p, wo, uComponent, ...) picks a delta (Specular)
// component: it does so exactly when uComponent < this value. 1 for the purely specular
// materials (smooth conductor and dielectrics, index-matched rough dielectric), the coating's
// Fresnel-weighted choice for `plastic`, 0 for materials without a delta component. A guided
// integrator (paper Sec. 5, "Materials, Mirrors and Glass") makes this choice first and guides
// only the non-delta remainder. 0 for a one-sided material seen from below (it is black; a
// coated one: its layer's reflection, coating.h) and for a non-finite wo.
PG_FN float pgBsdfDeltaSelectionProbability(PG_IN(BsdfParams) p, vec3 wo) {
    if (!pgIsFiniteVec3(wo)) return 0.0f;
    if (pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_DIELECTRIC)) {
        if (pgBsdfIsIndexMatchedRoughDielectric(p)) return 1.0f;
    }
    if (pgBsdfCoatingsEnabled()) {
        if (pgBsdfCoatedBackSide(p, wo)) return pgCoatedBackDeltaSelectionProbability(p);
    }
    vec3 unusedWi = vec3(0.0f);
    bool mirrored;
    if (!pgBsdfToUpperSide(p, wo, unusedWi, mirrored)) return 0.0f;
    if (pgBsdfCoatingsEnabled()) {
        if (p.coating != PG_COATING_NONE) return pgCoatedDeltaSelectionProbability(p, wo);
    }
    return pgMaterialDeltaSelectionProbability(p, wo);
}

// Directional albedo estimate for the albedo layer (normal incidence: exact for diffuse and the
// smooth materials' delta lobes, cheap and not exact for the rough ones).
PG_FN vec3 pgBsdfAlbedo(PG_IN(BsdfParams) p) {
    if (pgBsdfCoatingsEnabled()) {
        if (p.coating != PG_COATING_NONE) return pgCoatedAlbedo(p);
    }
    return pgMaterialAlbedo(p);
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_DISPATCH_H
