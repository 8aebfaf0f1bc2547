// Mitsuba 3's `principledthin` BSDF (src/bsdfs/principledthin.cpp, principledhelpers.h; after
// Burley 2015's thin-surface model), in the common subset of C++ and GLSL; conventions of
// dispatch.h (wo towards the viewer, wi sampled, f without the cosine: Mitsuba's value / |cos(wi)|).
// A thin sheet with the same medium on both sides: it handles both sides itself by mirroring
// wo (and wi with it) to the front (Mitsuba's mulsign by cos_theta_i), nothing refracts
// (transmission leaves on the far side in the mirror of the reflected direction) and eta only
// shapes the Fresnel terms and the transmission roughness.
//
// With wo on the front, wr = (wi.x, wi.y, |wi.z|), h = normalize(wo + wr), the GGX D and
// separable Smith G of (alphaX, alphaY) = calc_dist_params(anisotropic, roughness) (alphaU /
// alphaV), F the dielectric Fresnel at wo . h for eta, schlick(c) = clamp(1 - c, 0, 1)^5, and
// diff_trans already halved to [0, 1] (PrincipledParams::diffTrans):
//   specular reflection (wi.z > 0, wo . h > 0 and wi . h > 0):
//       spec_trans mix(F, S(c_tint R0(eta)), spec_tint) D G / (4 cos_o cos_i);
//   specular transmission (wi.z < 0, wo . h > 0 and wi . h < 0), D and G of the alphas of the
//       roughness (0.65 eta - 0.35) roughness: spec_trans base_color (1 - F) D G / (4 cos_o |cos_i|);
//   diffuse (wi.z > 0, spec_trans < 1, diff_trans < 1): (1 - spec_trans)(1 - diff_trans)
//       base_color / pi mix(Burley's diffuse + retro-reflection, the Hanrahan-Krueger fake
//       subsurface, flatness) (the principled BSDF's lobe, principled.h), plus the sheen
//       sheen (1 - spec_trans)(1 - diff_trans) schlick(|h . wi|) mix(1, c_tint, sheen_tint);
//   diffuse transmission (wi.z < 0, spec_trans < 1, diff_trans > 0):
//       (1 - spec_trans) diff_trans base_color / pi.
// Sampling (Mitsuba's): uComponent picks specular reflection (spec_trans rate_sr / 2),
// specular transmission (spec_trans rate_st / 2), cosine-weighted reflection (rate_dr (1 -
// spec_trans)(1 - diff_trans)) or transmission (rate_dt (1 - spec_trans) diff_trans),
// normalized; the specular lobes take a GGX visible normal from u (reflected, and for
// transmission mirrored through the sheet). The pdf is the sum of every strategy's density;
// a sample carries eval and pdf of its direction. Nothing is delta.
#ifndef PG_SHADERS_SHARED_BSDF_PRINCIPLED_THIN_H
#define PG_SHADERS_SHARED_BSDF_PRINCIPLED_THIN_H

#include "shaders/shared/bsdf/principled.h"

PG_SHARED_BEGIN

// The sheet's eta as resolveBsdfParams makes it from its texture's value: where that is not
// positive (a texture can hold anything), 1e-3 keeps the Fresnel terms finite.
PG_FN float pgPrincipledThinEta(float eta) { return max(eta, 1e-3f); }

// The four strategies' probabilities (specular reflection, specular transmission, diffuse
// reflection, diffuse transmission), normalized; zeros when none has any.
PG_FN vec4 pgPrincipledThinProbabilities(PG_IN(BsdfParams) p) {
    const PrincipledParams q = p.principled;
    vec4 prob = vec4(q.specTrans * q.specularRate * 0.5f, q.specTrans * q.specTransRate * 0.5f,
                     q.diffuseRate * (1.0f - q.specTrans) * (1.0f - q.diffTrans),
                     q.diffTransRate * (1.0f - q.specTrans) * q.diffTrans);
    const float total = prob.x + prob.y + prob.z + prob.w;
    if (!(total > 0.0f)) return vec4(0.0f);
    return prob / total;
}

// The specular transmission's GGX roughness: the main lobe's for roughness scaled by
// (0.65 eta - 0.35) (Burley 2015, Fig. 15), clamped as calc_dist_params clamps.
PG_FN MicrofacetRoughness pgPrincipledThinTransmissionRoughness(PG_IN(BsdfParams) p) {
    const float scaled = (0.65f * p.eta1 - 0.35f) * p.principled.roughness;
    const vec2 alphas = pgPrincipledAlphas(scaled, p.principled.anisotropic);
    return pgMakeMicrofacetRoughness(alphas.x, alphas.y, PG_MICROFACET_GGX);
}

