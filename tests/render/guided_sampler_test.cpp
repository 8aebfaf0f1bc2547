// The guided direction sampler of one path vertex (host/cpu/guided_direction_sampler.h, paper
// Eq. 3 and Sec. 5 "Materials, Mirrors and Glass") with a real guiding distribution: a
// guiding::Field fitted to synthetic samples, queried with findDistribution and multiplied by
// each product (radiance, cosine, BSDF approximation). For every material kind and
// alpha in {0.25, 0.5, 1}:
//  - pdf() integrates over the sphere to alpha * (integral of bsdfPdf) + (1 - alpha)(1 - P_delta),
//    which is 1 - P_delta when BSDF sampling never fails,
//  - sampled non-delta directions report pdf() as their density, delta ones P_delta,
//  - the directional albedo estimated with the guided sampler agrees with plain BSDF sampling,
//  - sampled directions follow pdf() (chi-square),
//  - purely specular materials are never guided.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bsdf/chi_square.h"
#include "guided_sampler_test_support.h"

namespace pg::test {
namespace {

std::string configName(const GuidedTestMaterial& material, GuidingProduct product, float alpha) {
    return material.name + ", product " + guidingProductName(product) + ", alpha " +
           std::to_string(alpha);
}

// Integral over the sphere of a density given in world space, by the adaptive Simpson rule of
// chi_square.h on 12 x 24 (theta, phi) cells with absolute tolerance 1e-7 per cell: Simpson's
// own error estimate then bounds the total error by about 288 * 1e-7 ~ 3e-5, and the float
// evaluation of the densities adds ~1e-6 relative (measured: the largest deviation over all
// configurations is ~1.3e-6). The assertions allow 3e-4, ten times the quadrature bound, which
// covers the error estimate misjudging the sharpest lobe (GGX alpha 0.12 at the mirror
// direction, the kappa-60 guide lobe), and is far below what a wrong factor produces (e.g. a
// missing (1 - P_delta) for plastic: >= 0.25 * 0.107 = 0.027).
double integrateDensity(const DirectionPdf& density) {
    return integrateOverSphere(density, 12, 24, 1e-7);
}
constexpr double kIntegralTolerance = 3e-4;

// Fraction of bsdfSample calls that produce a non-delta direction (what the integral of bsdfPdf
// must equal), with its standard error.
struct Fraction {
    double value = 0.0;
    double standardError = 0.0;
};
Fraction nonDeltaSampleFraction(const GuidedTestMaterial& material, int count, uint64_t seed) {
    TestRandom random(seed);
    int produced = 0;
    for (int i = 0; i < count; ++i) {
        const float uComponent = random.uniform();
        BsdfSample sample;
        if (bsdfSample(material.params, material.woLocal, uComponent, random.uniform2(),
                       &sample) &&
            (sample.flags & BsdfFlags::Specular) == 0)
            ++produced;
    }
    Fraction out;
    out.value = double(produced) / count;
    out.standardError = std::sqrt(std::max(out.value * (1.0 - out.value), 1e-12) / count);
    return out;
}

TEST(GuidedSampler, FieldFitsTheSyntheticTarget) {
    guiding::GuidingDistribution distribution;
    ASSERT_TRUE(guidingTestField().findDistribution(guidingQueryPoint(), distribution));
    EXPECT_GE(distribution.mixture().lobeCount, 2);
    // The fit puts more density towards the strongest emitter than opposite to it.
    const glm::vec3 strongest = guidingTestTarget().emitters[0].directionOrPosition;
    EXPECT_GT(distribution.pdf(strongest), 10.0f * distribution.pdf(-strongest));
}

TEST(GuidedSampler, DensityIntegratesToOneMinusDeltaProbability) {
    const ShadingFrame frame = tiltedShadingFrame();
    double worstDeviation = 0.0;
    for (const GuidedTestMaterial& material : guidableTestMaterials()) {
        const float deltaProbability =
            bsdfDeltaSelectionProbability(material.params, material.woLocal);
        const double bsdfIntegral = integrateDensity([&](glm::vec3 w) {
            return double(bsdfPdf(material.params, material.woLocal, frame.toLocal(w)));
        });
        // The BSDF part integrates to the probability that BSDF sampling yields a non-delta
        // direction: 1 - P_delta unless the sampler can fail (microfacet samples below the
        // horizon, one-sided materials seen from below).
        const Fraction produced = nonDeltaSampleFraction(material, 100000, 17);
        std::printf("%-32s P_delta %.4f  int bsdfPdf %.5f  non-delta sample fraction %.5f\n",
                    material.name.c_str(), deltaProbability, bsdfIntegral, produced.value);
        EXPECT_NEAR(bsdfIntegral, produced.value,
                    kIntegralTolerance + 4.0 * produced.standardError)
            << material.name;
        EXPECT_LE(bsdfIntegral, 1.0 - deltaProbability + kIntegralTolerance) << material.name;

        for (GuidingProduct product : kAllGuidingProducts) {
            const guiding::GuidingDistribution distribution =
                vertexDistribution(material, frame, product);
            for (float alpha : kTestBsdfSelectionProbabilities) {
                VertexDirectionSampler sampler(material.params, frame, material.woLocal);
                sampler.enableGuiding(&distribution, alpha);
                ASSERT_TRUE(sampler.guided()) << configName(material, product, alpha);
                const double integral = integrateDensity(
                    [&](glm::vec3 w) { return double(sampler.pdf(w, frame.toLocal(w))); });
                const double expected =
                    alpha * bsdfIntegral + (1.0 - alpha) * (1.0 - deltaProbability);
                worstDeviation = std::max(worstDeviation, std::abs(integral - expected));
                EXPECT_NEAR(integral, expected, kIntegralTolerance)
                    << configName(material, product, alpha);
            }
        }
    }
    std::printf("largest |integral of pdf - expected| over all configurations: %.2e\n",
                worstDeviation);
}

// What sample() reports (density, value, flags, etaScale) is what pdf() and the BSDF evaluate
// for the direction it returns; that the density is the right one is tested by
// DensityIntegratesToOneMinusDeltaProbability and SampledDirectionsFollowPdfChiSquare.
TEST(GuidedSampler, SamplesReportWhatPdfAndTheBsdfEvaluate) {
    const ShadingFrame frame = tiltedShadingFrame();
    for (const GuidedTestMaterial& material : guidableTestMaterials()) {
        const float deltaProbability =
            bsdfDeltaSelectionProbability(material.params, material.woLocal);
        for (GuidingProduct product : kAllGuidingProducts) {
            const guiding::GuidingDistribution distribution =
                vertexDistribution(material, frame, product);
            for (float alpha : kTestBsdfSelectionProbabilities) {
                const std::string name = configName(material, product, alpha);
                VertexDirectionSampler sampler(material.params, frame, material.woLocal);
                sampler.enableGuiding(&distribution, alpha);
                TestRandom random(1000 + uint64_t(alpha * 100.0f));
                const int count = 4000;
                int fromGuide = 0, checked = 0;
                for (int i = 0; i < count; ++i) {
                    const VertexDirectionRandom numbers = drawVertexRandom(random);
                    VertexDirectionSample sample;
                    if (!sampler.sample(numbers, &sample)) continue;
                    ASSERT_NEAR(glm::length(sample.wi), 1.0f, 1e-5f) << name;
                    const glm::vec3 local = frame.toLocal(sample.wi);
                    ASSERT_NEAR(glm::length(local - sample.wiLocal), 0.0f, 1e-5f) << name;
                    if ((sample.flags & BsdfFlags::Specular) != 0) {
                        // A delta component keeps its discrete probability (Sec. 5).
                        ASSERT_FALSE(sample.fromGuide) << name;
                        ASSERT_NEAR(sample.pdf, deltaProbability, 1e-6f * deltaProbability)
                            << name;
                        continue;
                    }
                    const float density = sampler.pdf(sample.wi, sample.wiLocal);
                    ++checked;
                    if (!sample.fromGuide) {
                        // A BSDF-sampled direction: Eq. 3 with the density bsdfSample reported.
                        // That agrees with bsdfPdf(wi) only to the BSDF's own sample-vs-eval
                        // rounding (bsdf_properties_test allows 2e-3: the rough dielectric
                        // recomputes the half vector from wi), so pdf() is checked to that and
                        // the combination itself to 1e-4.
                        BsdfSample bsdf;
                        ASSERT_TRUE(bsdfSample(material.params, material.woLocal, numbers.component,
                                               numbers.bsdf, &bsdf));
                        const float combined = alpha * bsdf.pdf + (1.0f - alpha) *
                                                                      (1.0f - deltaProbability) *
                                                                      distribution.pdf(sample.wi);
                        ASSERT_NEAR(sample.pdf, combined, 1e-4f * combined) << name;
                        ASSERT_NEAR(sample.pdf, density, 2e-3f * density) << name << ", sample " << i;
                        continue;
                    }
                    ASSERT_NEAR(sample.pdf, density, 1e-4f * density) << name << ", sample " << i;
                    ++fromGuide;
                    // A guided direction is evaluated, not sampled, by the BSDF.
                    const Rgb f = bsdfEval(material.params, material.woLocal, sample.wiLocal);
                    ASSERT_EQ(sample.f, f) << name;
                    ASSERT_NE(sample.flags & (BsdfFlags::Diffuse | BsdfFlags::Glossy), 0u);
                    // Transmission only for materials that transmit; the far side of a
                    // reflection-only surface is a zero-valued reflection.
                    const bool transmits =
                        (bsdfFlags(material.params) & BsdfFlags::Transmission) != 0;
                    const bool transmission =
                        transmits && sample.wiLocal.z * material.woLocal.z < 0.0f;
                    ASSERT_EQ((sample.flags & BsdfFlags::Transmission) != 0, transmission);
                    if (!transmits) {
                        ASSERT_NE(sample.flags & BsdfFlags::Reflection, 0u);
                    }
                    if (transmission && (material.params.type == MaterialType::RoughDielectric ||
                                         material.params.type == MaterialType::Principled)) {
                        // etaScale = (IOR on wi's side / IOR on wo's side)^2, as bsdfSample.
                        const float expected = material.woLocal.z > 0.0f ? 2.25f : 1.0f / 2.25f;
                        ASSERT_NEAR(sample.etaScale, expected, 1e-5f) << name;
                    } else {
                        ASSERT_EQ(sample.etaScale, 1.0f) << name;
                    }
                }
                // Non-delta directions come from the guide or from BSDF sampling.
                const double nonDelta =
                    (1.0 - alpha) * (1.0 - deltaProbability) +
                    alpha * nonDeltaSampleFraction(material, 20000, 23).value;
                if (nonDelta > 0.0) {
                    EXPECT_GT(checked, 0.5 * nonDelta * count) << name;
                }
                // The guide is chosen with probability (1 - alpha)(1 - P_delta) (Eq. 3 after the
                // delta choice); binomial standard deviation, 5 sigma.
                const double p = (1.0 - alpha) * (1.0 - deltaProbability);
                EXPECT_NEAR(double(fromGuide) / count, p,
                            5.0 * std::sqrt(p * (1.0 - p) / count) + 1e-9)
                    << name;
            }
        }
    }
}

struct MeanWithError {
    double mean[3] = {0.0, 0.0, 0.0};
    double standardError[3] = {0.0, 0.0, 0.0};
};

// Mean and standard error of per-sample weights (failed samples count as 0).
class WeightAccumulator {
public:
    void add(const Rgb& weight) {
        for (int c = 0; c < 3; ++c) {
            sum_[c] += double(weight[c]);
            sumSquares_[c] += double(weight[c]) * double(weight[c]);
        }
    }
    MeanWithError result(int count) const {
        MeanWithError out;
        for (int c = 0; c < 3; ++c) {
            out.mean[c] = sum_[c] / count;
            const double variance = std::max(sumSquares_[c] / count - out.mean[c] * out.mean[c], 0.0);
            out.standardError[c] = std::sqrt(variance / (count - 1));
        }
        return out;
    }

private:
    double sum_[3] = {0.0, 0.0, 0.0};
    double sumSquares_[3] = {0.0, 0.0, 0.0};
};

// Directional albedo int f |cos| dw estimated with plain BSDF sampling.
MeanWithError bsdfAlbedo(const GuidedTestMaterial& material, int count, uint64_t seed) {
    TestRandom random(seed);
    WeightAccumulator accumulator;
    for (int i = 0; i < count; ++i) {
        const float uComponent = random.uniform();
        BsdfSample sample;
        if (!bsdfSample(material.params, material.woLocal, uComponent, random.uniform2(), &sample))
            continue;
        accumulator.add(sample.f * (std::abs(sample.wi.z) / sample.pdf));
    }
    return accumulator.result(count);
}

// The same with the guided sampler (delta samples included: f is their weight / |cos|).
MeanWithError guidedAlbedo(const VertexDirectionSampler& sampler, int count, uint64_t seed) {
    TestRandom random(seed);
    WeightAccumulator accumulator;
    for (int i = 0; i < count; ++i) {
        VertexDirectionSample sample;
        if (!sampler.sample(drawVertexRandom(random), &sample)) continue;
        accumulator.add(sample.f * (std::abs(sample.wiLocal.z) / sample.pdf));
    }
    return accumulator.result(count);
}

TEST(GuidedSampler, DirectionalAlbedoIsUnbiased) {
    // alpha >= 0.25 bounds every weight by f |cos| / (alpha bsdfPdf): the estimators have finite
    // variance, so the difference of the means is normal with the combined standard error. 4.5
    // sigma over the 270 comparisons (10 materials x 3 products x 3 alphas x 3 channels) keeps
    // the chance of a false alarm near 2e-3 (and the seeds are fixed), while a density that is
    // off by 1% on this sample count already shows as > 10 sigma.
    const ShadingFrame frame = tiltedShadingFrame();
    const int bsdfCount = 100000, guidedCount = 40000;
    double worstSigma = 0.0;
    for (const GuidedTestMaterial& material : guidableTestMaterials()) {
        const MeanWithError reference = bsdfAlbedo(material, bsdfCount, 5);
        double materialWorst = 0.0;
        for (GuidingProduct product : kAllGuidingProducts) {
            const guiding::GuidingDistribution distribution =
                vertexDistribution(material, frame, product);
            for (float alpha : kTestBsdfSelectionProbabilities) {
                VertexDirectionSampler sampler(material.params, frame, material.woLocal);
                sampler.enableGuiding(&distribution, alpha);
                const MeanWithError guided =
                    guidedAlbedo(sampler, guidedCount, 77 + uint64_t(product) * 10 +
                                                           uint64_t(alpha * 4.0f));
                for (int c = 0; c < 3; ++c) {
                    const double combined =
                        std::hypot(reference.standardError[c], guided.standardError[c]);
                    const double difference = std::abs(guided.mean[c] - reference.mean[c]);
                    EXPECT_LE(difference, 4.5 * combined + 1e-7)
                        << configName(material, product, alpha) << ", channel " << c
                        << ": guided " << guided.mean[c] << " +- " << guided.standardError[c]
                        << ", BSDF " << reference.mean[c] << " +- " << reference.standardError[c];
                    if (combined > 0.0) materialWorst = std::max(materialWorst, difference / combined);
                }
            }
        }
        std::printf("%-32s albedo (BSDF sampling) %.4f %.4f %.4f +- %.4f; largest guided "
                    "deviation %.2f sigma\n",
                    material.name.c_str(), reference.mean[0], reference.mean[1],
                    reference.mean[2], reference.standardError[0], materialWorst);
        worstSigma = std::max(worstSigma, materialWorst);
    }
    std::printf("largest deviation over all configurations: %.2f sigma\n", worstSigma);
}

TEST(GuidedSampler, SampledDirectionsFollowPdfChiSquare) {
    // Diffuse and rough conductor (no delta component, so every sample has a density), guided
    // with the cosine and BSDF products, in world space. Sidak-corrected 1% overall level.
    const ShadingFrame frame = tiltedShadingFrame();
    const std::vector<GuidedTestMaterial> all = guidableTestMaterials();
    std::vector<GuidedTestMaterial> materials;
    for (const GuidedTestMaterial& material : all) {
        if (material.name == "diffuse one-sided" || material.name == "rough conductor")
            materials.push_back(material);
    }
    ASSERT_EQ(materials.size(), 2u);
    const GuidingProduct products[] = {GuidingProduct::Cosine, GuidingProduct::Bsdf};
    const float alphas[] = {0.25f, 0.5f};
    const double significance = sidakSignificance(0.01, 8);
    for (const GuidedTestMaterial& material : materials) {
        for (GuidingProduct product : products) {
            const guiding::GuidingDistribution distribution =
                vertexDistribution(material, frame, product);
            for (float alpha : alphas) {
                VertexDirectionSampler sampler(material.params, frame, material.woLocal);
                sampler.enableGuiding(&distribution, alpha);
                TestRandom guideRandom(31 + uint64_t(product));
                ChiSquareConfig config;
                config.thetaBins = 18;
                config.phiBins = 36;
                config.sampleCount = 150000;
                config.integrationTolerance = 1e-7;
                config.seed = 11 + uint64_t(alpha * 8.0f);
                const ChiSquareResult result = runChiSquareTest(
                    [&](float uComponent, glm::vec2 u, glm::vec3* direction) {
                        VertexDirectionRandom random;
                        random.component = uComponent;
                        random.bsdf = u;
                        random.guideSelect = guideRandom.uniform();
                        const float a = guideRandom.uniform();
                        const float b = guideRandom.uniform();
                        random.guide = glm::vec3(a, b, guideRandom.uniform());
                        VertexDirectionSample sample;
                        if (!sampler.sample(random, &sample)) return false;
                        *direction = sample.wi;
                        return true;
                    },
                    [&](glm::vec3 w) { return double(sampler.pdf(w, frame.toLocal(w))); },
                    config);
                const std::string name = configName(material, product, alpha);
                std::printf("chi-square %-44s statistic %.1f, dof %d, p %.3f, pdf integral "
                            "%.5f, sampled %.5f\n",
                            name.c_str(), result.statistic, result.degreesOfFreedom,
                            result.pValue, result.pdfIntegral, result.sampledFraction);
                EXPECT_TRUE(result.failure.empty()) << name << ": " << result.failure;
                EXPECT_GT(result.pValue, significance) << name;
                EXPECT_NEAR(result.pdfIntegral, result.sampledFraction, 5e-3) << name;
            }
        }
    }
}

TEST(GuidedSampler, PureDeltaMaterialsStayUnguided) {
    const ShadingFrame frame = tiltedShadingFrame();
    // Any fitted distribution: the sampler must refuse it for a purely specular BSDF.
    const guiding::GuidingDistribution distribution =
        vertexDistribution(guidableTestMaterials()[0], frame, GuidingProduct::Radiance);
    for (const GuidedTestMaterial& material : pureDeltaTestMaterials()) {
        EXPECT_EQ(bsdfDeltaSelectionProbability(material.params, material.woLocal), 1.0f)
            << material.name;
        guiding::GuidingDistribution unused;
        EXPECT_FALSE(buildVertexGuidingDistribution(guidingTestField(), guidingQueryPoint(),
                                                    material.params, frame, material.woLocal,
                                                    GuidingProduct::Cosine, &unused))
            << material.name;
        VertexDirectionSampler sampler(material.params, frame, material.woLocal);
        sampler.enableGuiding(&distribution, 0.25f);
        EXPECT_FALSE(sampler.guided()) << material.name;
        TestRandom random(3);
        for (int i = 0; i < 500; ++i) {
            const VertexDirectionRandom numbers = drawVertexRandom(random);
            VertexDirectionSample sample;
            BsdfSample reference;
            const bool produced = sampler.sample(numbers, &sample);
            ASSERT_EQ(produced, bsdfSample(material.params, material.woLocal, numbers.component,
                                           numbers.bsdf, &reference))
                << material.name;
            if (!produced) continue;
            ASSERT_FALSE(sample.fromGuide);
            ASSERT_NE(sample.flags & BsdfFlags::Specular, 0u) << material.name;
            ASSERT_EQ(sample.wiLocal, reference.wi);
            ASSERT_EQ(sample.f, reference.f);
            ASSERT_EQ(sample.pdf, reference.pdf);
            ASSERT_EQ(sample.etaScale, reference.etaScale);
        }
        const glm::vec3 probe = glm::normalize(glm::vec3(0.2f, 0.3f, 0.9f));
        EXPECT_EQ(sampler.pdf(probe, frame.toLocal(probe)), 0.0f) << material.name;
    }
}

}  // namespace
}  // namespace pg::test
