// Mitsuba 3's `principled` BSDF (src/bsdfs/principled.cpp, principledhelpers.h; after Burley
// 2012/2015), in the common subset of C++ and GLSL; conventions of dispatch.h (wo towards the
// viewer, wi sampled, f without the cosine: Mitsuba's value / |cos(wi)|). The material handles
// both sides itself: seen from below (wo.z < 0) only its transmission lobe's interface answers,
// and only when the BSDF lobe weight (1 - metallic) spec_trans is > 0 (else it is black there).
//
// With brdf = (1 - metallic)(1 - spec_trans), bsdf = (1 - metallic) spec_trans, eta = int / ext,
// etap = eta (wo outside) or 1 / eta, h the half vector normalize(wo + wi (reflection ? 1 :
// etap)) on the upper side, F the exact dielectric Fresnel at wo . h, GGX D and Smith's
// separable G1 G1 with (alphaX, alphaY) = max(0.001, roughness^2 (1 / aspect, aspect)),
// aspect = sqrt(1 - 0.9 anisotropic), and schlick(c) = clamp(1 - c, 0, 1)^5:
//   main specular reflection: F_p D G / (4 |cos_o cos_i|), F_p on the front side
//       (1 - metallic)(1 - spec_tint) F + metallic S(base_color) + (1 - metallic) spec_tint
//       S(c_tint R0(eta)), S(R0) = R0 + (1 - R0) schlick(.) of |wo . h| (or of the refracted
//       cosine where eta < 1), c_tint = base_color / luminance; on the back side bsdf F;
//   main specular transmission: sqrt(base_color) bsdf (1 - F) D G |wo.h wi.h| /
//       (|cos_o cos_i| (wo.h + etap wi.h)^2)  (radiance: Mitsuba's 1/etap^2 scale applied);
//   clearcoat (front): 0.25 clearcoat S(0.04) D_GTR1(h) G1_0.25(wo) G1_0.25(wi), GTR1 alpha
//       mix(0.1, 0.001, clearcoat_gloss); Mitsuba's value has |cos_i| where Burley's has
//       1 / (4 cos_o), so f carries no cosine denominator (kept as Mitsuba has it);
//   diffuse (front): brdf base_color / pi mix((1 - Fo/2)(1 - Fi/2) + Rr (Fo + Fi + Fo Fi
//       (Rr - 1)), 1.25 (Fss (1 / (cos_o + cos_i) - 0.5) + 0.5), flatness), Fo, Fi the
//       schlick weights of the two cosines, Rr = 2 roughness (h . wi)^2, Fss = mix(1, Rr / 2,
//       Fo) mix(1, Rr / 2, Fi);
//   sheen (front): sheen (1 - metallic) schlick(|h . wi|) mix(1, c_tint, sheen_tint).
// Sampling (Mitsuba's): a visible normal m of GGX from u first, F at wo . m, then uComponent
// picks diffuse (brdf rate_d), clearcoat (0.25 clearcoat rate_c), transmission (rate_s bsdf
// (1 - F)) or reflection (rate_s (1 - bsdf (1 - F))), normalized (back side: F and 1 - F); the
// diffuse lobe samples cos(wi) / pi and the clearcoat GTR1's D cos(h), both from u. The pdf is
// the sum of every strategy's density; a sample carries eval and pdf of its direction.
// Nothing is delta (both alphas stay >= 0.001).
#ifndef PG_SHADERS_SHARED_BSDF_PRINCIPLED_H
#define PG_SHADERS_SHARED_BSDF_PRINCIPLED_H

#include "shaders/shared/bsdf/bsdf_math.h"
#include "shaders/shared/bsdf/fresnel.h"
#include "shaders/shared/bsdf/microfacet_ggx.h"
#include "shaders/shared/bsdf_params.h"

PG_SHARED_BEGIN

// Mitsuba's luminance of linear sRGB (mitsuba::luminance of an RGB variant).
PG_FN float pgPrincipledLuminance(vec3 c) {
    return 0.212671f * c.x + 0.715160f * c.y + 0.072169f * c.z;
}

