// Mitsuba 3's principledthin BSDF (shaders/shared/bsdf/principled_thin.h): its value and density
// pinned against Mitsuba's formulas evaluated here independently in double precision
// (principledthin.cpp / principledhelpers.h, read in Mitsuba's source) on both sides of the
// sheet; eval / pdf / fused / sample agreement; the sheet's mirror symmetry; a chi-square test of
// its sampling; and the limit where it is a Lambertian transmitter.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bsdf/bsdf_test_support.h"
#include "bsdf/chi_square.h"
#include "bsdf/principled_reference.h"
#include "host/bsdf/bsdf.h"
#include "shaders/shared/bsdf/principled.h"

namespace pg::test {
namespace {

using glm::dvec3;
using namespace principled_reference;

struct ThinCase {
    std::string name;
    Rgb baseColor{0.5f};
    float roughness = 0.5f, anisotropic = 0.0f, specTrans = 0.0f, specTint = 0.0f;
    float sheen = 0.0f, sheenTint = 0.0f, flatness = 0.0f;
    float diffTrans = 0.0f;  // Mitsuba's [0, 2] parameter
    float eta = 1.5f;
    float diffReflRate = 1.0f, specReflRate = 1.0f, specTransRate = 1.0f, diffTransRate = 1.0f;
};

BsdfParams toParams(const ThinCase& c) {
    BsdfParams p;
    p.type = MaterialType::PrincipledThin;
    p.reflectance = c.baseColor;
    p.eta1 = c.eta;
    p.principled = {c.roughness, 0.0f, c.specTrans, c.specTint, c.sheen, c.sheenTint, c.flatness,
                    0.0f, 0.0f, c.diffReflRate, c.specReflRate, 1.0f, c.anisotropic,
                    0.5f * c.diffTrans, c.specTransRate, c.diffTransRate};
    const glm::vec2 alphas = pg_shared::pgPrincipledAlphas(c.roughness, c.anisotropic);
    p.alphaU = alphas.x;
    p.alphaV = alphas.y;
    p.distribution = MicrofacetDistribution::Ggx;
    return p;
}

void distParams(double roughness, double anisotropic, double* ax, double* ay) {
    const double r2 = roughness * roughness, aspect = std::sqrt(1.0 - 0.9 * anisotropic);
    *ax = std::max(0.001, r2 / aspect);
    *ay = std::max(0.001, r2 * aspect);
}

// Mitsuba's eval (value = f |cos wo|) divided by |cos wo|, and its pdf, for wi towards the viewer.
void mitsubaReference(const ThinCase& c, dvec3 wi, dvec3 wo, dvec3* f, double* pdfOut) {
    *f = dvec3(0.0);
    *pdfOut = 0.0;
    double cosThetaI = wi.z;
    if (cosThetaI == 0.0 || wo.z == 0.0) return;
    const double specTrans = c.specTrans, diffTrans = c.diffTrans / 2.0, eta = c.eta;
    const dvec3 base(c.baseColor);
    // Mirror to the front: the sheet is symmetric.
    const double sign = cosThetaI < 0 ? -1.0 : 1.0;
    wi *= sign;
    const dvec3 woT = wo * sign;
    cosThetaI = std::abs(cosThetaI);
    const double cosThetaO = woT.z;
    const bool reflect = cosThetaO > 0, refract = cosThetaO < 0;
    dvec3 woR = woT;
    woR.z = std::abs(woR.z);
    const dvec3 wh = glm::normalize(wi + woR);
    double ax, ay, axT, ayT;
    distParams(c.roughness, c.anisotropic, &ax, &ay);
    distParams((0.65 * eta - 0.35) * c.roughness, c.anisotropic, &axT, &ayT);
    dvec3 value(0.0);
    const bool specReflect = specTrans > 0 && reflect && macMic(wh, wi, woT, wi.z, true);
    const bool specRefract = specTrans > 0 && refract && macMic(wh, wi, woT, wi.z, false);
    const double F = fresnel(glm::dot(wi, wh), eta);
    if (specReflect) {
        const double lum = luminance(base);
        const dvec3 cTint = lum > 0 ? base / lum : dvec3(1.0);
        dvec3 Fthin(F);
        if (c.specTint > 0) {
            const double r0 = ((eta - 1) / (eta + 1)) * ((eta - 1) / (eta + 1));
            for (int k = 0; k < 3; ++k)
                Fthin[k] = F + (calcSchlick(cTint[k] * r0, glm::dot(wi, wh), eta) - F) * c.specTint;
        }
        const double G = smithG1(wi, wh, ax, ay) * smithG1(woT, wh, ax, ay);
        value += specTrans * Fthin * ggxD(wh, ax, ay) * G / (4 * cosThetaI);
    }
    if (specRefract) {
        const double G = smithG1(wi, wh, axT, ayT) * smithG1(woT, wh, axT, ayT);
        value += specTrans * base * (1 - F) * ggxD(wh, axT, ayT) * G / (4 * cosThetaI);
    }
    if (reflect && specTrans < 1 && diffTrans < 1) {
        const double Fo = schlickWeight(std::abs(cosThetaO)), Fi = schlickWeight(cosThetaI);
        const double fDiff = (1 - 0.5 * Fi) * (1 - 0.5 * Fo);
        const double cosD = glm::dot(wh, woT);
        const double Rr = 2 * c.roughness * cosD * cosD;
        const double fRetro = Rr * (Fo + Fi + Fo * Fi * (Rr - 1));
        const double Fss90 = Rr / 2;
        const double Fss = (1 + (Fss90 - 1) * Fo) * (1 + (Fss90 - 1) * Fi);
        const double fSs = 1.25 * (Fss * (1 / (std::abs(cosThetaO) + cosThetaI) - 0.5) + 0.5);
        value += (1 - specTrans) * cosThetaO * base / kPi * (1 - diffTrans) *
                 ((fDiff + fRetro) * (1 - c.flatness) + fSs * c.flatness);
        if (c.sheen > 0) {
            const double lum = luminance(base);
            const dvec3 cTint = lum > 0 ? base / lum : dvec3(1.0);
            const dvec3 cSheen = dvec3(1 - c.sheenTint) + cTint * double(c.sheenTint);
            value += c.sheen * (1 - specTrans) * schlickWeight(std::abs(cosD)) * cSheen *
                     (1 - diffTrans) * std::abs(cosThetaO);
        }
    }
    if (refract && specTrans < 1 && diffTrans > 0)
        value += (1 - specTrans) * diffTrans * base / kPi * std::abs(cosThetaO);
    *f = value / std::abs(cosThetaO);

    double pSR = specTrans * c.specReflRate / 2, pST = specTrans * c.specTransRate / 2;
    double pDR = c.diffReflRate * (1 - specTrans) * (1 - diffTrans);
    double pDT = c.diffTransRate * (1 - specTrans) * diffTrans;
    const double total = pSR + pST + pDR + pDT;
    pSR /= total, pST /= total, pDR /= total, pDT /= total;
    const double dwh = std::abs(1 / (4 * glm::dot(woR, wh)));
    auto vndf = [&](double x, double y) {
        return ggxD(wh, x, y) * smithG1(wi, wh, x, y) * std::abs(glm::dot(wi, wh)) / wi.z;
    };
    double pdf = 0;
    if (macMic(wh, wi, woT, wi.z, true) && reflect) pdf += pSR * vndf(ax, ay) * dwh;
    if (macMic(wh, wi, woT, wi.z, false) && refract) pdf += pST * vndf(axT, ayT) * dwh;
    if (reflect) pdf += pDR * std::max(woT.z, 0.0) / kPi;
    if (refract) pdf += pDT * std::max(-woT.z, 0.0) / kPi;
    *pdfOut = pdf;
}

std::vector<ThinCase> pinnedCases() {
    std::vector<ThinCase> cases;
    cases.push_back({"defaults"});
    // Mitsuba's documentation example.
    cases.push_back({"docs-example", Rgb(0.7f, 0.1f, 0.1f), 0.15f, 0.5f, 0.8f, 0.1f, 0, 0, 0, 0.3f, 1.33f});
    ThinCase everything{"every-lobe", Rgb(0.9f, 0.5f, 0.2f), 0.35f, 0.3f, 0.5f, 0.4f, 0.6f, 0.5f, 0.4f, 0.8f, 1.45f};
    everything.diffReflRate = 2.0f;
    everything.specTransRate = 0.5f;
    cases.push_back(everything);
    ThinCase glass{"glassy", Rgb(0.95f), 0.1f, 0.0f, 0.97f, 0.0f, 0, 0, 0, 0.1f, 1.6f};
    glass.specReflRate = 3.0f;
    cases.push_back(glass);
    cases.push_back({"eta-below-one", Rgb(0.3f, 0.8f, 0.6f), 0.6f, 0.8f, 0.4f, 0.9f, 0.2f, 1.0f, 0.7f, 1.2f, 0.7f});
    cases.push_back({"paper", Rgb(0.8f, 0.75f, 0.6f), 0.8f, 0.0f, 0.0f, 0.0f, 0, 0, 0.2f, 1.4f});
    return cases;
}

// Views of the front and of the back of the sheet.
std::vector<glm::vec3> viewDirections() {
    std::vector<glm::vec3> directions;
    for (float theta : {5.0f, 35.0f, 60.0f, 82.0f, 105.0f, 150.0f})
        directions.push_back(directionFromAngles(theta * kTestPi / 180.0f, 0.7f + theta / 90.0f));
    return directions;
}

TEST(PrincipledThin, MatchesMitsubasFormulasInDouble) {
    int compared = 0, nonzero = 0, transmitted = 0;
    for (const ThinCase& c : pinnedCases()) {
        const BsdfParams params = toParams(c);
        for (const glm::vec3& wo : viewDirections()) {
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
                            << c.name << " wo " << wo.x << "," << wo.y << "," << wo.z << " wi "
                            << wi.x << "," << wi.y << "," << wi.z << " channel " << ch;
                    EXPECT_NEAR(pdf, pdfRef, 2e-4 * pdfRef + 1e-6) << c.name;
                    ++compared;
                    if (fRef.x > 1e-4) ++nonzero;
                    if (fRef.x > 1e-4 && wo.z * wi.z < 0.0f) ++transmitted;
                }
            }
        }
    }
    EXPECT_GT(nonzero, compared / 3);
    EXPECT_GT(transmitted, compared / 10);
}

