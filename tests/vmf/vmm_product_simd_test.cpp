// SIMD products (productWithCosineSimd / productWithBsdfApproximationSimd, Width 4 SSE4.1 and
// Width 8 AVX2+FMA) against the scalar references productWithCosineScalar /
// productWithBsdfApproximationScalar, lane by lane: weights within 1e-5 relative, kappa, mean
// and distance identical (the kernels repeat the scalar float operations; only exp and the
// Eq. 6 normalisation are polynomial). Random mixtures of 1..32 lobes, kappas from 0 to beyond
// 1e5, normals random, grazing, opposite and not unit, degenerate weights; plus the fallbacks,
// the merge path (K * M > 32), and the normalisation / sampling of the SIMD products.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "guiding/sphere_utils.h"
#include "guiding/vmm_math.h"
#include "guiding/vmm_simd.h"
#include "vmf_test_utils.h"

namespace guiding {
namespace {

constexpr double kWeightTolerance = 1e-5;  // relative, per normalised weight
constexpr double kKappaTolerance = 1e-6;   // relative (the kernels reproduce kappa exactly)
constexpr double kMeanTolerance = 1e-6;    // absolute per component of a unit vector
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInfinity = std::numeric_limits<float>::infinity();

// kappa from 0 to kMaxKappa: log-uniform over [1e-6, 1e5] with exact 0, 1e5, 1e6 and the cap.
float randomKappa(std::mt19937& rng) {
    const float u = test::uniformFloat(rng);
    if (u < 0.05f) return 0.0f;
    if (u < 0.10f) return 1e5f;
    if (u < 0.13f) return 1e6f;
    if (u < 0.15f) return kMaxKappa;
    return std::pow(10.0f, -6.0f + 11.0f * test::uniformFloat(rng));
}

// Weights in (0, 1]; with `degenerate`, some are 0, negative, NaN, +inf or FLT_MAX.
float randomWeight(std::mt19937& rng, bool degenerate) {
    const float weight = 0.01f + test::uniformFloat(rng);
    if (!degenerate) return weight;
    const float u = test::uniformFloat(rng);
    if (u < 0.05f) return 0.0f;
    if (u < 0.10f) return -weight;
    if (u < 0.15f) return kNaN;
    if (u < 0.20f) return kInfinity;
    if (u < 0.25f) return FLT_MAX;
    return weight;
}

VMFMixture randomMixture(std::mt19937& rng, int lobeCount, bool degenerateWeights) {
    std::vector<VMFLobe> lobes;
    std::vector<float> distances;
    for (int i = 0; i < lobeCount; ++i) {
        lobes.push_back(VMFLobe{test::randomUnitVector(rng), randomKappa(rng),
                                randomWeight(rng, degenerateWeights)});
        distances.push_back(test::uniformFloat(rng) < 0.3f ? kInfinity
                                                            : 0.1f + 10.0f * test::uniformFloat(rng));
    }
    VMFMixture mixture;
    EXPECT_TRUE(makeMixture(lobes, mixture, distances));
    return mixture;
}

// Normals: random, grazing (perpendicular to a lobe mean), opposite or equal to a lobe mean,
// and random but not unit (length 1e-3 .. 1e3: the products renormalise).
glm::vec3 randomNormal(std::mt19937& rng, const VMFMixture& mixture, int mode) {
    const int lane = std::min(mixture.lobeCount - 1, int(test::uniformFloat(rng) * mixture.lobeCount));
    const glm::vec3 mean = getLobe(mixture, lane).mean;
    switch (mode % 5) {
        case 1: return buildOrthonormalBasis(mean).tangent;
        case 2: return -mean;
        case 3: return mean;
        case 4: return std::pow(10.0f, -3.0f + 6.0f * test::uniformFloat(rng)) *
                       test::randomUnitVector(rng);
        default: return test::randomUnitVector(rng);
    }
}

BsdfApproximation randomBsdf(std::mt19937& rng, const VMFMixture& mixture, int mode) {
    BsdfApproximation bsdf;
    bsdf.normal = randomNormal(rng, mixture, mode);
    bsdf.diffuseWeight = (mode % 3 == 0) ? 0.0f : 0.05f + test::uniformFloat(rng);
    const glm::vec3 glossyMean = randomNormal(rng, mixture, mode / 5);
    bsdf.glossy = VMFLobe{glossyMean, randomKappa(rng),
                          (mode % 3 == 1) ? 0.0f : 0.05f + test::uniformFloat(rng)};
    return bsdf;
}

// The factor lobes as the products form them (positive finite weight, renormalised mean).
std::vector<VMFLobe> factorLobes(const BsdfApproximation& bsdf) {
    std::vector<VMFLobe> lobes;
    auto positive = [](float w) { return w > 0.0f && std::isfinite(w); };
    if (positive(bsdf.diffuseWeight)) {
        lobes.push_back(VMFLobe{safeNormalize(bsdf.normal), kClampedCosineKappa, bsdf.diffuseWeight});
    }
    if (positive(bsdf.glossy.weight)) {
        lobes.push_back(VMFLobe{safeNormalize(bsdf.glossy.mean), bsdf.glossy.kappa, bsdf.glossy.weight});
    }
    return lobes;
}

// Absolute allowance per normalised product weight (output lane k * M + m): an exp result
// below FLT_MIN (exponents in [-104, -87.3], possible with a sharp factor lobe) is a denormal
// with an absolute error of up to ~1 ulp = 2^-149 in either implementation; the weight carries
// it times w_a w_b C_a C_b / C_ab, divided by the total weight. Allow 4 ulps. A normalised
// weight below FLT_MIN is itself a denormal, resolved to 2^-149: allow 2 ulps of that too.
std::vector<double> denormalSlack(const VMFMixture& mixture, const std::vector<VMFLobe>& factors) {
    const int count = std::clamp<int>(mixture.lobeCount, 0, kMaxLobes);
    std::vector<double> magnitude;
    double total = 0.0;
    for (int lane = 0; lane < count; ++lane) {
        VMFLobe a = getLobe(mixture, lane);
        if (!(a.weight > 0.0f && std::isfinite(a.weight))) a.weight = 0.0f;
        for (const VMFLobe& b : factors) {
            const VMFLobe product = vmfWeightedProductFloat(a, b);
            total += product.weight;
            magnitude.push_back(double(a.weight) * b.weight * vmfNormalization(a.kappa) *
                                vmfNormalization(b.kappa) / vmfNormalization(product.kappa));
        }
    }
    std::vector<double> slack(kMaxLobes * 2, 0x1p-148);
    if (total > 0.0) {
        for (size_t i = 0; i < magnitude.size(); ++i) slack[i] += magnitude[i] * 0x1p-147 / total;
    }
    return slack;
}

struct ProductComparison {
    double worstWeight = 0.0;  // relative, over weights >= 1e-30
    double worstKappa = 0.0;
    double worstMean = 0.0;
    double worstMoment = 0.0;  // merged products: |first moment difference|
    int lanes = 0;
    int mixtures = 0;

