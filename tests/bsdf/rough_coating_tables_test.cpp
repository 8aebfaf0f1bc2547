// The rough plastic's tabulated coating terms against direct quadrature and smooth limits.
#include <cmath>

#include <gtest/gtest.h>

#include "host/bsdf/fresnel.h"
#include "host/bsdf/rough_coating_tables.h"

namespace pg {
namespace {

TEST(RoughCoatingTables, InterpolationMatchesDirectQuadrature) {
    for (float eta : {1.3f, 1.5f, 2.1f})
        for (float alpha : {0.02f, 0.15f, 0.6f})
            for (float mu : {0.05f, 0.3f, 0.77f, 1.0f}) {
                const float direct = integrateRoughCoatingReflectance(mu, alpha, eta, 24);
                EXPECT_NEAR(roughCoatingReflectance(mu, alpha, eta), direct, 0.01f + 0.03f * direct)
                    << eta << " " << alpha << " " << mu;
            }
}

TEST(RoughCoatingTables, SmoothLimitIsTheFresnelReflectance) {
    // As alpha -> 0 the coating reflectance becomes F(mu), and R_int becomes Fdr(1/eta).
    for (float mu : {0.2f, 0.5f, 1.0f})
        EXPECT_NEAR(integrateRoughCoatingReflectance(mu, 1e-4f, 1.5f, 16), fresnelDielectric(mu, 1.5f), 2e-3f);
    EXPECT_NEAR(integrateRoughCoatingInternalReflectance(1e-4f, 1.5f, 8), fresnelDiffuseReflectance(1.0f / 1.5f),
                5e-3f);
    EXPECT_NEAR(roughCoatingInternalReflectance(1e-4f, 1.5f), fresnelDiffuseReflectance(1.0f / 1.5f), 1e-2f);
}

TEST(RoughCoatingTables, ValuesAreProbabilitiesAndClampOutsideTheDomain) {
    for (float eta : {0.5f, 1.0f, 1.5f, 5.0f})
        for (float alpha : {0.0f, 1e-4f, 0.5f, 3.0f})
            for (float mu : {-1.0f, 0.0f, 0.5f, 1.0f, 2.0f}) {
                const float r = roughCoatingReflectance(mu, alpha, eta);
                EXPECT_TRUE(r >= 0.0f && r <= 1.0f);
                const float internal = roughCoatingInternalReflectance(alpha, eta);
                EXPECT_TRUE(internal >= 0.0f && internal <= 1.0f);
            }
    EXPECT_TRUE(std::isfinite(roughCoatingReflectance(std::nanf(""), 0.1f, 1.5f)));
}

}  // namespace
}  // namespace pg
