// Smooth dielectric interface (eta = intIor / extIor). The component is chosen with the
// Fresnel probabilities R and T = 1 - R; the weights are scaled by specularReflectance and
// specularTransmittance. Refraction of radiance carries 1/etap^2 (etap = IOR on wi's side /
// IOR on wo's side) and reports etaScale = etap^2, so that throughput * etaScale undoes the
// scaling for Russian roulette (pbrt-v4).
#include "host/bsdf/bsdf_components.h"
#include "host/bsdf/bsdf_math.h"
#include "host/bsdf/fresnel.h"

namespace pg {

bool dielectricSample(const BsdfParams& params, glm::vec3 wo, float uComponent, BsdfSample* out) {
    if (wo.z == 0.0f) return false;  // grazing: both lobes degenerate
    const float reflectance = fresnelDielectric(wo.z, params.eta1);
    const float transmittance = 1.0f - reflectance;
    if (uComponent < reflectance) {
        const glm::vec3 wi = reflectAboutShadingNormal(wo);
        out->wi = wi;
        out->f = params.specularReflectance * (reflectance / std::abs(wi.z));
        out->pdf = reflectance;
        out->flags = BsdfFlags::Reflection | BsdfFlags::Specular;
        out->etaScale = 1.0f;
        return true;
    }
    glm::vec3 wi;
    float etap;
    if (!refractDirection(wo, glm::vec3(0.0f, 0.0f, 1.0f), params.eta1, &etap, &wi)) return false;
    if (wi.z == 0.0f || sameHemisphere(wo, wi)) return false;
    out->wi = wi;
    out->f = params.specularTransmittance * (transmittance / (std::abs(wi.z) * etap * etap));
    out->pdf = transmittance;
    out->flags = BsdfFlags::Transmission | BsdfFlags::Specular;
    out->etaScale = etap * etap;
    return true;
}

}  // namespace pg
