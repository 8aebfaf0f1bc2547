// The shared mixture math (shaders/shared/vmf_shared.h, vmm_shared.h, vmm_product_shared.h)
// compiled as C++, against the library: the single-lobe helpers against the double-precision
// references, and 10^4 random mixture cases (tests/field/mixture_cases.h) through the export
// twins (exportedRegionDistribution, then the shared pdf, sampling and products) against the
// library's scalar references. The same cases run on the device in
// tests/vulkan/guiding_consistency_test.cpp; this test needs no Vulkan.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "guiding/field_export.h"
#include "guiding/vmf_lobe.h"
#include "tests/field/mixture_cases.h"
#include "tests/field/mixture_compare.h"

namespace guiding {
namespace {

using namespace mixture_cases;

TEST(VmfShared, MeanCosineAndItsExactInverseMatchTheDoubleReference) {
    double worstMeanCosine = 0.0, worstOneMinus = 0.0, worstInverse = 0.0;
    for (int i = 0; i <= 2000; ++i) {
        const float kappa = std::pow(10.0f, -7.0f + 14.0f * float(i) / 2000.0f);  // 1e-7 .. 1e7
        const double rbar = kappaToMeanCosine(double(kappa));
        const double oneMinus = kappaToOneMinusMeanCosine(double(kappa));
        worstMeanCosine = std::max(worstMeanCosine,
                                   std::abs(pg_shared::pgKappaToMeanCosine(kappa) - rbar) / rbar);
        worstOneMinus = std::max(
            worstOneMinus, std::abs(pg_shared::pgKappaToOneMinusMeanCosine(kappa) - oneMinus) / oneMinus);
        // The inverse from (rbar, 1 - rbar) each rounded to float, as the merge forms them.
        const float inverse = pg_shared::pgMeanCosineToKappaExact(float(rbar), float(oneMinus));
        const double expected = meanCosineToKappaExact(double(float(rbar)));
        const double expectedFromOneMinus = oneMinusMeanCosineToKappaExact(double(float(oneMinus)));
        // Each float input carries its own rounding; the inverse must be as good as the better.
        const double error = std::min(std::abs(inverse - expected) / expected,
                                      std::abs(inverse - expectedFromOneMinus) / expectedFromOneMinus);
        worstInverse = std::max(worstInverse, error);
    }
    std::printf("pgKappaToMeanCosine worst rel %.3g, pgKappaToOneMinusMeanCosine %.3g, "
                "pgMeanCosineToKappaExact %.3g\n", worstMeanCosine, worstOneMinus, worstInverse);
    EXPECT_LT(worstMeanCosine, 1e-6);
    EXPECT_LT(worstOneMinus, 1e-6);
    EXPECT_LT(worstInverse, 2e-6);
    EXPECT_EQ(pg_shared::pgMeanCosineToKappaExact(0.0f, 1.0f), 0.0f);
    EXPECT_EQ(pg_shared::pgMeanCosineToKappaExact(1.0f, 0.0f), kMaxKappa);
    EXPECT_EQ(pg_shared::pgMeanCosineToKappaExact(1.0f - 1e-8f, 1e-8f), kMaxKappa);
}

TEST(VmfShared, NormalizationPdfAndLog1pMatchTheLibrary) {
    double worstNormalization = 0.0, worstLog1p = 0.0;
    for (int i = 0; i <= 2000; ++i) {
        const float kappa = std::pow(10.0f, -8.0f + 15.5f * float(i) / 2000.0f);
        const double expected = vmfNormalization(double(kappa));
        worstNormalization = std::max(
            worstNormalization, std::abs(pg_shared::pgVmfNormalization(kappa) - expected) / expected);
        const float x = -0.99f + 1.98f * float(i) / 2000.0f;
        const double log1pExpected = std::log1p(double(x));
        if (x != 0.0f)
            worstLog1p = std::max(worstLog1p, std::abs(pg_shared::pgVmfLog1p(x) - log1pExpected) /
                                                  std::abs(log1pExpected));
    }
    std::printf("pgVmfNormalization worst rel %.3g, pgVmfLog1p %.3g\n", worstNormalization, worstLog1p);
    EXPECT_LT(worstNormalization, 1e-6);
    EXPECT_LT(worstLog1p, 1e-6);
    EXPECT_EQ(pg_shared::pgVmfNormalization(0.0f), kInvFourPi);
    EXPECT_EQ(pg_shared::pgVmfNormalization(std::nanf("")), kInvFourPi);
    EXPECT_EQ(pg_shared::pgVmfPdf(glm::vec3(0, 0, 1), 1e7f, glm::vec3(0, 0, -1)), 0.0f);
    EXPECT_EQ(pg_shared::pgVmfPdf(glm::vec3(0, 0, 1), 0.0f, glm::vec3(1, 0, 0)), kInvFourPi);
}

// The float merge against the library's double mergeLobes on random sets of lobes, from broad
// to kMaxKappa, clustered (1 - rbar far below float epsilon) and spread.
TEST(VmfShared, FloatMergeMatchesTheDoubleMerge) {
    std::mt19937_64 engine(99);
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    ErrorTracker weight("merged weight", 1e-5, 1e-30), kappa("merged kappa", 1e-4, 1e-6),
        mean("merged mean", 1e-5, 1e-5);
    for (int trial = 0; trial < 4000; ++trial) {
        const int count = 2 + trial % 33;
        const float logKappa = -3.0f + 10.0f * uniform(engine);
        const float spread = std::pow(10.0f, -5.0f + 5.0f * uniform(engine));  // radians
        const glm::vec3 center = glm::normalize(glm::vec3(uniform(engine), uniform(engine), uniform(engine)) - 0.5f);
        pg_shared::PgProductLobes products;
        products.count = uint32_t(count);
        std::vector<VMFLobe> lobes;
        for (int i = 0; i < count; ++i) {
            const glm::vec3 jitter = spread * (glm::vec3(uniform(engine), uniform(engine), uniform(engine)) - 0.5f);
            const VMFLobe lobe{glm::normalize(center + jitter),
                               std::pow(10.0f, logKappa + uniform(engine)), 1e-3f + uniform(engine)};
            lobes.push_back(lobe);
            products.lobes[i] = pg_shared::pgMakeVmfLobe(lobe.mean, lobe.kappa, lobe.weight, 1.0f);
            products.order[i] = uint32_t(i);
        }
        const VMFLobe want = mergeLobes(std::span<const VMFLobe>(lobes));
        const pg_shared::PgVmfLobe got = pg_shared::pgMergeProductLobes(products, 0u);
        const std::string where = "trial " + std::to_string(trial);
        weight.add(got.weight, want.weight, where);
        kappa.add(got.kappa, want.kappa, where + " kappa range 1e" + std::to_string(logKappa));
        mean.addDirection(got.mean, want.mean, where);
        EXPECT_EQ(got.distance, std::numeric_limits<float>::infinity());
    }
    std::printf("%s\n%s\n%s\n", weight.summary().c_str(), kappa.summary().c_str(), mean.summary().c_str());
    EXPECT_EQ(weight.failures + kappa.failures + mean.failures, 0u);
}

// Merge degenerate cases as the library: no positive weight, |r| = 0.
TEST(VmfShared, MergeDegenerateCases) {
    pg_shared::PgProductLobes products;
    products.count = 2;
    products.order[0] = 0;
    products.order[1] = 1;
    products.lobes[0] = pg_shared::pgMakeVmfLobe(glm::vec3(0, 0, 1), 5.0f, 0.0f, 1.0f);
    products.lobes[1] = pg_shared::pgMakeVmfLobe(glm::vec3(1, 0, 0), 50.0f, 0.0f, 1.0f);
    pg_shared::PgVmfLobe merged = pg_shared::pgMergeProductLobes(products, 0u);
    EXPECT_EQ(merged.weight, 0.0f);
    EXPECT_EQ(merged.kappa, 50.0f);  // the sharpest
    EXPECT_EQ(merged.mean, glm::vec3(1, 0, 0));
    products.lobes[0] = pg_shared::pgMakeVmfLobe(glm::vec3(0, 0, 1), 5.0f, 0.5f, 1.0f);
    products.lobes[1] = pg_shared::pgMakeVmfLobe(glm::vec3(0, 0, -1), 5.0f, 0.5f, 1.0f);
    merged = pg_shared::pgMergeProductLobes(products, 0u);
    EXPECT_EQ(merged.weight, 1.0f);
    EXPECT_EQ(merged.kappa, 0.0f);
    EXPECT_EQ(merged.mean, glm::vec3(0, 0, 1));  // the heaviest (the first of equal weights)
}

// 10^4 random cases through the C++ twins of the shaders, against the library.
TEST(VmmShared, RandomMixtureCasesMatchTheLibrarysScalarReferences) {
    const std::vector<MixtureCase> cases = makeMixtureCases(10000, 2024);
    const FieldExport exported = exportCases(cases);
    CaseTrackers trackers;
    for (size_t i = 0; i < cases.size(); ++i) {
        const MixtureCase& c = cases[i];
        SharedResults got;
        got.valid = exportedRegionDistribution(exported, uint32_t(i), c.queryPoint, got.warped);
        if (got.valid) {
            got.cosine = got.warped;
            pg_shared::pgApplyCosineProduct(got.cosine, c.cosineNormal);
            got.bsdf = got.warped;
            pg_shared::pgApplyBsdfProduct(got.bsdf, toSharedBsdfApproximation(c.bsdf));
            for (int d = 0; d < kDirections; ++d) {
                got.warpedPdf[d] = pg_shared::pgMixturePdf(got.warped, c.directions[d]);
                got.cosinePdf[d] = pg_shared::pgMixturePdf(got.cosine, c.directions[d]);
                got.bsdfPdf[d] = pg_shared::pgMixturePdf(got.bsdf, c.directions[d]);
            }
            for (int s = 0; s < kSamples; ++s) {
                got.warpedSamples[s] = pg_shared::pgSampleMixture(got.warped, c.uniforms[s]);
                got.cosineSamples[s] = pg_shared::pgSampleMixture(got.cosine, c.uniforms[s]);
                got.bsdfSamples[s] = pg_shared::pgSampleMixture(got.bsdf, c.uniforms[s]);
            }
        }
        compareCase(c, referenceResults(c), got, trackers, i);
    }
    std::printf("C++ shared code vs library scalar references:\n%s\n", trackers.summary().c_str());
    EXPECT_TRUE(trackers.ok()) << trackers.summary();
    EXPECT_GT(trackers.mergedMixtures, 1000u);
}

}  // namespace
}  // namespace guiding
