// The switch over the material types (PG_MATERIAL_*) behind dispatch.h, in the common subset of
// C++ and GLSL: each material's own BSDF, for directions already mapped to its upper side (or,
// for the dielectrics and the diffuse transmitter, as they come), without the coating a
// material may carry (coating.h calls these for the coated material inside the layer).
// Conventions of dispatch.h.
#ifndef PG_SHADERS_SHARED_BSDF_MATERIAL_DISPATCH_H
#define PG_SHADERS_SHARED_BSDF_MATERIAL_DISPATCH_H

#include "shaders/shared/bsdf/bsdf_math.h"
#include "shaders/shared/bsdf/conductor.h"
#include "shaders/shared/bsdf/dielectric.h"
#include "shaders/shared/bsdf/diffuse.h"
#include "shaders/shared/bsdf/diffuse_transmitter.h"
#include "shaders/shared/bsdf/fresnel.h"
#include "shaders/shared/bsdf/microfacet.h"
#include "shaders/shared/bsdf/phong.h"
#include "shaders/shared/bsdf/plastic.h"
#include "shaders/shared/bsdf/principled.h"
#include "shaders/shared/bsdf/principled_thin.h"
#include "shaders/shared/bsdf/rough_dielectric.h"
#include "shaders/shared/bsdf/rough_plastic.h"
#include "shaders/shared/bsdf/ward.h"
#include "shaders/shared/bsdf_params.h"

PG_SHARED_BEGIN

// Materials a kernel does not need are not paid for: each side provides
//     bool pgBsdfMaterialEnabled(uint type);   // PG_MATERIAL_*
// C++: defined here (always true); GLSL: the including shader defines it, as a function or as a
// macro defined before this header (scene_access.glsl: the material types the scene's meshes
// may shade with, a specialization constant; the BSDF test kernel: true). A type reported unused
// is compiled out (its cases evaluate as black).
#ifdef __cplusplus
PG_FN bool pgBsdfMaterialEnabled(uint) { return true; }
#elif !defined(pgBsdfMaterialEnabled)
bool pgBsdfMaterialEnabled(uint type);
#endif

// Union of the PG_BSDF_* flags of the material's own components.
PG_FN uint pgMaterialFlags(PG_IN(BsdfParams) p) {
    switch (p.type) {
        case PG_MATERIAL_DIFFUSE:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_DIFFUSE)) break;
            return PG_BSDF_REFLECTION | PG_BSDF_DIFFUSE;
        case PG_MATERIAL_CONDUCTOR:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_CONDUCTOR)) break;
            return PG_BSDF_REFLECTION | PG_BSDF_SPECULAR;
        case PG_MATERIAL_ROUGH_CONDUCTOR:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_CONDUCTOR)) break;
            return PG_BSDF_REFLECTION | PG_BSDF_GLOSSY;
        case PG_MATERIAL_DIELECTRIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_DIELECTRIC)) break;
            return PG_BSDF_REFLECTION | PG_BSDF_TRANSMISSION | PG_BSDF_SPECULAR;
        case PG_MATERIAL_THIN_DIELECTRIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_THIN_DIELECTRIC)) break;
            return PG_BSDF_REFLECTION | PG_BSDF_TRANSMISSION | PG_BSDF_SPECULAR;
        case PG_MATERIAL_ROUGH_DIELECTRIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_DIELECTRIC)) break;
            return PG_BSDF_REFLECTION | PG_BSDF_TRANSMISSION | PG_BSDF_GLOSSY;
        case PG_MATERIAL_PLASTIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PLASTIC)) break;
            return PG_BSDF_REFLECTION | PG_BSDF_DIFFUSE | PG_BSDF_SPECULAR;
        case PG_MATERIAL_ROUGH_PLASTIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_PLASTIC)) break;
            return PG_BSDF_REFLECTION | PG_BSDF_DIFFUSE | PG_BSDF_GLOSSY;
        case PG_MATERIAL_DIFFUSE_TRANSMITTER:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_DIFFUSE_TRANSMITTER)) break;
            return PG_BSDF_TRANSMISSION | PG_BSDF_DIFFUSE;
        case PG_MATERIAL_PHONG:
        case PG_MATERIAL_WARD:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PHONG) &&
                !pgBsdfMaterialEnabled(PG_MATERIAL_WARD))
                break;
            return PG_BSDF_REFLECTION | PG_BSDF_DIFFUSE | PG_BSDF_GLOSSY;
        case PG_MATERIAL_PRINCIPLED:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PRINCIPLED)) break;
            return pgPrincipledFlags(p);
        case PG_MATERIAL_PRINCIPLED_THIN:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PRINCIPLED_THIN)) break;
            return pgPrincipledThinFlags(p);
        default:
            break;
    }
    return 0u;
}

