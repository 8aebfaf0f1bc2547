// Fresnel reflectance of dielectric and conductor interfaces (unpolarized light), and the
// derived quantities the layered and thin-slab materials need. Pure functions.
#pragma once

#include "scenes/scene.h"

namespace pg {

// Reflectance of a dielectric interface.
//  cosThetaI: cosine between the incident direction and the normal; negative means the
//             direction is below the interface (inside), which swaps the media.
//  eta:       relative IOR eta_inside / eta_outside (> 0), "inside" being the side the
//             normal points away from.
// Returns R in [0, 1]; 1 under total internal reflection (and at grazing incidence).
float fresnelDielectric(float cosThetaI, float eta);

// Reflectance of a conductor with complex relative IOR eta + i k, for one wavelength.
//  cosThetaI: cosine of the incident direction to the normal, clamped to [0, 1].
//  eta, k:    real and imaginary parts of the conductor's IOR relative to the exterior.
// Returns R in [0, 1]. A purely imaginary IOR (eta = 0, k > 0) reflects everything.
float fresnelConductor(float cosThetaI, float eta, float k);

// fresnelConductor per RGB channel.
Rgb fresnelConductorRgb(float cosThetaI, Rgb eta, Rgb k);

// Hemispherical average of the dielectric reflectance for diffuse (cosine-weighted)
// illumination: 2 * integral_0^1 fresnelDielectric(mu, eta) mu dmu.
//  eta: relative IOR of the far side over the near side (> 0). eta > 1: light arriving from
//       the less dense side (Mitsuba's fdr_ext for eta = intIor / extIor); eta < 1: from the
//       denser side, total internal reflection included (fdr_int for eta = extIor / intIor).
// eta >= 1 uses d'Eon and Irving's 2011 polynomial fit (rel. error ~0.1% for 1 <= eta <= 10);
// eta < 1 is derived from it exactly through the interface reciprocity relation
// 1 - Fdr(1/eta) = (1 - Fdr(eta)) / eta^2 (so the two sides always balance energy).
float fresnelDiffuseReflectance(float eta);

// Total reflectance of a thin non-absorbing slab whose two faces each reflect R: the sum of
// all inter-reflections, R + T^2 R / (1 - R^2) with T = 1 - R, i.e. 2R / (1 + R) (Mitsuba's
// thindielectric). The slab transmits the rest, 1 - result.
float thinSlabReflectance(float singleInterfaceReflectance);

}  // namespace pg
