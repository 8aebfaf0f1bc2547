// GGX rough dielectric (Walter, Marschner, Li, Torrance 2007, "Microfacet Models for
// Refraction through Rough Surfaces"), with visible-normal sampling and the height-correlated
// Smith G2. eta = intIor / extIor; wo.z > 0 is outside, wo.z < 0 inside. The microfacet
// normal wm is always taken on the upper side (wm.z > 0).
//   reflection:   f = D F G2 / (4 |cos_o cos_i|)                                 (Walter Eq. 20)
//   transmission: f = D (1 - F) G2 |wi.wm wo.wm| / (|cos_o cos_i| (wi.wm + wo.wm/etap)^2)
//                     / etap^2                                (Walter Eq. 21, radiance scaling)
// where etap = IOR on wi's side / IOR on wo's side. The lobe is chosen with R = F(wo . wm) and
// T = 1 - R; the pdf includes that choice and the Jacobians dwm/dwi: 1 / (4 |wo.wm|) for
// reflection (Walter Eq. 14) and |wi.wm| / (wi.wm + wo.wm/etap)^2 for transmission (Eq. 17).
#include "host/bsdf/bsdf_components.h"
#include "host/bsdf/bsdf_math.h"
#include "host/bsdf/fresnel.h"
#include "host/bsdf/microfacet_ggx.h"

namespace pg {
namespace {

// The generalized half vector of (wo, wi) on the upper side, and etap. Returns false when it
// is undefined or when wo or wi lies on the back of that microfacet (Walter Eq. 16).
bool generalizedHalfVector(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi, glm::vec3* wm,
                           float* etap) {
    const float cosO = wo.z, cosI = wi.z;
    if (cosO == 0.0f || cosI == 0.0f) return false;
    const bool reflection = cosO * cosI > 0.0f;
    *etap = reflection ? 1.0f : (cosO > 0.0f ? params.eta1 : 1.0f / params.eta1);
    glm::vec3 h = wi * (*etap) + wo;
    const float lengthSquared = glm::dot(h, h);
    if (!(lengthSquared > 0.0f)) return false;
    h /= std::sqrt(lengthSquared);
    if (h.z < 0.0f) h = -h;
    if (glm::dot(h, wi) * cosI <= 0.0f || glm::dot(h, wo) * cosO <= 0.0f) return false;
    *wm = h;
    return true;
}

// Fresnel reflectance at the microfacet, seen from wo.
float microfacetFresnel(const BsdfParams& params, glm::vec3 wo, glm::vec3 wm) {
    return fresnelDielectric(glm::dot(wo, wm), params.eta1);
}

Rgb reflectionValue(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi, glm::vec3 wm,
                    float fresnel, GgxRoughness roughness) {
    const float value = ggxDistribution(wm, roughness) * ggxMaskingShadowing(wo, wi, roughness) *
                        fresnel / std::abs(4.0f * wo.z * wi.z);
    return params.specularReflectance * value;
}

// (wi . wm + wo . wm / etap)^2, the squared denominator of the transmission Jacobian.
float transmissionDenominator(glm::vec3 wo, glm::vec3 wi, glm::vec3 wm, float etap) {
    return sqr(glm::dot(wi, wm) + glm::dot(wo, wm) / etap);
}

Rgb transmissionValue(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi, glm::vec3 wm,
                      float etap, float fresnel, GgxRoughness roughness) {
    const float denominator = transmissionDenominator(wo, wi, wm, etap) * wo.z * wi.z;
    if (denominator == 0.0f) return Rgb(0.0f);
    const float value = ggxDistribution(wm, roughness) * (1.0f - fresnel) *
                        ggxMaskingShadowing(wo, wi, roughness) *
                        std::abs(glm::dot(wi, wm) * glm::dot(wo, wm) / denominator) / (etap * etap);
    return params.specularTransmittance * value;
}

float reflectionDensity(glm::vec3 wo, glm::vec3 wm, float fresnel, GgxRoughness roughness) {
    return ggxVisibleNormalPdf(wo, wm, roughness) / (4.0f * std::abs(glm::dot(wo, wm))) * fresnel;
}

float transmissionDensity(glm::vec3 wo, glm::vec3 wi, glm::vec3 wm, float etap, float fresnel,
                          GgxRoughness roughness) {
    const float denominator = transmissionDenominator(wo, wi, wm, etap);
    if (!(denominator > 0.0f)) return 0.0f;
    const float jacobian = std::abs(glm::dot(wi, wm)) / denominator;
    return ggxVisibleNormalPdf(wo, wm, roughness) * jacobian * (1.0f - fresnel);
}

}  // namespace

Rgb roughDielectricEval(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi) {
    glm::vec3 wm;
    float etap;
    if (!generalizedHalfVector(params, wo, wi, &wm, &etap)) return Rgb(0.0f);
    const GgxRoughness roughness = bsdfRoughness(params);
    const float fresnel = microfacetFresnel(params, wo, wm);
    if (sameHemisphere(wo, wi)) return reflectionValue(params, wo, wi, wm, fresnel, roughness);
    return transmissionValue(params, wo, wi, wm, etap, fresnel, roughness);
}

float roughDielectricPdf(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi) {
    glm::vec3 wm;
    float etap;
    if (!generalizedHalfVector(params, wo, wi, &wm, &etap)) return 0.0f;
    const GgxRoughness roughness = bsdfRoughness(params);
    const float fresnel = microfacetFresnel(params, wo, wm);
    if (sameHemisphere(wo, wi)) return reflectionDensity(wo, wm, fresnel, roughness);
    return transmissionDensity(wo, wi, wm, etap, fresnel, roughness);
}

bool roughDielectricSample(const BsdfParams& params, glm::vec3 wo, float uComponent, glm::vec2 u,
                           BsdfSample* out) {
    if (wo.z == 0.0f) return false;
    const GgxRoughness roughness = bsdfRoughness(params);
    const glm::vec3 wm = ggxSampleVisibleNormal(wo, u, roughness);
    // The sampled normal must face wo's side (it does up to rounding).
    if (glm::dot(wo, wm) * wo.z <= 0.0f) return false;
    const float fresnel = microfacetFresnel(params, wo, wm);
    if (uComponent < fresnel) {
        const glm::vec3 wi = reflectAboutNormal(wo, wm);
        if (!sameHemisphere(wo, wi)) return false;
        const float pdf = reflectionDensity(wo, wm, fresnel, roughness);
        if (!(pdf > 0.0f)) return false;
        out->wi = wi;
        out->f = reflectionValue(params, wo, wi, wm, fresnel, roughness);
        out->pdf = pdf;
        out->flags = BsdfFlags::Reflection | BsdfFlags::Glossy;
        out->etaScale = 1.0f;
        return true;
    }
    glm::vec3 wi;
    float etap;
    if (!refractDirection(wo, wm, params.eta1, &etap, &wi)) return false;
    if (wi.z == 0.0f || sameHemisphere(wo, wi)) return false;
    const float pdf = transmissionDensity(wo, wi, wm, etap, fresnel, roughness);
    if (!(pdf > 0.0f)) return false;
    out->wi = wi;
    out->f = transmissionValue(params, wo, wi, wm, etap, fresnel, roughness);
    out->pdf = pdf;
    out->flags = BsdfFlags::Transmission | BsdfFlags::Glossy;
    out->etaScale = etap * etap;
    return true;
}

}  // namespace pg