// Mitsuba's eval_1 of a texture holding rgb: the value of a grey texture, else its luminance.
PG_FN float pgPrincipledScalar(vec3 rgb) {
    if (rgb.x == rgb.y && rgb.y == rgb.z) return rgb.x;
    return pgPrincipledLuminance(rgb);
}

// calc_dist_params: the main lobes' GGX alphas from roughness and anisotropic.
PG_FN vec2 pgPrincipledAlphas(float roughness, float anisotropic) {
    const float roughness2 = roughness * roughness;
    const float aspect = sqrt(1.0f - 0.9f * anisotropic);
    return vec2(max(0.001f, roughness2 / aspect), max(0.001f, roughness2 * aspect));
}

// Mitsuba's specular -> eta: 2 / (1 - sqrt(0.08 specular)) - 1.
PG_FN float pgPrincipledEtaFromSpecular(float specular) {
    return 2.0f / (1.0f - sqrt(0.08f * specular)) - 1.0f;
}

// schlick_weight: clamp(1 - c, 0, 1)^5.
PG_FN float pgPrincipledSchlickWeight(float c) {
    const float m = clamp(1.0f - c, 0.0f, 1.0f);
    const float m2 = m * m;
    return m2 * m2 * m;
}

// calc_schlick: R0 + (1 - R0) w, w the Schlick weight of |cosine| where the ray enters the
// denser side (eta_it > 1), else of the refracted cosine (1 under total internal reflection).
PG_FN float pgPrincipledSchlickWeightAt(float cosine, float eta) {
    const float etaIt = cosine >= 0.0f ? eta : 1.0f / eta;
    if (etaIt > 1.0f) return pgPrincipledSchlickWeight(pgBsdfAbs(cosine));
    const float etaTi = 1.0f / etaIt;
    const float cosT = pgSafeSqrt(1.0f - (1.0f - cosine * cosine) * etaTi * etaTi);
    return pgPrincipledSchlickWeight(cosT);
}

PG_FN vec3 pgPrincipledSchlick(vec3 r0, float weight) { return r0 + (vec3(1.0f) - r0) * weight; }

// base_color / luminance (1 where the luminance is not > 0).
PG_FN vec3 pgPrincipledTint(vec3 baseColor) {
    const float lum = pgPrincipledLuminance(baseColor);
    return lum > 0.0f ? baseColor / lum : vec3(1.0f);
}

// GTR1 of the clearcoat: D(h) = (a^2 - 1) / (pi log(a^2) (1 + (a^2 - 1) h.z^2)), 0 unless
// D h.z > 1e-20.
PG_FN float pgPrincipledGtr1(vec3 h, float alpha) {
    const float alpha2 = alpha * alpha;
    const float d = (alpha2 - 1.0f) / (kPgPi * log(alpha2) * (1.0f + (alpha2 - 1.0f) * h.z * h.z));
    return d * h.z > 1e-20f ? d : 0.0f;
}

PG_FN float pgPrincipledClearcoatAlpha(PG_IN(BsdfParams) p) {
    return mix(0.1f, 0.001f, p.principled.clearcoatGloss);
}

struct PrincipledLobeWeights {
    float brdf;  // (1 - metallic)(1 - spec_trans)
    float bsdf;  // (1 - metallic) spec_trans
};

PG_FN PrincipledLobeWeights pgPrincipledWeights(PG_IN(BsdfParams) p) {
    PrincipledLobeWeights w;
    w.brdf = (1.0f - p.principled.metallic) * (1.0f - p.principled.specTrans);
    w.bsdf = (1.0f - p.principled.metallic) * p.principled.specTrans;
    return w;
}

// The strategies' probabilities (diffuse, clearcoat, transmission, reflection), normalized,
// for wo on the front side (front) or not, with the dielectric Fresnel F at the microfacet.
PG_FN vec4 pgPrincipledStrategyProbabilities(PG_IN(BsdfParams) p, PrincipledLobeWeights w, bool front,
                                             float fresnel) {
    const float rateS = p.principled.specularRate;
    vec4 prob;
    prob.x = front ? w.brdf * p.principled.diffuseRate : 0.0f;
    prob.y = front ? 0.25f * p.principled.clearcoat * p.principled.clearcoatRate : 0.0f;
    prob.z = front ? rateS * w.bsdf * (1.0f - fresnel) : 1.0f - fresnel;
    prob.w = front ? rateS * (1.0f - w.bsdf * (1.0f - fresnel)) : fresnel;
    if (!(w.bsdf > 0.0f)) prob.z = 0.0f;
    const float total = prob.x + prob.y + prob.z + prob.w;
    if (!(total > 0.0f)) return vec4(0.0f);
    return prob / total;
}

