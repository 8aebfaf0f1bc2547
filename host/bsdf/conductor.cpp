// Smooth conductor: a perfect mirror whose reflectance is the exact complex Fresnel term of
// each RGB channel (eta + i k relative to the exterior), scaled by specularReflectance.
#include "host/bsdf/bsdf_components.h"
#include "host/bsdf/bsdf_math.h"
#include "host/bsdf/fresnel.h"

namespace pg {

bool conductorSample(const BsdfParams& params, glm::vec3 wo, BsdfSample* out) {
    if (wo.z <= 0.0f) return false;
    const glm::vec3 wi = reflectAboutShadingNormal(wo);
    // Delta weight F / |cos(wi)|, so that f |cos| / pdf = F with pdf = 1.
    const Rgb reflectance =
        params.specularReflectance * fresnelConductorRgb(wo.z, params.eta, params.k);
    out->wi = wi;
    out->f = reflectance / wi.z;
    out->pdf = 1.0f;
    out->flags = BsdfFlags::Reflection | BsdfFlags::Specular;
    out->etaScale = 1.0f;
    return true;
}

}  // namespace pg
