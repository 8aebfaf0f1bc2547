// Smooth plastic (Mitsuba's `plastic`): a smooth dielectric coating (eta = intIor / extIor)
// over a Lambertian base. The coating reflects the Fresnel fraction F(cos_o) as a mirror
// (delta, scaled by specularReflectance). The base is seen through the coating:
//   f_diffuse = rho' / pi * (1 - F(cos_o)) (1 - F(cos_i)) / eta^2,
//   rho' = rho / (1 - Fdr_int)        (linear)      or  rho / (1 - rho Fdr_int)  (nonlinear),
// where Fdr_int = fresnelDiffuseReflectance(1 / eta) is the fraction of diffusely scattered
// light that the coating reflects back inside; the 1 / eta^2 is the radiance compression into
// and out of the coating. Sampling picks the coating with Mitsuba's probability
// (plasticSpecularProbability), else the base with cosine-weighted sampling.
#include "host/bsdf/bsdf_components.h"
#include "host/bsdf/bsdf_math.h"
#include "host/bsdf/fresnel.h"

namespace pg {
namespace {

// Mitsuba's specular sampling weight mean(specular) / (mean(specular) + mean(diffuse)).
float specularSamplingWeight(const BsdfParams& params) {
    const float specularMean = std::max(channelMean(params.specularReflectance), 0.0f);
    const float diffuseMean = std::max(channelMean(params.reflectance), 0.0f);
    const float total = specularMean + diffuseMean;
    return total > 0.0f ? specularMean / total : 0.5f;
}

}  // namespace

float plasticSpecularProbability(const BsdfParams& params, float cosThetaO) {
    const float weight = specularSamplingWeight(params);
    const float fresnel = fresnelDielectric(cosThetaO, params.eta1);
    const float specular = fresnel * weight;
    const float diffuse = (1.0f - fresnel) * (1.0f - weight);
    const float total = specular + diffuse;
    if (!(total > 0.0f)) return fresnel >= 1.0f ? 1.0f : 0.0f;
    return specular / total;
}

Rgb plasticEval(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return Rgb(0.0f);
    const float eta = params.eta1;
    const float fresnelO = fresnelDielectric(wo.z, eta);
    const float fresnelI = fresnelDielectric(wi.z, eta);
    const float internalReflectance = fresnelDiffuseReflectance(1.0f / eta);
    const Rgb rho = params.reflectance;
    const Rgb denominator =
        params.nonlinear ? Rgb(1.0f) - rho * internalReflectance : Rgb(1.0f - internalReflectance);
    const Rgb corrected = rho / glm::max(denominator, Rgb(1e-6f));
    return corrected * (kBsdfInvPi * (1.0f - fresnelO) * (1.0f - fresnelI) / (eta * eta));
}

float plasticPdf(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
    return (1.0f - plasticSpecularProbability(params, wo.z)) * cosineHemispherePdf(wi.z);
}

bool plasticSample(const BsdfParams& params, glm::vec3 wo, float uComponent, glm::vec2 u,
                   BsdfSample* out) {
    if (wo.z <= 0.0f) return false;
    const float specularProbability = plasticSpecularProbability(params, wo.z);
    out->etaScale = 1.0f;
    if (uComponent < specularProbability) {
        const glm::vec3 wi = reflectAboutShadingNormal(wo);
        const float fresnel = fresnelDielectric(wo.z, params.eta1);
        out->wi = wi;
        out->f = params.specularReflectance * (fresnel / wi.z);
        out->pdf = specularProbability;
        out->flags = BsdfFlags::Reflection | BsdfFlags::Specular;
        return true;
    }
    const glm::vec3 wi = sampleCosineHemisphere(u);
    const float pdf = plasticPdf(params, wo, wi);
    if (!(pdf > 0.0f)) return false;
    out->wi = wi;
    out->f = plasticEval(params, wo, wi);
    out->pdf = pdf;
    out->flags = BsdfFlags::Reflection | BsdfFlags::Diffuse;
    return true;
}

}  // namespace pg
