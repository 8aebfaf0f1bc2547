// The masking-shadowing of the rough BSDFs pinned against values computed here, independently of
// the shared code: Smith's G1 as Mitsuba 0.6 and Mitsuba 3 evaluate it (smith_g1 in
// src/bsdfs/microfacet.h and include/mitsuba/render/microfacet.h: GGX 2 / (1 + sqrt(1 + alpha^2
// tan^2 theta)), Beckmann Walter et al.'s rational fit in a = 1 / (alpha tan theta), 0 when
// (v . m) cos(v) <= 0), their separable G = G1(wo) G1(wi), and the directional albedo of the
// rough conductor with F = 1, which must equal a quadrature of D G1(o) G1(i) (o . h) / cos_o.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>

#include "bsdf_test_support.h"
#include "host/bsdf/fresnel.h"
#include "host/bsdf/microfacet.h"

namespace pg::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Mitsuba's smith_g1 in double, for a direction at polar angle theta (wm = +z faces it) with
// projected roughness alphaProjected.
double mitsubaG1(MicrofacetDistribution distribution, double theta, double alphaProjected) {
    const double tanTheta = std::abs(std::tan(theta));
    if (tanTheta == 0.0) return 1.0;  // perpendicular incidence
    if (distribution == MicrofacetDistribution::Ggx) {
        const double root = alphaProjected * tanTheta;
        return 2.0 / (1.0 + std::sqrt(1.0 + root * root));
    }
    const double a = 1.0 / (alphaProjected * tanTheta);
    if (a >= 1.6) return 1.0;
    return (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a);
}

// The exact Beckmann G1 = 1 / (1 + Lambda) (Walter et al. 2007), in double.
double exactBeckmannG1(double theta, double alpha) {
    const double a = 1.0 / (alpha * std::tan(theta));
    const double lambda = 0.5 * (std::erf(a) - 1.0) + std::exp(-a * a) / (2.0 * a * std::sqrt(kPi));
    return 1.0 / (1.0 + lambda);
}

const char* nameOf(MicrofacetDistribution d) {
    return d == MicrofacetDistribution::Beckmann ? "beckmann" : "ggx";
}

constexpr MicrofacetDistribution kDistributions[] = {MicrofacetDistribution::Ggx,
                                                     MicrofacetDistribution::Beckmann};

