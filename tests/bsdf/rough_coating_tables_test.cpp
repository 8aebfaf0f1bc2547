// The rough plastic's tabulated coating terms against direct quadrature and smooth limits.
#include "host/bsdf/rough_coating_tables.h"

#include <gtest/gtest.h>

#include <cmath>

#include "host/bsdf/fresnel.h"
#include "shaders/shared/bsdf/rough_coating.h"
#include "shaders/shared/bsdf_layout.h"

namespace pg {
namespace {

constexpr MicrofacetDistribution kDistributions[] = {MicrofacetDistribution::Ggx,
                                                     MicrofacetDistribution::Beckmann};

TEST(RoughCoatingTables, InterpolationMatchesDirectQuadrature) {
    for (MicrofacetDistribution distribution : kDistributions)
        for (float eta : {1.3f, 1.5f, 2.1f})
            for (float alpha : {0.02f, 0.15f, 0.6f})
                for (float mu : {0.05f, 0.3f, 0.77f, 1.0f}) {
                    const float direct =
                        integrateRoughCoatingReflectance(mu, alpha, eta, 24, distribution);
                    EXPECT_NEAR(roughCoatingReflectance(mu, alpha, eta, distribution), direct,
                                0.01f + 0.03f * direct)
                        << int(distribution) << " " << eta << " " << alpha << " " << mu;
                }
}

TEST(RoughCoatingTables, EachDistributionHasItsOwnTable) {
    // Beckmann has shorter tails than GGX: at grazing incidence and large alpha the coatings
    // reflect measurably different amounts, at normal incidence and small alpha the same.
    const float ggx = integrateRoughCoatingReflectance(0.1f, 0.6f, 1.5f, 24);
    const float beckmann =
        integrateRoughCoatingReflectance(0.1f, 0.6f, 1.5f, 24, MicrofacetDistribution::Beckmann);
    EXPECT_GT(std::abs(ggx - beckmann), 0.01f) << ggx << " " << beckmann;
    EXPECT_NEAR(roughCoatingReflectance(1.0f, 1e-3f, 1.5f),
                roughCoatingReflectance(1.0f, 1e-3f, 1.5f, MicrofacetDistribution::Beckmann),
                1e-3f);
    EXPECT_NE(roughCoatingInternalReflectance(0.6f, 1.5f),
              roughCoatingInternalReflectance(0.6f, 1.5f, MicrofacetDistribution::Beckmann));
}

TEST(RoughCoatingTables, SmoothLimitIsTheFresnelReflectance) {
    // As alpha -> 0 the coating reflectance becomes F(mu), and R_int becomes Fdr(1/eta).
    for (MicrofacetDistribution distribution : kDistributions)
        for (float mu : {0.2f, 0.5f, 1.0f})
            EXPECT_NEAR(integrateRoughCoatingReflectance(mu, 1e-4f, 1.5f, 16, distribution),
                        fresnelDielectric(mu, 1.5f), 2e-3f);
    EXPECT_NEAR(integrateRoughCoatingInternalReflectance(1e-4f, 1.5f, 8),
                fresnelDiffuseReflectance(1.0f / 1.5f), 5e-3f);
    EXPECT_NEAR(roughCoatingInternalReflectance(1e-4f, 1.5f),
                fresnelDiffuseReflectance(1.0f / 1.5f), 1e-2f);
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

TEST(RoughCoatingTables, ViewExposesTheNodesTheLookupInterpolates) {
    const RoughCoatingTableView view = roughCoatingTableView();
    ASSERT_NE(view.reflectance, nullptr);
    // At a node the lookup returns the stored value: last eta node, last alpha node, mu = 1.
    const int e = view.etaNodes - 1, a = view.sqrtAlphaNodes - 1, c = view.cosineNodes - 1;
    const float stored = view.reflectance[(e * view.sqrtAlphaNodes + a) * view.cosineNodes + c];
    EXPECT_FLOAT_EQ(
        roughCoatingReflectance(1.0f, view.sqrtAlphaMax * view.sqrtAlphaMax, view.etaMax), stored);
    EXPECT_FLOAT_EQ(
        roughCoatingInternalReflectance(view.sqrtAlphaMin * view.sqrtAlphaMin, view.etaMin),
        view.internalReflectance[0]);
}

TEST(RoughCoatingTables, FlatDataIsWhatTheSharedAccessorAndTheViewRead) {
    // The buffer the shaders get (binding PG_BINDING_ROUGH_COATING_TABLE) is the C++ table.
    const std::span<const float> data = roughCoatingTableData();
    ASSERT_EQ(data.size(), size_t(PG_ROUGH_COATING_TABLE_SIZE));
    const RoughCoatingTableView view = roughCoatingTableView();
    EXPECT_EQ(view.reflectance, data.data());
    EXPECT_EQ(view.internalReflectance, data.data() + PG_ROUGH_COATING_INTERNAL_OFFSET);
    const RoughCoatingTableView beckmann = roughCoatingTableView(MicrofacetDistribution::Beckmann);
    EXPECT_EQ(beckmann.reflectance, data.data() + PG_ROUGH_COATING_DISTRIBUTION_STRIDE);
    EXPECT_EQ(beckmann.internalReflectance, data.data() + PG_ROUGH_COATING_DISTRIBUTION_STRIDE +
                                                PG_ROUGH_COATING_INTERNAL_OFFSET);
    EXPECT_EQ(view.cosineNodes * view.sqrtAlphaNodes * view.etaNodes,
              PG_ROUGH_COATING_REFLECTANCE_COUNT);
    for (size_t i = 0; i < data.size(); ++i) {
        ASSERT_EQ(pg_shared::pgRoughCoatingTable(uint32_t(i)), data[i]) << i;
        ASSERT_TRUE(data[i] >= 0.0f && data[i] <= 1.0f) << i;
    }
}

}  // namespace
}  // namespace pg