// Value (f, no cosine) and density at (wo, wi), the one routine eval, pdf and the fused call
// share. Both sides: wo and wi are mirrored to wo's front.
PG_FN vec3 pgPrincipledThinEvaluate(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, PG_OUT(float) pdf) {
    pdf = 0.0f;
    if (wo.z == 0.0f || wi.z == 0.0f) return vec3(0.0f);
    if (wo.z < 0.0f) {
        wo = -wo;
        wi = -wi;
    }
    const PrincipledParams q = p.principled;
    const float cosO = wo.z;
    const float absCosI = pgBsdfAbs(wi.z);
    const bool reflection = wi.z > 0.0f;
    const vec3 mirrored = vec3(wi.x, wi.y, absCosI);
    const vec3 hSum = wo + mirrored;
    const float hLengthSquared = dot(hSum, hSum);
    if (!(hLengthSquared > 0.0f)) return vec3(0.0f);
    const vec3 h = hSum / sqrt(hLengthSquared);
    const float cosineOH = dot(wo, h);
    const float cosineIH = dot(wi, h);
    // mac_mic_compatibility: wo in front of h, wi in front (reflection) or behind (transmission).
    const bool compatible = cosineOH > 0.0f && (reflection ? cosineIH > 0.0f : cosineIH < 0.0f);
    const vec4 prob = pgPrincipledThinProbabilities(p);
    vec3 value = vec3(0.0f);
    float density = 0.0f;
    if (q.specTrans > 0.0f && compatible) {
        const float fresnel = pgFresnelDielectric(cosineOH, p.eta1);
        const float jacobian = 1.0f / (4.0f * pgBsdfAbs(dot(mirrored, h)));
        const MicrofacetRoughness roughness =
            reflection ? pgMakeMicrofacetRoughness(p.alphaU, p.alphaV, PG_MICROFACET_GGX)
                       : pgPrincipledThinTransmissionRoughness(p);
        const float stretchedO = pgGgxStretchedLength(wo, roughness);
        const float d = pgGgxDistribution(h, roughness);
        const float g = pgGgxMaskingShadowingFromLengths(wo, wi, h, stretchedO,
                                                         pgGgxStretchedLength(wi, roughness));
        const float lobe = q.specTrans * d * g / (4.0f * cosO * absCosI);
        if (reflection) {
            vec3 f = vec3(fresnel);
            if (q.specTint > 0.0f) {
                const vec3 r0 = pgPrincipledTint(p.reflectance) * pgSqr((p.eta1 - 1.0f) / (p.eta1 + 1.0f));
                const vec3 schlick = pgPrincipledSchlick(r0, pgPrincipledSchlickWeightAt(cosineOH, p.eta1));
                f = mix(f, schlick, q.specTint);
            }
            value += f * lobe;
            density += prob.x * pgGgxVisibleNormalPdfFromTerms(wo, h, stretchedO, d) * jacobian;
        } else {
            value += p.reflectance * ((1.0f - fresnel) * lobe);
            density += prob.y * pgGgxVisibleNormalPdfFromTerms(wo, h, stretchedO, d) * jacobian;
        }
    }
    if (reflection) {
        if (q.specTrans < 1.0f && q.diffTrans < 1.0f) {
            const float fo = pgPrincipledSchlickWeight(absCosI);
            const float fi = pgPrincipledSchlickWeight(cosO);
            const float rr = 2.0f * q.roughness * cosineIH * cosineIH;
            float lobe = (1.0f - 0.5f * fi) * (1.0f - 0.5f * fo) + rr * (fo + fi + fo * fi * (rr - 1.0f));
            if (q.flatness > 0.0f) {
                const float fss90 = 0.5f * rr;
                const float fss = mix(1.0f, fss90, fo) * mix(1.0f, fss90, fi);
                const float subsurface = 1.25f * (fss * (1.0f / (absCosI + cosO) - 0.5f) + 0.5f);
                lobe = mix(lobe, subsurface, q.flatness);
            }
            const float weight = (1.0f - q.specTrans) * (1.0f - q.diffTrans);
            value += p.reflectance * (weight * kPgInvPi * lobe);
            if (q.sheen > 0.0f) {
                vec3 tint = vec3(1.0f);
                if (q.sheenTint > 0.0f) tint = mix(vec3(1.0f), pgPrincipledTint(p.reflectance), q.sheenTint);
                value += tint * (q.sheen * weight * pgPrincipledSchlickWeight(pgBsdfAbs(cosineIH)));
            }
        }
        density += prob.z * pgCosineHemispherePdf(absCosI);
    } else {
        if (q.specTrans < 1.0f && q.diffTrans > 0.0f)
            value += p.reflectance * ((1.0f - q.specTrans) * q.diffTrans * kPgInvPi);
        density += prob.w * pgCosineHemispherePdf(absCosI);
    }
    pdf = density;
    return value;
}

