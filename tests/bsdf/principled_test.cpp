// Mitsuba 3's principled BSDF (shaders/shared/bsdf/principled.h): its value and density pinned
// against Mitsuba's formulas evaluated here independently in double precision (principled.cpp /
// principledhelpers.h, read in Mitsuba's source), eval / pdf / fused / sample agreement, a
// chi-square test of its sampling, and the limits where the model reduces to a closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <algorithm>
#include <string>
#include <vector>

#include "bsdf/bsdf_test_support.h"
#include "bsdf/chi_square.h"
#include "bsdf/principled_reference.h"
#include "host/bsdf/bsdf.h"

namespace pg::test {
namespace {

using glm::dvec3;

struct PrincipledCase {
    std::string name;
    Rgb baseColor{0.5f};
    float roughness = 0.5f, anisotropic = 0.0f, metallic = 0.0f, specTrans = 0.0f;
    float specTint = 0.0f, sheen = 0.0f, sheenTint = 0.0f, flatness = 0.0f;
    float clearcoat = 0.0f, clearcoatGloss = 0.0f, eta = 1.5f;
    float diffuseRate = 1.0f, specularRate = 1.0f, clearcoatRate = 1.0f;
};

BsdfParams toParams(const PrincipledCase& c) {
    BsdfParams p;
    p.type = MaterialType::Principled;
    p.reflectance = c.baseColor;
    p.eta1 = c.eta;
    p.principled = {c.roughness, c.metallic, c.specTrans, c.specTint, c.sheen, c.sheenTint,
                    c.flatness, c.clearcoat, c.clearcoatGloss, c.diffuseRate, c.specularRate,
                    c.clearcoatRate, 0.0f, 0.0f, 1.0f, 1.0f};
    const float aspect = std::sqrt(1.0f - 0.9f * c.anisotropic);
    p.alphaU = std::max(0.001f, c.roughness * c.roughness / aspect);
    p.alphaV = std::max(0.001f, c.roughness * c.roughness * aspect);
    p.distribution = MicrofacetDistribution::Ggx;
    return p;
}

// ---- Mitsuba's formulas in double (principled_reference.h) -----------------------------------

using namespace principled_reference;

// Mitsuba's eval (value = f |cos wo|) divided by |cos wo|, and its pdf.
void mitsubaReference(const PrincipledCase& c, dvec3 wi, dvec3 wo, dvec3* f, double* pdfOut) {
    *f = dvec3(0.0);
    *pdfOut = 0.0;
    const dvec3 base(c.baseColor);
    const double metallic = c.metallic, specTrans = c.specTrans, eta = c.eta;
    const double brdf = (1 - metallic) * (1 - specTrans), bsdf = (1 - metallic) * specTrans;
    const double cosI = wi.z, cosO = wo.z;
    if (cosI == 0.0) return;
    const bool reflect = cosI * cosO > 0, refract = cosI * cosO < 0, front = cosI > 0;
    if (!front && !(bsdf > 0)) return;  // (Mitsuba's sampler produces nothing there either)
    const double etaPath = front ? eta : 1 / eta;
    const double r2 = double(c.roughness) * c.roughness;
    const double aspect = std::sqrt(1.0 - 0.9 * double(c.anisotropic));
    const double ax = std::max(0.001, r2 / aspect), ay = std::max(0.001, r2 * aspect);
    dvec3 wh = glm::normalize(wi + wo * (reflect ? 1.0 : etaPath));
    if (wh.z < 0) wh = -wh;
    const double F = fresnel(glm::dot(wi, wh), eta);
    const bool reflComp = macMic(wh, wi, wo, cosI, true), refrComp = macMic(wh, wi, wo, cosI, false);
    const double D = ggxD(wh, ax, ay);
    const double G = smithG1(wi, wh, ax, ay) * smithG1(wo, wh, ax, ay);
    dvec3 value(0.0);
    const double lum = luminance(base);
    const dvec3 cTint = lum > 0 ? base / lum : dvec3(1.0);
    if (reflect && reflComp && F > 0) {
        dvec3 Fp;
        if (front) {
            const double cosH = glm::dot(wi, wh);
            const double etaIt = cosH >= 0 ? eta : 1 / eta;
            const double r0 = ((etaIt - 1) / (etaIt + 1)) * ((etaIt - 1) / (etaIt + 1));
            dvec3 schlick(0.0);
            for (int k = 0; k < 3; ++k) {
                schlick[k] = metallic * calcSchlick(base[k], cosH, eta) +
                             (1 - metallic) * c.specTint * calcSchlick(cTint[k] * r0, cosH, eta);
            }
            Fp = dvec3((1 - metallic) * (1 - c.specTint) * F) + schlick;
        } else {
            Fp = dvec3(bsdf * F);
        }
        value += Fp * D * G / (4 * std::abs(cosI));
    }
    if (bsdf > 0 && refract && refrComp && F < 1) {
        const double scale = 1 / (etaPath * etaPath);
        const double hi = glm::dot(wi, wh), ho = glm::dot(wo, wh);
        value += glm::sqrt(base) * bsdf *
                 std::abs(scale * (1 - F) * D * G * etaPath * etaPath * hi * ho /
                          (cosI * (hi + etaPath * ho) * (hi + etaPath * ho)));
    }
    const double ccAlpha = 0.1 + c.clearcoatGloss * (0.001 - 0.1);
    if (c.clearcoat > 0 && reflect && reflComp && front) {
        const double Fcc = calcSchlick(0.04, glm::dot(wi, wh), eta);
        const double Gcc = smithG1(wi, wh, 0.25, 0.25) * smithG1(wo, wh, 0.25, 0.25);
        value += dvec3(c.clearcoat * 0.25 * Fcc * gtr1D(wh, ccAlpha) * Gcc * std::abs(cosO));
    }
    const double cosD = glm::dot(wh, wo);
    if (brdf > 0 && reflect && front) {
        const double Fo = schlickWeight(std::abs(cosO)), Fi = schlickWeight(std::abs(cosI));
        const double fDiff = (1 - 0.5 * Fi) * (1 - 0.5 * Fo);
        const double Rr = 2 * c.roughness * cosD * cosD;
        const double fRetro = Rr * (Fo + Fi + Fo * Fi * (Rr - 1));
        const double Fss90 = Rr / 2;
        const double Fss = (1 + Fo * (Fss90 - 1)) * (1 + Fi * (Fss90 - 1));
        const double fSs = 1.25 * (Fss * (1 / (std::abs(cosO) + std::abs(cosI)) - 0.5) + 0.5);
        const double lobe = (fDiff + fRetro) * (1 - c.flatness) + fSs * c.flatness;
        value += brdf * std::abs(cosO) * base / kPi * lobe;
    }
    if (c.sheen > 0 && reflect && (1 - metallic) > 0 && front) {
        const dvec3 cSheen = dvec3(1.0) * (1.0 - c.sheenTint) + cTint * double(c.sheenTint);
        value += c.sheen * (1 - metallic) * schlickWeight(std::abs(cosD)) * cSheen * std::abs(cosO);
    }
    *f = value / std::abs(cosO);
    // pdf
    double pSR = front ? c.specularRate * (1 - bsdf * (1 - F)) : F;
    double pST = bsdf > 0 ? (front ? c.specularRate * bsdf * (1 - F) : 1 - F) : 0.0;
    double pCC = front ? 0.25 * c.clearcoat * c.clearcoatRate : 0.0;
    double pD = front ? brdf * c.diffuseRate : 0.0;
    const double total = pSR + pST + pCC + pD;
    pSR /= total, pST /= total, pCC /= total, pD /= total;
    const double hi = glm::dot(wi, wh), ho = glm::dot(wo, wh);
    const double dwh = reflect ? std::abs(1 / (4 * ho))
                               : std::abs(etaPath * etaPath * ho / ((hi + etaPath * ho) * (hi + etaPath * ho)));
    const dvec3 wiUp = cosI < 0 ? -wi : wi;
    const double vndf = D * smithG1(wiUp, wh, ax, ay) * std::abs(glm::dot(wiUp, wh)) / wiUp.z;
    double pdf = 0;
    if (reflComp && reflect) pdf += pSR * vndf * dwh + pCC * (wh.z < 0 ? 0 : wh.z * gtr1D(wh, ccAlpha)) * dwh;
    if (reflect) pdf += pD * std::max(wo.z, 0.0) / kPi;
    if (refrComp && refract) pdf += pST * vndf * dwh;
    *pdfOut = pdf;
}

std::vector<PrincipledCase> pinnedCases() {
    std::vector<PrincipledCase> cases;
    cases.push_back({"defaults"});
    PrincipledCase docs{"mitsuba-docs-example", Rgb(1.0f), 0.2f, 0.5f, 0.7f, 0.4f, 0.4f, 0.3f,
                        0.2f, 0.0f, 0.6f, 0.3f, 1.4905f};
    cases.push_back(docs);
    cases.push_back({"tinted-sheen-flat", Rgb(0.8f, 0.3f, 0.1f), 0.7f, 0.0f, 0.2f, 0.0f, 0.8f,
                     1.0f, 0.5f, 0.6f, 0.0f, 0.0f, 1.3f, 0.5f, 2.0f, 1.0f});
    cases.push_back({"glass-like", Rgb(0.9f, 0.95f, 1.0f), 0.3f, 0.0f, 0.0f, 0.9f, 0.0f, 0.0f,
                     0.0f, 0.0f, 0.0f, 0.0f, 1.5f});
    cases.push_back({"clearcoat-aniso", Rgb(0.2f, 0.5f, 0.3f), 0.4f, 0.8f, 0.3f, 0.0f, 0.0f,
                     0.0f, 0.0f, 0.0f, 1.0f, 0.7f, 1.6f, 1.0f, 1.0f, 3.0f});
    cases.push_back({"eta-below-one", Rgb(0.6f), 0.5f, 0.0f, 0.5f, 0.5f, 0.5f, 0.0f, 0.0f, 0.0f,
                     0.0f, 0.0f, 0.8f});
    return cases;
}

std::vector<glm::vec3> outgoingDirections() {
    std::vector<glm::vec3> d;
    for (float theta : {5.0f, 35.0f, 60.0f, 82.0f})
        d.push_back(directionFromAngles(theta * kTestPi / 180.0f, 0.7f));
    d.push_back(directionFromAngles(140.0f * kTestPi / 180.0f, 2.0f));  // from inside
    return d;
}

TEST(Principled, MatchesMitsubasFormulasInDouble) {
    int compared = 0, nonzero = 0;
    for (const PrincipledCase& c : pinnedCases()) {
        const BsdfParams params = toParams(c);
        for (const glm::vec3& wo : outgoingDirections()) {
            for (int t = 0; t < 12; ++t) {
                for (int k = 0; k < 8; ++k) {
                    const float theta = (float(t) + 0.5f) / 12.0f * kTestPi;
                    const glm::vec3 wi = directionFromAngles(theta, float(k) * 0.79f + 0.1f);
                    dvec3 fRef;
                    double pdfRef;
                    mitsubaReference(c, dvec3(wo), dvec3(wi), &fRef, &pdfRef);
                    const Rgb f = bsdfEval(params, wo, wi);
                    const float pdf = bsdfPdf(params, wo, wi);
                    for (int ch = 0; ch < 3; ++ch)
                        EXPECT_NEAR(f[ch], fRef[ch], 2e-4 * std::abs(fRef[ch]) + 1e-6)
                            << c.name << " theta_o " << std::acos(wo.z) << " wi " << wi.x << ","
                            << wi.y << "," << wi.z << " channel " << ch;
                    EXPECT_NEAR(pdf, pdfRef, 2e-4 * pdfRef + 1e-6) << c.name;
                    ++compared;
                    if (fRef.x > 1e-4) ++nonzero;
                }
            }
        }
    }
    EXPECT_GT(nonzero, compared / 3);  // the grid is not all zeros
}

TEST(Principled, EvalPdfFusedAndSampleAgreeBitForBit) {
    TestRandom random(7);
    for (const PrincipledCase& c : pinnedCases()) {
        const BsdfParams params = toParams(c);
        for (const glm::vec3& wo : outgoingDirections()) {
            int produced = 0;
            for (int i = 0; i < 2000; ++i) {
                const glm::vec3 wi = directionFromCosine(2.0f * random.uniform() - 1.0f,
                                                         2.0f * kTestPi * random.uniform());
                float fusedPdf = -1.0f;
                const Rgb fused = bsdfEvalPdf(params, wo, wi, &fusedPdf);
                const Rgb f = bsdfEval(params, wo, wi);
                const float pdf = bsdfPdf(params, wo, wi);
                ASSERT_EQ(std::memcmp(&fused, &f, sizeof(f)), 0) << c.name;
                ASSERT_EQ(std::memcmp(&fusedPdf, &pdf, sizeof(pdf)), 0) << c.name;
                BsdfSample s;
                if (!bsdfSample(params, wo, random.uniform(), random.uniform2(), &s)) continue;
                ++produced;
                EXPECT_EQ(s.flags & BsdfFlags::Specular, 0u);
                const Rgb fs = bsdfEval(params, wo, s.wi);
                ASSERT_EQ(std::memcmp(&fs, &s.f, sizeof(fs)), 0) << c.name;
                ASSERT_EQ(bsdfPdf(params, wo, s.wi), s.pdf) << c.name;
                const bool transmitted = s.wi.z * wo.z < 0.0f;
                EXPECT_EQ(transmitted, (s.flags & BsdfFlags::Transmission) != 0u);
                if (transmitted) {
                    const float etap = wo.z > 0.0f ? params.eta1 : 1.0f / params.eta1;
                    EXPECT_FLOAT_EQ(s.etaScale, etap * etap);
                }
            }
            if (wo.z > 0.0f || c.specTrans > 0.0f) EXPECT_GT(produced, 1000) << c.name;
            else EXPECT_EQ(produced, 0) << c.name;  // black from below without transmission
        }
        EXPECT_EQ(bsdfDeltaSelectionProbability(params, glm::vec3(0, 0, 1)), 0.0f);
        EXPECT_EQ((bsdfFlags(params) & BsdfFlags::Transmission) != 0u, c.specTrans > 0.0f && c.metallic < 1.0f);
    }
}

TEST(Principled, ChiSquareOfItsSampling) {
    std::vector<PrincipledCase> cases = pinnedCases();
    cases.erase(cases.begin() + 5);  // eta < 1 is pinned above; keep the run short
    const double significance = sidakSignificance(0.01, int(cases.size()) * 3);
    uint64_t seed = 99;
    for (const PrincipledCase& c : cases) {
        const BsdfParams params = toParams(c);
        std::vector<float> angles = {20.0f, 65.0f};
        angles.push_back(c.specTrans > 0.0f ? 130.0f : 45.0f);
        for (float thetaO : angles) {
            const glm::vec3 wo = directionFromAngles(thetaO * kTestPi / 180.0f, 0.4f);
            expectBsdfSamplingMatchesItsPdf(params, wo, "principled " + c.name, 400000, ++seed, significance);
        }
    }
}

// Directional albedo sum f |cos| / pdf over stratified samples.
Rgb sampledAlbedo(const BsdfParams& params, glm::vec3 wo, int n = 256) {
    Rgb sum(0.0f);
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            const glm::vec2 u((float(i) + 0.5f) / float(n), (float(j) + 0.5f) / float(n));
            const float uc = (float((i * 7 + j * 13) % n) + 0.5f) / float(n);
            BsdfSample s;
            if (!bsdfSample(params, wo, uc, u, &s)) continue;
            sum += s.f * std::abs(s.wi.z) / s.pdf;
        }
    }
    return sum / float(n * n);
}