    void compareLane(const VMFMixture& simd, const VMFMixture& scalar, int lane, double slack) {
        const float w = simd.weight[lane], wRef = scalar.weight[lane];
        ASSERT_TRUE(std::isfinite(w)) << "lane " << lane;
        EXPECT_LE(std::abs(double(w) - wRef), kWeightTolerance * wRef + slack)
            << "lane " << lane << " weight simd " << w << " scalar " << wRef;
        if (wRef >= 1e-30f) worstWeight = std::max(worstWeight, std::abs(double(w) / wRef - 1.0));
        const float k = simd.kappa[lane], kRef = scalar.kappa[lane];
        EXPECT_LE(std::abs(double(k) - kRef), kKappaTolerance * kRef)
            << "lane " << lane << " kappa simd " << k << " scalar " << kRef;
        if (kRef > 0.0f) worstKappa = std::max(worstKappa, std::abs(double(k) / kRef - 1.0));
        const glm::vec3 mean = getLobe(simd, lane).mean, meanRef = getLobe(scalar, lane).mean;
        for (int axis = 0; axis < 3; ++axis) {
            const double difference = std::abs(double(mean[axis]) - meanRef[axis]);
            EXPECT_LE(difference, kMeanTolerance) << "lane " << lane << " mean axis " << axis;
            worstMean = std::max(worstMean, difference);
        }
        EXPECT_EQ(simd.distance[lane], scalar.distance[lane]) << "lane " << lane;
        ++lanes;
    }

    // Every lane (padding included) of a product without merge.
    void compare(const VMFMixture& simd, const VMFMixture& scalar,
                 const std::vector<double>& slack) {
        ASSERT_EQ(simd.lobeCount, scalar.lobeCount);
        for (int lane = 0; lane < kMaxLobes; ++lane) compareLane(simd, scalar, lane, slack[lane]);
        ++mixtures;
    }

