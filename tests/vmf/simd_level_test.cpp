// The SIMD override (guiding/vmm_simd_level.h): names and parsing, refusal of an unsupported
// level, and that every dispatching kernel (mixture pdf and per-lobe pdfs, warp, cosine and
// BSDF products, the fit's E-step) follows the active level: Scalar bit-identical to the scalar
// references, Sse4 and Avx2 within their documented tolerances of them (vmm_math.h, fit_estep.h).
#include <cmath>
#include <cstddef>
#include <cstring>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "guiding/fit_batch.h"
#include "guiding/fit_estep.h"
#include "guiding/vmm_math.h"
#include "guiding/vmm_simd.h"
#include "guiding/vmm_simd_level.h"

namespace guiding {
namespace {

// Restores the level that was active when the test started.
class SimdLevelTest : public ::testing::Test {
protected:
    void TearDown() override { setSimdLevel(saved_); }
    std::vector<SimdLevel> supportedLevels() const {
        std::vector<SimdLevel> levels = {SimdLevel::Scalar, SimdLevel::Sse4};
        if (simdLevelSupported(SimdLevel::Avx2)) levels.push_back(SimdLevel::Avx2);
        return levels;
    }

private:
    SimdLevel saved_ = activeSimdLevel();
};

VMFMixture randomMixture(std::mt19937_64& engine, int lobeCount) {
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    const float kappas[] = {0.0f, 1e-6f, 1e-3f, 1.0f, 10.0f, 100.0f, 1e4f, 1e5f, 1e7f};
    VMFMixture mixture;
    mixture.lobeCount = lobeCount;
    for (int k = 0; k < lobeCount; ++k) {
        const glm::vec3 mean = glm::normalize(
            glm::vec3(uniform(engine), uniform(engine), uniform(engine)) - 0.5f);
        const float distance = k % 3 == 0 ? std::numeric_limits<float>::infinity()
                                          : 0.1f + 10.0f * uniform(engine);
        setLobe(mixture, k, VMFLobe{mean, kappas[k % 9], 0.01f + uniform(engine)}, distance);
    }
    normalizeWeights(mixture);
    return mixture;
}

bool sameBits(const VMFMixture& a, const VMFMixture& b) {
    return a.lobeCount == b.lobeCount && std::memcmp(a.weight, b.weight, sizeof a.weight) == 0 &&
           std::memcmp(a.kappa, b.kappa, sizeof a.kappa) == 0 &&
           std::memcmp(a.meanX, b.meanX, sizeof a.meanX) == 0 &&
           std::memcmp(a.meanY, b.meanY, sizeof a.meanY) == 0 &&
           std::memcmp(a.meanZ, b.meanZ, sizeof a.meanZ) == 0 &&
           std::memcmp(a.distance, b.distance, sizeof a.distance) == 0;
}

// Worst relative difference of the weights (kappa, mean and distance must agree exactly or to
// the products' documented 1e-5).
double worstWeightDifference(const VMFMixture& a, const VMFMixture& b) {
    double worst = 0.0;
    for (int k = 0; k < b.lobeCount; ++k)
        worst = std::max(worst, double(std::abs(a.weight[k] - b.weight[k])) /
                                    std::max(double(b.weight[k]), 1e-30));
    return worst;
}

TEST_F(SimdLevelTest, NamesParseAndDefault) {
    EXPECT_EQ(activeSimdLevel(), bestSupportedSimdLevel());
    EXPECT_EQ(bestSupportedSimdLevel() == SimdLevel::Avx2, cpuSupportsAvx2());
    for (SimdLevel level : {SimdLevel::Scalar, SimdLevel::Sse4, SimdLevel::Avx2}) {
        SimdLevel parsed = SimdLevel::Scalar;
        ASSERT_TRUE(parseSimdLevel(simdLevelName(level), &parsed)) << simdLevelName(level);
        EXPECT_EQ(parsed, level);
    }
    EXPECT_STREQ(simdLevelName(SimdLevel::Scalar), "scalar");
    EXPECT_STREQ(simdLevelName(SimdLevel::Sse4), "sse4");
    EXPECT_STREQ(simdLevelName(SimdLevel::Avx2), "avx2");
    SimdLevel untouched = SimdLevel::Sse4;
    for (const char* bad : {"", "AVX2", "sse", "sse4.1", "avx", " scalar", "avx512"}) {
        EXPECT_FALSE(parseSimdLevel(bad, &untouched)) << bad;
        EXPECT_EQ(untouched, SimdLevel::Sse4);
    }
}

TEST_F(SimdLevelTest, UnsupportedOrInvalidLevelsAreRefused) {
    EXPECT_THROW(setSimdLevel(static_cast<SimdLevel>(7)), std::invalid_argument);
    if (cpuSupportsAvx2()) {
        setSimdLevel(SimdLevel::Avx2);
        EXPECT_EQ(activeSimdLevel(), SimdLevel::Avx2);
    } else {
        try {
            setSimdLevel(SimdLevel::Avx2);
            FAIL() << "avx2 accepted on a CPU without AVX2";
        } catch (const std::invalid_argument& error) {
            EXPECT_NE(std::string(error.what()).find("avx2"), std::string::npos) << error.what();
            EXPECT_NE(std::string(error.what()).find("AVX2"), std::string::npos) << error.what();
        }
        EXPECT_NE(activeSimdLevel(), SimdLevel::Avx2);
    }
    setSimdLevel(SimdLevel::Scalar);
    EXPECT_EQ(activeSimdLevel(), SimdLevel::Scalar);
}

// Every mixture kernel of vmm_math.h at every supported level against the scalar reference.
TEST_F(SimdLevelTest, MixtureKernelsFollowTheLevel) {
    std::mt19937_64 engine(5);
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    for (SimdLevel level : supportedLevels()) {
        SCOPED_TRACE(simdLevelName(level));
        setSimdLevel(level);
        double worstPdf = 0.0, worstWeight = 0.0;
        for (int trial = 0; trial < 300; ++trial) {
            const VMFMixture mixture = randomMixture(engine, 1 + trial % kMaxLobes);
            const glm::vec3 direction = glm::normalize(
                glm::vec3(uniform(engine), uniform(engine), uniform(engine)) - 0.5f);
            const glm::vec3 reference(uniform(engine), uniform(engine), uniform(engine));
            const glm::vec3 query = reference + 3.0f * (glm::vec3(uniform(engine), uniform(engine), uniform(engine)) - 0.5f);
            BsdfApproximation bsdf;
            bsdf.normal = glm::normalize(glm::vec3(0.2f, -0.3f, 1.0f));
            bsdf.diffuseWeight = 0.6f;
            bsdf.glossy = VMFLobe{glm::normalize(glm::vec3(0.5f, 0.1f, 0.8f)), 50.0f, 0.4f};

            const float pdf = mixturePdf(mixture, direction);
            const float pdfScalar = mixturePdfScalar(mixture, direction);
            float lobes[kMaxLobes], lobesScalar[kMaxLobes];
            const float sum = mixtureLobePdfs(mixture, direction, lobes);
            const float sumScalar = mixtureLobePdfsScalar(mixture, direction, lobesScalar);
            const VMFMixture warped = warpMixture(mixture, reference, query);
            const VMFMixture warpedScalar = warpMixtureScalar(mixture, reference, query);
            const VMFMixture cosine = productWithCosine(warped, bsdf.normal);
            const VMFMixture cosineScalar = productWithCosineScalar(warped, bsdf.normal);
            const VMFMixture product = productWithBsdfApproximation(warped, bsdf);
            const VMFMixture productScalar = productWithBsdfApproximationScalar(warped, bsdf);
            if (level == SimdLevel::Scalar) {
                ASSERT_EQ(std::memcmp(&pdf, &pdfScalar, sizeof pdf), 0) << trial;
                ASSERT_EQ(std::memcmp(&sum, &sumScalar, sizeof sum), 0) << trial;
                ASSERT_EQ(std::memcmp(lobes, lobesScalar, sizeof lobes), 0) << trial;
                ASSERT_TRUE(sameBits(warped, warpedScalar)) << trial;
                ASSERT_TRUE(sameBits(cosine, cosineScalar)) << trial;
                ASSERT_TRUE(sameBits(product, productScalar)) << trial;
                continue;
            }
            worstPdf = std::max(worstPdf, std::abs(double(pdf) - pdfScalar) / std::max(double(pdfScalar), 1e-30));
            worstPdf = std::max(worstPdf, std::abs(double(sum) - sumScalar) / std::max(double(sumScalar), 1e-30));
            ASSERT_TRUE(sameBits(warped, warpedScalar)) << trial;  // the warp is exact in SIMD
            ASSERT_EQ(cosine.lobeCount, cosineScalar.lobeCount);
            worstWeight = std::max(worstWeight, worstWeightDifference(cosine, cosineScalar));
            if (product.lobeCount * 2 <= kMaxLobes) {
                worstWeight = std::max(worstWeight, worstWeightDifference(product, productScalar));
            }
        }
        if (level != SimdLevel::Scalar) {
            std::printf("%s: worst pdf rel %.3g, product weight rel %.3g\n", simdLevelName(level),
                        worstPdf, worstWeight);
            EXPECT_LT(worstPdf, 1e-6);
            EXPECT_LT(worstWeight, 1e-5);
        }
    }
}

// The cached-normalisation forms of the guided vertex (vmm_math.h: mixtureNormalizations,
// mixturePdf with LobeNormalizations, the *Into products, warpMixtureInto) give the results of
// the plain forms bit for bit on every level; the cosine product may be formed in place.
TEST_F(SimdLevelTest, CachedNormalizationsAndInPlaceProductsChangeNoBit) {
    std::mt19937_64 engine(11);
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    for (SimdLevel level : supportedLevels()) {
        SCOPED_TRACE(simdLevelName(level));
        setSimdLevel(level);
        for (int trial = 0; trial < 300; ++trial) {
            const VMFMixture mixture = randomMixture(engine, trial % (kMaxLobes + 1));
            const glm::vec3 direction = glm::normalize(
                glm::vec3(uniform(engine), uniform(engine), uniform(engine)) - 0.5f);
            const glm::vec3 reference(uniform(engine), uniform(engine), uniform(engine));
            const glm::vec3 query = reference + 3.0f * (glm::vec3(uniform(engine), uniform(engine),
                                                                  uniform(engine)) - 0.5f);
            const glm::vec3 normal = glm::normalize(glm::vec3(0.2f, -0.3f, 1.0f));
            BsdfApproximation bsdf;
            bsdf.normal = normal;
            bsdf.diffuseWeight = trial % 5 == 0 ? 0.0f : 0.6f;
            bsdf.glossy = VMFLobe{glm::normalize(glm::vec3(0.5f, 0.1f, 0.8f)), 50.0f,
                                  trial % 7 == 0 ? 0.0f : 0.4f};

            VMFMixture warped;
            warpMixtureInto(mixture, reference, query, warped);
            ASSERT_TRUE(sameBits(warped, warpMixture(mixture, reference, query))) << trial;
            LobeNormalizations normalizations;
            mixtureNormalizations(warped, normalizations);
            const float pdf = mixturePdf(warped, direction);
            const float cachedPdf = mixturePdf(warped, normalizations, direction);
            ASSERT_EQ(std::memcmp(&pdf, &cachedPdf, sizeof pdf), 0) << trial;

            VMFMixture cosine = warped;  // in place
            LobeNormalizations cosineNormalizations = normalizations;
            productWithCosineInto(cosine, cosineNormalizations, normal, cosine,
                                  cosineNormalizations);
            ASSERT_TRUE(sameBits(cosine, productWithCosine(warped, normal))) << trial;
            const float cosinePdf = mixturePdf(cosine, direction);
            const float cachedCosinePdf = mixturePdf(cosine, cosineNormalizations, direction);
            ASSERT_EQ(std::memcmp(&cosinePdf, &cachedCosinePdf, sizeof cosinePdf), 0) << trial;

            VMFMixture product;
            LobeNormalizations productNormalizations;
            productWithBsdfApproximationInto(warped, normalizations, bsdf, product,
                                             productNormalizations);
            ASSERT_TRUE(sameBits(product, productWithBsdfApproximation(warped, bsdf))) << trial;
            const float productPdf = mixturePdf(product, direction);
            const float cachedProductPdf = mixturePdf(product, productNormalizations, direction);
            ASSERT_EQ(std::memcmp(&productPdf, &cachedProductPdf, sizeof productPdf), 0) << trial;
        }
    }
}

// vectorVmfNormalization skips its exp when every lane of a block has 2 kappa > 18 (1 - e^-2k
// rounds to 1 there): a lane's C(kappa) must not depend on whether its neighbours took that
// path, so each kappa is normalised once in a block of equals and once next to a broad lobe.
TEST_F(SimdLevelTest, NormalisationDoesNotDependOnTheNeighbouringLanes) {
    for (SimdLevel level : supportedLevels()) {
        SCOPED_TRACE(simdLevelName(level));
        setSimdLevel(level);
        for (float kappa = 8.5f; kappa < 9.5f; kappa += 0.0137f) {
            for (float scale : {1.0f, 10.0f, 1e3f, 1e5f}) {
                VMFMixture uniform, mixed;
                uniform.lobeCount = mixed.lobeCount = kMaxLobes;
                for (int lane = 0; lane < kMaxLobes; ++lane) {
                    uniform.kappa[lane] = mixed.kappa[lane] = kappa * scale;
                }
                for (int lane = 0; lane < kMaxLobes; lane += 4) mixed.kappa[lane] = 0.1f;
                LobeNormalizations a, b;
                mixtureNormalizations(uniform, a);
                mixtureNormalizations(mixed, b);
                for (int lane = 0; lane < kMaxLobes; ++lane) {
                    if (lane % 4 == 0) continue;
                    ASSERT_EQ(std::memcmp(&a.value[lane], &b.value[lane], sizeof(float)), 0)
                        << kappa * scale << " lane " << lane;
                }
                const double expected = vmfNormalization(double(kappa * scale));
                EXPECT_NEAR(a.value[1], expected, 2e-6 * expected) << kappa * scale;
            }
        }
    }
}

// The warp writes padding into every lane >= lobeCount, whatever those lanes held, on every
// level and in the scalar reference alike.
TEST_F(SimdLevelTest, WarpWritesPaddingBeyondTheLobeCount) {
    std::mt19937_64 engine(12);
    for (SimdLevel level : supportedLevels()) {
        SCOPED_TRACE(simdLevelName(level));
        setSimdLevel(level);
        for (int lobeCount : {0, 1, 3, 4, 5, 8, 9, 31}) {
            VMFMixture mixture = randomMixture(engine, kMaxLobes);
            mixture.lobeCount = lobeCount;  // lanes beyond hold lobes, not padding
            VMFMixture warped = randomMixture(engine, kMaxLobes);  // stale contents
            warpMixtureInto(mixture, glm::vec3(0.1f, 0.2f, 0.3f), glm::vec3(1.0f, -0.5f, 0.25f),
                            warped);
            ASSERT_TRUE(sameBits(warped, warpMixtureScalar(mixture, glm::vec3(0.1f, 0.2f, 0.3f),
                                                           glm::vec3(1.0f, -0.5f, 0.25f))));
            ASSERT_EQ(warped.lobeCount, lobeCount);
            for (int lane = lobeCount; lane < kMaxLobes; ++lane) {
                EXPECT_EQ(warped.weight[lane], 0.0f) << lane;
                EXPECT_EQ(warped.kappa[lane], 0.0f) << lane;
                EXPECT_EQ(warped.meanZ[lane], 1.0f) << lane;
                EXPECT_TRUE(std::isinf(warped.distance[lane])) << lane;
            }
        }
    }
}

PreparedBatch randomBatch(std::mt19937_64& engine, size_t count) {
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    PreparedBatch batch;
    for (size_t n = 0; n < count; ++n) {
        const glm::vec3 direction = glm::normalize(
            glm::vec3(uniform(engine), uniform(engine), uniform(engine)) - 0.5f);
        batch.directionX.push_back(direction.x);
        batch.directionY.push_back(direction.y);
        batch.directionZ.push_back(direction.z);
        batch.weight.push_back(0.1f + uniform(engine));
        batch.weightTimesPdf.push_back(0.05f + uniform(engine));
        batch.inverseDistance.push_back(uniform(engine));
        batch.weightSum += batch.weight.back();
    }
    batch.validSampleCount = count;
    return batch;
}

// The fit's E-step dispatch: Scalar is expectationStepScalar bit for bit; the SIMD levels agree
// with it within fit_estep.h's ~1e-6 (checked on the total weight and log-likelihood here; the
// per-sum comparison is tests/fit/estep_simd_test.cpp).
TEST_F(SimdLevelTest, EStepFollowsTheLevel) {
    std::mt19937_64 engine(11);
    const VMFMixture mixture = randomMixture(engine, 13);
    const PreparedBatch batch = randomBatch(engine, 500);
    EStepResult reference;
    expectationStepScalar(mixture, batch, reference);
    for (SimdLevel level : supportedLevels()) {
        SCOPED_TRACE(simdLevelName(level));
        setSimdLevel(level);
        EStepResult result;
        expectationStep(mixture, batch, result);
        if (level == SimdLevel::Scalar) {
            // The sums (the bytes before lobeCount; no padding among doubles) and the count.
            EXPECT_EQ(std::memcmp(&result.statistics, &reference.statistics,
                                  offsetof(SufficientStatistics, lobeCount)), 0);
            EXPECT_EQ(result.statistics.lobeCount, reference.statistics.lobeCount);
            EXPECT_EQ(std::memcmp(result.splitSum, reference.splitSum, sizeof result.splitSum), 0);
            EXPECT_EQ(result.logLikelihood, reference.logLikelihood);
        } else {
            EXPECT_NEAR(result.logLikelihood, reference.logLikelihood,
                        1e-6 * (std::abs(reference.logLikelihood) + reference.weightSum));
            for (int k = 0; k < mixture.lobeCount; ++k)
                EXPECT_NEAR(result.statistics.weightSum[k], reference.statistics.weightSum[k],
                            1e-6 * reference.statistics.weightSum[k] + 1e-30) << k;
        }
        EXPECT_EQ(result.weightSum, reference.weightSum);
    }
}

}  // namespace
}  // namespace guiding
