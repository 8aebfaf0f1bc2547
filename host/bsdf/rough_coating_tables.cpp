#include "host/bsdf/rough_coating_tables.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <vector>

#include "host/bsdf/bsdf_math.h"
#include "host/bsdf/fresnel.h"
#include "host/bsdf/microfacet.h"
#include "shaders/shared/bsdf/rough_coating.h"
#include "shaders/shared/bsdf_layout.h"

namespace pg {
namespace {

constexpr int kCosineNodes = PG_ROUGH_COATING_COSINE_NODES;
constexpr int kSqrtAlphaNodes = PG_ROUGH_COATING_SQRT_ALPHA_NODES;
constexpr int kEtaNodes = PG_ROUGH_COATING_ETA_NODES;
constexpr float kSqrtAlphaMin = PG_ROUGH_COATING_SQRT_ALPHA_MIN;
constexpr float kSqrtAlphaMax = PG_ROUGH_COATING_SQRT_ALPHA_MAX;
constexpr float kEtaMin = PG_ROUGH_COATING_ETA_MIN, kEtaMax = PG_ROUGH_COATING_ETA_MAX;
constexpr int kTableStrata = 12;          // visible-normal strata per axis when building
constexpr int kInternalCosineNodes = 64;  // midpoint nodes in mu for R_int
// Smallest cos(theta_o) integrated; the reflectance is continuous at grazing incidence.
constexpr float kMinCosine = 1e-3f;

float sqrtAlphaNode(int i) {
    return kSqrtAlphaMin + (kSqrtAlphaMax - kSqrtAlphaMin) * float(i) / float(kSqrtAlphaNodes - 1);
}
float etaNode(int i) { return kEtaMin + (kEtaMax - kEtaMin) * float(i) / float(kEtaNodes - 1); }
float cosineNode(int i) { return float(i) / float(kCosineNodes - 1); }

// Flat indices into the table (the layout of shaders/shared/bsdf_layout.h).
size_t blockOffset(MicrofacetDistribution distribution) {
    return size_t(pg_shared::pgRoughCoatingBlock(uint32_t(distribution)));
}
size_t reflectanceIndex(MicrofacetDistribution distribution, int eta, int sqrtAlpha, int cosine) {
    return blockOffset(distribution) +
           size_t((eta * kSqrtAlphaNodes + sqrtAlpha) * kCosineNodes + cosine);
}
size_t internalIndex(MicrofacetDistribution distribution, int eta, int sqrtAlpha) {
    return blockOffset(distribution) +
           size_t(PG_ROUGH_COATING_INTERNAL_OFFSET + eta * kSqrtAlphaNodes + sqrtAlpha);
}

std::vector<float> buildTable() {
    std::vector<float> table(PG_ROUGH_COATING_TABLE_SIZE);
    for (MicrofacetDistribution distribution :
         {MicrofacetDistribution::Ggx, MicrofacetDistribution::Beckmann}) {
        for (int e = 0; e < kEtaNodes; ++e) {
            for (int a = 0; a < kSqrtAlphaNodes; ++a) {
                const float alpha = sqr(sqrtAlphaNode(a));
                for (int c = 0; c < kCosineNodes; ++c) {
                    table[reflectanceIndex(distribution, e, a, c)] =
                        integrateRoughCoatingReflectance(cosineNode(c), alpha, etaNode(e),
                                                         kTableStrata, distribution);
                }
                table[internalIndex(distribution, e, a)] = integrateRoughCoatingInternalReflectance(
                    alpha, etaNode(e), kTableStrata, distribution);
            }
        }
    }
    return table;
}

const std::vector<float>& coatingTable() {
    static const std::vector<float> table = buildTable();
    return table;
}

}  // namespace

float integrateRoughCoatingReflectance(float cosTheta, float alpha, float eta, int strataPerAxis,
                                       MicrofacetDistribution distribution) {
    const float mu = std::clamp(cosTheta, kMinCosine, 1.0f);
    const glm::vec3 wo(safeSqrt(1.0f - mu * mu), 0.0f, mu);
    const MicrofacetRoughness roughness{std::max(alpha, kMinGgxAlpha),
                                        std::max(alpha, kMinGgxAlpha), uint32_t(distribution)};
    const float maskingO = microfacetMasking(wo, roughness);
    if (!(maskingO > 0.0f)) return 0.0f;
    // rho_s = E_{wm ~ D_wo}[F(wo . wm) G(wo, wi, wm) / G1(wo)], wi = reflect(wo, wm), with the
    // BSDF's separable G = G1'(wo, wm) G1'(wi, wm) and the visible normals' exact G1(wo): the
    // weight is F G1'(wi, wm) G1'(wo, wm) / G1(wo), F G1'(wi, wm) exactly for GGX (G1' = G1,
    // the same bits) and within the rational fit's 0.31 % of it for Beckmann.
    double sum = 0.0;
    for (int i = 0; i < strataPerAxis; ++i) {
        for (int j = 0; j < strataPerAxis; ++j) {
            const glm::vec2 u((float(i) + 0.5f) / float(strataPerAxis),
                              (float(j) + 0.5f) / float(strataPerAxis));
            const glm::vec3 wm = microfacetSampleVisibleNormal(wo, u, roughness);
            const glm::vec3 wi = reflectAboutNormal(wo, wm);
            if (wi.z <= 0.0f) continue;
            const float fresnel = fresnelDielectric(glm::dot(wo, wm), eta);
            sum += double(fresnel * (microfacetSmithG1(wo, wm, roughness) / maskingO) *
                          microfacetSmithG1(wi, wm, roughness));
        }
    }
    return float(sum / double(strataPerAxis * strataPerAxis));
}

float integrateRoughCoatingInternalReflectance(float alpha, float eta, int strataPerAxis,
                                               MicrofacetDistribution distribution) {
    // 2 integral_0^1 rho_s(mu, alpha, 1/eta) mu dmu, midpoint rule in mu.
    double sum = 0.0;
    for (int c = 0; c < kInternalCosineNodes; ++c) {
        const float mu = (float(c) + 0.5f) / float(kInternalCosineNodes);
        sum += double(mu * integrateRoughCoatingReflectance(mu, alpha, 1.0f / eta, strataPerAxis,
                                                            distribution));
    }
    return float(2.0 * sum / double(kInternalCosineNodes));
}

std::span<const float> roughCoatingTableData() { return coatingTable(); }

RoughCoatingTableView roughCoatingTableView(MicrofacetDistribution distribution) {
    const float* table = coatingTable().data() + blockOffset(distribution);
    return RoughCoatingTableView{table,
                                 table + PG_ROUGH_COATING_INTERNAL_OFFSET,
                                 kCosineNodes,
                                 kSqrtAlphaNodes,
                                 kEtaNodes,
                                 kSqrtAlphaMin,
                                 kSqrtAlphaMax,
                                 kEtaMin,
                                 kEtaMax};
}

float roughCoatingReflectance(float cosTheta, float alpha, float eta,
                              MicrofacetDistribution distribution) {
    return pg_shared::pgRoughCoatingReflectance(cosTheta, alpha, eta, uint32_t(distribution));
}

float roughCoatingInternalReflectance(float alpha, float eta, MicrofacetDistribution distribution) {
    return pg_shared::pgRoughCoatingInternalReflectance(alpha, eta, uint32_t(distribution));
}

}  // namespace pg

// The C++ accessor of the shared lookups (shaders/shared/bsdf/rough_coating.h).
float pg_shared::pgRoughCoatingTable(uint index) { return pg::coatingTable()[index]; }
