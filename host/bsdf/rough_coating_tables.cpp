#include "host/bsdf/rough_coating_tables.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/glm.hpp>
#include <vector>

#include "host/bsdf/bsdf_math.h"
#include "host/bsdf/fresnel.h"
#include "host/bsdf/microfacet_ggx.h"

namespace pg {
namespace {

constexpr int kCosineNodes = 33;
constexpr int kSqrtAlphaNodes = 16;
constexpr int kEtaNodes = 17;
constexpr float kSqrtAlphaMin = 0.01f, kSqrtAlphaMax = 1.0f;
constexpr float kEtaMin = 1.0f, kEtaMax = 3.0f;
constexpr int kTableStrata = 12;          // visible-normal strata per axis when building
constexpr int kInternalCosineNodes = 64;  // midpoint nodes in mu for R_int
// Smallest cos(theta_o) integrated; the reflectance is continuous at grazing incidence.
constexpr float kMinCosine = 1e-3f;

float sqrtAlphaNode(int i) {
    return kSqrtAlphaMin + (kSqrtAlphaMax - kSqrtAlphaMin) * float(i) / float(kSqrtAlphaNodes - 1);
}
float etaNode(int i) { return kEtaMin + (kEtaMax - kEtaMin) * float(i) / float(kEtaNodes - 1); }
float cosineNode(int i) { return float(i) / float(kCosineNodes - 1); }

float linearInterpolate(float a, float b, float t) { return a + (b - a) * t; }

// Flat indices into the two tables (the layout RoughCoatingTableView documents).
int reflectanceIndex(int eta, int sqrtAlpha, int cosine) {
    return (eta * kSqrtAlphaNodes + sqrtAlpha) * kCosineNodes + cosine;
}
int internalIndex(int eta, int sqrtAlpha) { return eta * kSqrtAlphaNodes + sqrtAlpha; }

struct CoatingTables {
    std::vector<float> reflectance;          // [eta][sqrtAlpha][cosine]
    std::vector<float> internalReflectance;  // [eta][sqrtAlpha]
};

CoatingTables buildTables() {
    CoatingTables tables;
    tables.reflectance.resize(size_t(kEtaNodes) * kSqrtAlphaNodes * kCosineNodes);
    tables.internalReflectance.resize(size_t(kEtaNodes) * kSqrtAlphaNodes);
    for (int e = 0; e < kEtaNodes; ++e) {
        for (int a = 0; a < kSqrtAlphaNodes; ++a) {
            const float alpha = sqr(sqrtAlphaNode(a));
            for (int c = 0; c < kCosineNodes; ++c) {
                tables.reflectance[size_t(reflectanceIndex(e, a, c))] =
                    integrateRoughCoatingReflectance(cosineNode(c), alpha, etaNode(e),
                                                     kTableStrata);
            }
            tables.internalReflectance[size_t(internalIndex(e, a))] =
                integrateRoughCoatingInternalReflectance(alpha, etaNode(e), kTableStrata);
        }
    }
    return tables;
}

const CoatingTables& coatingTables() {
    static const CoatingTables tables = buildTables();
    return tables;
}

// Position of x on a uniform grid of `count` nodes over [lo, hi]: lower node and fraction.
void gridCoordinate(float x, float lo, float hi, int count, int* index, float* fraction) {
    float t = (x - lo) / (hi - lo) * float(count - 1);
    if (!(t > 0.0f)) t = 0.0f;  // also catches NaN
    t = std::min(t, float(count - 1));
    int i = std::min(int(t), count - 2);
    *index = i;
    *fraction = t - float(i);
}

}  // namespace

float integrateRoughCoatingReflectance(float cosTheta, float alpha, float eta, int strataPerAxis) {
    const float mu = std::clamp(cosTheta, kMinCosine, 1.0f);
    const glm::vec3 wo(safeSqrt(1.0f - mu * mu), 0.0f, mu);
    const GgxRoughness roughness{std::max(alpha, kMinGgxAlpha), std::max(alpha, kMinGgxAlpha)};
    const float maskingO = ggxMasking(wo, roughness);
    if (!(maskingO > 0.0f)) return 0.0f;
    // rho_s = E_{wm ~ D_wo}[F(wo . wm) G2(wo, wi) / G1(wo)], wi = reflect(wo, wm).
    double sum = 0.0;
    for (int i = 0; i < strataPerAxis; ++i) {
        for (int j = 0; j < strataPerAxis; ++j) {
            const glm::vec2 u((float(i) + 0.5f) / float(strataPerAxis),
                              (float(j) + 0.5f) / float(strataPerAxis));
            const glm::vec3 wm = ggxSampleVisibleNormal(wo, u, roughness);
            const glm::vec3 wi = reflectAboutNormal(wo, wm);
            if (wi.z <= 0.0f) continue;
            const float fresnel = fresnelDielectric(glm::dot(wo, wm), eta);
            sum += double(fresnel * ggxMaskingShadowing(wo, wi, roughness) / maskingO);
        }
    }
    return float(sum / double(strataPerAxis * strataPerAxis));
}

float integrateRoughCoatingInternalReflectance(float alpha, float eta, int strataPerAxis) {
    // 2 integral_0^1 rho_s(mu, alpha, 1/eta) mu dmu, midpoint rule in mu.
    double sum = 0.0;
    for (int c = 0; c < kInternalCosineNodes; ++c) {
        const float mu = (float(c) + 0.5f) / float(kInternalCosineNodes);
        sum += double(mu * integrateRoughCoatingReflectance(mu, alpha, 1.0f / eta, strataPerAxis));
    }
    return float(2.0 * sum / double(kInternalCosineNodes));
}

RoughCoatingTableView roughCoatingTableView() {
    const CoatingTables& tables = coatingTables();
    return RoughCoatingTableView{tables.reflectance.data(),
                                 tables.internalReflectance.data(),
                                 kCosineNodes,
                                 kSqrtAlphaNodes,
                                 kEtaNodes,
                                 kSqrtAlphaMin,
                                 kSqrtAlphaMax,
                                 kEtaMin,
                                 kEtaMax};
}

float roughCoatingReflectance(float cosTheta, float alpha, float eta) {
    const float* table = coatingTables().reflectance.data();
    int e, a, c;
    float fe, fa, fc;
    gridCoordinate(eta, kEtaMin, kEtaMax, kEtaNodes, &e, &fe);
    gridCoordinate(std::sqrt(std::max(alpha, 0.0f)), kSqrtAlphaMin, kSqrtAlphaMax, kSqrtAlphaNodes,
                   &a, &fa);
    gridCoordinate(cosTheta, 0.0f, 1.0f, kCosineNodes, &c, &fc);
    const float v00 = linearInterpolate(table[reflectanceIndex(e, a, c)],
                                        table[reflectanceIndex(e, a, c + 1)], fc);
    const float v01 = linearInterpolate(table[reflectanceIndex(e, a + 1, c)],
                                        table[reflectanceIndex(e, a + 1, c + 1)], fc);
    const float v10 = linearInterpolate(table[reflectanceIndex(e + 1, a, c)],
                                        table[reflectanceIndex(e + 1, a, c + 1)], fc);
    const float v11 = linearInterpolate(table[reflectanceIndex(e + 1, a + 1, c)],
                                        table[reflectanceIndex(e + 1, a + 1, c + 1)], fc);
    const float value =
        linearInterpolate(linearInterpolate(v00, v01, fa), linearInterpolate(v10, v11, fa), fe);
    return std::clamp(value, 0.0f, 1.0f);
}

float roughCoatingInternalReflectance(float alpha, float eta) {
    const float* table = coatingTables().internalReflectance.data();
    int e, a;
    float fe, fa;
    gridCoordinate(eta, kEtaMin, kEtaMax, kEtaNodes, &e, &fe);
    gridCoordinate(std::sqrt(std::max(alpha, 0.0f)), kSqrtAlphaMin, kSqrtAlphaMax, kSqrtAlphaNodes,
                   &a, &fa);
    const float low =
        linearInterpolate(table[internalIndex(e, a)], table[internalIndex(e, a + 1)], fa);
    const float high =
        linearInterpolate(table[internalIndex(e + 1, a)], table[internalIndex(e + 1, a + 1)], fa);
    return std::clamp(linearInterpolate(low, high, fe), 0.0f, 1.0f);
}

}  // namespace pg
