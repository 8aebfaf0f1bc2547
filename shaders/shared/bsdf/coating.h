// A dielectric layer over a material (Mitsuba 0.6's `coating` and `roughcoating`, after
// Weidlich and Wilkie 2007), in the common subset of C++ and GLSL; conventions of dispatch.h,
// upper side (the back side of a one-sided coated surface: pgCoatedBack* below). The layer has the
// relative IOR eta = coatingEta, absorbs exp(-A (1/cos_o' + 1/cos_i')) on the way in and out
// (A = sigmaA * thickness), and its interface is smooth or rough:
//   f = f_interface + t(cos_o) t(cos_i) exp(-A (1/cos_o' + 1/cos_i')) / eta^2 f_m(wo', wi'),
// where w' is w refracted into the layer through its flat (macro) surface, keeping its side
// (Snell: w' = (w.x / eta, w.y / eta, cos_t)), and f_m the material's own BSDF
// (material_dispatch.h). 1 / eta^2 (times the cosines folded into the refraction's Jacobian) is
// the solid-angle compression of Mitsuba's eval; light reflected inside the layer is lost, as in
// Mitsuba. Smooth: f_interface is the delta reflection R(cos_o) coatingSpecular, t = 1 - R.
// Rough: f_interface is the rough plastic's microfacet reflection lobe (coatingAlpha,
// coatingDistribution), t = 1 - rho_s from the rough-coating tables (rough_coating.h), Mitsuba's
// rough transmittance. Sampling picks the interface with Mitsuba's probability
//   P = r w / (r w + (1 - r) (1 - w)),  r = 1 - t(cos_o), w = coatingSpecularWeight,
// else samples the material at wo' and refracts its direction out (the pdf times the
// Jacobian dw'/dw = cos_i / (eta^2 cos_i')). Unlike Mitsuba's roughcoating, a delta component
// of the material under a rough layer keeps the 1 / (1 - P) of its choice.
#ifndef PG_SHADERS_SHARED_BSDF_COATING_H
#define PG_SHADERS_SHARED_BSDF_COATING_H

#include "shaders/shared/bsdf/material_dispatch.h"
#include "shaders/shared/bsdf/rough_coating.h"

PG_SHARED_BEGIN

// Coatings a kernel does not need are not paid for: each side provides
//     bool pgBsdfCoatingsEnabled();
// C++: defined here (true); GLSL: the including shader defines it, as a function or as a macro
// defined before this header (scene_access.glsl: whether a material of the scene has a coating;
// the BSDF test kernel: true).
#ifdef __cplusplus
PG_FN bool pgBsdfCoatingsEnabled() { return true; }
#elif !defined(pgBsdfCoatingsEnabled)
bool pgBsdfCoatingsEnabled();
#endif

// w (w.z > 0, outside) refracted into the layer of relative IOR eta, on the same side; vec3(0)
// under total internal reflection (eta < 1).
PG_FN vec3 pgCoatingRefractIn(vec3 w, float eta) {
    const float sin2Inside = max(1.0f - w.z * w.z, 0.0f) / (eta * eta);
    if (sin2Inside >= 1.0f) return vec3(0.0f);
    return vec3(w.x / eta, w.y / eta, sqrt(1.0f - sin2Inside));
}

// The inverse: a direction inside the layer (v.z > 0) leaving it; vec3(0) under total internal
// reflection.
PG_FN vec3 pgCoatingRefractOut(vec3 v, float eta) {
    const float sin2Outside = max(1.0f - v.z * v.z, 0.0f) * (eta * eta);
    if (sin2Outside >= 1.0f) return vec3(0.0f);
    return vec3(v.x * eta, v.y * eta, sqrt(1.0f - sin2Outside));
}

PG_FN MicrofacetRoughness pgCoatingRoughness(PG_IN(BsdfParams) p) {
    return pgMakeMicrofacetRoughness(p.coatingAlpha, p.coatingAlpha,
                                     p.coatingDistribution == PG_MICROFACET_BECKMANN
                                         ? PG_MICROFACET_BECKMANN
                                         : PG_MICROFACET_GGX);
}

// t(cosTheta): the fraction of light from that outside direction that enters the layer.
PG_FN float pgCoatingTransmittance(PG_IN(BsdfParams) p, float cosTheta) {
    if (p.coating == PG_COATING_ROUGH) {
        return 1.0f - pgRoughCoatingReflectance(cosTheta, p.coatingAlpha, p.coatingEta,
                                                p.coatingDistribution);
    }
    return 1.0f - pgFresnelDielectric(cosTheta, p.coatingEta);
}