TEST(PrincipledThin, EvalPdfFusedSampleAndTheMirrorAgreeBitForBit) {
    TestRandom random(11);
    for (const ThinCase& c : pinnedCases()) {
        const BsdfParams params = toParams(c);
        for (const glm::vec3& wo : viewDirections()) {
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
                // A sheet: the same seen from behind, with the light behind too.
                const Rgb mirrored = bsdfEval(params, -wo, -wi);
                ASSERT_EQ(std::memcmp(&mirrored, &f, sizeof(f)), 0) << c.name;
                BsdfSample s;
                if (!bsdfSample(params, wo, random.uniform(), random.uniform2(), &s)) continue;
                ++produced;
                EXPECT_EQ(s.flags & BsdfFlags::Specular, 0u);
                const Rgb fs = bsdfEval(params, wo, s.wi);
                ASSERT_EQ(std::memcmp(&fs, &s.f, sizeof(fs)), 0) << c.name;
                ASSERT_EQ(bsdfPdf(params, wo, s.wi), s.pdf) << c.name;
                EXPECT_EQ(s.wi.z * wo.z < 0.0f, (s.flags & BsdfFlags::Transmission) != 0u);
                EXPECT_EQ(s.etaScale, 1.0f);  // nothing refracts
            }
            EXPECT_GT(produced, 1000) << c.name;
        }
        EXPECT_EQ(bsdfDeltaSelectionProbability(params, glm::vec3(0, 0, 1)), 0.0f);
        EXPECT_EQ((bsdfFlags(params) & BsdfFlags::Transmission) != 0u,
                  c.specTrans > 0.0f || c.diffTrans > 0.0f);
    }
}

