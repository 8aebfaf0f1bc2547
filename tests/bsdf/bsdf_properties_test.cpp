// Structural properties of the BSDFs: sample/eval/pdf consistency, reciprocity, one-sided and
// two-sided behaviour, flags, parameter resolution, and robustness at grazing or degenerate
// inputs (no NaN or Inf anywhere).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "bsdf_test_support.h"
#include "host/bsdf/bsdf_components.h"
#include "host/sampling.h"

namespace pg::test {
namespace {

struct NamedParams {
    std::string name;
    BsdfParams params;
};

// Every material type with ordinary and extreme parameters.
std::vector<NamedParams> allMaterials() {
    std::vector<NamedParams> all;
    all.push_back({"diffuse", diffuseParams(Rgb(0.7f))});
    all.push_back({"difftrans", diffuseTransmitterParams(Rgb(0.6f, 0.3f, 0.9f))});
    for (float exponent : {0.0f, 20.0f, 1e4f})
        all.push_back({"phong_" + std::to_string(exponent), phongParams(exponent)});
    all.push_back({"phong_specular_only", phongParams(50.0f, Rgb(0.0f), Rgb(0.8f))});
    all.push_back({"ward", wardParams(WardVariant::Original, 0.2f, 0.2f)});
    all.push_back({"ward_duer_aniso", wardParams(WardVariant::Duer, 0.05f, 0.5f)});
    all.push_back({"ward_balanced", wardParams(WardVariant::Balanced, 0.3f, 0.1f)});
    all.push_back({"ward_balanced_tiny", wardParams(WardVariant::Balanced, 1e-4f, 1e-4f)});
    all.push_back({"conductor", conductorParams(false, 0.1f, 0.1f)});
    for (float alpha : {1e-4f, 0.05f, 0.5f, 2.0f})
        all.push_back(
            {"roughconductor_" + std::to_string(alpha), conductorParams(true, alpha, alpha)});
    all.push_back({"roughconductor_aniso", conductorParams(true, 1e-4f, 0.7f)});
    all.push_back({"dielectric", dielectricParams(MaterialType::Dielectric, 1.5f)});
    all.push_back({"dielectric_eta1", dielectricParams(MaterialType::Dielectric, 1.0f)});
    all.push_back({"thindielectric", dielectricParams(MaterialType::ThinDielectric, 1.5f)});
    for (float alpha : {1e-4f, 0.1f, 0.8f})
        all.push_back({"roughdielectric_" + std::to_string(alpha),
                       dielectricParams(MaterialType::RoughDielectric, 1.5f, alpha, alpha)});
    all.push_back({"roughdielectric_eta0.7",
                   dielectricParams(MaterialType::RoughDielectric, 0.7f, 0.2f, 0.05f)});
    all.push_back({"roughdielectric_eta1.00001",
                   dielectricParams(MaterialType::RoughDielectric, 1.00001f, 0.2f, 0.2f)});
    all.push_back({"roughdielectric_eta1",
                   dielectricParams(MaterialType::RoughDielectric, 1.0f, 0.2f, 0.2f)});
    all.push_back({"plastic", plasticParams(false, Rgb(0.5f), 1.5f)});
    all.push_back({"plastic_nonlinear_white", plasticParams(false, Rgb(1.0f), 1.5f, 0.1f, true)});
    all.push_back({"plastic_black", plasticParams(false, Rgb(0.0f), 1.5f)});
    for (float alpha : {1e-4f, 0.2f, 1.0f})
        all.push_back(
            {"roughplastic_" + std::to_string(alpha), plasticParams(true, Rgb(0.5f), 1.5f, alpha)});
    // Every rough material once more with the Beckmann distribution.
    const size_t ggxCount = all.size();
    for (size_t i = 0; i < ggxCount; ++i) {
        if (!isRoughMaterial(all[i].params.type)) continue;
        all.push_back({all[i].name + "_beckmann", beckmann(all[i].params)});
    }
    // Coated materials (Mitsuba 0.6's coating / roughcoating) over a delta, a diffuse, a glossy
    // and a layered material, clear and absorbing, smooth and rough (Beckmann and GGX).
    all.push_back({"coating_diffuse", coated(diffuseParams(Rgb(0.7f)), CoatingType::Smooth, 1.5f)});
    all.push_back({"coating_conductor_absorbing",
                   coated(conductorParams(false, 0.1f, 0.1f), CoatingType::Smooth, 1.7f,
                          Rgb(0.1f, 0.3f, 0.6f))});
    all.push_back({"coating_roughconductor",
                   coated(conductorParams(true, 0.2f, 0.2f), CoatingType::Smooth, 1.5f)});
    all.push_back({"coating_plastic",
                   coated(plasticParams(false, Rgb(0.5f), 1.5f), CoatingType::Smooth, 1.3f)});
    all.push_back({"coating_eta0.8_diffuse",
                   coated(diffuseParams(Rgb(0.7f)), CoatingType::Smooth, 0.8f)});
    all.push_back({"roughcoating_diffuse",
                   coated(diffuseParams(Rgb(0.7f)), CoatingType::Rough, 1.5f, Rgb(0.0f), 0.2f)});
    all.push_back({"roughcoating_conductor", coated(conductorParams(false, 0.1f, 0.1f),
                                                    CoatingType::Rough, 1.5f, Rgb(0.2f), 0.1f)});
    BsdfParams ggxCoating =
        coated(conductorParams(true, 0.3f, 0.3f), CoatingType::Rough, 1.6f, Rgb(0.0f), 0.05f);
    ggxCoating.coatingDistribution = MicrofacetDistribution::Ggx;
    all.push_back({"roughcoating_roughconductor_ggx", ggxCoating});
    std::vector<NamedParams> withTwoSided = all;
    for (NamedParams p : all) {
        p.params.twoSided = true;
        p.name += "_twosided";
        withTwoSided.push_back(p);
    }
    return withTwoSided;
}

bool isOneSidedType(MaterialType type) {
    return type != MaterialType::Dielectric && type != MaterialType::ThinDielectric &&
           type != MaterialType::RoughDielectric && type != MaterialType::DiffuseTransmitter;
}

float relativeDifference(float a, float b) {
    return std::abs(a - b) / std::max(std::max(std::abs(a), std::abs(b)), 1e-20f);
}

TEST(BsdfProperties, SampleAgreesWithEvalAndPdf) {
    const std::vector<glm::vec3> views = {directionFromAngles(0.3f, 0.2f),
                                          directionFromAngles(1.2f, 2.0f),
                                          directionFromAngles(2.4f, 4.0f)};
    for (const NamedParams& m : allMaterials()) {
        // Near-delta lobes (alpha 1e-4): eval recomputes the half vector from the sampled wi, and
        // D varies by ~1e-3 per float ulp of wm there; only a looser agreement is meaningful.
        const bool nearDelta = m.params.type != MaterialType::Diffuse &&
                               std::min(m.params.alphaU, m.params.alphaV) < 1e-3f;
        const float tolerance = nearDelta ? 2e-2f : 2e-3f;
        TestRandom random(99);
        for (glm::vec3 wo : views) {
            int checked = 0;
            for (int i = 0; i < 3000; ++i) {
                BsdfSample s;
                if (!bsdfSample(m.params, wo, random.uniform(), random.uniform2(), &s)) continue;
                ASSERT_GT(s.pdf, 0.0f) << m.name;
                ASSERT_NEAR(glm::length(s.wi), 1.0f, 1e-4f) << m.name;
                if (s.flags & BsdfFlags::Specular) continue;
                ASSERT_EQ(s.flags & bsdfFlags(m.params), s.flags) << m.name;
                const float pdf = bsdfPdf(m.params, wo, s.wi);
                const Rgb f = bsdfEval(m.params, wo, s.wi);
                ASSERT_LT(relativeDifference(pdf, s.pdf), tolerance)
                    << m.name << " pdf " << pdf << " vs " << s.pdf;
                for (int c = 0; c < 3; ++c)
                    ASSERT_LT(relativeDifference(f[c], s.f[c]), tolerance)
                        << m.name << " f " << f[c] << " vs " << s.f[c];
                ++checked;
            }
            const bool seesNonDelta = !(bsdfFlags(m.params) & BsdfFlags::Specular) ||
                                      m.params.type == MaterialType::Plastic;
            const bool black = isOneSidedType(m.params.type) && !m.params.twoSided && wo.z <= 0.0f;
            if (seesNonDelta && !black && m.params.reflectance.x > 0.0f) {
                EXPECT_GT(checked, 100) << m.name;
            }
        }
    }
}

// The fused eval + pdf (NEE, MIS) is eval and pdf bit for bit: on sampled directions, on
// random ones of both hemispheres, at grazing angles and with non-finite inputs.
TEST(BsdfProperties, FusedEvalPdfIsEvalAndPdfBitForBit) {
    const float inf = std::numeric_limits<float>::infinity();
    for (const NamedParams& m : allMaterials()) {
        TestRandom random(7);
        std::vector<std::pair<glm::vec3, glm::vec3>> pairs;
        for (int i = 0; i < 2000; ++i) {
            const glm::vec3 wo = sampleUniformSphere(random.uniform2());
            pairs.push_back({wo, sampleUniformSphere(random.uniform2())});
            BsdfSample s;
            if (bsdfSample(m.params, wo, random.uniform(), random.uniform2(), &s))
                pairs.push_back({wo, s.wi});
        }
        pairs.push_back({glm::vec3(0.0f, 0.0f, 1.0f), glm::vec3(1.0f, 0.0f, 0.0f)});
        pairs.push_back({glm::vec3(1.0f, 0.0f, 0.0f), glm::vec3(0.0f, 0.0f, 1.0f)});
        pairs.push_back({glm::vec3(0.6f, 0.0f, 0.8f), glm::vec3(-0.6f, 0.0f, 0.8f)});
        pairs.push_back({glm::vec3(0.6f, 0.0f, 0.8f), glm::vec3(-0.6f, 0.0f, -0.8f)});
        pairs.push_back({glm::vec3(0.0f, 0.0f, 1.0f), glm::vec3(inf, 0.0f, 1.0f)});
        for (const auto& [wo, wi] : pairs) {
            float pdf = -1.0f;
            const Rgb f = bsdfEvalPdf(m.params, wo, wi, &pdf);
            const Rgb expectedF = bsdfEval(m.params, wo, wi);
            const float expectedPdf = bsdfPdf(m.params, wo, wi);
            ASSERT_EQ(std::memcmp(&pdf, &expectedPdf, sizeof pdf), 0)
                << m.name << " pdf " << pdf << " vs " << expectedPdf;
            for (int c = 0; c < 3; ++c) {
                ASSERT_EQ(std::memcmp(&f[c], &expectedF[c], sizeof(float)), 0)
                    << m.name << " f " << f[c] << " vs " << expectedF[c];
            }
        }
    }
}

TEST(BsdfProperties, DeltaOnlyMaterialsHaveNoEvaluableLobes) {
    for (const NamedParams& m : allMaterials()) {
        const MaterialType t = m.params.type;
        if (t != MaterialType::Conductor && t != MaterialType::Dielectric &&
            t != MaterialType::ThinDielectric)
            continue;
        if (m.params.coating == CoatingType::Rough) continue;  // a glossy interface on top
        const glm::vec3 wo = directionFromAngles(0.7f, 1.0f);
        BsdfSample s;
        ASSERT_TRUE(bsdfSample(m.params, wo, 0.3f, glm::vec2(0.5f), &s)) << m.name;
        EXPECT_TRUE(s.flags & BsdfFlags::Specular);
        EXPECT_EQ(bsdfPdf(m.params, wo, s.wi), 0.0f);
        EXPECT_EQ(bsdfEval(m.params, wo, s.wi), Rgb(0.0f));
    }
}

TEST(BsdfProperties, DeltaComponentsAreChosenWithTheirReportedProbability) {
    // A delta sample's pdf is the discrete probability of its component: the observed frequency
    // of each delta component must match it (Mitsuba's choice weights for the plastic).
    struct Case {
        std::string name;
        BsdfParams params;
        float theta;
    };
    const Case cases[] = {
        {"dielectric_outside", dielectricParams(MaterialType::Dielectric, 1.5f), 1.2f},
        {"dielectric_inside", dielectricParams(MaterialType::Dielectric, 1.5f), 2.5f},
        {"thindielectric", dielectricParams(MaterialType::ThinDielectric, 1.5f), 1.3f},
        {"plastic", plasticParams(false, Rgb(0.3f, 0.5f, 0.7f), 1.5f), 1.1f},
    };
    const int n = 100000;
    for (const Case& c : cases) {
        const glm::vec3 wo = directionFromAngles(c.theta, 0.5f);
        TestRandom random(31);
        int reflections = 0, transmissions = 0;
        float reflectionPdf = -1.0f, transmissionPdf = -1.0f;
        for (int i = 0; i < n; ++i) {
            BsdfSample s;
            if (!bsdfSample(c.params, wo, random.uniform(), random.uniform2(), &s)) continue;
            if (!(s.flags & BsdfFlags::Specular)) continue;
            if (s.flags & BsdfFlags::Reflection) {
                ++reflections;
                reflectionPdf = s.pdf;
            } else {
                ++transmissions;
                transmissionPdf = s.pdf;
            }
        }
        for (auto [count, pdf] :
             {std::pair{reflections, reflectionPdf}, std::pair{transmissions, transmissionPdf}}) {
            if (count == 0) continue;
            const double sigma = std::sqrt(double(pdf) * (1.0 - pdf) / n);
            EXPECT_NEAR(double(count) / n, pdf, 5.0 * sigma + 1e-6) << c.name;
        }
        if (c.params.type == MaterialType::Plastic)
            EXPECT_NEAR(reflectionPdf, plasticSpecularProbability(c.params, wo.z), 1e-6f);
        else
            EXPECT_NEAR(double(reflections + transmissions) / n, 1.0, 1e-9) << c.name;
    }
}

// The guided integrator decides delta or not first (bsdfDeltaSelectionProbability) and then asks
// bsdfSample for the rest: a sample is a delta one exactly when uComponent is below that
// probability. Every material, over a grid of uComponent, from several views.
TEST(BsdfProperties, DeltaIsSampledExactlyBelowTheDeltaSelectionProbability) {
    const std::vector<glm::vec3> views = {directionFromAngles(0.2f, 0.3f),
                                          directionFromAngles(1.0f, 1.0f),
                                          directionFromAngles(1.5f, 2.0f)};
    for (const NamedParams& m : allMaterials()) {
        for (const glm::vec3 wo : views) {
            const float probability = bsdfDeltaSelectionProbability(m.params, wo);
            TestRandom random(5);
            for (int i = 0; i < 400; ++i) {
                const float uComponent = (float(i) + 0.5f) / 400.0f;
                BsdfSample s;
                if (!bsdfSample(m.params, wo, uComponent, random.uniform2(), &s)) continue;
                ASSERT_EQ((s.flags & BsdfFlags::Specular) != 0, uComponent < probability)
                    << m.name << " uComponent " << uComponent << " probability " << probability;
            }
        }
    }
}

TEST(BsdfProperties, ReflectionIsReciprocal) {
    TestRandom random(3);
    for (const NamedParams& m : allMaterials()) {
        for (int i = 0; i < 200; ++i) {
            const glm::vec3 a =
                directionFromCosine(0.02f + 0.98f * random.uniform(), 6.28f * random.uniform());
            const glm::vec3 b =
                directionFromCosine(0.02f + 0.98f * random.uniform(), 6.28f * random.uniform());
            const Rgb fab = bsdfEval(m.params, a, b), fba = bsdfEval(m.params, b, a);
            for (int c = 0; c < 3; ++c)
                ASSERT_LT(relativeDifference(fab[c], fba[c]), 1e-3f)
                    << m.name << " " << fab[c] << " " << fba[c];
        }
    }
}

TEST(BsdfProperties, RoughTransmissionObeysGeneralizedReciprocity) {
    // Radiance BTDF: f(wo, wi) / eta_wo^2 = f(wi, wo) / eta_wi^2 (Walter et al. 2007, Sec. 5.2).
    const float eta = 1.5f;
    const BsdfParams glass = dielectricParams(MaterialType::RoughDielectric, eta, 0.3f, 0.3f);
    TestRandom random(4);
    int nonZero = 0;
    for (int i = 0; i < 500; ++i) {
        const glm::vec3 outside =
            directionFromCosine(0.05f + 0.95f * random.uniform(), 6.28f * random.uniform());
        const glm::vec3 inside =
            directionFromCosine(-(0.05f + 0.95f * random.uniform()), 6.28f * random.uniform());
        const float forward = bsdfEval(glass, outside, inside).x / 1.0f;          // wo outside
        const float backward = bsdfEval(glass, inside, outside).x / (eta * eta);  // wo inside
        if (forward > 0.0f) ++nonZero;
        ASSERT_LT(relativeDifference(forward, backward), 1e-3f) << forward << " " << backward;
    }
    EXPECT_GT(nonZero, 100);
}

TEST(BsdfProperties, DiffuseTransmitterTransmitsOnlyAndFromBothSides) {
    // Mitsuba 0.6's difftrans: T / pi to the other side, nothing back to wo's side, the same
    // from above and from below, never mirrored by the one-sided rule.
    const BsdfParams sheet = diffuseTransmitterParams(Rgb(0.6f, 0.3f, 0.9f));
    const glm::vec3 above = directionFromAngles(0.6f, 1.9f), below = directionFromAngles(2.2f, 0.4f);
    for (glm::vec3 wo : {above, below}) {
        const glm::vec3 across = wo.z > 0.0f ? below : above;
        const glm::vec3 same = wo.z > 0.0f ? directionFromAngles(1.0f, 3.0f)
                                           : directionFromAngles(2.0f, 3.0f);
        EXPECT_EQ(bsdfEval(sheet, wo, across), sheet.specularTransmittance * (1.0f / kTestPi));
        EXPECT_FLOAT_EQ(bsdfPdf(sheet, wo, across), std::abs(across.z) / kTestPi);
        EXPECT_EQ(bsdfEval(sheet, wo, same), Rgb(0.0f));
        EXPECT_EQ(bsdfPdf(sheet, wo, same), 0.0f);
        BsdfSample s;
        ASSERT_TRUE(bsdfSample(sheet, wo, 0.5f, glm::vec2(0.3f, 0.6f), &s));
        EXPECT_LT(s.wi.z * wo.z, 0.0f);
        EXPECT_EQ(s.flags, uint32_t(BsdfFlags::Transmission | BsdfFlags::Diffuse));
        EXPECT_EQ(s.etaScale, 1.0f);
    }
    EXPECT_EQ(bsdfDeltaSelectionProbability(sheet, above), 0.0f);
    EXPECT_EQ(bsdfAlbedo(sheet), sheet.specularTransmittance);
    BsdfSample s;
    EXPECT_FALSE(bsdfSample(sheet, glm::vec3(1, 0, 0), 0.5f, glm::vec2(0.3f), &s));
}

TEST(BsdfProperties, OneSidedMaterialsAreBlackFromBelow) {
    const glm::vec3 below = directionFromAngles(2.2f, 0.4f),
                    above = directionFromAngles(0.6f, 1.9f);
    for (const NamedParams& m : allMaterials()) {
        if (!isOneSidedType(m.params.type)) continue;
        // A coated one reflects off its layer there (CoatedSurfacesReflectOffTheirLayerFromBelow).
        if (!m.params.twoSided && m.params.coating == CoatingType::None) {
            EXPECT_EQ(bsdfEval(m.params, below, above), Rgb(0.0f)) << m.name;
            EXPECT_EQ(bsdfEval(m.params, below, -above), Rgb(0.0f)) << m.name;
            EXPECT_EQ(bsdfPdf(m.params, below, -above), 0.0f) << m.name;
            BsdfSample s;
            EXPECT_FALSE(bsdfSample(m.params, below, 0.5f, glm::vec2(0.3f, 0.6f), &s)) << m.name;
            EXPECT_FALSE(bsdfSample(m.params, glm::vec3(1, 0, 0), 0.5f, glm::vec2(0.3f, 0.6f), &s))
                << m.name;
        }
        // Reflection-only: nothing is transmitted to the other side.
        EXPECT_EQ(bsdfEval(m.params, above, below), Rgb(0.0f)) << m.name;
        EXPECT_EQ(bsdfPdf(m.params, above, below), 0.0f) << m.name;
    }
}

// Mitsuba 0.6's coating and roughcoating reflect off the layer's back side too: seen from below,
// a one-sided coated surface is its interface's reflection alone (the material under the layer
// is black from below), the mirror image of the upper side's interface lobe, sampled with
// probability 1.
TEST(BsdfProperties, CoatedSurfacesReflectOffTheirLayerFromBelow) {
    auto flip = [](glm::vec3 w) { return glm::vec3(w.x, w.y, -w.z); };
    for (const NamedParams& m : allMaterials()) {
        if (m.params.coating == CoatingType::None || m.params.twoSided) continue;
        BsdfParams interfaceOnly = m.params;  // the same layer over a black diffuse material
        interfaceOnly.type = MaterialType::Diffuse;
        interfaceOnly.reflectance = Rgb(0.0f);
        TestRandom random(17);
        for (int i = 0; i < 200; ++i) {
            const glm::vec3 wo =
                directionFromCosine(0.05f + 0.95f * random.uniform(), 6.28f * random.uniform());
            const glm::vec3 wi =
                directionFromCosine(0.05f + 0.95f * random.uniform(), 6.28f * random.uniform());
            // Below: the interface's lobe, as above over a black material; nothing transmitted.
            const Rgb expected = bsdfEval(interfaceOnly, wo, wi);
            EXPECT_EQ(bsdfEval(m.params, flip(wo), flip(wi)), expected) << m.name;
            EXPECT_EQ(bsdfEval(m.params, flip(wo), wi), Rgb(0.0f)) << m.name;
            EXPECT_EQ(bsdfPdf(m.params, flip(wo), wi), 0.0f) << m.name;
            float pdf = -1.0f;
            const Rgb fused = bsdfEvalPdf(m.params, flip(wo), flip(wi), &pdf);
            EXPECT_EQ(fused, expected) << m.name;
            EXPECT_EQ(pdf, bsdfPdf(m.params, flip(wo), flip(wi))) << m.name;
            const float delta = bsdfDeltaSelectionProbability(m.params, flip(wo));
            BsdfSample s;
            if (!bsdfSample(m.params, flip(wo), random.uniform(), random.uniform2(), &s)) {
                EXPECT_EQ(m.params.coating, CoatingType::Rough) << m.name;  // wi below the horizon
                continue;
            }
            EXPECT_LT(s.wi.z, 0.0f) << m.name;
            if (m.params.coating == CoatingType::Smooth) {
                // The delta reflection R(|cos_o|) coatingSpecular, always chosen: the weight of
                // the upper side's interface sample (picked there for uComponent 0).
                BsdfSample top;
                ASSERT_TRUE(bsdfSample(m.params, wo, 0.0f, glm::vec2(0.5f), &top)) << m.name;
                EXPECT_EQ(delta, 1.0f) << m.name;
                EXPECT_TRUE(s.flags & BsdfFlags::Specular) << m.name;
                EXPECT_EQ(s.pdf, 1.0f) << m.name;
                EXPECT_EQ(s.wi, flip(top.wi)) << m.name;
                EXPECT_EQ(s.f, top.f) << m.name;
            } else {
                // The rough interface's lobe with its whole density: sample, eval and pdf agree.
                EXPECT_EQ(delta, 0.0f) << m.name;
                EXPECT_TRUE(s.flags & BsdfFlags::Glossy) << m.name;
                EXPECT_LT(relativeDifference(s.pdf, bsdfPdf(m.params, flip(wo), s.wi)), 2e-3f)
                    << m.name;
                const Rgb f = bsdfEval(m.params, flip(wo), s.wi);
                for (int c = 0; c < 3; ++c)
                    EXPECT_LT(relativeDifference(s.f[c], f[c]), 2e-3f) << m.name;
            }
        }
    }
}

TEST(BsdfProperties, TwoSidedMaterialsMirrorTheUpperSide) {
    auto flip = [](glm::vec3 w) { return glm::vec3(w.x, w.y, -w.z); };
    TestRandom random(5);
    for (const NamedParams& m : allMaterials()) {
        if (!isOneSidedType(m.params.type) || !m.params.twoSided) continue;
        for (int i = 0; i < 100; ++i) {
            const glm::vec3 wo =
                directionFromCosine(0.05f + 0.95f * random.uniform(), 6.28f * random.uniform());
            const glm::vec3 wi =
                directionFromCosine(0.05f + 0.95f * random.uniform(), 6.28f * random.uniform());
            EXPECT_EQ(bsdfEval(m.params, wo, wi), bsdfEval(m.params, flip(wo), flip(wi))) << m.name;
            EXPECT_EQ(bsdfPdf(m.params, wo, wi), bsdfPdf(m.params, flip(wo), flip(wi))) << m.name;
            const float uc = random.uniform();
            const glm::vec2 u = random.uniform2();
            BsdfSample top, bottom;
            const bool a = bsdfSample(m.params, wo, uc, u, &top);
            const bool b = bsdfSample(m.params, flip(wo), uc, u, &bottom);
            ASSERT_EQ(a, b) << m.name;
            if (!a) continue;
            EXPECT_EQ(top.wi, flip(bottom.wi)) << m.name;
            EXPECT_EQ(top.f, bottom.f) << m.name;
            EXPECT_EQ(top.pdf, bottom.pdf) << m.name;
            EXPECT_LT(bottom.wi.z, 0.0f) << m.name;
        }
    }
}

TEST(BsdfProperties, NoNaNOrInfAtGrazingOrDegenerateDirections) {
    const std::vector<glm::vec3> directions = {{0, 0, 1},
                                               {0, 0, -1},
                                               {1, 0, 0},
                                               {0, -1, 0},
                                               glm::normalize(glm::vec3(1, 1, 0)),
                                               directionFromCosine(1e-7f, 0.3f),
                                               directionFromCosine(-1e-7f, 2.3f),
                                               directionFromCosine(1e-4f, 1.0f),
                                               directionFromCosine(0.9999999f, 0.5f),
                                               directionFromCosine(-0.5f, 0.2f),
                                               directionFromCosine(0.5f, 0.2f),
                                               {0, 0, 0}};
    for (const NamedParams& m : allMaterials()) {
        for (glm::vec3 wo : directions) {
            for (glm::vec3 wi : directions) {
                for (glm::vec3 candidate : {wi, -wo, glm::vec3(-wo.x, -wo.y, wo.z), wo}) {
                    const Rgb f = bsdfEval(m.params, wo, candidate);
                    const float pdf = bsdfPdf(m.params, wo, candidate);
                    ASSERT_TRUE(isFiniteRgb(f) && f.x >= 0.0f && f.y >= 0.0f && f.z >= 0.0f)
                        << m.name;
                    ASSERT_TRUE(std::isfinite(pdf) && pdf >= 0.0f) << m.name;
                }
            }
            TestRandom random(7);
            for (int i = 0; i < 300; ++i) {
                BsdfSample s;
                // Include the extremes of the unit square.
                glm::vec2 u = random.uniform2();
                float uc = random.uniform();
                if (i < 4) u = glm::vec2(i & 1 ? 0.99999994f : 0.0f, i & 2 ? 0.99999994f : 0.0f);
                if (i == 4) uc = 0.0f;
                if (i == 5) uc = 0.99999994f;
                if (!bsdfSample(m.params, wo, uc, u, &s)) continue;
                ASSERT_TRUE(std::isfinite(s.pdf) && s.pdf > 0.0f) << m.name;
                ASSERT_TRUE(isFiniteRgb(s.f) && s.f.x >= 0.0f && s.f.y >= 0.0f && s.f.z >= 0.0f)
                    << m.name;
                ASSERT_TRUE(isFiniteRgb(s.wi) && std::abs(glm::length(s.wi) - 1.0f) < 1e-3f)
                    << m.name;
                ASSERT_TRUE(std::isfinite(s.etaScale) && s.etaScale > 0.0f) << m.name;
                const Rgb weight = s.f * std::abs(s.wi.z) / s.pdf;
                ASSERT_TRUE(isFiniteRgb(weight)) << m.name;
            }
        }
        // Non-finite input is rejected, not propagated.
        const glm::vec3 nan(std::nanf(""), 0, 1);
        BsdfSample s;
        EXPECT_FALSE(bsdfSample(m.params, nan, 0.5f, glm::vec2(0.5f), &s)) << m.name;
        EXPECT_EQ(bsdfPdf(m.params, glm::vec3(0, 0, 1), nan), 0.0f) << m.name;
    }
}

TEST(BsdfProperties, RefractionSetsEtaScale) {
    const BsdfParams glass = dielectricParams(MaterialType::Dielectric, 1.5f);
    BsdfSample s;
    // uComponent close to 1 picks transmission.
    ASSERT_TRUE(bsdfSample(glass, glm::vec3(0, 0, 1), 0.99f, glm::vec2(0.5f), &s));
    EXPECT_TRUE(s.flags & BsdfFlags::Transmission);
    EXPECT_NEAR(s.etaScale, 2.25f, 1e-5f);
    EXPECT_NEAR(s.wi.z, -1.0f, 1e-6f);
    ASSERT_TRUE(bsdfSample(glass, glm::vec3(0, 0, -1), 0.99f, glm::vec2(0.5f), &s));
    EXPECT_NEAR(s.etaScale, 1.0f / 2.25f, 1e-5f);
    // Snell's law.
    const glm::vec3 wo = directionFromAngles(0.6f, 0.0f);
    ASSERT_TRUE(bsdfSample(glass, wo, 0.99f, glm::vec2(0.5f), &s));
    EXPECT_NEAR(std::sin(0.6f), 1.5f * std::sqrt(1.0f - s.wi.z * s.wi.z), 1e-5f);
    EXPECT_LT(s.wi.x * wo.x, 0.0f);  // continues to the other side of the normal
    // Thin dielectric: straight through, no scaling.
    const BsdfParams slab = dielectricParams(MaterialType::ThinDielectric, 1.5f);
    ASSERT_TRUE(bsdfSample(slab, wo, 0.99f, glm::vec2(0.5f), &s));
    EXPECT_EQ(s.wi, -wo);
    EXPECT_EQ(s.etaScale, 1.0f);
}

TEST(BsdfProperties, IndexMatchedRoughDielectricPassesStraightThrough) {
    const BsdfParams matched = dielectricParams(MaterialType::RoughDielectric, 1.0f, 0.3f, 0.3f);
    EXPECT_TRUE(bsdfFlags(matched) & BsdfFlags::Specular);
    const glm::vec3 wo = directionFromAngles(0.8f, 1.0f);
    BsdfSample s;
    ASSERT_TRUE(bsdfSample(matched, wo, 0.5f, glm::vec2(0.3f), &s));
    EXPECT_NEAR(glm::length(s.wi + wo), 0.0f, 1e-5f);
    EXPECT_NEAR(s.f.x * std::abs(s.wi.z) / s.pdf, 1.0f, 1e-5f);
}

TEST(BsdfProperties, FlagsDescribeEachMaterial) {
    using namespace BsdfFlags;
    EXPECT_EQ(bsdfFlags(diffuseParams(Rgb(0.5f))), uint32_t(Reflection | Diffuse));
    EXPECT_EQ(bsdfFlags(diffuseTransmitterParams(Rgb(0.5f))), uint32_t(Transmission | Diffuse));
    EXPECT_EQ(bsdfFlags(phongParams(10.0f)), uint32_t(Reflection | Diffuse | Glossy));
    EXPECT_EQ(bsdfFlags(wardParams(WardVariant::Balanced, 0.1f, 0.1f)),
              uint32_t(Reflection | Diffuse | Glossy));
    EXPECT_EQ(bsdfFlags(conductorParams(false, 0, 0)), uint32_t(Reflection | Specular));
    EXPECT_EQ(bsdfFlags(conductorParams(true, 0.1f, 0.1f)), uint32_t(Reflection | Glossy));
    EXPECT_EQ(bsdfFlags(dielectricParams(MaterialType::Dielectric, 1.5f)),
              uint32_t(Reflection | Transmission | Specular));
    EXPECT_EQ(bsdfFlags(dielectricParams(MaterialType::ThinDielectric, 1.5f)),
              uint32_t(Reflection | Transmission | Specular));
    EXPECT_EQ(bsdfFlags(dielectricParams(MaterialType::RoughDielectric, 1.5f)),
              uint32_t(Reflection | Transmission | Glossy));
    EXPECT_EQ(bsdfFlags(plasticParams(false, Rgb(0.5f), 1.5f)),
              uint32_t(Reflection | Diffuse | Specular));
    EXPECT_EQ(bsdfFlags(plasticParams(true, Rgb(0.5f), 1.5f)),
              uint32_t(Reflection | Diffuse | Glossy));
}

TEST(BsdfProperties, ResolveEvaluatesTexturesAndRelativeIors) {
    Scene scene;
    Material material;
    material.type = MaterialType::RoughConductor;
    material.specularReflectance = scene.addConstantTexture(Rgb(0.25f, 0.5f, 0.75f));
    material.eta = Rgb(0.2f, 0.4f, 1.5f);
    material.k = Rgb(3.0f, 2.5f, 2.0f);
    material.extIor = 1.25f;
    material.intIor = 1.875f;
    material.alphaU = 0.0f;
    material.alphaV = 0.3f;
    material.twoSided = true;
    const BsdfParams p = resolveBsdfParams(scene, material, glm::vec2(0.5f));
    EXPECT_EQ(p.type, MaterialType::RoughConductor);
    EXPECT_TRUE(p.twoSided);
    EXPECT_EQ(p.specularReflectance, Rgb(0.25f, 0.5f, 0.75f));
    EXPECT_EQ(p.specularTransmittance, Rgb(1.0f));
    EXPECT_EQ(p.reflectance, Rgb(0.5f));  // Mitsuba's default
    // Conductor IORs arrive relative to the exterior already (the loader divides by ext_eta).
    EXPECT_EQ(p.eta, material.eta);
    EXPECT_EQ(p.k, material.k);
    EXPECT_NEAR(p.eta1, 1.5f, 1e-6f);
    EXPECT_EQ(p.alphaU, kMinGgxAlpha);
    EXPECT_EQ(p.alphaV, 0.3f);
    Material bad = material;
    bad.extIor = std::nanf("");
    bad.intIor = -1.0f;
    const BsdfParams q = resolveBsdfParams(scene, bad, glm::vec2(0.5f));
    EXPECT_TRUE(std::isfinite(q.eta1) && q.eta1 > 0.0f);
}

TEST(BsdfProperties, AlbedoEstimatesAreSensible) {
    EXPECT_EQ(bsdfAlbedo(diffuseParams(Rgb(0.3f, 0.4f, 0.5f))), Rgb(0.3f, 0.4f, 0.5f));
    EXPECT_NEAR(bsdfAlbedo(conductorParams(false, 0, 0, Rgb(0.0f), Rgb(1.0f))).y, 1.0f, 1e-5f);
    EXPECT_NEAR(bsdfAlbedo(dielectricParams(MaterialType::Dielectric, 1.5f)).x, 1.0f, 1e-5f);
    const Rgb plastic = bsdfAlbedo(plasticParams(false, Rgb(0.5f), 1.5f));
    EXPECT_GT(plastic.x, 0.5f);
    EXPECT_LT(plastic.x, 0.6f);
}

}  // namespace
}  // namespace pg::test