    // A merged product (kMaxLobes - 1 heaviest product lobes sorted by weight, the rest merged
    // into the last lane). Weights that differ by less than the ~1e-6 between the
    // implementations may swap places in the sort, so: the sorted weights agree position by
    // position; with `matchLobes`, every kept SIMD lobe is a kept scalar lobe with the same
    // kappa, mean and distance; and the first moment sum w rbar mu of the whole product (which
    // the merge preserves) agrees. Without matchLobes (degenerate weights such as FLT_MAX,
    // whose products tie within rounding) a tie may also straddle the merge boundary.
    void compareMerged(const VMFMixture& simd, const VMFMixture& scalar, double slack,
                       bool matchLobes) {
        ASSERT_EQ(simd.lobeCount, kMaxLobes);
        ASSERT_EQ(scalar.lobeCount, kMaxLobes);
        for (int lane = 0; lane < kMaxLobes; ++lane) {
            const double w = simd.weight[lane], wRef = scalar.weight[lane];
            EXPECT_LE(std::abs(w - wRef), kWeightTolerance * wRef + slack) << "lane " << lane;
            if (wRef >= 1e-30) worstWeight = std::max(worstWeight, std::abs(w / wRef - 1.0));
        }
        for (int lane = 0; matchLobes && lane + 1 < kMaxLobes; ++lane) {
            bool found = false;
            for (int other = 0; other + 1 < kMaxLobes && !found; ++other) {
                found = simd.kappa[lane] == scalar.kappa[other] &&
                        getLobe(simd, lane).mean == getLobe(scalar, other).mean &&
                        simd.distance[lane] == scalar.distance[other] &&
                        std::abs(double(simd.weight[lane]) - scalar.weight[other]) <=
                            kWeightTolerance * scalar.weight[other] + slack;
            }
            EXPECT_TRUE(found) << "kept lobe " << lane << " kappa " << simd.kappa[lane]
                               << " weight " << simd.weight[lane] << " not in the scalar product";
            ++lanes;
        }
        auto firstMoment = [](const VMFMixture& mixture) {
            glm::dvec3 moment(0.0);
            for (int lane = 0; lane < mixture.lobeCount; ++lane) {
                moment += double(mixture.weight[lane]) *
                          kappaToMeanCosine(double(mixture.kappa[lane])) *
                          glm::dvec3(getLobe(mixture, lane).mean);
            }
            return moment;
        };
        const double momentDifference = glm::length(firstMoment(simd) - firstMoment(scalar));
        EXPECT_LE(momentDifference, kWeightTolerance);
        worstMoment = std::max(worstMoment, momentDifference);
        ++mixtures;
    }

