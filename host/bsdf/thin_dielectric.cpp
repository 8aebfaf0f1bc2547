// Thin dielectric slab (Mitsuba's thindielectric): both faces reflect with the Fresnel term of
// eta, all inter-reflections summed into R' = 2R / (1 + R); the rest passes straight through
// (wi = -wo, no refraction, no radiance scaling). The component is chosen with R' and 1 - R'.
#include "host/bsdf/bsdf_components.h"
#include "host/bsdf/bsdf_math.h"
#include "host/bsdf/fresnel.h"

namespace pg {

bool thinDielectricSample(const BsdfParams& params, glm::vec3 wo, float uComponent,
                          BsdfSample* out) {
    if (wo.z == 0.0f) return false;
    const float reflectance = thinSlabReflectance(fresnelDielectric(std::abs(wo.z), params.eta1));
    const float transmittance = 1.0f - reflectance;
    const float absCosine = std::abs(wo.z);
    out->etaScale = 1.0f;
    if (uComponent < reflectance) {
        out->wi = reflectAboutShadingNormal(wo);
        out->f = params.specularReflectance * (reflectance / absCosine);
        out->pdf = reflectance;
        out->flags = BsdfFlags::Reflection | BsdfFlags::Specular;
        return true;
    }
    out->wi = -wo;
    out->f = params.specularTransmittance * (transmittance / absCosine);
    out->pdf = transmittance;
    out->flags = BsdfFlags::Transmission | BsdfFlags::Specular;
    return true;
}

}  // namespace pg
