// The pieces around the guided direction sampler (host/cpu/guided_direction_sampler.h,
// host/bsdf/bsdf.h): the BSDF's delta selection probability against bsdfSample's actual
// choice, alpha = 1 and "no guide" as exact BSDF sampling, the GGX reflection concentration,
// the two-lobe BSDF approximation of Sec. 5 and how buildVertexGuidingDistribution applies the
// products.
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "guided_sampler_test_support.h"
#include "guiding/vmm_math.h"
#include "host/bsdf/bsdf_components.h"

namespace pg::test {
namespace {

float meanOf(const Rgb& value) { return (value.x + value.y + value.z) / 3.0f; }

// Probe directions over the whole sphere (world space).
std::vector<glm::vec3> probeDirections() {
    std::vector<glm::vec3> directions;
    for (int t = 0; t < 9; ++t) {
        for (int p = 0; p < 8; ++p) {
            directions.push_back(directionFromAngles((float(t) + 0.5f) * kTestPi / 9.0f,
                                                     (float(p) + 0.3f) * kTestPi / 4.0f));
        }
    }
    return directions;
}

TEST(BsdfDeltaSelection, PlasticChoosesTheCoatingExactlyBelowTheProbability) {
    // Several angles, two base colours (the selection weight depends on both), both sides of a
    // two-sided plastic.
    const float thetas[] = {0.0f, 0.4f, 0.9f, 1.3f, 1.52f};
    const Rgb bases[] = {Rgb(0.5f, 0.4f, 0.3f), Rgb(0.05f)};
    for (const Rgb& base : bases) {
        for (bool twoSided : {false, true}) {
            BsdfParams params = plasticParams(false, base, 1.5f);
            params.twoSided = twoSided;
            for (float theta : thetas) {
                glm::vec3 wo = directionFromAngles(theta, 0.6f);
                if (twoSided) wo.z = -wo.z;  // seen from below: mirrored to the upper side
                const float probability = bsdfDeltaSelectionProbability(params, wo);
                SCOPED_TRACE("theta " + std::to_string(theta) + ", two-sided " +
                             std::to_string(twoSided) + ", P " + std::to_string(probability));
                ASSERT_GT(probability, 0.0f);
                ASSERT_LT(probability, 1.0f);
                // A sweep of uComponent plus the two floats around the threshold.
                std::vector<float> components;
                for (int i = 0; i < 200; ++i) components.push_back((float(i) + 0.5f) / 200.0f);
                components.push_back(probability);
                components.push_back(std::nextafter(probability, 0.0f));
                for (float uComponent : components) {
                    BsdfSample sample;
                    ASSERT_TRUE(bsdfSample(params, wo, uComponent, glm::vec2(0.3f, 0.7f), &sample));
                    const bool specular = (sample.flags & BsdfFlags::Specular) != 0;
                    ASSERT_EQ(specular, uComponent < probability) << "uComponent " << uComponent;
                    if (specular) {
                        ASSERT_EQ(sample.pdf, probability);
                    }
                }
            }
        }
    }
    // Fresnel: the coating is chosen more often at grazing angles.
    const BsdfParams params = plasticParams(false, Rgb(0.5f), 1.5f);
    EXPECT_LT(bsdfDeltaSelectionProbability(params, directionFromAngles(0.1f, 0.0f)),
              bsdfDeltaSelectionProbability(params, directionFromAngles(1.4f, 0.0f)));
}

TEST(BsdfDeltaSelection, OneForPureDeltaZeroWithoutDeltaComponent) {
    TestRandom random(8);
    for (const GuidedTestMaterial& material : pureDeltaTestMaterials()) {
        for (float cosTheta : {0.9f, 0.3f, -0.5f}) {
            const glm::vec3 wo = directionFromCosine(cosTheta, 1.1f);
            const float probability = bsdfDeltaSelectionProbability(material.params, wo);
            if (material.params.type == MaterialType::Conductor && cosTheta < 0.0f) {
                EXPECT_EQ(probability, 0.0f) << material.name << ": one-sided, seen from below";
                continue;
            }
            EXPECT_EQ(probability, 1.0f) << material.name << ", cos " << cosTheta;
            for (int i = 0; i < 100; ++i) {
                BsdfSample sample;
                const float uComponent = random.uniform();
                if (!bsdfSample(material.params, wo, uComponent, random.uniform2(), &sample))
                    continue;
                ASSERT_NE(sample.flags & BsdfFlags::Specular, 0u) << material.name;
            }
        }
    }
    for (const GuidedTestMaterial& material : guidableTestMaterials()) {
        if (material.params.type == MaterialType::Plastic) continue;
        EXPECT_EQ(bsdfDeltaSelectionProbability(material.params, material.woLocal), 0.0f)
            << material.name;
    }
    // A one-sided plastic seen from below is black: nothing is selected.
    const BsdfParams plastic = plasticParams(false, Rgb(0.5f), 1.5f);
    EXPECT_EQ(bsdfDeltaSelectionProbability(plastic, glm::vec3(0.0f, 0.6f, -0.8f)), 0.0f);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    EXPECT_EQ(bsdfDeltaSelectionProbability(plastic, glm::vec3(nan, 0.0f, 1.0f)), 0.0f);
}

// Compares the sampler's output with bsdfSample's for the same numbers, bit for bit.
void expectExactBsdfSampling(const VertexDirectionSampler& sampler,
                             const GuidedTestMaterial& material, const ShadingFrame& frame,
                             const std::string& name) {
    TestRandom random(12);
    for (int i = 0; i < 1000; ++i) {
        const VertexDirectionRandom numbers = drawVertexRandom(random);
        VertexDirectionSample sample;
        BsdfSample reference;
        const bool expected = bsdfSample(material.params, material.woLocal, numbers.component,
                                         numbers.bsdf, &reference);
        ASSERT_EQ(sampler.sample(numbers, &sample), expected) << name;
        if (!expected) continue;
        ASSERT_FALSE(sample.fromGuide) << name;
        ASSERT_EQ(sample.wiLocal, reference.wi) << name;
        ASSERT_EQ(sample.wi, glm::normalize(frame.toWorld(reference.wi))) << name;
        ASSERT_EQ(sample.f, reference.f) << name;
        ASSERT_EQ(sample.pdf, reference.pdf) << name;
        ASSERT_EQ(sample.flags, reference.flags) << name;
        ASSERT_EQ(sample.etaScale, reference.etaScale) << name;
    }
    for (const glm::vec3& w : probeDirections()) {
        const glm::vec3 local = frame.toLocal(w);
        ASSERT_EQ(sampler.pdf(w, local), bsdfPdf(material.params, material.woLocal, local))
            << name;
    }
}

TEST(GuidedSamplerHelpers, AlphaOneIsExactlyBsdfSampling) {
    const ShadingFrame frame = tiltedShadingFrame();
    for (const GuidedTestMaterial& material : guidableTestMaterials()) {
        for (GuidingProduct product : kAllGuidingProducts) {
            const guiding::GuidingDistribution distribution =
                vertexDistribution(material, frame, product);
            VertexDirectionSampler sampler(material.params, frame, material.woLocal);
            sampler.enableGuiding(&distribution, 1.0f);
            EXPECT_TRUE(sampler.guided());
            expectExactBsdfSampling(sampler, material, frame,
                                    material.name + ", alpha 1, " + guidingProductName(product));
        }
    }
}

TEST(GuidedSamplerHelpers, WithoutDistributionIsExactlyBsdfSampling) {
    const ShadingFrame frame = tiltedShadingFrame();
    for (const GuidedTestMaterial& material : guidableTestMaterials()) {
        VertexDirectionSampler plain(material.params, frame, material.woLocal);
        EXPECT_FALSE(plain.guided());
        expectExactBsdfSampling(plain, material, frame, material.name + ", no guiding");
        VertexDirectionSampler refused(material.params, frame, material.woLocal);
        refused.enableGuiding(nullptr, 0.5f);
        EXPECT_FALSE(refused.guided());
        expectExactBsdfSampling(refused, material, frame, material.name + ", null distribution");
    }
}

TEST(GuidedSamplerHelpers, GgxReflectionKappaIsMonotoneAndClamped) {
    // kappa = 1 / (2 alpha^2) in the unclamped range.
    EXPECT_FLOAT_EQ(ggxReflectionKappa(0.5f), 2.0f);
    EXPECT_FLOAT_EQ(ggxReflectionKappa(0.1f), 50.0f);
    float previous = std::numeric_limits<float>::infinity();
    for (float alpha = 1e-5f; alpha < 4.0f; alpha *= 1.05f) {
        const float kappa = ggxReflectionKappa(alpha);
        ASSERT_TRUE(std::isfinite(kappa)) << "alpha " << alpha;
        ASSERT_GT(kappa, 0.0f) << "alpha " << alpha;
        ASSERT_LE(kappa, 1e4f) << "alpha " << alpha;
        ASSERT_LE(kappa, previous) << "alpha " << alpha << ": not non-increasing";
        previous = kappa;
    }
    // Rougher surfaces spread more: strictly decreasing once above the clamp.
    EXPECT_LT(ggxReflectionKappa(0.3f), ggxReflectionKappa(0.2f));
    // Tiny and zero roughness hit the clamp instead of overflowing.
    EXPECT_EQ(ggxReflectionKappa(0.0f), 1e4f);
    EXPECT_EQ(ggxReflectionKappa(1e-6f), 1e4f);
    EXPECT_EQ(ggxReflectionKappa(-1.0f), 1e4f);
}

TEST(GuidedSamplerHelpers, BsdfApproximationCoversReflectionOnlyMaterials) {
    const ShadingFrame frame = tiltedShadingFrame();
    for (const GuidedTestMaterial& material : guidableTestMaterials()) {
        guiding::BsdfApproximation approximation;
        const bool covered = approximateBsdf(material.params, frame, material.woLocal,
                                             &approximation);
        const bool transmissive = (bsdfFlags(material.params) & BsdfFlags::Transmission) != 0;
        EXPECT_EQ(covered, !transmissive) << material.name;
        if (!covered) continue;
        // The diffuse lobe sits around the normal on wo's side.
        const glm::vec3 expectedNormal = material.woLocal.z < 0.0f ? -frame.n : frame.n;
        EXPECT_NEAR(glm::length(approximation.normal - expectedNormal), 0.0f, 1e-6f)
            << material.name;
        EXPECT_GE(approximation.diffuseWeight, 0.0f) << material.name;
        EXPECT_GE(approximation.glossy.weight, 0.0f) << material.name;
        EXPECT_GT(approximation.diffuseWeight + approximation.glossy.weight, 0.0f)
            << material.name;
        const MaterialType type = material.params.type;
        if (type == MaterialType::Diffuse || type == MaterialType::Plastic) {
            EXPECT_EQ(approximation.glossy.weight, 0.0f) << material.name;
            EXPECT_NEAR(approximation.diffuseWeight, meanOf(material.params.reflectance),
                        1e-6f)
                << material.name;
        }
        if (type == MaterialType::RoughConductor || type == MaterialType::RoughPlastic) {
            // The glossy lobe points along wo mirrored about the shading normal.
            const glm::vec3 mirror = frame.toWorld(
                glm::vec3(-material.woLocal.x, -material.woLocal.y, material.woLocal.z));
            EXPECT_NEAR(glm::length(approximation.glossy.mean - mirror), 0.0f, 1e-5f)
                << material.name;
            const MicrofacetRoughness roughness = bsdfRoughness(material.params);
            EXPECT_FLOAT_EQ(approximation.glossy.kappa,
                            ggxReflectionKappa(std::sqrt(roughness.alphaX * roughness.alphaY)))
                << material.name;
            EXPECT_GT(approximation.glossy.weight, 0.0f) << material.name;
        }
        if (type == MaterialType::RoughConductor) {
            EXPECT_EQ(approximation.diffuseWeight, 0.0f) << material.name;
        }
    }
    for (const GuidedTestMaterial& material : pureDeltaTestMaterials()) {
        guiding::BsdfApproximation approximation;
        EXPECT_FALSE(approximateBsdf(material.params, frame, material.woLocal, &approximation))
            << material.name;
    }
}

TEST(GuidedSamplerHelpers, VertexDistributionAppliesTheRequestedProduct) {
    const ShadingFrame frame = tiltedShadingFrame();
    guiding::GuidingDistribution plain;
    ASSERT_TRUE(guidingTestField().findDistribution(guidingQueryPoint(), plain));
    auto samePdf = [&](const guiding::GuidingDistribution& a,
                       const guiding::GuidingDistribution& b, float relative) {
        for (const glm::vec3& w : probeDirections()) {
            const float pa = a.pdf(w), pb = b.pdf(w);
            if (std::abs(pa - pb) > relative * std::max(pa, pb) + 1e-12f) return false;
        }
        return true;
    };
    for (const GuidedTestMaterial& material : guidableTestMaterials()) {
        const guiding::GuidingDistribution radiance =
            vertexDistribution(material, frame, GuidingProduct::Radiance);
        const guiding::GuidingDistribution cosine =
            vertexDistribution(material, frame, GuidingProduct::Cosine);
        const guiding::GuidingDistribution bsdf =
            vertexDistribution(material, frame, GuidingProduct::Bsdf);
        // Radiance: the field's own warped mixture.
        EXPECT_TRUE(samePdf(radiance, plain, 0.0f)) << material.name;
        const bool transmissive = (bsdfFlags(material.params) & BsdfFlags::Transmission) != 0;
        if (transmissive) {
            // Both hemispheres matter: no product is applied.
            EXPECT_TRUE(samePdf(cosine, plain, 0.0f)) << material.name;
            EXPECT_TRUE(samePdf(bsdf, plain, 0.0f)) << material.name;
            continue;
        }
        // Cosine: the product with the clamped-cosine lobe around the normal on wo's side.
        guiding::GuidingDistribution expectedCosine = plain;
        expectedCosine.applyCosineProduct(material.woLocal.z < 0.0f ? -frame.n : frame.n);
        EXPECT_TRUE(samePdf(cosine, expectedCosine, 0.0f)) << material.name;
        // The product moves probability to wo's side of the surface.
        const glm::vec3 side = material.woLocal.z < 0.0f ? -frame.n : frame.n;
        double upper = 0.0, lower = 0.0, upperPlain = 0.0, lowerPlain = 0.0;
        for (const glm::vec3& w : probeDirections()) {
            (glm::dot(w, side) > 0.0f ? upper : lower) += cosine.pdf(w);
            (glm::dot(w, side) > 0.0f ? upperPlain : lowerPlain) += plain.pdf(w);
        }
        EXPECT_GT(upper / (upper + lower), upperPlain / (upperPlain + lowerPlain))
            << material.name;
        // Bsdf: the product with approximateBsdf's lobes.
        guiding::BsdfApproximation approximation;
        ASSERT_TRUE(approximateBsdf(material.params, frame, material.woLocal, &approximation));
        guiding::GuidingDistribution expectedBsdf = plain;
        expectedBsdf.applyBsdfProduct(approximation);
        EXPECT_TRUE(samePdf(bsdf, expectedBsdf, 0.0f)) << material.name;
        if (approximation.glossy.weight == 0.0f) {
            // A purely diffuse approximation is the cosine lobe: same as the cosine product.
            EXPECT_TRUE(samePdf(bsdf, cosine, 1e-3f)) << material.name;
        }
    }
}

}  // namespace
}  // namespace pg::test