// Probability of sampling the interface for wo (Mitsuba's reallocation of samples).
PG_FN float pgCoatingInterfaceProbability(PG_IN(BsdfParams) p, float transmittanceO) {
    const float w = p.coatingSpecularWeight;
    const float interfaceShare = (1.0f - transmittanceO) * w;
    const float layerShare = transmittanceO * (1.0f - w);
    if (!(interfaceShare + layerShare > 0.0f)) return transmittanceO > 0.0f ? 0.0f : 1.0f;
    return interfaceShare / (interfaceShare + layerShare);
}

// Everything (wo, wi) needs: the refracted directions, the transmittances, the absorption and
// the Jacobian factor wi.z / (eta^2 wi'.z); `valid` false when a direction cannot enter.
struct CoatingPair {
    vec3 woInside;
    vec3 wiInside;
    vec3 attenuation;  // t_o t_i exp(-A (1/cos_o' + 1/cos_i')) / eta^2
    float jacobian;    // dw'/dw at wi: wi.z / (eta^2 wi'.z)
    float transmittanceO;
    bool valid;
};

PG_FN CoatingPair pgCoatingPair(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    CoatingPair pair;
    pair.woInside = pgCoatingRefractIn(wo, p.coatingEta);
    pair.wiInside = pgCoatingRefractIn(wi, p.coatingEta);
    pair.transmittanceO = pgCoatingTransmittance(p, wo.z);
    pair.valid = pair.woInside.z > 0.0f && pair.wiInside.z > 0.0f;
    pair.attenuation = vec3(0.0f);
    pair.jacobian = 0.0f;
    if (pair.valid) {
        const float invEta2 = 1.0f / (p.coatingEta * p.coatingEta);
        const vec3 absorbed =
            exp(-p.coatingAbsorption * (1.0f / pair.woInside.z + 1.0f / pair.wiInside.z));
        const float transmittances = pair.transmittanceO * pgCoatingTransmittance(p, wi.z);
        pair.attenuation = absorbed * (transmittances * invEta2);
        pair.jacobian = wi.z * invEta2 / pair.wiInside.z;
    }
    return pair;
}

// The rough interface's reflection lobe (the rough plastic's coating lobe): value and the
// solid-angle density of sampling it by visible normals.
PG_FN vec3 pgCoatingInterfaceEvalPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, PG_OUT(float) pdf) {
    pdf = 0.0f;
    const vec3 sum = wo + wi;
    const float lengthSquared = dot(sum, sum);
    if (!(lengthSquared > 0.0f)) return vec3(0.0f);
    const MicrofacetRoughness roughness = pgCoatingRoughness(p);
    const vec3 wm = sum / sqrt(lengthSquared);
    const float cosineOm = dot(wo, wm);
    const MicrofacetTerms terms = pgMicrofacetTerms(wo, wi, wm, roughness);
    if (cosineOm > 0.0f)
        pdf = pgMicrofacetVisibleNormalPdfFromTerms(wo, wm, terms, roughness) / (4.0f * cosineOm);
    const float fresnel = pgFresnelDielectric(cosineOm, p.coatingEta);
    return p.coatingSpecular * (terms.distribution * fresnel *
                                terms.maskingShadowing /
                                (4.0f * wo.z * wi.z));
}

// The smooth interface's delta reflection as a sample chosen with `probability`: f = R(cos_o)
// coatingSpecular / |cos| (R = 1 - transmittanceO).
PG_FN bool pgCoatingDeltaReflection(PG_IN(BsdfParams) p, vec3 wo, float transmittanceO, float probability,
                                    PG_OUT(BsdfSample) s) {
    s.wi = pgReflectAboutShadingNormal(wo);
    s.pdf = probability;
    s.f = p.coatingSpecular * ((1.0f - transmittanceO) / s.wi.z);
    s.flags = PG_BSDF_REFLECTION | PG_BSDF_SPECULAR;
    s.etaScale = 1.0f;  // every field is written: in GLSL `s` is an out parameter
    return s.wi.z > 0.0f;
}