PG_FN vec3 pgPrincipledThinEval(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    float unusedPdf;
    return pgPrincipledThinEvaluate(p, wo, wi, unusedPdf);
}

PG_FN float pgPrincipledThinPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    float pdf;
    pgPrincipledThinEvaluate(p, wo, wi, pdf);
    return pdf;
}

PG_FN vec3 pgPrincipledThinEvalPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, PG_OUT(float) pdf) {
    return pgPrincipledThinEvaluate(p, wo, wi, pdf);
}

PG_FN uint pgPrincipledThinFlags(PG_IN(BsdfParams) p) {
    const PrincipledParams q = p.principled;
    uint flags = PG_BSDF_REFLECTION | PG_BSDF_DIFFUSE;
    if (q.specTrans > 0.0f) flags |= PG_BSDF_GLOSSY | PG_BSDF_TRANSMISSION;
    if (q.specTrans < 1.0f && q.diffTrans > 0.0f) flags |= PG_BSDF_TRANSMISSION;
    return flags;
}

// Mitsuba's sample: f and pdf are those of the whole BSDF at the sampled direction.
PG_FN bool pgPrincipledThinSample(PG_IN(BsdfParams) p, vec3 wo, float uComponent, vec2 u,
                                  PG_OUT(BsdfSample) s) {
    if (wo.z == 0.0f) return false;
    const float side = wo.z > 0.0f ? 1.0f : -1.0f;
    const vec3 front = wo * side;
    const vec4 prob = pgPrincipledThinProbabilities(p);
    vec3 wi;
    uint flags;
    if (uComponent < prob.x || (uComponent < prob.x + prob.y)) {
        const bool transmission = !(uComponent < prob.x);
        const MicrofacetRoughness roughness =
            transmission ? pgPrincipledThinTransmissionRoughness(p)
                         : pgMakeMicrofacetRoughness(p.alphaU, p.alphaV, PG_MICROFACET_GGX);
        const vec3 m = pgGgxSampleVisibleNormal(front, u, roughness);
        wi = pgReflectAboutNormal(front, m);
        if (transmission) wi.z = -wi.z;
        const float cosineIM = dot(wi, m);
        if (!(dot(front, m) > 0.0f) || !(transmission ? cosineIM < 0.0f : cosineIM > 0.0f))
            return false;
        if (transmission ? !(wi.z < 0.0f) : !(wi.z > 0.0f)) return false;
        flags = (transmission ? PG_BSDF_TRANSMISSION : PG_BSDF_REFLECTION) | PG_BSDF_GLOSSY;
    } else if (uComponent < prob.x + prob.y + prob.z) {
        wi = pgSampleCosineHemisphere(u);
        flags = PG_BSDF_REFLECTION | PG_BSDF_DIFFUSE;
    } else {
        if (!(prob.w > 0.0f)) return false;
        wi = -pgSampleCosineHemisphere(u);
        flags = PG_BSDF_TRANSMISSION | PG_BSDF_DIFFUSE;
    }
    wi = wi * side;
    float pdf;
    const vec3 f = pgPrincipledThinEvaluate(p, wo, wi, pdf);
    if (!(pdf > 0.0f)) return false;
    s.wi = wi;
    s.f = f;
    s.pdf = pdf;
    s.flags = flags;
    s.etaScale = 1.0f;
    return true;
}

// A cheap directional-albedo estimate at normal incidence (the albedo layer): what reflects
// and what passes, both counted.
PG_FN vec3 pgPrincipledThinAlbedo(PG_IN(BsdfParams) p) {
    const PrincipledParams q = p.principled;
    const float f0 = pgFresnelDielectric(1.0f, p.eta1);
    const vec3 base = max(p.reflectance, vec3(0.0f));
    return vec3(q.specTrans * f0) + base * (q.specTrans * (1.0f - f0)) +
           base * ((1.0f - q.specTrans) * ((1.0f - q.diffTrans) + q.diffTrans));
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_PRINCIPLED_THIN_H