// The main lobes' Fresnel F_p of reflection (principled_fresnel).
PG_FN vec3 pgPrincipledFresnel(PG_IN(BsdfParams) p, PrincipledLobeWeights w, bool front, float fresnel,
                               float cosineOH) {
    if (!front) return vec3(w.bsdf * fresnel);
    const float metallic = p.principled.metallic;
    const float specTint = p.principled.specTint;
    vec3 schlick = vec3(0.0f);
    if (metallic > 0.0f || specTint > 0.0f) {
        const float weight = pgPrincipledSchlickWeightAt(cosineOH, p.eta1);
        if (metallic > 0.0f) schlick += metallic * pgPrincipledSchlick(p.reflectance, weight);
        if (specTint > 0.0f) {
            const float etaIt = cosineOH >= 0.0f ? p.eta1 : 1.0f / p.eta1;
            const vec3 r0 = pgPrincipledTint(p.reflectance) * pgSqr((etaIt - 1.0f) / (etaIt + 1.0f));
            schlick += (1.0f - metallic) * specTint * pgPrincipledSchlick(r0, weight);
        }
    }
    return vec3((1.0f - metallic) * (1.0f - specTint) * fresnel) + schlick;
}

// Value (f, no cosine) and density at (wo, wi), the one routine eval, pdf and the fused call
// share (so the three agree bit for bit).
PG_FN vec3 pgPrincipledEvaluate(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, PG_OUT(float) pdf) {
    pdf = 0.0f;
    const float cosO = wo.z;
    const float cosI = wi.z;
    if (cosO == 0.0f || cosI == 0.0f) return vec3(0.0f);
    const PrincipledLobeWeights w = pgPrincipledWeights(p);
    const bool front = cosO > 0.0f;
    if (!front && !(w.bsdf > 0.0f)) return vec3(0.0f);
    const bool reflection = cosO * cosI > 0.0f;
    const float etap = front ? p.eta1 : 1.0f / p.eta1;
    vec3 h = wo + wi * (reflection ? 1.0f : etap);
    const float hLengthSquared = dot(h, h);
    if (!(hLengthSquared > 0.0f)) return vec3(0.0f);
    h = h / sqrt(hLengthSquared);
    if (h.z < 0.0f) h = -h;
    const float cosineOH = dot(wo, h);
    const float cosineIH = dot(wi, h);
    // mac_mic_compatibility: both directions on the sides of h the lobe needs.
    const float side = front ? 1.0f : -1.0f;
    const bool compatible = cosineOH * side > 0.0f && cosineIH * side * (reflection ? 1.0f : -1.0f) > 0.0f;
    const float fresnel = pgFresnelDielectric(cosineOH, p.eta1);
    const vec4 prob = pgPrincipledStrategyProbabilities(p, w, front, fresnel);
    const MicrofacetRoughness roughness = pgMakeMicrofacetRoughness(p.alphaU, p.alphaV, PG_MICROFACET_GGX);
    const float stretchedO = pgGgxStretchedLength(wo, roughness);
    const float d = pgGgxDistribution(h, roughness);
    const float g = pgGgxMaskingShadowingFromLengths(wo, wi, h, stretchedO,
                                                     pgGgxStretchedLength(wi, roughness));
    const float absCosO = pgBsdfAbs(cosO);
    const float absCosI = pgBsdfAbs(cosI);
    vec3 value = vec3(0.0f);
    float density = 0.0f;
    if (compatible) {
        const float visible = pgGgxVisibleNormalPdfFromTerms(wo, h, stretchedO, d);
        if (reflection) {
            const float jacobian = 1.0f / (4.0f * pgBsdfAbs(cosineIH));
            if (fresnel > 0.0f) {
                value += pgPrincipledFresnel(p, w, front, fresnel, cosineOH) * (d * g / (4.0f * absCosO * absCosI));
            }
            density += prob.w * visible * jacobian;
            if (front && p.principled.clearcoat > 0.0f) {
                const float alpha = pgPrincipledClearcoatAlpha(p);
                const float dc = pgPrincipledGtr1(h, alpha);
                const MicrofacetRoughness coat = pgMakeMicrofacetRoughness(0.25f, 0.25f, PG_MICROFACET_GGX);
                const float fc = 0.04f + 0.96f * pgPrincipledSchlickWeightAt(cosineOH, p.eta1);
                value += vec3(0.25f * p.principled.clearcoat * fc * dc * pgGgxMaskingShadowing(wo, wi, h, coat));
                density += prob.y * (h.z < 0.0f ? 0.0f : h.z * dc) * jacobian;
            }
        } else {
            const float denominator = pgSqr(cosineOH + etap * cosineIH);
            if (denominator > 0.0f) {
                if (w.bsdf > 0.0f && fresnel < 1.0f) {
                    value += sqrt(max(p.reflectance, vec3(0.0f))) *
                             (w.bsdf * (1.0f - fresnel) * d * g *
                              pgBsdfAbs(cosineOH * cosineIH / (absCosO * absCosI * denominator)));
                }
                density += prob.z * visible * pgBsdfAbs(etap * etap * cosineIH) / denominator;
            }
        }
    }
    if (reflection && front) {
        const float fo = pgPrincipledSchlickWeight(absCosI);
        const float fi = pgPrincipledSchlickWeight(absCosO);
        const float cosineD = cosineIH;
        if (w.brdf > 0.0f) {
            const float rr = 2.0f * p.principled.roughness * cosineD * cosineD;
            float lobe = (1.0f - 0.5f * fi) * (1.0f - 0.5f * fo) + rr * (fo + fi + fo * fi * (rr - 1.0f));
            if (p.principled.flatness > 0.0f) {
                const float fss90 = 0.5f * rr;
                const float fss = mix(1.0f, fss90, fo) * mix(1.0f, fss90, fi);
                const float subsurface = 1.25f * (fss * (1.0f / (absCosI + absCosO) - 0.5f) + 0.5f);
                lobe = mix(lobe, subsurface, p.principled.flatness);
            }
            value += p.reflectance * (w.brdf * kPgInvPi * lobe);
        }
        // (Mitsuba's masks: the sheen does not need brdf > 0.)
        const float oneMinusMetallic = 1.0f - p.principled.metallic;
        if (p.principled.sheen > 0.0f && oneMinusMetallic > 0.0f) {
            vec3 tint = vec3(1.0f);
            if (p.principled.sheenTint > 0.0f)
                tint = mix(vec3(1.0f), pgPrincipledTint(p.reflectance), p.principled.sheenTint);
            value += tint * (p.principled.sheen * oneMinusMetallic * pgPrincipledSchlickWeight(pgBsdfAbs(cosineD)));
        }
        density += prob.x * pgCosineHemispherePdf(cosI);
    }
    pdf = density;
    return value;
}

