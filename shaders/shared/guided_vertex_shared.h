// The per-vertex pieces of guided direction sampling (paper Eq. 3 and Sec. 5) that do not touch
// the field: which materials are guided, the normal of the sampled side, and the two-lobe
// BSDF x cosine approximation of Sec. 5 that the BSDF product multiplies the mixture by. Common
// subset of C++ and GLSL: the CPU sampler (host/cpu/guided_direction_sampler.cpp) and the
// megakernel (shaders/path_trace.comp) call these same functions.
#ifndef PG_SHADERS_SHARED_GUIDED_VERTEX_SHARED_H
#define PG_SHADERS_SHARED_GUIDED_VERTEX_SHARED_H

#include "shaders/shared/bsdf/dispatch.h"
#include "shaders/shared/bsdf_params.h"
#include "shaders/shared/common_subset.h"
#include "shaders/shared/shading_frame.h"
#include "shaders/shared/vmm_product_shared.h"

PG_SHARED_BEGIN

// Largest concentration of the glossy approximation lobe.
const float kPgMaxGlossyKappa = 1e4f;

PG_FN bool pgBsdfReflectionOnly(PG_IN(BsdfParams) p) { return (pgBsdfFlags(p) & PG_BSDF_TRANSMISSION) == 0u; }
PG_FN bool pgBsdfHasNonDeltaComponent(PG_IN(BsdfParams) p) {
    return (pgBsdfFlags(p) & (PG_BSDF_DIFFUSE | PG_BSDF_GLOSSY)) != 0u;
}

// The shading normal on the side wo lies (two-sided materials seen from below sample below).
PG_FN vec3 pgNormalOnOutgoingSide(ShadingFrame frame, vec3 woLocal) {
    return woLocal.z < 0.0f ? -frame.n : frame.n;
}

// Concentration of a vMF that approximates the spread of GGX reflection directions around the
// mirror direction: half vectors spread with variance ~ alpha^2 / 2 per axis, reflection doubles
// angles (variance 2 alpha^2) and a vMF with kappa has variance 1 / kappa: kappa = 1 / (2 alpha^2),
// clamped to [0, 1e4].
PG_FN float pgGgxReflectionKappa(float alpha) {
    const float a = max(alpha, PG_MIN_GGX_ALPHA);
    return min(1.0f / (2.0f * a * a), kPgMaxGlossyKappa);
}

PG_FN float pgPositiveChannelMean(vec3 value) { return max(pgChannelMean(value), 0.0f); }