TEST(MicrofacetMasking, SmithG1IsMitsubasAtManyAnglesAndRoughnesses) {
    const glm::vec3 up(0.0f, 0.0f, 1.0f);
    for (MicrofacetDistribution distribution : kDistributions) {
        for (glm::vec2 alpha : {glm::vec2(0.02f), glm::vec2(0.1f), glm::vec2(0.3f), glm::vec2(0.6f),
                                glm::vec2(1.5f), glm::vec2(0.1f, 0.7f)}) {
            const MicrofacetRoughness r = makeRoughness(alpha.x, alpha.y, distribution);
            for (float theta : {0.0f, 0.05f, 0.3f, 0.7f, 1.0f, 1.25f, 1.45f, 1.55f, 1.5707f}) {
                for (float phi : {0.0f, 0.6f, 2.0f}) {
                    const glm::vec3 w = directionFromAngles(theta, phi);
                    // Mitsuba 3's projected roughness: sqrt(cos^2 phi ax^2 + sin^2 phi ay^2).
                    const double projected = std::sqrt(std::pow(std::cos(phi) * alpha.x, 2.0) +
                                                       std::pow(std::sin(phi) * alpha.y, 2.0));
                    const double expected = mitsubaG1(distribution, theta, projected);
                    const float g1 = microfacetSmithG1(w, up, r);
                    EXPECT_NEAR(g1, expected, 2e-6 + 2e-6 * expected)
                        << nameOf(distribution) << " alpha " << alpha.x << "," << alpha.y
                        << " theta " << theta << " phi " << phi;
                    // Seen from below, a microfacet of the upper side shows its front to -w:
                    // G1(-w, -up) is G1(w, up) (Mitsuba's orientation rule uses the sign of
                    // (v . m) cos(v), not of cos(v)).
                    EXPECT_EQ(microfacetSmithG1(-w, up, r), g1);
                }
            }
        }
        const MicrofacetRoughness r = makeRoughness(0.3f, 0.3f, distribution);
        // Normal incidence: no masking; exactly grazing: all masked.
        EXPECT_EQ(microfacetSmithG1(up, up, r), 1.0f);
        EXPECT_EQ(microfacetSmithG1(glm::vec3(1, 0, 0), glm::normalize(glm::vec3(1, 0, 1)), r),
                  0.0f);
        // The back of the microfacet is never seen: (v . m) cos(v) <= 0 gives 0, from either
        // side of the surface.
        const glm::vec3 w = directionFromAngles(1.2f, 0.0f);
        const glm::vec3 away = glm::normalize(glm::vec3(-1.0f, 0.0f, 0.2f));
        ASSERT_LT(glm::dot(w, away), 0.0f);
        EXPECT_EQ(microfacetSmithG1(w, away, r), 0.0f);
        const glm::vec3 below(w.x, w.y, -w.z), tilted = glm::normalize(glm::vec3(w.x, w.y, 0.05f));
        ASSERT_GT(glm::dot(below, tilted), 0.0f);
        EXPECT_EQ(microfacetSmithG1(below, tilted, r), 0.0f);
        EXPECT_GT(microfacetSmithG1(w, tilted, r), 0.0f);
        EXPECT_EQ(microfacetMaskingShadowing(w, up, away, r), 0.0f);
        EXPECT_EQ(microfacetMaskingShadowing(up, w, away, r), 0.0f);
    }
    // Beckmann: 1 from a = 1.6 on (here tan theta = 1 / (1.7 alpha)), continuous below it.
    const MicrofacetRoughness beckmann =
        makeRoughness(0.2f, 0.2f, MicrofacetDistribution::Beckmann);
    EXPECT_EQ(microfacetSmithG1(directionFromAngles(std::atan(1.0f / (1.7f * 0.2f)), 0.0f),
                                glm::vec3(0, 0, 1), beckmann),
              1.0f);
    EXPECT_NEAR(microfacetSmithG1(directionFromAngles(std::atan(1.0f / (1.599f * 0.2f)), 0.0f),
                                  glm::vec3(0, 0, 1), beckmann),
                1.0f, 1e-4f);
}

TEST(MicrofacetMasking, BeckmannFitStaysWithinMitsubasQuotedErrorOfTheExactG1) {
    // Mitsuba quotes < 0.35 % relative error for the rational G1; the exact G1 is what the
    // visible normals are sampled with (microfacetMasking).
    const glm::vec3 up(0.0f, 0.0f, 1.0f);
    double worst = 0.0;
    for (float alpha : {0.05f, 0.3f, 1.0f}) {
        const MicrofacetRoughness r = makeRoughness(alpha, alpha, MicrofacetDistribution::Beckmann);
        for (int i = 1; i < 200; ++i) {
            const float theta = 1.5707f * float(i) / 200.0f;
            const glm::vec3 w = directionFromAngles(theta, 0.3f);
            const double exact = exactBeckmannG1(theta, alpha);
            EXPECT_NEAR(microfacetMasking(w, r), exact, 2e-6) << alpha << " " << theta;
            const double relative = std::abs(microfacetSmithG1(w, up, r) / exact - 1.0);
            worst = std::max(worst, relative);
            EXPECT_LT(relative, 3.5e-3) << alpha << " " << theta;
        }
    }
    std::printf("[ masking  ] Beckmann rational G1 vs exact: worst relative error %.5f\n", worst);
}