PG_FN vec3 pgPrincipledEval(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    float unusedPdf;
    return pgPrincipledEvaluate(p, wo, wi, unusedPdf);
}

PG_FN float pgPrincipledPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi) {
    float pdf;
    pgPrincipledEvaluate(p, wo, wi, pdf);
    return pdf;
}

PG_FN vec3 pgPrincipledEvalPdf(PG_IN(BsdfParams) p, vec3 wo, vec3 wi, PG_OUT(float) pdf) {
    return pgPrincipledEvaluate(p, wo, wi, pdf);
}

// Mitsuba's GTR1 sample: phi = 2 pi u.x, cos^2 = (1 - a^2^(1 - u.y)) / (1 - a^2).
PG_FN vec3 pgPrincipledSampleGtr1(vec2 u, float alpha) {
    const float alpha2 = alpha * alpha;
    const float phi = 2.0f * kPgPi * u.x;
    const float cos2 = (1.0f - pow(alpha2, 1.0f - u.y)) / (1.0f - alpha2);
    const float sinTheta = pgSafeSqrt(1.0f - cos2);
    return vec3(cos(phi) * sinTheta, sin(phi) * sinTheta, pgSafeSqrt(cos2));
}

PG_FN uint pgPrincipledFlags(PG_IN(BsdfParams) p) {
    const PrincipledLobeWeights w = pgPrincipledWeights(p);
    return PG_BSDF_REFLECTION | PG_BSDF_DIFFUSE | PG_BSDF_GLOSSY |
           (w.bsdf > 0.0f ? PG_BSDF_TRANSMISSION : 0u);
}