// f(wo, wi) of the non-delta components, without the cosine.
PG_FN vec3 pgMaterialEval(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    switch (p.type) {
        case PG_MATERIAL_DIFFUSE:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_DIFFUSE)) break;
            return pgDiffuseEval(p, wo, wi);
        case PG_MATERIAL_ROUGH_CONDUCTOR:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_CONDUCTOR)) break;
            return pgRoughConductorEval(p, wo, wi);
        case PG_MATERIAL_ROUGH_DIELECTRIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_DIELECTRIC)) break;
            return pgRoughDielectricEval(p, wo, wi);
        case PG_MATERIAL_PLASTIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PLASTIC)) break;
            return pgPlasticEval(p, wo, wi);
        case PG_MATERIAL_ROUGH_PLASTIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_PLASTIC)) break;
            return pgRoughPlasticEval(p, wo, wi);
        case PG_MATERIAL_DIFFUSE_TRANSMITTER:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_DIFFUSE_TRANSMITTER)) break;
            return pgDiffuseTransmitterEval(p, wo, wi);
        case PG_MATERIAL_PHONG:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PHONG)) break;
            return pgPhongEval(p, wo, wi);
        case PG_MATERIAL_WARD:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_WARD)) break;
            return pgWardEval(p, wo, wi);
        case PG_MATERIAL_PRINCIPLED:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PRINCIPLED)) break;
            return pgPrincipledEval(p, wo, wi);
        case PG_MATERIAL_PRINCIPLED_THIN:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PRINCIPLED_THIN)) break;
            return pgPrincipledThinEval(p, wo, wi);
        default:
            break;  // conductor, dielectric, thin dielectric: delta only
    }
    return vec3(0.0f);
}

// Solid-angle pdf of pgMaterialSample producing wi through a non-delta component.
PG_FN float pgMaterialPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    switch (p.type) {
        case PG_MATERIAL_DIFFUSE:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_DIFFUSE)) break;
            return pgDiffusePdf(p, wo, wi);
        case PG_MATERIAL_ROUGH_CONDUCTOR:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_CONDUCTOR)) break;
            return pgRoughConductorPdf(p, wo, wi);
        case PG_MATERIAL_ROUGH_DIELECTRIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_DIELECTRIC)) break;
            return pgRoughDielectricPdf(p, wo, wi);
        case PG_MATERIAL_PLASTIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PLASTIC)) break;
            return pgPlasticPdf(p, wo, wi);
        case PG_MATERIAL_ROUGH_PLASTIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_PLASTIC)) break;
            return pgRoughPlasticPdf(p, wo, wi);
        case PG_MATERIAL_DIFFUSE_TRANSMITTER:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_DIFFUSE_TRANSMITTER)) break;
            return pgDiffuseTransmitterPdf(p, wo, wi);
        case PG_MATERIAL_PHONG:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PHONG)) break;
            return pgPhongPdf(p, wo, wi);
        case PG_MATERIAL_WARD:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_WARD)) break;
            return pgWardPdf(p, wo, wi);
        case PG_MATERIAL_PRINCIPLED:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PRINCIPLED)) break;
            return pgPrincipledPdf(p, wo, wi);
        case PG_MATERIAL_PRINCIPLED_THIN:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PRINCIPLED_THIN)) break;
            return pgPrincipledThinPdf(p, wo, wi);
        default:
            break;
    }
    return 0.0f;
}

