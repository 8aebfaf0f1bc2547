// resolveBsdfParams: textures evaluated at the hit (its uv; its triangle for mesh attributes),
// eta1 = intIor / extIor, roughness clamped to the range the microfacet code is robust in.
#include <cmath>

#include "host/bsdf/bsdf.h"
#include "shaders/shared/bsdf_params.h"
#include "shaders/shared/bsdf/microfacet_roughness.h"
#include "shaders/shared/bsdf/principled.h"
#include "shaders/shared/bsdf/principled_thin.h"

namespace pg {
namespace {

Rgb textureOr(const Scene& scene, TextureId id, const TextureLookup& at, Rgb fallback) {
    return id == kNone ? fallback : evalTexture(scene, id, at);
}

float positiveOr(float value, float fallback) {
    return std::isfinite(value) && value > 0.0f ? value : fallback;
}

// A principled parameter as Mitsuba's eval_1 reads its texture; `fallback` where it has none.
float scalarOr(const Scene& scene, TextureId id, const TextureLookup& at, float fallback) {
    return id == kNone ? fallback : pg_shared::pgPrincipledScalar(evalTexture(scene, id, at));
}

// The principled fields (pg_shared::PrincipledParams; shaders/include/scene_access.glsl reads
// them the same way on the device).
void resolvePrincipled(const Scene& scene, const Material& material, const TextureLookup& at,
                       BsdfParams& params) {
    const Principled& m = material.principled;
    pg_shared::PrincipledParams& p = params.principled;
    p.roughness = scalarOr(scene, m.roughness, at, 0.5f);
    p.metallic = scalarOr(scene, m.metallic, at, 0.0f);
    p.specTrans = scalarOr(scene, m.specTrans, at, 0.0f);
    p.specTint = scalarOr(scene, m.specTint, at, 0.0f);
    p.sheen = scalarOr(scene, m.sheen, at, 0.0f);
    p.sheenTint = scalarOr(scene, m.sheenTint, at, 0.0f);
    p.flatness = scalarOr(scene, m.flatness, at, 0.0f);
    p.clearcoat = scalarOr(scene, m.clearcoat, at, 0.0f);
    p.clearcoatGloss = scalarOr(scene, m.clearcoatGloss, at, 0.0f);
    p.diffuseRate = m.diffuseRate;
    p.specularRate = m.specularRate;
    p.clearcoatRate = m.clearcoatRate;
    p.anisotropic = scalarOr(scene, m.anisotropic, at, 0.0f);
    const glm::vec2 alphas = pg_shared::pgPrincipledAlphas(p.roughness, p.anisotropic);
    params.alphaU = alphas.x;
    params.alphaV = alphas.y;
    params.eta1 = m.eta;
    params.distribution = MicrofacetDistribution::Ggx;
    if (material.type == MaterialType::PrincipledThin) {
        p.diffTrans = 0.5f * scalarOr(scene, m.diffTrans, at, 0.0f);  // Mitsuba halves it
        p.specTransRate = m.specularTransmittanceRate;
        p.diffTransRate = m.diffuseTransmittanceRate;
        params.eta1 = pg_shared::pgPrincipledThinEta(scalarOr(scene, m.thinEta, at, 1.5f));
    }
}

}  // namespace

BsdfParams resolveBsdfParams(const Scene& scene, const Material& material,
                             const TextureLookup& at) {
    BsdfParams params;
    params.type = material.type;
    params.twoSided = material.twoSided;
    params.reflectance = textureOr(scene, material.reflectance, at, Rgb(0.5f));
    params.specularReflectance = textureOr(scene, material.specularReflectance, at, Rgb(1.0f));
    params.specularTransmittance = textureOr(scene, material.specularTransmittance, at, Rgb(1.0f));
    // Conductors: the loader has already made eta + i k relative to the exterior (Mitsuba 0.6's
    // ext_eta divides it; Mitsuba 3 has no exterior medium for conductors), so it is used as is.
    params.eta = material.eta;
    params.k = material.k;
    const float exteriorIor = positiveOr(material.extIor, 1.0f);
    params.eta1 = positiveOr(material.intIor, 1.5046f) / exteriorIor;
    params.alphaU = pg_shared::pgClampGgxAlpha(material.alphaU);
    params.alphaV = pg_shared::pgClampGgxAlpha(material.alphaV);
    params.distribution = material.distribution;
    params.exponent = std::isfinite(material.exponent) ? std::max(material.exponent, 0.0f) : 0.0f;
    params.wardVariant = material.wardVariant;
    params.nonlinear = material.nonlinear;
    if (material.type == MaterialType::Principled || material.type == MaterialType::PrincipledThin)
        resolvePrincipled(scene, material, at, params);
    const Coating& coating = material.coating;
    if (coating.type != CoatingType::None) {
        params.coating = coating.type;
        params.coatingEta =
            positiveOr(coating.intIor, 1.5046f) / positiveOr(coating.extIor, 1.0f);
        params.coatingAbsorption =
            textureOr(scene, coating.sigmaA, at, Rgb(0.0f)) * coating.usableThickness();
        params.coatingSpecular = textureOr(scene, coating.specularReflectance, at, Rgb(1.0f));
        params.coatingSpecularWeight =
            pg_shared::pgCoatingSpecularSamplingWeight(params.coatingAbsorption);
        params.coatingAlpha = pg_shared::pgClampGgxAlpha(coating.alpha);
        params.coatingDistribution = coating.distribution;
    }
    return params;
}

}  // namespace pg