// The Sec. 5 approximation of the BSDF x cosine of `p` seen from woLocal, in world space.
// Returns false for materials it does not cover (transmission, or no non-delta component).
//   diffuse part: weight = diffuse albedo (times the coating's 1 - F for rough plastic), lobe
//                 around the normal on wo's side;
//   glossy part (rough conductor, rough plastic coating, principled specular and clearcoat):
//                 weight = Fresnel-weighted specular albedo, mean = wo mirrored about the
//                 shading normal, kappa from the roughness.
// (Each material's case is compiled in only for a scene that has it, pgBsdfMaterialEnabled: on
// lavapipe an `if` runs both sides.)
PG_FN bool pgApproximateBsdf(PG_IN(BsdfParams) p, ShadingFrame frame, vec3 woLocal,
                             PG_OUT(PgBsdfApproximation) approximation) {
    approximation.normal = pgNormalOnOutgoingSide(frame, woLocal);
    approximation.diffuseWeight = 0.0f;
    approximation.glossyMean = pgShadingFrameToWorld(frame, vec3(-woLocal.x, -woLocal.y, woLocal.z));
    approximation.glossyKappa = 0.0f;
    approximation.glossyWeight = 0.0f;
    if (!pgBsdfReflectionOnly(p) || !pgBsdfHasNonDeltaComponent(p)) return false;
    const float cosThetaO = min(abs(woLocal.z), 1.0f);
    const MicrofacetRoughness roughness = pgBsdfRoughness(p);
    const float alpha = sqrt(roughness.alphaX * roughness.alphaY);
    // Each material's hook guards in a store of its own (see shaders/shared/bsdf/dispatch.h).
    bool diffuseOnly = false;
    if (pgBsdfMaterialEnabled(PG_MATERIAL_DIFFUSE)) diffuseOnly = p.type == PG_MATERIAL_DIFFUSE;
    if (pgBsdfMaterialEnabled(PG_MATERIAL_PLASTIC))
        diffuseOnly = diffuseOnly || p.type == PG_MATERIAL_PLASTIC;
    bool diffuseAndMirrorLobe = false;
    if (pgBsdfMaterialEnabled(PG_MATERIAL_PHONG)) diffuseAndMirrorLobe = p.type == PG_MATERIAL_PHONG;
    if (pgBsdfMaterialEnabled(PG_MATERIAL_WARD))
        diffuseAndMirrorLobe = diffuseAndMirrorLobe || p.type == PG_MATERIAL_WARD;
    bool roughConductor = false;
    if (pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_CONDUCTOR))
        roughConductor = p.type == PG_MATERIAL_ROUGH_CONDUCTOR;
    bool principled = false;
    if (pgBsdfMaterialEnabled(PG_MATERIAL_PRINCIPLED)) principled = p.type == PG_MATERIAL_PRINCIPLED;
    bool principledThin = false;
    if (pgBsdfMaterialEnabled(PG_MATERIAL_PRINCIPLED_THIN))
        principledThin = p.type == PG_MATERIAL_PRINCIPLED_THIN;
    bool roughPlastic = false;
    if (pgBsdfMaterialEnabled(PG_MATERIAL_ROUGH_PLASTIC))
        roughPlastic = p.type == PG_MATERIAL_ROUGH_PLASTIC;
    if (diffuseOnly) {
        // (plastic: the delta coating is chosen before guiding)
        approximation.diffuseWeight = max(pgPositiveChannelMean(p.reflectance), 1e-3f);
        return true;
    }
    if (roughConductor) {
        approximation.glossyKappa = pgGgxReflectionKappa(alpha);
        approximation.glossyWeight = 1.0f;
        return true;
    }
    if (diffuseAndMirrorLobe) {
        // Diffuse + glossy around the mirror direction: Phong's cos^n is a vMF of kappa ~ n
        // near its peak (cos^n a ~ exp(n (cos a - 1))), Ward's spread is that of its alphas.
        approximation.diffuseWeight = pgPositiveChannelMean(p.reflectance);
        approximation.glossyKappa = p.type == PG_MATERIAL_PHONG
                                        ? min(max(p.exponent, 0.0f), kPgMaxGlossyKappa)
                                        : pgGgxReflectionKappa(alpha);
        approximation.glossyWeight = pgPositiveChannelMean(p.specularReflectance);
        if (!(approximation.diffuseWeight + approximation.glossyWeight > 0.0f)) {
            approximation.diffuseWeight = 1.0f;
        }
        return true;
    }
    if (principled) {
        // (Reflection only: no spec_trans, or metallic 1.) Burley's diffuse around the normal;
        // the main specular lobe, its Fresnel at normal-ish incidence of wo, and the clearcoat
        // (folded into the same lobe) around the mirror direction with the GGX kappa of the
        // main lobe's alphas. The sheen, a grazing rim, is left out.
        const PrincipledParams q = p.principled;
        const PrincipledLobeWeights w = pgPrincipledWeights(p);
        const float fresnel = pgFresnelDielectric(cosThetaO, p.eta1);
        approximation.diffuseWeight = w.brdf * pgPositiveChannelMean(p.reflectance);
        approximation.glossyKappa = pgGgxReflectionKappa(alpha);
        approximation.glossyWeight =
            pgPositiveChannelMean(pgPrincipledFresnel(p, w, true, fresnel, cosThetaO)) +
            0.25f * q.clearcoat * (0.04f + 0.96f * pgPrincipledSchlickWeight(cosThetaO));
        if (!(approximation.diffuseWeight + approximation.glossyWeight > 0.0f)) {
            approximation.diffuseWeight = 1.0f;
        }
        return true;
    }
    if (principledThin) {
        // (Reflection only: no spec_trans and no diff_trans.) Its diffuse lobe alone reflects.
        approximation.diffuseWeight = max(pgPositiveChannelMean(p.reflectance), 1e-3f);
        return true;
    }
    if (roughPlastic) {
        const float fresnel = pgFresnelDielectric(cosThetaO, p.eta1);
        approximation.diffuseWeight = (1.0f - fresnel) * pgPositiveChannelMean(p.reflectance);
        approximation.glossyKappa = pgGgxReflectionKappa(alpha);
        approximation.glossyWeight = fresnel * pgPositiveChannelMean(p.specularReflectance);
        if (!(approximation.diffuseWeight + approximation.glossyWeight > 0.0f)) {
            approximation.diffuseWeight = 1.0f;
        }
        return true;
    }
    return false;
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_GUIDED_VERTEX_SHARED_H