// pgMaterialEval, and pgMaterialPdf into pdf, in one call.
PG_FN vec3 pgMaterialEvalPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, PG_OUT(float) pdf) {
    pdf = 0.0f;
    switch (p.type) {
        case PG_MATERIAL_DIFFUSE:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_DIFFUSE)) break;
            return pgDiffuseEvalPdf(p, wo, wi, pdf);
        case PG_MATERIAL_ROUGH_CONDUCTOR:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_CONDUCTOR)) break;
            return pgRoughConductorEvalPdf(p, wo, wi, pdf);
        case PG_MATERIAL_ROUGH_DIELECTRIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_DIELECTRIC)) break;
            return pgRoughDielectricEvalPdf(p, wo, wi, pdf);
        case PG_MATERIAL_PLASTIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PLASTIC)) break;
            return pgPlasticEvalPdf(p, wo, wi, pdf);
        case PG_MATERIAL_ROUGH_PLASTIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_PLASTIC)) break;
            return pgRoughPlasticEvalPdf(p, wo, wi, pdf);
        case PG_MATERIAL_DIFFUSE_TRANSMITTER:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_DIFFUSE_TRANSMITTER)) break;
            return pgDiffuseTransmitterEvalPdf(p, wo, wi, pdf);
        case PG_MATERIAL_PHONG:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PHONG)) break;
            return pgPhongEvalPdf(p, wo, wi, pdf);
        case PG_MATERIAL_WARD:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_WARD)) break;
            return pgWardEvalPdf(p, wo, wi, pdf);
        case PG_MATERIAL_PRINCIPLED:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PRINCIPLED)) break;
            return pgPrincipledEvalPdf(p, wo, wi, pdf);
        case PG_MATERIAL_PRINCIPLED_THIN:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PRINCIPLED_THIN)) break;
            return pgPrincipledThinEvalPdf(p, wo, wi, pdf);
        default:
            break;  // conductor, dielectric, thin dielectric: delta only
    }
    return vec3(0.0f);
}

// Samples a direction (dispatch.h's pgBsdfSample without its checks of the result).
PG_FN bool pgMaterialSample(PG_IN(BsdfParams) p, vec3 wo, float uComponent, vec2 u, PG_OUT(BsdfSample) s) {
    bool produced = false;
    switch (p.type) {
        case PG_MATERIAL_DIFFUSE:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_DIFFUSE)) break;
            produced = pgDiffuseSample(p, wo, u, s);
            break;
        case PG_MATERIAL_CONDUCTOR:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_CONDUCTOR)) break;
            produced = pgConductorSample(p, wo, s);
            break;
        case PG_MATERIAL_ROUGH_CONDUCTOR:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_CONDUCTOR)) break;
            produced = pgRoughConductorSample(p, wo, u, s);
            break;
        case PG_MATERIAL_DIELECTRIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_DIELECTRIC)) break;
            produced = pgDielectricSample(p, wo, uComponent, s);
            break;
        case PG_MATERIAL_THIN_DIELECTRIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_THIN_DIELECTRIC)) break;
            produced = pgThinDielectricSample(p, wo, uComponent, s);
            break;
        case PG_MATERIAL_ROUGH_DIELECTRIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_DIELECTRIC)) break;
            produced = pgRoughDielectricSample(p, wo, uComponent, u, s);
            break;
        case PG_MATERIAL_PLASTIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PLASTIC)) break;
            produced = pgPlasticSample(p, wo, uComponent, u, s);
            break;
        case PG_MATERIAL_ROUGH_PLASTIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_PLASTIC)) break;
            produced = pgRoughPlasticSample(p, wo, uComponent, u, s);
            break;
        case PG_MATERIAL_DIFFUSE_TRANSMITTER:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_DIFFUSE_TRANSMITTER)) break;
            produced = pgDiffuseTransmitterSample(p, wo, u, s);
            break;
        case PG_MATERIAL_PHONG:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PHONG)) break;
            produced = pgPhongSample(p, wo, uComponent, u, s);
            break;
        case PG_MATERIAL_WARD:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_WARD)) break;
            produced = pgWardSample(p, wo, uComponent, u, s);
            break;
        case PG_MATERIAL_PRINCIPLED:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PRINCIPLED)) break;
            produced = pgPrincipledSample(p, wo, uComponent, u, s);
            break;
        case PG_MATERIAL_PRINCIPLED_THIN:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PRINCIPLED_THIN)) break;
            produced = pgPrincipledThinSample(p, wo, uComponent, u, s);
            break;
        default:
            break;
    }
    return produced;
}