// A direction reflected off the rough interface, about a visible normal sampled from u.
PG_FN vec3 pgCoatingInterfaceSampleDirection(PG_IN(BsdfParams) p, vec3 wo, vec2 u) {
    return pgReflectAboutNormal(wo, pgMicrofacetSampleVisibleNormal(wo, u, pgCoatingRoughness(p)));
}

PG_FN uint pgCoatedFlags(PG_IN(BsdfParams) p) {
    const uint interfaceFlags = p.coating == PG_COATING_ROUGH ? PG_BSDF_GLOSSY : PG_BSDF_SPECULAR;
    return pgMaterialFlags(p) | PG_BSDF_REFLECTION | interfaceFlags;
}

// f and the pdf of pgCoatedSample's non-delta components at (wo, wi), both on the upper side.
PG_FN vec3 pgCoatedEvalPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, PG_OUT(float) pdf) {
    pdf = 0.0f;
    if (wo.z <= 0.0f || wi.z <= 0.0f) return vec3(0.0f);
    const CoatingPair pair = pgCoatingPair(p, wo, wi);
    const float interfaceProbability = pgCoatingInterfaceProbability(p, pair.transmittanceO);
    vec3 value = vec3(0.0f);
    if (p.coating == PG_COATING_ROUGH) {
        float interfacePdf;
        value += pgCoatingInterfaceEvalPdf(p, wo, wi, interfacePdf);
        pdf += interfaceProbability * interfacePdf;
    }
    if (pair.valid) {
        float materialPdf;
        const vec3 materialValue = pgMaterialEvalPdf(p, pair.woInside, pair.wiInside, materialPdf);
        value += materialValue * pair.attenuation;
        pdf += (1.0f - interfaceProbability) * materialPdf * pair.jacobian;
    }
    return value;
}

PG_FN vec3 pgCoatedEval(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    float unusedPdf;
    return pgCoatedEvalPdf(p, wo, wi, unusedPdf);
}

PG_FN float pgCoatedPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    float pdf;
    pgCoatedEvalPdf(p, wo, wi, pdf);
    return pdf;
}

// uComponent picks the interface (with probability P) or the material below, which gets
// uComponent rescaled to [0, 1) and u. The delta choices come first, so that a delta component is
// picked exactly when uComponent < pgCoatedDeltaSelectionProbability: the smooth interface on
// [0, P) before the material, the rough interface on [1 - P, 1) after it. A sample through a
// non-delta component carries the full non-delta f and pdf; a delta one (the smooth interface,
// or a delta component of the material) its weight / |cos| and discrete probability.
PG_FN bool pgCoatedSample(PG_IN(BsdfParams) p, vec3 wo, float uComponent, vec2 u, PG_OUT(BsdfSample) s) {
    if (wo.z <= 0.0f) return false;
    const float transmittanceO = pgCoatingTransmittance(p, wo.z);
    const float interfaceProbability = pgCoatingInterfaceProbability(p, transmittanceO);
    const bool smoothLayer = p.coating == PG_COATING_SMOOTH;
    const bool interfaceChosen =
        smoothLayer ? uComponent < interfaceProbability : uComponent >= 1.0f - interfaceProbability;
    s.etaScale = 1.0f;
    if (interfaceChosen) {
        if (p.coating == PG_COATING_SMOOTH)
            return pgCoatingDeltaReflection(p, wo, transmittanceO, interfaceProbability, s);
        const vec3 wi = pgCoatingInterfaceSampleDirection(p, wo, u);
        if (wi.z <= 0.0f) return false;
        s.wi = wi;
        s.f = pgCoatedEvalPdf(p, wo, wi, s.pdf);
        s.flags = PG_BSDF_REFLECTION | PG_BSDF_GLOSSY;
        return s.pdf > 0.0f;
    }
    const vec3 woInside = pgCoatingRefractIn(wo, p.coatingEta);
    if (!(woInside.z > 0.0f)) return false;
    const float uMaterial = min(smoothLayer ? (uComponent - interfaceProbability) /
                                             (1.0f - interfaceProbability)
                                       : uComponent / (1.0f - interfaceProbability),
                                kPgOneMinusEpsilon);
    BsdfSample inside;
    if (!pgMaterialSample(p, woInside, uMaterial, u, inside)) return false;
    if (!(inside.wi.z > 0.0f)) return false;
    const vec3 wi = pgCoatingRefractOut(inside.wi, p.coatingEta);
    if (!(wi.z > 0.0f)) return false;
    s.wi = wi;
    s.flags = inside.flags;
    if ((inside.flags & PG_BSDF_SPECULAR) != 0u) {
        // The material's throughput weight f' cos_i' / pdf', through the layer and divided by
        // the probability of having chosen the material.
        const CoatingPair pair = pgCoatingPair(p, wo, wi);
        if (!pair.valid) return false;
        s.pdf = (1.0f - interfaceProbability) * inside.pdf;
        const vec3 weight = inside.f * (inside.wi.z / inside.pdf) * pair.attenuation *
                            (p.coatingEta * p.coatingEta / (1.0f - interfaceProbability));
        s.f = weight * (s.pdf / wi.z);
        return true;
    }
    s.f = pgCoatedEvalPdf(p, wo, wi, s.pdf);
    return s.pdf > 0.0f;
}

