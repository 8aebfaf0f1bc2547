// Tabulated energy terms of a rough dielectric coating, for the rough plastic (Mitsuba's
// `roughplastic` precomputes the same two quantities per material; here one table per microfacet
// distribution, GGX and Beckmann, serves all materials). Isotropic roughness alpha, and the
// coating lobe's own masking-shadowing: Mitsuba's separable Smith G = G1(wo, wm) G1(wi, wm)
// (shaders/shared/bsdf/microfacet.h). Mitsuba's roughplastic reads precomputed tables instead
// (data/microfacet/*.dat), which its `rdielprec` utility integrated by sampling its own
// roughdielectric plugin, so with the same separable G. Ours are integrated from the shared BSDF
// functions when first used (below), so they follow the lobe's G: there is no data file to
// regenerate.
//
//   coating reflectance   rho_s(mu, alpha, eta) = integral over wi of the coating's specular
//                         reflection f_s(wo, wi) cos(theta_i), for cos(theta_o) = mu: the
//                         fraction of light from wo that the coating reflects;
//                         1 - rho_s is what reaches the base (Mitsuba's external transmittance);
//   internal reflectance  R_int(alpha, eta) = 2 integral_0^1 rho_s(mu, alpha, 1/eta) mu dmu:
//                         the fraction of diffuse light from the base that the coating sends
//                         back inside (total internal reflection included).
//
// Table domain (shaders/shared/bsdf_layout.h): mu in [0, 1] (33 nodes), sqrt(alpha) in
// [0.01, 1] (16 nodes), eta in [1, 3] (17 nodes); lookups interpolate (tri)linearly and clamp
// arguments outside the domain (alpha > 1, eta > 3 or eta < 1 use the nearest edge). The
// lookups are the shared ones (shaders/shared/bsdf/rough_coating.h) that the compute shaders
// run on the uploaded table; this file defines their C++ accessor pg_shared::pgRoughCoatingTable.
// The table is built on first use (thread-safe, ~0.1 s) by deterministic stratified quadrature
// over the visible normals.
#pragma once

#include <span>

#include "scenes/scene.h"

namespace pg {

// Interpolated rho_s(cosTheta, alpha, eta) in [0, 1].
float roughCoatingReflectance(float cosTheta, float alpha, float eta,
                              MicrofacetDistribution distribution = MicrofacetDistribution::Ggx);

// Interpolated R_int(alpha, eta) in [0, 1].
float roughCoatingInternalReflectance(
    float alpha, float eta, MicrofacetDistribution distribution = MicrofacetDistribution::Ggx);

// The whole table as the shaders read it (PG_ROUGH_COATING_TABLE_SIZE floats in the layout of
// shaders/shared/bsdf_layout.h): upload it as is to the buffer at PG_BINDING_ROUGH_COATING_TABLE.
std::span<const float> roughCoatingTableData();

// One distribution's raw tables as two arrays (views into roughCoatingTableData()).
struct RoughCoatingTableView {
    const float* reflectance;          // [eta][sqrtAlpha][cosine], cosine fastest
    const float* internalReflectance;  // [eta][sqrtAlpha]
    int cosineNodes, sqrtAlphaNodes, etaNodes;
    float sqrtAlphaMin, sqrtAlphaMax, etaMin, etaMax;  // node ranges (cosine: [0, 1])
};
RoughCoatingTableView roughCoatingTableView(
    MicrofacetDistribution distribution = MicrofacetDistribution::Ggx);

// Direct quadrature of rho_s with strataPerAxis^2 visible-normal strata (what the table
// stores; exposed for tests). cosTheta in (0, 1], alpha > 0, eta > 0 (eta < 1: from inside).
float integrateRoughCoatingReflectance(
    float cosTheta, float alpha, float eta, int strataPerAxis,
    MicrofacetDistribution distribution = MicrofacetDistribution::Ggx);

// Direct quadrature of R_int (exposed for tests).
float integrateRoughCoatingInternalReflectance(
    float alpha, float eta, int strataPerAxis,
    MicrofacetDistribution distribution = MicrofacetDistribution::Ggx);

}  // namespace pg
