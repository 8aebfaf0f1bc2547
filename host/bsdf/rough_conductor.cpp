// GGX rough conductor (Cook-Torrance): f = D(wm) F(wo . wm) G2(wo, wi) / (4 cos_o cos_i) with
// the complex Fresnel term per channel, sampled through the visible normals of wo
// (Heitz 2018): pdf = D_wo(wm) / (4 wo . wm).
#include "host/bsdf/bsdf_components.h"
#include "host/bsdf/bsdf_math.h"
#include "host/bsdf/fresnel.h"
#include "host/bsdf/microfacet_ggx.h"

namespace pg {
namespace {

// Half vector of a reflection pair on the upper side; false when undefined.
bool reflectionHalfVector(glm::vec3 wo, glm::vec3 wi, glm::vec3* wm) {
    const glm::vec3 sum = wo + wi;
    const float lengthSquared = glm::dot(sum, sum);
    if (!(lengthSquared > 0.0f)) return false;
    *wm = sum / std::sqrt(lengthSquared);
    return true;
}

Rgb roughConductorValue(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi, glm::vec3 wm,
                        GgxRoughness roughness) {
    const float cosineOm = glm::dot(wo, wm);
    if (cosineOm <= 0.0f) return Rgb(0.0f);
    const Rgb fresnel = fresnelConductorRgb(cosineOm, params.eta, params.k);
    const float scalar = ggxDistribution(wm, roughness) * ggxMaskingShadowing(wo, wi, roughness) /
                         (4.0f * wo.z * wi.z);
    return params.specularReflectance * fresnel * scalar;
}

float roughConductorDensity(glm::vec3 wo, glm::vec3 wm, GgxRoughness roughness) {
    const float cosineOm = glm::dot(wo, wm);
    if (cosineOm <= 0.0f) return 0.0f;
    // Jacobian of the reflection map: dwm / dwi = 1 / (4 wo . wm).
    return ggxVisibleNormalPdf(wo, wm, roughness) / (4.0f * cosineOm);
}

}  // namespace

Rgb roughConductorEval(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return Rgb(0.0f);
    glm::vec3 wm;
    if (!reflectionHalfVector(wo, wi, &wm)) return Rgb(0.0f);
    return roughConductorValue(params, wo, wi, wm, bsdfRoughness(params));
}

float roughConductorPdf(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
    glm::vec3 wm;
    if (!reflectionHalfVector(wo, wi, &wm)) return 0.0f;
    return roughConductorDensity(wo, wm, bsdfRoughness(params));
}

bool roughConductorSample(const BsdfParams& params, glm::vec3 wo, glm::vec2 u, BsdfSample* out) {
    if (wo.z <= 0.0f) return false;
    const GgxRoughness roughness = bsdfRoughness(params);
    const glm::vec3 wm = ggxSampleVisibleNormal(wo, u, roughness);
    const glm::vec3 wi = reflectAboutNormal(wo, wm);
    if (wi.z <= 0.0f) return false;  // reflected below the surface: the sample is lost
    const float pdf = roughConductorDensity(wo, wm, roughness);
    if (!(pdf > 0.0f)) return false;
    out->wi = wi;
    out->f = roughConductorValue(params, wo, wi, wm, roughness);
    out->pdf = pdf;
    out->flags = BsdfFlags::Reflection | BsdfFlags::Glossy;
    out->etaScale = 1.0f;
    return true;
}

}  // namespace pg