// The probability with which pgCoatedSample picks a delta component.
PG_FN float pgCoatedDeltaSelectionProbability(PG_IN(BsdfParams) p, vec3 wo) {
    if (wo.z <= 0.0f) return 0.0f;
    const float interfaceProbability =
        pgCoatingInterfaceProbability(p, pgCoatingTransmittance(p, wo.z));
    const vec3 woInside = pgCoatingRefractIn(wo, p.coatingEta);
    const float materialDelta =
        woInside.z > 0.0f ? pgMaterialDeltaSelectionProbability(p, woInside) : 0.0f;
    const float interfaceDelta = p.coating == PG_COATING_SMOOTH ? interfaceProbability : 0.0f;
    return interfaceDelta + (1.0f - interfaceProbability) * materialDelta;
}

// ---- The back side ---------------------------------------------------------------------------
// A one-sided coated surface seen from below (dispatch.h mirrors wo and wi to the upper side)
// still reflects off its layer, as Mitsuba 0.6's coating and roughcoating do: the interface's
// reflection depends on |cos| alone, while the material under it is one-sided and black from
// below. So there the BSDF is the interface's reflection alone, and it is sampled with
// probability 1 (Mitsuba keeps its probability P and returns nothing for the other 1 - P of
// its samples: the same expectation, with their variance).

// f and pdf of the back side's non-delta part (the rough interface's lobe; 0 for a smooth one).
PG_FN vec3 pgCoatedBackEvalPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, PG_OUT(float) pdf) {
    pdf = 0.0f;
    if (wo.z <= 0.0f || wi.z <= 0.0f || p.coating != PG_COATING_ROUGH) return vec3(0.0f);
    return pgCoatingInterfaceEvalPdf(p, wo, wi, pdf);
}

// The back side's sample: the smooth interface's delta reflection R(cos_o) coatingSpecular, or
// the rough interface's lobe by visible normals.
PG_FN bool pgCoatedBackSample(PG_IN(BsdfParams) p, vec3 wo, vec2 u, PG_OUT(BsdfSample) s) {
    if (wo.z <= 0.0f) return false;
    s.etaScale = 1.0f;
    if (p.coating == PG_COATING_SMOOTH)
        return pgCoatingDeltaReflection(p, wo, pgCoatingTransmittance(p, wo.z), 1.0f, s);
    const vec3 wi = pgCoatingInterfaceSampleDirection(p, wo, u);
    if (wi.z <= 0.0f) return false;
    s.wi = wi;
    s.f = pgCoatedBackEvalPdf(p, wo, wi, s.pdf);
    s.flags = PG_BSDF_REFLECTION | PG_BSDF_GLOSSY;
    return s.pdf > 0.0f;
}

// The back side picks a delta component always (smooth interface) or never (rough).
PG_FN float pgCoatedBackDeltaSelectionProbability(PG_IN(BsdfParams) p) {
    return p.coating == PG_COATING_SMOOTH ? 1.0f : 0.0f;
}

// Albedo estimate at normal incidence: the interface's reflectance and the material's albedo
// through the layer (absorption at normal incidence).
PG_FN vec3 pgCoatedAlbedo(PG_IN(BsdfParams) p) {
    const float transmittance = pgCoatingTransmittance(p, 1.0f);
    return p.coatingSpecular * (1.0f - transmittance) +
           pgMaterialAlbedo(p) * (transmittance * transmittance) * exp(-2.0f * p.coatingAbsorption);
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_COATING_H
