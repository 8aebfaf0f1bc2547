// Chi-square goodness-of-fit of every non-delta BSDF sampling routine against bsdfPdf, for
// several viewing angles and roughnesses (both sides of the rough dielectric, the diffuse part
// of the smooth plastic). Delta samples are left out of the histogram; bsdfPdf covers exactly
// the non-delta part, so its integral equals the fraction of non-delta samples.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "bsdf_test_support.h"
#include "chi_square.h"

namespace pg::test {
namespace {

struct ChiSquareCase {
    std::string name;
    BsdfParams params;
    float thetaODegrees;  // > 90: wo below the surface
    float phiODegrees = 30.0f;
};

std::vector<ChiSquareCase> chiSquareCases() {
    std::vector<ChiSquareCase> cases;
    cases.push_back({"diffuse_30", diffuseParams(Rgb(0.8f)), 30});
    cases.push_back({"diffuse_85", diffuseParams(Rgb(0.8f)), 85});
    BsdfParams twoSidedDiffuse = diffuseParams(Rgb(0.8f));
    twoSidedDiffuse.twoSided = true;
    cases.push_back({"diffuse_twosided_below_130", twoSidedDiffuse, 130});
    cases.push_back({"difftrans_40", diffuseTransmitterParams(Rgb(0.7f)), 40});
    cases.push_back({"difftrans_below_150", diffuseTransmitterParams(Rgb(0.7f)), 150});
    cases.push_back({"phong_n10_30", phongParams(10.0f), 30});
    cases.push_back({"phong_n200_70", phongParams(200.0f, Rgb(0.2f), Rgb(0.7f)), 70});
    cases.push_back({"ward_original_0.2_40", wardParams(WardVariant::Original, 0.2f, 0.2f), 40});
    cases.push_back({"ward_duer_aniso_0.05_0.4_60",
                     wardParams(WardVariant::Duer, 0.05f, 0.4f, Rgb(0.1f), Rgb(0.8f)), 60});
    cases.push_back({"ward_balanced_0.3_80", wardParams(WardVariant::Balanced, 0.3f, 0.3f), 80});
    for (float alpha : {0.05f, 0.3f, 1.0f}) {
        for (float theta : {0.0f, 40.0f, 80.0f}) {
            cases.push_back(
                {"roughconductor_a" + std::to_string(alpha) + "_" + std::to_string(int(theta)),
                 conductorParams(true, alpha, alpha), theta});
        }
    }
    cases.push_back({"roughconductor_aniso_0.08_0.4_60", conductorParams(true, 0.08f, 0.4f), 60});
    BsdfParams twoSidedConductor = conductorParams(true, 0.2f, 0.2f);
    twoSidedConductor.twoSided = true;
    cases.push_back({"roughconductor_twosided_below_120", twoSidedConductor, 120});
    for (float alpha : {0.1f, 0.5f}) {
        for (float theta : {20.0f, 70.0f, 160.0f, 110.0f}) {
            cases.push_back({"roughdielectric_eta1.5_a" + std::to_string(alpha) + "_" +
                                 std::to_string(int(theta)),
                             dielectricParams(MaterialType::RoughDielectric, 1.5f, alpha, alpha),
                             theta});
        }
    }
    cases.push_back({"roughdielectric_eta0.75_aniso_45",
                     dielectricParams(MaterialType::RoughDielectric, 0.75f, 0.15f, 0.3f), 45});
    cases.push_back({"roughdielectric_eta1.33_grazing_below_95",
                     dielectricParams(MaterialType::RoughDielectric, 1.33f, 0.2f, 0.2f), 95});
    for (float theta : {30.0f, 75.0f}) {
        cases.push_back({"plastic_diffuse_" + std::to_string(int(theta)),
                         plasticParams(false, Rgb(0.5f, 0.3f, 0.2f), 1.5f), theta});
    }
    for (float alpha : {0.1f, 0.4f}) {
        for (float theta : {30.0f, 75.0f}) {
            cases.push_back(
                {"roughplastic_a" + std::to_string(alpha) + "_" + std::to_string(int(theta)),
                 plasticParams(true, Rgb(0.5f, 0.3f, 0.2f), 1.5f, alpha), theta});
        }
    }
    // Beckmann (Mitsuba's default distribution): its visible-slope sampler at normal,
    // oblique and grazing views, anisotropic, through both sides of the dielectric.
    for (float alpha : {0.05f, 0.5f}) {
        for (float theta : {0.0f, 50.0f, 85.0f}) {
            cases.push_back({"roughconductor_beckmann_a" + std::to_string(alpha) + "_" +
                                 std::to_string(int(theta)),
                             beckmann(conductorParams(true, alpha, alpha)), theta});
        }
    }
    cases.push_back({"roughconductor_beckmann_aniso_0.08_0.4_60",
                     beckmann(conductorParams(true, 0.08f, 0.4f)), 60});
    for (float theta : {30.0f, 150.0f}) {
        cases.push_back(
            {"roughdielectric_beckmann_eta1.5_a0.3_" + std::to_string(int(theta)),
             beckmann(dielectricParams(MaterialType::RoughDielectric, 1.5f, 0.3f, 0.3f)), theta});
    }
    cases.push_back({"roughplastic_beckmann_a0.2_60",
                     beckmann(plasticParams(true, Rgb(0.5f, 0.3f, 0.2f), 1.5f, 0.2f)), 60});
    // Coatings: the material's sample refracted out of the layer (its density times the
    // refraction's Jacobian), and the rough interface's lobe mixed in.
    for (float theta : {20.0f, 70.0f}) {
        cases.push_back({"coating_diffuse_" + std::to_string(int(theta)),
                         coated(diffuseParams(Rgb(0.8f)), CoatingType::Smooth, 1.5f), theta});
        cases.push_back({"coating_roughconductor_0.3_" + std::to_string(int(theta)),
                         coated(conductorParams(true, 0.3f, 0.3f), CoatingType::Smooth, 1.5f,
                                Rgb(0.2f)),
                         theta});
        cases.push_back({"roughcoating_diffuse_0.2_" + std::to_string(int(theta)),
                         coated(diffuseParams(Rgb(0.6f)), CoatingType::Rough, 1.5f, Rgb(0.0f), 0.2f),
                         theta});
    }
    cases.push_back({"roughcoating_roughplastic_60",
                     coated(plasticParams(true, Rgb(0.5f, 0.3f, 0.2f), 1.4f, 0.3f),
                            CoatingType::Rough, 1.6f, Rgb(0.1f), 0.1f),
                     60});
    cases.push_back({"coating_eta0.7_diffuse_30",  // (total internal reflection above 44 deg)
                     coated(diffuseParams(Rgb(0.8f)), CoatingType::Smooth, 0.7f), 30});
    // A rough layer seen from below: its interface lobe alone.
    for (float theta : {120.0f, 160.0f}) {
        cases.push_back({"roughcoating_diffuse_0.2_below_" + std::to_string(int(theta)),
                         coated(diffuseParams(Rgb(0.6f)), CoatingType::Rough, 1.5f, Rgb(0.0f), 0.2f),
                         theta});
    }
    return cases;
}

TEST(BsdfChiSquare, EverySamplerMatchesItsPdf) {
    const std::vector<ChiSquareCase> cases = chiSquareCases();
    const double significance = sidakSignificance(0.01, int(cases.size()));
    uint64_t seed = 1234;
    for (const ChiSquareCase& testCase : cases) {
        const glm::vec3 wo = directionFromAngles(testCase.thetaODegrees * kTestPi / 180.0f,
                                                 testCase.phiODegrees * kTestPi / 180.0f);
        const BsdfParams params = testCase.params;
        DirectionSampler sampler = [&](float uComponent, glm::vec2 u, glm::vec3* direction) {
            BsdfSample s;
            if (!bsdfSample(params, wo, uComponent, u, &s)) return false;
            if (s.flags & BsdfFlags::Specular) return false;
            *direction = s.wi;
            return true;
        };
        DirectionPdf pdf = [&](glm::vec3 wi) { return double(bsdfPdf(params, wo, wi)); };
        ChiSquareConfig config;
        config.seed = ++seed;
        const ChiSquareResult result = runChiSquareTest(sampler, pdf, config);
        std::printf(
            "[chi2] %-42s p = %.4f  chi2 = %9.1f  dof = %4d  pdf integral = %.5f  non-delta "
            "fraction = %.5f\n",
            testCase.name.c_str(), result.pValue, result.statistic, result.degreesOfFreedom,
            result.pdfIntegral, result.sampledFraction);
        EXPECT_TRUE(result.failure.empty()) << testCase.name << ": " << result.failure;
        EXPECT_GT(result.pValue, significance) << testCase.name << ": chi2 " << result.statistic
                                               << " with " << result.degreesOfFreedom << " dof";
        // The pdf integrates to the probability of a non-delta sample (a loose check; the
        // chi-square test is the sharp one).
        EXPECT_NEAR(result.pdfIntegral, result.sampledFraction, 2e-3) << testCase.name;
    }
}

TEST(ChiSquare, UpperTailMatchesKnownQuantiles) {
    // chi^2 quantiles: P(X > 3.841) = 0.05 for 1 dof, P(X > 18.307) = 0.05 for 10 dof,
    // P(X > 124.342) = 0.05 for 100 dof.
    EXPECT_NEAR(chiSquareUpperTail(3.841459, 1), 0.05, 1e-5);
    EXPECT_NEAR(chiSquareUpperTail(18.307038, 10), 0.05, 1e-5);
    EXPECT_NEAR(chiSquareUpperTail(124.342113, 100), 0.05, 1e-5);
    EXPECT_NEAR(chiSquareUpperTail(2.0, 2), std::exp(-1.0), 1e-12);
}

TEST(ChiSquare, RejectsAWrongPdf) {
    // Samples cosine-weighted but claims a uniform hemisphere: must be rejected.
    DirectionSampler sampler = [](float, glm::vec2 u, glm::vec3* direction) {
        BsdfSample s;
        if (!bsdfSample(diffuseParams(Rgb(1.0f)), glm::vec3(0, 0, 1), 0.5f, u, &s)) return false;
        *direction = s.wi;
        return true;
    };
    DirectionPdf uniform = [](glm::vec3 w) { return w.z > 0.0f ? 1.0 / (2.0 * kTestPi) : 0.0; };
    ChiSquareConfig config;
    config.sampleCount = 100000;
    config.thetaBins = 18;
    config.phiBins = 36;
    const ChiSquareResult result = runChiSquareTest(sampler, uniform, config);
    EXPECT_LT(result.pValue, 1e-6);
}

}  // namespace
}  // namespace pg::test