    void print(const char* what) const {
        std::printf("[ metric   ] %s: %d mixtures, %d lanes; max rel weight diff %.3g, "
                    "kappa %.3g, max abs mean diff %.3g, first moment diff %.3g\n",
                    what, mixtures, lanes, worstWeight, worstKappa, worstMean, worstMoment);
    }
};

template <int Width>
void compareCosineProducts(uint32_t seed, bool degenerateWeights, ProductComparison& comparison) {
    std::mt19937 rng(seed);
    const bool failedBefore = ::testing::Test::HasFailure();
    for (int lobeCount = 1; lobeCount <= kMaxLobes; ++lobeCount) {
        for (int trial = 0; trial < 10; ++trial) {
            const VMFMixture mixture = randomMixture(rng, lobeCount, degenerateWeights);
            const glm::vec3 normal = randomNormal(rng, mixture, trial);
            const VMFMixture scalar = productWithCosineScalar(mixture, normal);
            const VMFMixture simd = productWithCosineSimd<Width>(mixture, normal);
            const std::vector<VMFLobe> factors = {
                VMFLobe{safeNormalize(normal), kClampedCosineKappa, 1.0f}};
            comparison.compare(simd, scalar, denormalSlack(mixture, factors));
            if (::testing::Test::HasFailure() && !failedBefore) {
                ADD_FAILURE() << "lobes " << lobeCount << " trial " << trial;
                return;
            }
        }
    }
}

template <int Width>
void compareBsdfProducts(uint32_t seed, bool degenerateWeights, ProductComparison& direct,
                         ProductComparison& merged) {
    std::mt19937 rng(seed);
    const bool failedBefore = ::testing::Test::HasFailure();
    for (int lobeCount = 1; lobeCount <= kMaxLobes; ++lobeCount) {
        for (int trial = 0; trial < 15; ++trial) {
            const VMFMixture mixture = randomMixture(rng, lobeCount, degenerateWeights);
            const BsdfApproximation bsdf = randomBsdf(rng, mixture, trial);
            const VMFMixture scalar = productWithBsdfApproximationScalar(mixture, bsdf);
            const VMFMixture simd = productWithBsdfApproximationSimd<Width>(mixture, bsdf);
            const std::vector<VMFLobe> factors = factorLobes(bsdf);
            const std::vector<double> slack = denormalSlack(mixture, factors);
            if (lobeCount * int(factors.size()) <= kMaxLobes) {
                direct.compare(simd, scalar, slack);
            } else {
                merged.compareMerged(simd, scalar, *std::max_element(slack.begin(), slack.end()),
                                     !degenerateWeights);
            }
            if (::testing::Test::HasFailure() && !failedBefore) {
                ADD_FAILURE() << "lobes " << lobeCount << " trial " << trial;
                return;
            }
        }
    }
}

template <int Width>
void compareAllProducts(const char* isa) {
    ProductComparison cosine, cosineDegenerate, bsdf, bsdfMerged;
    compareCosineProducts<Width>(100 + Width, false, cosine);
    compareCosineProducts<Width>(200 + Width, true, cosineDegenerate);
    compareBsdfProducts<Width>(300 + Width, false, bsdf, bsdfMerged);
    compareBsdfProducts<Width>(400 + Width, true, bsdf, bsdfMerged);
    const std::string prefix = std::string(isa) + " vs scalar, ";
    cosine.print((prefix + "cosine product").c_str());
    cosineDegenerate.print((prefix + "cosine product, degenerate weights").c_str());
    bsdf.print((prefix + "BSDF product <= 32 lobes").c_str());
    bsdfMerged.print((prefix + "BSDF product merged to 32 lobes").c_str());
    EXPECT_EQ(cosine.mixtures, kMaxLobes * 10);
    EXPECT_GT(bsdf.mixtures, 400);
    EXPECT_GT(bsdfMerged.mixtures, 100);
}

TEST(VmmProductSimd, SseMatchesScalar) { compareAllProducts<4>("SSE"); }

TEST(VmmProductSimd, Avx2MatchesScalar) {
    if (!cpuSupportsAvx2()) GTEST_SKIP() << "CPU without AVX2+FMA";
    compareAllProducts<8>("AVX2");
}

TEST(VmmProductSimd, DispatchMatchesScalar) {
    std::mt19937 rng(11);
    ProductComparison comparison;
    for (int trial = 0; trial < 40; ++trial) {
        const VMFMixture mixture = randomMixture(rng, 1 + trial % 16, false);
        const glm::vec3 normal = randomNormal(rng, mixture, trial);
        comparison.compare(productWithCosine(mixture, normal),
                           productWithCosineScalar(mixture, normal),
                           std::vector<double>(kMaxLobes, 0.0));
        BsdfApproximation bsdf = randomBsdf(rng, mixture, trial);
        bsdf.glossy.kappa = std::min(bsdf.glossy.kappa, 1e3f);  // no denormal exps here
        comparison.compare(productWithBsdfApproximation(mixture, bsdf),
                           productWithBsdfApproximationScalar(mixture, bsdf),
                           std::vector<double>(kMaxLobes, 0.0));
    }
}

// Runs `check` with the SSE and, where available, the AVX2 versions of both products.
template <class Check>
void forEachWidth(const Check& check) {
    check(&productWithCosineSimd<4>, &productWithBsdfApproximationSimd<4>, "SSE");
    if (cpuSupportsAvx2()) check(&productWithCosineSimd<8>, &productWithBsdfApproximationSimd<8>, "AVX2");
}
using CosineProduct = VMFMixture (*)(const VMFMixture&, glm::vec3);
using BsdfProduct = VMFMixture (*)(const VMFMixture&, const BsdfApproximation&);

TEST(VmmProductSimd, FallbacksMatchTheScalar) {
    forEachWidth([](CosineProduct cosine, BsdfProduct bsdfProduct, const char* isa) {
        SCOPED_TRACE(isa);
        ProductComparison comparison;
        const std::vector<double> noSlack(kMaxLobes, 0.0);
        // Empty mixture and all weights invalid: the cosine lobe itself (1 lobe, weight 1).
        const VMFMixture empty;
        std::mt19937 rng(12);
        VMFMixture badWeights = randomMixture(rng, 9, false);
        for (int lane = 0; lane < 9; ++lane) badWeights.weight[lane] = (lane % 2) ? kNaN : -1.0f;
        const glm::vec3 normal(0.0f, 0.6f, 0.8f);
        for (const VMFMixture& mixture : {empty, badWeights}) {
            const VMFMixture simd = cosine(mixture, normal);
            EXPECT_EQ(simd.lobeCount, 1);
            EXPECT_EQ(simd.kappa[0], kClampedCosineKappa);
            EXPECT_EQ(simd.weight[0], 1.0f);
            comparison.compare(simd, productWithCosineScalar(mixture, normal), noSlack);
        }
        // Glossy-only approximation opposite sharp lobes: every product underflows, the
        // result is the glossy lobe.
        VMFMixture sharp;
        const VMFLobe sharpLobes[2] = {{{0, 0, -1}, 1e5f, 0.5f}, {{0, 0.6f, -0.8f}, 1e6f, 0.5f}};
        ASSERT_TRUE(makeMixture(sharpLobes, sharp));
        BsdfApproximation glossyOnly;
        glossyOnly.diffuseWeight = 0.0f;
        glossyOnly.glossy = VMFLobe{{0, 0, 1}, 1e5f, 0.7f};
        const VMFMixture underflow = bsdfProduct(sharp, glossyOnly);
        EXPECT_EQ(underflow.lobeCount, 1);
        EXPECT_EQ(underflow.kappa[0], 1e5f);
        comparison.compare(underflow, productWithBsdfApproximationScalar(sharp, glossyOnly), noSlack);
        // M = 0 (no positive BSDF weight, NaN included): the input, normalised.
        BsdfApproximation nothing;
        nothing.diffuseWeight = kNaN;
        nothing.glossy.weight = -1.0f;
        const VMFMixture normalized = bsdfProduct(sharp, nothing);
        EXPECT_EQ(normalized.lobeCount, 2);
        EXPECT_FLOAT_EQ(normalized.weight[0] + normalized.weight[1], 1.0f);
        comparison.compare(normalized, productWithBsdfApproximationScalar(sharp, nothing), noSlack);
        // BSDF fallback with both lobes: all mixture weights NaN.
        BsdfApproximation both;
        both.glossy = VMFLobe{{1, 0, 0}, 50.0f, 1.0f};
        const VMFMixture bothFallback = bsdfProduct(badWeights, both);
        EXPECT_EQ(bothFallback.lobeCount, 2);
        comparison.compare(bothFallback, productWithBsdfApproximationScalar(badWeights, both), noSlack);
        EXPECT_EQ(comparison.mixtures, 5);
    });
}

TEST(VmmProductSimd, GarbageBeyondLobeCountAndOutOfRangeCountsAreIgnored) {
    forEachWidth([](CosineProduct cosine, BsdfProduct bsdfProduct, const char* isa) {
        SCOPED_TRACE(isa);
        std::mt19937 rng(13);
        ProductComparison comparison;
        const std::vector<double> noSlack(kMaxLobes * 2, 0.0);
        BsdfApproximation bsdf;
        bsdf.normal = glm::vec3(0.0f, 0.0f, 2.0f);  // not unit
        bsdf.glossy = VMFLobe{glm::normalize(glm::vec3(0.2f, 0.1f, 1.0f)), 80.0f, 0.5f};
        for (int lobeCount : {1, 3, 5, 13, 16, 17}) {
            VMFMixture mixture = randomMixture(rng, kMaxLobes, false);
            mixture.lobeCount = lobeCount;  // lanes beyond: real-looking lobes, must not count
            for (int lane = lobeCount + 1; lane < kMaxLobes; lane += 2) {
                mixture.weight[lane] = kNaN;
                mixture.kappa[lane] = kNaN;
                mixture.meanX[lane] = kNaN;
            }
            const VMFMixture scalarCosine = productWithCosineScalar(mixture, bsdf.normal);
            EXPECT_EQ(scalarCosine.lobeCount, lobeCount);
            comparison.compare(cosine(mixture, bsdf.normal), scalarCosine, noSlack);
            comparison.compare(bsdfProduct(mixture, bsdf),
                               productWithBsdfApproximationScalar(mixture, bsdf), noSlack);
        }
        for (int lobeCount : {-3, 40}) {
            VMFMixture mixture = randomMixture(rng, kMaxLobes, false);
            mixture.lobeCount = lobeCount;
            comparison.compare(cosine(mixture, bsdf.normal),
                               productWithCosineScalar(mixture, bsdf.normal), noSlack);
        }
        EXPECT_EQ(comparison.mixtures, 14);
    });
}

TEST(VmmProductSimd, ProductsIntegrateToOne) {
    // Broad enough lobes for the spherical Fibonacci rule (kappa <= 60, product kappa <= 140).
    forEachWidth([](CosineProduct cosine, BsdfProduct bsdfProduct, const char* isa) {
        std::mt19937 rng(14);
        double worst = 0.0;
        for (int lobeCount : {1, 7, 20, 32}) {
            std::vector<VMFLobe> lobes;
            for (int i = 0; i < lobeCount; ++i) {
                lobes.push_back(VMFLobe{test::randomUnitVector(rng), 60.0f * test::uniformFloat(rng),
                                        0.05f + test::uniformFloat(rng)});
            }
            VMFMixture mixture;
            ASSERT_TRUE(makeMixture(lobes, mixture));
            normalizeWeights(mixture);
            BsdfApproximation bsdf;
            bsdf.normal = test::randomUnitVector(rng);
            bsdf.diffuseWeight = 0.3f;
            bsdf.glossy = VMFLobe{test::randomUnitVector(rng), 80.0f, 0.7f};
            for (const VMFMixture& product : {cosine(mixture, bsdf.normal), bsdfProduct(mixture, bsdf)}) {
                const double integral = test::fibonacciIntegral(
                    [&](glm::vec3 d) { return double(mixturePdf(product, d)); }, 1u << 17);
                EXPECT_NEAR(integral, 1.0, 1e-4) << isa << " lobes " << lobeCount;
                worst = std::max(worst, std::abs(integral - 1.0));
                double weightSum = 0.0;
                for (int lane = 0; lane < product.lobeCount; ++lane) weightSum += product.weight[lane];
                EXPECT_NEAR(weightSum, 1.0, 1e-6);
            }
        }
        std::printf("[ metric   ] %s products: max |integral - 1| %.2e\n", isa, worst);
    });
}

TEST(VmmProductSimd, BsdfProductSamplingPassesChiSquare) {
    // The dispatched (SIMD) BSDF product with 2 x 20 lobes (merge path): samples against pdf.
    std::mt19937 rng(15);
    std::vector<VMFLobe> lobes;
    for (int i = 0; i < 20; ++i) {
        lobes.push_back(VMFLobe{test::randomUnitVector(rng), 30.0f * test::uniformFloat(rng),
                                0.05f + test::uniformFloat(rng)});
    }
    VMFMixture mixture;
    ASSERT_TRUE(makeMixture(lobes, mixture));
    BsdfApproximation bsdf;
    bsdf.normal = glm::vec3(0.0f, 0.0f, 1.0f);
    bsdf.diffuseWeight = 0.5f;
    bsdf.glossy = VMFLobe{glm::normalize(glm::vec3(0.4f, 0.0f, 0.9f)), 40.0f, 0.5f};
    const VMFMixture product = productWithBsdfApproximation(mixture, bsdf);
    ASSERT_EQ(product.lobeCount, kMaxLobes);
    const test::ChiSquareResult result = test::chiSquareTest(
        [&](std::mt19937& r) {
            return sampleMixture(product, glm::vec3{test::uniformFloat(r), test::uniformFloat(r),
                                                    test::uniformFloat(r)});
        },
        [&](glm::dvec3 d) { return double(mixturePdfScalar(product, glm::vec3(d))); },
        glm::dvec3(0, 0, 1), test::kPiLong, 40, 24, 400000, 4321);
    std::printf("[ metric   ] SIMD BSDF product sampling chi2=%.1f dof=%d p=%.3g\n",
                result.statistic, result.degreesOfFreedom, result.pValue);
    EXPECT_NEAR(result.expectedTotal, 1.0, 1e-3);
    EXPECT_GT(result.pValue, 1e-3);
}

}  // namespace
}  // namespace guiding
