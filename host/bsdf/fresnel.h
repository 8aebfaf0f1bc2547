// Fresnel reflectance of dielectric and conductor interfaces (unpolarized light), and the
// derived quantities the layered and thin-slab materials need: the CPU path's names for the
// shared implementations in shaders/shared/bsdf/fresnel.h (documented there), which the compute
// shaders run too.
#pragma once

#include "scenes/scene.h"
#include "shaders/shared/bsdf/fresnel.h"

namespace pg {

// Reflectance of a dielectric interface, R in [0, 1]; cosThetaI < 0 means from inside, eta =
// eta_inside / eta_outside (> 0). 1 under total internal reflection.
inline float fresnelDielectric(float cosThetaI, float eta) {
    return pg_shared::pgFresnelDielectric(cosThetaI, eta);
}

// Reflectance of a conductor with complex relative IOR eta + i k, for one wavelength;
// cosThetaI clamped to [0, 1]. A purely imaginary IOR (eta = 0, k > 0) reflects everything.
inline float fresnelConductor(float cosThetaI, float eta, float k) {
    return pg_shared::pgFresnelConductor(cosThetaI, eta, k);
}

// fresnelConductor per RGB channel.
inline Rgb fresnelConductorRgb(float cosThetaI, Rgb eta, Rgb k) {
    return pg_shared::pgFresnelConductorRgb(cosThetaI, eta, k);
}

// Hemispherical average 2 integral_0^1 fresnelDielectric(mu, eta) mu dmu; eta > 1 from the less
// dense side, eta < 1 from the denser side (total internal reflection included). d'Eon and
// Irving's 2011 fit for eta >= 1, exact reciprocity 1 - Fdr(1/eta) = (1 - Fdr(eta)) / eta^2 for
// eta < 1.
inline float fresnelDiffuseReflectance(float eta) {
    return pg_shared::pgFresnelDiffuseReflectance(eta);
}

// Total reflectance 2R / (1 + R) of a thin non-absorbing slab whose two faces each reflect R.
inline float thinSlabReflectance(float singleInterfaceReflectance) {
    return pg_shared::pgThinSlabReflectance(singleInterfaceReflectance);
}

}  // namespace pg
