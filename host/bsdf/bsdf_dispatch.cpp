// The switch over MaterialType behind bsdf.h (STYLE.md 3), and the handling shared by all
// one-sided materials: black for wo.z <= 0, or mirrored to the upper side when twoSided.
#include <cmath>

#include "host/bsdf/bsdf.h"
#include "host/bsdf/bsdf_components.h"
#include "host/bsdf/bsdf_math.h"
#include "host/bsdf/fresnel.h"

namespace pg {
namespace {

// The dielectrics model an interface between two media and handle both sides themselves.
bool isInterface(MaterialType type) {
    return type == MaterialType::Dielectric || type == MaterialType::ThinDielectric ||
           type == MaterialType::RoughDielectric;
}

// A rough dielectric with matched indices is an invisible interface: light passes straight
// through, which is a delta event the microfacet formulas cannot express (wm = wi + wo = 0).
// It is handled as the smooth dielectric (all transmission, Specular).
bool isIndexMatchedRoughDielectric(const BsdfParams& params) {
    return params.type == MaterialType::RoughDielectric && std::abs(params.eta1 - 1.0f) < 1e-4f;
}

// Maps (wo, wi) of a one-sided material to its upper side. Returns false when the material is
// black for this wo (one-sided and wo.z <= 0). *mirrored tells whether z was negated.
bool toUpperSide(const BsdfParams& params, glm::vec3* wo, glm::vec3* wi, bool* mirrored) {
    *mirrored = false;
    if (isInterface(params.type)) return true;
    if (wo->z > 0.0f) return true;
    if (!params.twoSided || !(wo->z < 0.0f)) return false;
    wo->z = -wo->z;
    wi->z = -wi->z;
    *mirrored = true;
    return true;
}

}  // namespace

uint32_t bsdfFlags(const BsdfParams& params) {
    using namespace BsdfFlags;
    if (isIndexMatchedRoughDielectric(params)) return Reflection | Transmission | Specular;
    switch (params.type) {
        case MaterialType::Diffuse:
            return Reflection | Diffuse;
        case MaterialType::Conductor:
            return Reflection | Specular;
        case MaterialType::RoughConductor:
            return Reflection | Glossy;
        case MaterialType::Dielectric:
            return Reflection | Transmission | Specular;
        case MaterialType::ThinDielectric:
            return Reflection | Transmission | Specular;
        case MaterialType::RoughDielectric:
            return Reflection | Transmission | Glossy;
        case MaterialType::Plastic:
            return Reflection | Diffuse | Specular;
        case MaterialType::RoughPlastic:
            return Reflection | Diffuse | Glossy;
    }
    return 0;
}

Rgb bsdfEval(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi) {
    if (!isFiniteVector(wo) || !isFiniteVector(wi)) return Rgb(0.0f);
    bool mirrored;
    if (!toUpperSide(params, &wo, &wi, &mirrored)) return Rgb(0.0f);
    if (isIndexMatchedRoughDielectric(params)) return Rgb(0.0f);
    switch (params.type) {
        case MaterialType::Diffuse:
            return diffuseEval(params, wo, wi);
        case MaterialType::RoughConductor:
            return roughConductorEval(params, wo, wi);
        case MaterialType::RoughDielectric:
            return roughDielectricEval(params, wo, wi);
        case MaterialType::Plastic:
            return plasticEval(params, wo, wi);
        case MaterialType::RoughPlastic:
            return roughPlasticEval(params, wo, wi);
        case MaterialType::Conductor:
        case MaterialType::Dielectric:
        case MaterialType::ThinDielectric:
            return Rgb(0.0f);  // delta only
    }
    return Rgb(0.0f);
}

float bsdfPdf(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi) {
    if (!isFiniteVector(wo) || !isFiniteVector(wi)) return 0.0f;
    bool mirrored;
    if (!toUpperSide(params, &wo, &wi, &mirrored)) return 0.0f;
    if (isIndexMatchedRoughDielectric(params)) return 0.0f;
    switch (params.type) {
        case MaterialType::Diffuse:
            return diffusePdf(params, wo, wi);
        case MaterialType::RoughConductor:
            return roughConductorPdf(params, wo, wi);
        case MaterialType::RoughDielectric:
            return roughDielectricPdf(params, wo, wi);
        case MaterialType::Plastic:
            return plasticPdf(params, wo, wi);
        case MaterialType::RoughPlastic:
            return roughPlasticPdf(params, wo, wi);
        case MaterialType::Conductor:
        case MaterialType::Dielectric:
        case MaterialType::ThinDielectric:
            return 0.0f;
    }
    return 0.0f;
}

bool bsdfSample(const BsdfParams& params, glm::vec3 wo, float uComponent, glm::vec2 u,
                BsdfSample* out) {
    if (!isFiniteVector(wo)) return false;
    glm::vec3 unusedWi(0.0f);
    bool mirrored;
    if (!toUpperSide(params, &wo, &unusedWi, &mirrored)) return false;
    bool produced = false;
    if (isIndexMatchedRoughDielectric(params)) {
        produced = dielectricSample(params, wo, uComponent, out);
    } else {
        switch (params.type) {
            case MaterialType::Diffuse:
                produced = diffuseSample(params, wo, u, out);
                break;
            case MaterialType::Conductor:
                produced = conductorSample(params, wo, out);
                break;
            case MaterialType::RoughConductor:
                produced = roughConductorSample(params, wo, u, out);
                break;
            case MaterialType::Dielectric:
                produced = dielectricSample(params, wo, uComponent, out);
                break;
            case MaterialType::ThinDielectric:
                produced = thinDielectricSample(params, wo, uComponent, out);
                break;
            case MaterialType::RoughDielectric:
                produced = roughDielectricSample(params, wo, uComponent, u, out);
                break;
            case MaterialType::Plastic:
                produced = plasticSample(params, wo, uComponent, u, out);
                break;
            case MaterialType::RoughPlastic:
                produced = roughPlasticSample(params, wo, uComponent, u, out);
                break;
        }
    }
    if (!produced) return false;
    // Never hand the integrator a NaN/Inf weight or an unusable pdf.
    if (!(out->pdf > 0.0f) || !std::isfinite(out->pdf) || !isFiniteVector(out->f) ||
        !isFiniteVector(out->wi))
        return false;
    if (mirrored) out->wi.z = -out->wi.z;
    return true;
}

float bsdfDeltaSelectionProbability(const BsdfParams& params, glm::vec3 wo) {
    if (!isFiniteVector(wo)) return 0.0f;
    if (isIndexMatchedRoughDielectric(params)) return 1.0f;
    glm::vec3 unusedWi(0.0f);
    bool mirrored;
    if (!toUpperSide(params, &wo, &unusedWi, &mirrored)) return 0.0f;
    switch (params.type) {
        case MaterialType::Conductor:
        case MaterialType::Dielectric:
        case MaterialType::ThinDielectric:
            return 1.0f;
        case MaterialType::Plastic:
            return plasticSpecularProbability(params, wo.z);
        case MaterialType::Diffuse:
        case MaterialType::RoughConductor:
        case MaterialType::RoughDielectric:
        case MaterialType::RoughPlastic:
            return 0.0f;
    }
    return 0.0f;
}

Rgb bsdfAlbedo(const BsdfParams& params) {
    // Normal-incidence estimates: exact for diffuse and the smooth materials' delta lobes.
    switch (params.type) {
        case MaterialType::Diffuse:
            return params.reflectance;
        case MaterialType::Conductor:
        case MaterialType::RoughConductor:
            return params.specularReflectance * fresnelConductorRgb(1.0f, params.eta, params.k);
        case MaterialType::Dielectric:
        case MaterialType::RoughDielectric: {
            const float reflectance = fresnelDielectric(1.0f, params.eta1);
            return params.specularReflectance * reflectance +
                   params.specularTransmittance * (1.0f - reflectance);
        }
        case MaterialType::ThinDielectric: {
            const float reflectance = thinSlabReflectance(fresnelDielectric(1.0f, params.eta1));
            return params.specularReflectance * reflectance +
                   params.specularTransmittance * (1.0f - reflectance);
        }
        case MaterialType::Plastic:
        case MaterialType::RoughPlastic: {
            const float reflectance = fresnelDielectric(1.0f, params.eta1);
            return params.specularReflectance * reflectance +
                   params.reflectance * (1.0f - reflectance);
        }
    }
    return Rgb(0.0f);
}

}  // namespace pg
