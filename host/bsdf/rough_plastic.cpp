// Rough plastic (Mitsuba's `roughplastic`): a GGX rough dielectric coating (eta = intIor /
// extIor) over a Lambertian base.
//   f = f_coating + f_base,
//   f_coating = specularReflectance D(wm) F(wo . wm) G2(wo, wi) / (4 cos_o cos_i),
//   f_base    = rho' / pi * t(cos_o) t(cos_i) / eta^2,  t = 1 - rho_s (coating transmittance),
//   rho' = rho / (1 - R_int) (linear) or rho / (1 - rho R_int) (nonlinear),
// with rho_s and R_int from rough_coating_tables.h at the isotropic alpha sqrt(alphaU alphaV)
// (the coating lobe itself keeps alphaU, alphaV). Sampling chooses the coating (visible-normal
// sampling) with Mitsuba's probability (1 - t_o) w_s / ((1 - t_o) w_s + t_o (1 - w_s)),
// w_s = mean(specular) / (mean(specular) + mean(diffuse)), else the base (cosine-weighted);
// both lobes are non-delta, so eval and pdf are the full mixtures.
#include "host/bsdf/bsdf_components.h"
#include "host/bsdf/bsdf_math.h"
#include "host/bsdf/fresnel.h"
#include "host/bsdf/microfacet_ggx.h"
#include "host/bsdf/rough_coating_tables.h"

namespace pg {
namespace {

float coatingAlpha(GgxRoughness roughness) {
    return std::sqrt(roughness.alphaX * roughness.alphaY);
}

float coatingTransmittance(const BsdfParams& params, float cosTheta, GgxRoughness roughness) {
    return 1.0f - roughCoatingReflectance(cosTheta, coatingAlpha(roughness), params.eta1);
}

float coatingProbability(const BsdfParams& params, float transmittanceO) {
    const float specularMean = std::max(channelMean(params.specularReflectance), 0.0f);
    const float diffuseMean = std::max(channelMean(params.reflectance), 0.0f);
    const float total = specularMean + diffuseMean;
    const float weight = total > 0.0f ? specularMean / total : 0.5f;
    const float coating = (1.0f - transmittanceO) * weight;
    const float base = transmittanceO * (1.0f - weight);
    if (!(coating + base > 0.0f)) return transmittanceO > 0.0f ? 0.0f : 1.0f;
    return coating / (coating + base);
}

}  // namespace

Rgb roughPlasticEval(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return Rgb(0.0f);
    const GgxRoughness roughness = bsdfRoughness(params);
    Rgb value(0.0f);
    const glm::vec3 sum = wo + wi;
    const float lengthSquared = glm::dot(sum, sum);
    if (lengthSquared > 0.0f) {
        const glm::vec3 wm = sum / std::sqrt(lengthSquared);
        const float fresnel = fresnelDielectric(glm::dot(wo, wm), params.eta1);
        value += params.specularReflectance *
                 (ggxDistribution(wm, roughness) * fresnel *
                  ggxMaskingShadowing(wo, wi, roughness) / (4.0f * wo.z * wi.z));
    }
    const float internalReflectance =
        roughCoatingInternalReflectance(coatingAlpha(roughness), params.eta1);
    const Rgb rho = params.reflectance;
    const Rgb denominator =
        params.nonlinear ? Rgb(1.0f) - rho * internalReflectance : Rgb(1.0f - internalReflectance);
    const Rgb corrected = rho / glm::max(denominator, Rgb(1e-6f));
    const float transmittance = coatingTransmittance(params, wo.z, roughness) *
                                coatingTransmittance(params, wi.z, roughness);
    value += corrected * (kBsdfInvPi * transmittance / sqr(params.eta1));
    return value;
}

float roughPlasticPdf(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
    const GgxRoughness roughness = bsdfRoughness(params);
    const float coating = coatingProbability(params, coatingTransmittance(params, wo.z, roughness));
    float coatingPdf = 0.0f;
    const glm::vec3 sum = wo + wi;
    const float lengthSquared = glm::dot(sum, sum);
    if (lengthSquared > 0.0f) {
        const glm::vec3 wm = sum / std::sqrt(lengthSquared);
        const float cosineOm = glm::dot(wo, wm);
        if (cosineOm > 0.0f)
            coatingPdf = ggxVisibleNormalPdf(wo, wm, roughness) / (4.0f * cosineOm);
    }
    return coating * coatingPdf + (1.0f - coating) * cosineHemispherePdf(wi.z);
}

bool roughPlasticSample(const BsdfParams& params, glm::vec3 wo, float uComponent, glm::vec2 u,
                        BsdfSample* out) {
    if (wo.z <= 0.0f) return false;
    const GgxRoughness roughness = bsdfRoughness(params);
    const float coating = coatingProbability(params, coatingTransmittance(params, wo.z, roughness));
    glm::vec3 wi;
    if (uComponent < coating) {
        wi = reflectAboutNormal(wo, ggxSampleVisibleNormal(wo, u, roughness));
    } else {
        wi = sampleCosineHemisphere(u);
    }
    if (wi.z <= 0.0f) return false;
    const float pdf = roughPlasticPdf(params, wo, wi);
    if (!(pdf > 0.0f)) return false;
    out->wi = wi;
    out->f = roughPlasticEval(params, wo, wi);
    out->pdf = pdf;
    out->flags =
        BsdfFlags::Reflection | (uComponent < coating ? BsdfFlags::Glossy : BsdfFlags::Diffuse);
    out->etaScale = 1.0f;
    return true;
}

}  // namespace pg