TEST(Principled, MetallicLimitIsTheConductorsSchlickFresnel) {
    // metallic 1: brdf = bsdf = 0, F_p = S(base_color): a GGX conductor with Schlick's Fresnel;
    // at roughness 0.1 (alpha 0.01) its albedo is S(base_color) at cos_o, up to G1 ~ 1.
    PrincipledCase c{"metal", Rgb(0.9f, 0.6f, 0.2f), 0.1f};
    c.metallic = 1.0f;
    const BsdfParams params = toParams(c);
    for (float cosO : {0.9f, 0.5f, 0.2f}) {
        const glm::vec3 wo = directionFromCosine(cosO, 0.3f);
        const Rgb albedo = sampledAlbedo(params, wo, 128);
        const double w = schlickWeight(cosO);
        for (int ch = 0; ch < 3; ++ch) {
            const double expected = c.baseColor[ch] + (1.0 - c.baseColor[ch]) * w;
            EXPECT_NEAR(albedo[ch], expected, 4e-3 * expected) << "cos_o " << cosO;
        }
    }
}

TEST(Principled, ZeroBaseColorZeroTintIsTheRoughDielectricsReflection) {
    // base_color 0, metallic 0, spec_tint 0, sheen 0, clearcoat 0: only (1 - 0) F D G / 4cc is left,
    // the rough dielectric's reflection lobe (GGX, same alphas and eta).
    PrincipledCase c{"black", Rgb(0.0f), 0.45f, 0.3f};
    const BsdfParams params = toParams(c);
    BsdfParams dielectric;
    dielectric.type = MaterialType::RoughDielectric;
    dielectric.eta1 = c.eta;
    dielectric.alphaU = params.alphaU;
    dielectric.alphaV = params.alphaV;
    dielectric.distribution = MicrofacetDistribution::Ggx;
    int checked = 0;
    for (const glm::vec3& wo : outgoingDirections()) {
        if (wo.z <= 0.0f) continue;
        for (int i = 0; i < 64; ++i) {
            const glm::vec3 wi = directionFromAngles((float(i % 8) + 0.5f) / 8.0f * 1.5f, float(i / 8) * 0.8f);
            const Rgb a = bsdfEval(params, wo, wi);
            const Rgb b = bsdfEval(dielectric, wo, wi);
            for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(a[ch], b[ch], 1e-5f * b[ch] + 1e-7f);
            checked += b.x > 0.0f;
        }
    }
    EXPECT_GT(checked, 100);
}

