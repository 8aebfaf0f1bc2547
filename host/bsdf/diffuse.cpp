// Lambertian diffuse reflection: f = reflectance / pi on the upper hemisphere.
#include "host/bsdf/bsdf_components.h"
#include "host/bsdf/bsdf_math.h"

namespace pg {

Rgb diffuseEval(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return Rgb(0.0f);
    return params.reflectance * kBsdfInvPi;
}

float diffusePdf(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
    return cosineHemispherePdf(wi.z);
}

bool diffuseSample(const BsdfParams& params, glm::vec3 wo, glm::vec2 u, BsdfSample* out) {
    if (wo.z <= 0.0f) return false;
    const glm::vec3 wi = sampleCosineHemisphere(u);
    const float pdf = cosineHemispherePdf(wi.z);
    if (!(pdf > 0.0f)) return false;  // sample on the horizon
    out->wi = wi;
    out->f = params.reflectance * kBsdfInvPi;
    out->pdf = pdf;
    out->flags = BsdfFlags::Reflection | BsdfFlags::Diffuse;
    out->etaScale = 1.0f;
    return true;
}

}  // namespace pg