TEST(MicrofacetMasking, SeparableGIsTheProductOfTheTwoG1AndTheFusedTermsAgree) {
    for (MicrofacetDistribution distribution : kDistributions) {
        const MicrofacetRoughness r = makeRoughness(0.2f, 0.6f, distribution);
        const glm::vec3 wo = directionFromAngles(1.1f, 0.3f), wi = directionFromAngles(0.4f, 2.5f);
        const glm::vec3 wm = glm::normalize(wo + wi);
        const float g = microfacetMaskingShadowing(wo, wi, wm, r);
        EXPECT_EQ(g, microfacetSmithG1(wo, wm, r) * microfacetSmithG1(wi, wm, r));
        EXPECT_EQ(g, microfacetMaskingShadowing(wi, wo, wm, r));
        // The separable G never keeps more than the height-correlated one; with the exact G1
        // (GGX) it keeps less wherever both directions are masked.
        const float correlated = 1.0f / (1.0f + microfacetLambda(wo, r) + microfacetLambda(wi, r));
        if (distribution == MicrofacetDistribution::Ggx) {
            EXPECT_LT(g, correlated);
        }
        const pg_shared::MicrofacetTerms terms = pg_shared::pgMicrofacetTerms(wo, wi, wm, r);
        EXPECT_EQ(terms.maskingShadowing, g);
        EXPECT_EQ(terms.distribution, microfacetDistribution(wm, r));
        EXPECT_EQ(pg_shared::pgMicrofacetVisibleNormalPdfFromTerms(wo, wm, terms, r),
                  microfacetVisibleNormalPdf(wo, wm, r));
        // Refraction geometry: wi below, wm the generalized half vector on the upper side.
        const glm::vec3 below = directionFromAngles(2.6f, 3.5f);
        const glm::vec3 wt = glm::normalize(-(below * 1.5f + wo));
        ASSERT_GT(wt.z, 0.0f);
        EXPECT_EQ(microfacetMaskingShadowing(wo, below, wt, r),
                  microfacetSmithG1(wo, wt, r) * microfacetSmithG1(below, wt, r));
    }
}

// Directional albedo of an isotropic rough conductor with F = 1 seen from cos(theta_o) = muO:
// int D(h) G(o, i, h) (o . h) / muO dw_h over the half vectors whose mirror direction i is above
// the surface, G = G1(o) G1(i) of Mitsuba (mitsubaG1), or the height-correlated
// 1 / (1 + Lambda(o) + Lambda(i)) for comparison (GGX only). Midpoint rule in theta_h and phi_h.
double conductorAlbedo(MicrofacetDistribution distribution, double muO, double alpha,
                       bool heightCorrelated = false) {
    const double a2 = alpha * alpha;
    auto distributionAt = [&](double cosH) {
        const double c2 = cosH * cosH;
        if (distribution == MicrofacetDistribution::Beckmann)
            return std::exp(-(1.0 - c2) / (c2 * a2)) / (kPi * a2 * c2 * c2);
        const double d = (a2 - 1.0) * c2 + 1.0;
        return a2 / (kPi * d * d);
    };
    auto lambdaGgx = [&](double cosTheta) {
        const double tan2 = (1.0 - cosTheta * cosTheta) / (cosTheta * cosTheta);
        return 0.5 * (std::sqrt(1.0 + a2 * tan2) - 1.0);
    };
    const glm::dvec3 o(std::sqrt(1.0 - muO * muO), 0.0, muO);
    const double g1O = mitsubaG1(distribution, std::acos(muO), alpha);
    const int thetaSteps = 1500, phiSteps = 256;
    double sum = 0.0;
    for (int t = 0; t < thetaSteps; ++t) {
        const double thetaH = (t + 0.5) / thetaSteps * 0.5 * kPi;
        const double cosH = std::cos(thetaH), sinH = std::sin(thetaH);
        const double d = distributionAt(cosH);
        for (int p = 0; p < phiSteps; ++p) {
            const double phi = (p + 0.5) / phiSteps * 2.0 * kPi;
            const glm::dvec3 h(sinH * std::cos(phi), sinH * std::sin(phi), cosH);
            const double oDotH = glm::dot(o, h);
            if (oDotH <= 0.0) continue;
            const double iz = 2.0 * oDotH * h.z - o.z;
            if (iz <= 0.0) continue;
            const double g = heightCorrelated ? 1.0 / (1.0 + lambdaGgx(muO) + lambdaGgx(iz))
                                              : g1O * mitsubaG1(distribution, std::acos(iz), alpha);
            sum += d * g * oDotH / muO * sinH;
        }
    }
    return sum * (0.5 * kPi / thetaSteps) * (2.0 * kPi / phiSteps);
}