TEST(Principled, SpecularZeroIsBurleysDiffuseAndSheenAddsItsLobe) {
    // specular 0 -> eta 1 -> F = 0: the main specular lobe vanishes; what is left is
    // base_color / pi ((1 - Fo/2)(1 - Fi/2) + retro) (Mitsuba's split of Burley's diffuse),
    // and a sheen s adds s schlick(h . wi) exactly.
    PrincipledCase c{"diffuse-only", Rgb(0.7f, 0.5f, 0.3f), 0.6f};
    c.eta = 1.0f;
    PrincipledCase sheen = c;
    sheen.sheen = 0.8f;
    const BsdfParams params = toParams(c), sheenParams = toParams(sheen);
    for (const glm::vec3& wo : outgoingDirections()) {
        if (wo.z <= 0.0f) continue;
        for (int i = 0; i < 40; ++i) {
            const glm::vec3 wi = directionFromAngles((float(i % 8) + 0.5f) / 8.0f * 1.55f, float(i / 8) * 1.3f);
            const dvec3 h = glm::normalize(dvec3(wo) + dvec3(wi));
            const double fo = schlickWeight(wi.z), fi = schlickWeight(wo.z);
            const double rr = 2.0 * c.roughness * glm::dot(h, dvec3(wi)) * glm::dot(h, dvec3(wi));
            const double lobe = (1 - 0.5 * fi) * (1 - 0.5 * fo) + rr * (fo + fi + fo * fi * (rr - 1));
            const Rgb f = bsdfEval(params, wo, wi);
            const Rgb fs = bsdfEval(sheenParams, wo, wi);
            const double sheenLobe = 0.8 * schlickWeight(glm::dot(h, dvec3(wi)));
            for (int ch = 0; ch < 3; ++ch) {
                const double expected = c.baseColor[ch] / kPi * lobe;
                EXPECT_NEAR(f[ch], expected, 1e-5 * expected);
                EXPECT_NEAR(fs[ch] - f[ch], sheenLobe, 1e-6 + 1e-5 * sheenLobe);
            }
        }
    }
}