// Mitsuba's sample: f and pdf are those of the whole BSDF at the sampled direction.
PG_FN bool pgPrincipledSample(PG_IN(BsdfParams) p, vec3 wo, float uComponent, vec2 u, PG_OUT(BsdfSample) s) {
    const float cosO = wo.z;
    if (cosO == 0.0f) return false;
    const PrincipledLobeWeights w = pgPrincipledWeights(p);
    const bool front = cosO > 0.0f;
    if (!front && !(w.bsdf > 0.0f)) return false;
    const MicrofacetRoughness roughness = pgMakeMicrofacetRoughness(p.alphaU, p.alphaV, PG_MICROFACET_GGX);
    const vec3 m = pgGgxSampleVisibleNormal(wo, u, roughness);
    const float fresnel = pgFresnelDielectric(dot(wo, m), p.eta1);
    const vec4 prob = pgPrincipledStrategyProbabilities(p, w, front, fresnel);
    vec3 wi;
    uint flags;
    float etaScale = 1.0f;
    const float side = front ? 1.0f : -1.0f;
    if (uComponent < prob.x) {
        wi = pgSampleCosineHemisphere(u);
        flags = PG_BSDF_REFLECTION | PG_BSDF_DIFFUSE;
    } else if (uComponent < prob.x + prob.y) {
        const vec3 mc = pgPrincipledSampleGtr1(u, pgPrincipledClearcoatAlpha(p));
        wi = pgReflectAboutNormal(wo, mc);
        if (!(dot(wo, mc) * side > 0.0f) || !(dot(wi, mc) * side > 0.0f)) return false;
        flags = PG_BSDF_REFLECTION | PG_BSDF_GLOSSY;
    } else if (uComponent < prob.x + prob.y + prob.z) {
        float etap;
        if (!pgRefractDirection(wo, m, p.eta1, etap, wi)) return false;
        if (!(dot(wo, m) * side > 0.0f) || !(dot(wi, m) * side < 0.0f)) return false;
        flags = PG_BSDF_TRANSMISSION | PG_BSDF_GLOSSY;
        etaScale = etap * etap;
    } else {
        wi = pgReflectAboutNormal(wo, m);
        if (!(dot(wo, m) * side > 0.0f) || !(dot(wi, m) * side > 0.0f)) return false;
        flags = PG_BSDF_REFLECTION | PG_BSDF_GLOSSY;
    }
    const bool wantReflection = (flags & PG_BSDF_REFLECTION) != 0u;
    if (wantReflection ? !(cosO * wi.z > 0.0f) : !(cosO * wi.z < 0.0f)) return false;
    float pdf;
    const vec3 f = pgPrincipledEvaluate(p, wo, wi, pdf);
    if (!(pdf > 0.0f)) return false;
    s.wi = wi;
    s.f = f;
    s.pdf = pdf;
    s.flags = flags;
    s.etaScale = etaScale;
    return true;
}

// A cheap directional-albedo estimate at normal incidence (the albedo layer).
PG_FN vec3 pgPrincipledAlbedo(PG_IN(BsdfParams) p) {
    const PrincipledLobeWeights w = pgPrincipledWeights(p);
    const float f0 = pgFresnelDielectric(1.0f, p.eta1);
    const vec3 base = max(p.reflectance, vec3(0.0f));
    const vec3 specular = pgPrincipledFresnel(p, w, true, f0, 1.0f);
    return base * w.brdf + specular + sqrt(base) * (w.bsdf * (1.0f - f0)) +
           vec3(0.25f * 0.04f * p.principled.clearcoat);
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_PRINCIPLED_H