TEST(PrincipledThin, ChiSquareOfItsSampling) {
    const std::vector<ThinCase> cases = pinnedCases();
    const double significance = sidakSignificance(0.01, int(cases.size()) * 3);
    uint64_t seed = 41;
    for (const ThinCase& c : cases) {
        const BsdfParams params = toParams(c);
        for (float thetaO : {20.0f, 70.0f, 140.0f}) {
            const glm::vec3 wo = directionFromAngles(thetaO * kTestPi / 180.0f, 0.4f);
            expectBsdfSamplingMatchesItsPdf(params, wo, "principledthin " + c.name, 300000, ++seed, significance);
        }
    }
}

// diff_trans 2 and no specular transmission: all light passes, diffusely, tinted by base_color
// (f = base / pi behind the sheet, nothing in front): the transmitted albedo is base_color.
TEST(PrincipledThin, FullDiffuseTransmissionIsALambertianTransmitter) {
    ThinCase c{"transmitter", Rgb(0.8f, 0.5f, 0.3f), 0.4f};
    c.diffTrans = 2.0f;
    const BsdfParams params = toParams(c);
    for (const glm::vec3& wo : viewDirections()) {
        const glm::vec3 below = directionFromAngles(2.5f, 1.0f) * (wo.z > 0.0f ? 1.0f : -1.0f);
        const glm::vec3 above = -below;
        const Rgb f = bsdfEval(params, wo, below);
        for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(f[ch], c.baseColor[ch] / kTestPi, 1e-6f);
        EXPECT_EQ(bsdfEval(params, wo, above), Rgb(0.0f));
        const int n = 128;
        dvec3 sum(0.0);
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j) {
                BsdfSample s;
                const glm::vec2 u((float(i) + 0.5f) / float(n), (float(j) + 0.5f) / float(n));
                if (!bsdfSample(params, wo, 0.5f, u, &s)) continue;
                EXPECT_LT(s.wi.z * wo.z, 0.0f);
                sum += dvec3(s.f * std::abs(s.wi.z) / s.pdf);
            }
        }
        for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(sum[ch] / double(n * n), c.baseColor[ch], 1e-5);
    }
}

}  // namespace
}  // namespace pg::test