TEST(Principled, FurnaceBounds) {
    // Mitsuba's principled adds its lobes without sharing energy (the diffuse lobe has no
    // (1 - F) of the specular above it, sheen and clearcoat are added on top, Burley's
    // retro-reflection FD90 = 0.5 + 2 roughness cos_d^2 exceeds 1), so a white principled with
    // the defaults reflects more than arrives (checked below, so that the bounds are not vacuous).
    // Each part alone stays <= 1: the metal (Schlick F <= 1), the dielectric specular (base 0),
    // the smooth diffuse (specular 0, roughness 0: (1 - Fo/2)(1 - Fi/2) <= 1) and, with
    // spec_trans 1, reflection plus radiance-scaled transmission seen from outside.
    std::vector<PrincipledCase> bounded;
    for (float roughness : {0.1f, 0.5f, 1.0f}) {
        PrincipledCase metal{"metal", Rgb(1.0f), roughness};
        metal.metallic = 1.0f;
        PrincipledCase dielectric{"dielectric specular", Rgb(0.0f), roughness};
        PrincipledCase glass{"glass", Rgb(1.0f), roughness};
        glass.specTrans = 1.0f;
        bounded.insert(bounded.end(), {metal, dielectric, glass});
    }
    PrincipledCase smooth{"smooth diffuse", Rgb(1.0f), 0.0f};
    smooth.eta = 1.0f;
    bounded.push_back(smooth);
    for (const PrincipledCase& c : bounded) {
        const BsdfParams params = toParams(c);
        for (float cosO : {0.95f, 0.6f, 0.3f, 0.1f}) {
            const Rgb albedo = sampledAlbedo(params, directionFromCosine(cosO, 1.0f), 128);
            EXPECT_LE(std::max(albedo.x, std::max(albedo.y, albedo.z)), 1.0f + 2e-3f)
                << c.name << " roughness " << c.roughness << " cos_o " << cosO;
            EXPECT_GT(albedo.x, 0.0f) << c.name;
        }
    }
    PrincipledCase white{"white", Rgb(1.0f)};
    EXPECT_GT(sampledAlbedo(toParams(white), directionFromCosine(0.3f, 1.0f), 128).x, 1.02f);
}

}  // namespace
}  // namespace pg::test