// Probability with which pgMaterialSample picks a delta component
// (pgBsdfDeltaSelectionProbability).
PG_FN float pgMaterialDeltaSelectionProbability(PG_IN(BsdfParams) p, vec3 wo) {
    switch (p.type) {
        case PG_MATERIAL_CONDUCTOR:
        case PG_MATERIAL_DIELECTRIC:
        case PG_MATERIAL_THIN_DIELECTRIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_CONDUCTOR) &&
                !pgBsdfMaterialEnabled(PG_MATERIAL_DIELECTRIC) &&
                !pgBsdfMaterialEnabled(PG_MATERIAL_THIN_DIELECTRIC))
                break;
            return 1.0f;
        case PG_MATERIAL_PLASTIC:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PLASTIC)) break;
            return pgPlasticSpecularProbability(p, wo.z);
        default:
            break;  // diffuse, rough conductor, rough dielectric, rough plastic, principled
    }
    return 0.0f;
}

// Directional albedo estimate at normal incidence (pgBsdfAlbedo).
PG_FN vec3 pgMaterialAlbedo(PG_IN(BsdfParams) p) {
    switch (p.type) {
        case PG_MATERIAL_DIFFUSE:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_DIFFUSE)) break;
            return p.reflectance;
        case PG_MATERIAL_CONDUCTOR:
        case PG_MATERIAL_ROUGH_CONDUCTOR:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_CONDUCTOR) &&
                !pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_CONDUCTOR))
                break;
            return p.specularReflectance * pgFresnelConductorRgb(1.0f, p.eta, p.k);
        case PG_MATERIAL_DIELECTRIC:
        case PG_MATERIAL_ROUGH_DIELECTRIC: {
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_DIELECTRIC) &&
                !pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_DIELECTRIC))
                break;
            const float reflectance = pgFresnelDielectric(1.0f, p.eta1);
            return p.specularReflectance * reflectance +
                   p.specularTransmittance * (1.0f - reflectance);
        }
        case PG_MATERIAL_THIN_DIELECTRIC: {
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_THIN_DIELECTRIC)) break;
            const float reflectance = pgThinSlabReflectance(pgFresnelDielectric(1.0f, p.eta1));
            return p.specularReflectance * reflectance +
                   p.specularTransmittance * (1.0f - reflectance);
        }
        case PG_MATERIAL_PLASTIC:
        case PG_MATERIAL_ROUGH_PLASTIC: {
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PLASTIC) &&
                !pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_PLASTIC))
                break;
            const float reflectance = pgFresnelDielectric(1.0f, p.eta1);
            return p.specularReflectance * reflectance + p.reflectance * (1.0f - reflectance);
        }
        case PG_MATERIAL_DIFFUSE_TRANSMITTER:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_DIFFUSE_TRANSMITTER)) break;
            return p.specularTransmittance;
        case PG_MATERIAL_PHONG:
        case PG_MATERIAL_WARD:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PHONG) &&
                !pgBsdfMaterialEnabled(PG_MATERIAL_WARD))
                break;
            return p.reflectance + p.specularReflectance;
        case PG_MATERIAL_PRINCIPLED:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PRINCIPLED)) break;
            return pgPrincipledAlbedo(p);
        case PG_MATERIAL_PRINCIPLED_THIN:
            if (!pgBsdfMaterialEnabled(PG_MATERIAL_PRINCIPLED_THIN)) break;
            return pgPrincipledThinAlbedo(p);
        default:
            break;
    }
    return vec3(0.0f);
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_MATERIAL_DISPATCH_H