TEST(MicrofacetMasking, RoughConductorAlbedoIsTheQuadratureOfTheSeparableG) {
    // Stratified sampling through bsdfSample (visible normals): E[f cos / pdf] on a 384^2 grid
    // of strata, against the quadrature above. F = 1 (material "none": eta 0, k 1).
    const int strata = 384;
    for (MicrofacetDistribution distribution : kDistributions) {
        for (float alpha : {0.1f, 0.3f, 0.6f}) {
            BsdfParams metal = conductorParams(true, alpha, alpha, Rgb(0.0f), Rgb(1.0f));
            metal.distribution = distribution;
            for (float mu : {0.1f, 0.3f, 0.5f, 0.9f}) {
                const glm::vec3 wo = directionFromCosine(mu, 0.0f);
                double sum = 0.0;
                for (int i = 0; i < strata; ++i) {
                    for (int j = 0; j < strata; ++j) {
                        const glm::vec2 u((float(i) + 0.5f) / float(strata),
                                          (float(j) + 0.5f) / float(strata));
                        BsdfSample s;
                        if (!bsdfSample(metal, wo, 0.5f, u, &s)) continue;
                        sum += double(s.f.x) * double(s.wi.z) / double(s.pdf);
                    }
                }
                const double sampled = sum / double(strata * strata);
                const double expected = conductorAlbedo(distribution, double(wo.z), alpha);
                std::printf(
                    "[ masking  ] roughconductor %-8s alpha %.1f mu %.1f: sampled %.5f "
                    "quadrature %.5f\n",
                    nameOf(distribution), alpha, mu, sampled, expected);
                EXPECT_NEAR(sampled, expected, 5e-4)
                    << nameOf(distribution) << " alpha " << alpha << " mu " << mu;
            }
        }
    }
    // The check can tell the two G apart: at grazing views they differ by far more than 5e-4.
    EXPECT_GT(conductorAlbedo(MicrofacetDistribution::Ggx, 0.1, 0.6, true) -
                  conductorAlbedo(MicrofacetDistribution::Ggx, 0.1, 0.6),
              0.05);
}

TEST(MicrofacetMasking, GgxSampleWeightIsFresnelTimesTheLightsG1) {
    // Mitsuba's closed form of a visible-normal sample's weight, F(wo . m) G1(wi, m): f cos / pdf
    // of a sample equals it for GGX, whose G1 is also the sampler's, and f and pdf are those of
    // eval and pdf at the sampled direction.
    const Rgb eta(0.143f, 0.374f, 1.442f), k(3.983f, 2.385f, 1.603f);  // Au: coloured F
    const BsdfParams metal = conductorParams(true, 0.3f, 0.15f, eta, k);
    const MicrofacetRoughness r = makeRoughness(0.3f, 0.15f, MicrofacetDistribution::Ggx);
    TestRandom random(23);
    int produced = 0;
    for (int i = 0; i < 2000; ++i) {
        const glm::vec3 wo = directionFromCosine(0.05f + 0.95f * random.uniform(),
                                                 2.0f * kTestPi * random.uniform());
        BsdfSample s;
        if (!bsdfSample(metal, wo, 0.5f, random.uniform2(), &s)) continue;
        ++produced;
        const glm::vec3 wm = glm::normalize(wo + s.wi);
        const Rgb weight = s.f * (s.wi.z / s.pdf);
        const Rgb closedForm =
            fresnelConductorRgb(glm::dot(wo, wm), eta, k) * microfacetSmithG1(s.wi, wm, r);
        const Rgb evaluated = bsdfEval(metal, wo, s.wi) * (s.wi.z / bsdfPdf(metal, wo, s.wi));
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(weight[c], closedForm[c], 2e-5f) << i << " " << c;
            EXPECT_NEAR(weight[c], evaluated[c], 1e-5f * evaluated[c]) << i << " " << c;
        }
    }
    EXPECT_GT(produced, 1800);
}

}  // namespace
}  // namespace pg::test
