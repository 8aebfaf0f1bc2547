#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "field_test_support.h"
#include "guiding/fit_quality.h"
#include "guiding/seed_hash.h"
#include "guiding/sphere_utils.h"
#include "guiding/vmm_simd_level.h"

namespace guiding {
namespace {

using field_test::smallConfig;
using field_test::syntheticBatches;
using field_test::unitBox;

// Mean KL(target || field) over a few fixed query points of the box.
double meanKlDivergence(const Field& field, const SyntheticTarget& target) {
    const glm::vec3 points[] = {{0.2f, 0.3f, 0.4f}, {0.7f, 0.6f, 0.2f}, {0.5f, 0.5f, 0.5f},
                                {0.8f, 0.1f, 0.9f}};
    double sum = 0.0;
    for (const glm::vec3& x : points) {
        GuidingDistribution distribution;
        EXPECT_TRUE(field.findDistribution(x, distribution));
        sum += klDivergence(distribution.mixture(), target.mixtureAt(x), 4000, 5).value;
    }
    return sum / std::size(points);
}

TEST(Field, RejectsInvalidConfigurationAndBounds) {
    FieldConfig config;
    config.splitSampleThreshold = 0;
    EXPECT_THROW(Field(unitBox(), config), std::invalid_argument);
    config = FieldConfig{};
    config.splattingRelativeSize = std::numeric_limits<float>::quiet_NaN();
    EXPECT_THROW(Field(unitBox(), config), std::invalid_argument);
    for (float weightPrior : {-0.01f, 1.5f, std::numeric_limits<float>::quiet_NaN()}) {
        config = FieldConfig{};
        config.fit.weightPrior = weightPrior;
        EXPECT_THROW(Field(unitBox(), config), std::invalid_argument) << weightPrior;
    }
    for (float significance : {-1.0f, std::numeric_limits<float>::infinity()}) {
        config = FieldConfig{};
        config.fit.splitSignificance = significance;
        EXPECT_THROW(Field(unitBox(), config), std::invalid_argument) << significance;
    }
    PositionBounds bad = unitBox();
    bad.upper.x = std::numeric_limits<float>::infinity();
    EXPECT_THROW(Field(bad, FieldConfig{}), std::invalid_argument);
}

TEST(Field, InvalidSamplesAreCountedPerReasonAndNeverFitted) {
    Field field(unitBox(), smallConfig());
    const SyntheticTarget target = makeMultiLobeTarget(2, glm::vec3(0.5f), 0.0f, 1);
    auto samples = generateSyntheticSamples(target, unitBox(), 400, 3);
    samples[0].radiance = std::numeric_limits<float>::quiet_NaN();
    samples[1].radiance = -1.0f;
    samples[2].pdf = 0.0f;
    samples[3].direction *= 1.5f;
    samples[4].distance = -2.0f;
    samples[5].position.x = std::numeric_limits<float>::infinity();
    field.addSamples(samples);
    const FieldUpdateReport report = field.update();
    EXPECT_EQ(report.samplesUsed, 394u);
    EXPECT_EQ(report.rejected.total(), 6u);
    for (int reason = 1; reason < kSampleRejectionReasonCount; ++reason)
        EXPECT_GE(report.rejected.byReason[reason], 1u) << sampleRejectionName(SampleRejection(reason));
    EXPECT_EQ(field.regions()[0].positions.count(), 394u);
    EXPECT_EQ(field.totalRejected().total(), 6u);
    EXPECT_EQ(field.update().rejected.total(), 0u);  // counts are per update
}

TEST(Field, NoDistributionBeforeTheFirstFit) {
    Field field(unitBox(), smallConfig());
    GuidingDistribution distribution;
    EXPECT_FALSE(field.findDistribution(glm::vec3(0.5f), distribution));
    EXPECT_EQ(field.pdf(glm::vec3(0.5f), glm::vec3(0, 0, 1)), 0.0f);
    field.update();  // nothing queued
    EXPECT_FALSE(field.findDistribution(glm::vec3(0.5f), distribution));
}

// The same samples give a bit-identical field on 1 and 2 threads (subdivision, splatting,
// per-region seeds, parallel fits), over several iterations with splits.
TEST(Field, BitIdenticalForAnyThreadCount) {
    const SyntheticTarget target = makeMultiLobeTarget(3, glm::vec3(0.5f), 2.0f, 2);
    const auto batches = syntheticBatches(target, unitBox(), 4, 1500);
    Field one(unitBox(), smallConfig(1000, 1));
    Field two(unitBox(), smallConfig(1000, 2));
    for (const auto& batch : batches) {
        one.addSamples(batch);
        two.addSamples(batch);
        const FieldUpdateReport a = one.update();
        const FieldUpdateReport b = two.update();
        EXPECT_EQ(a.regionsSplit, b.regionsSplit);
        EXPECT_EQ(a.regionsUpdated, b.regionsUpdated);
    }
    ASSERT_GT(one.regions().size(), 4u);
    FieldConfig sameThreads = two.config();
    sameThreads.threads = 1;
    const Field twoAsOne = Field::fromParts(two.sceneBounds(), sameThreads, two.tree().nodes(),
                                            two.regions(), two.persistentState());
    EXPECT_EQ(serializeField(one), serializeField(twoAsOne));
}

// Several regions subdivide in one update, some recursively (their plans are made in parallel
// and applied in region order): the same tree, region ids and fits on 1, 2 and 3 threads.
TEST(Field, ParallelSubdivisionIsBitIdenticalForAnyThreadCount) {
    const SyntheticTarget target = makeMultiLobeTarget(3, glm::vec3(0.5f), 2.0f, 5);
    const auto batches = syntheticBatches(target, unitBox(), 3, 6000);
    std::vector<std::vector<uint8_t>> serialized;
    std::vector<uint32_t> splitsOfSecondUpdate;
    for (int threads : {1, 2, 3}) {
        Field field(unitBox(), smallConfig(400, threads));
        for (size_t b = 0; b < batches.size(); ++b) {
            field.addSamples(batches[b]);
            const FieldUpdateReport report = field.update();
            if (b == 1) splitsOfSecondUpdate.push_back(report.regionsSplit);
        }
        FieldConfig oneThread = field.config();
        oneThread.threads = 1;
        serialized.push_back(serializeField(Field::fromParts(
            field.sceneBounds(), oneThread, field.tree().nodes(), field.regions(),
            field.persistentState())));
    }
    EXPECT_GT(splitsOfSecondUpdate[0], 8u);  // several leaves split in that update
    EXPECT_EQ(splitsOfSecondUpdate[1], splitsOfSecondUpdate[0]);
    EXPECT_EQ(serialized[1], serialized[0]);
    EXPECT_EQ(serialized[2], serialized[0]);
}

// A region holding most of a big batch is fitted alone with its E-steps spread over the pool
// (the first update has one region): still bit-identical to one thread, fit from scratch
// (exponential scheme) and incrementally.
TEST(Field, OneBigRegionIsBitIdenticalOnTwoThreads) {
    const SyntheticTarget target = makeMultiLobeTarget(4, glm::vec3(0.5f), 2.0f, 3);
    const auto batches = syntheticBatches(target, unitBox(), 2, 40000);
    for (TrainingScheme scheme : {TrainingScheme::Incremental, TrainingScheme::Exponential}) {
        FieldConfig oneThread = smallConfig(1u << 30, 1);
        oneThread.scheme = scheme;
        FieldConfig twoThreads = oneThread;
        twoThreads.threads = 2;
        Field one(unitBox(), oneThread), two(unitBox(), twoThreads);
        for (const auto& batch : batches) {
            one.addSamples(batch);
            two.addSamples(batch);
            one.update();
            two.update();
        }
        ASSERT_EQ(two.regions().size(), 1u);
        ASSERT_TRUE(two.regions()[0].fit.valid);
        const Field twoAsOne = Field::fromParts(two.sceneBounds(), oneThread, two.tree().nodes(),
                                                two.regions(), two.persistentState());
        EXPECT_EQ(serializeField(one), serializeField(twoAsOne));
    }
}

// Both schemes learn: the divergence to the target shrinks from the first to the last update.
void expectSchemeImproves(TrainingScheme scheme) {
    const SyntheticTarget target = makeMultiLobeTarget(4, glm::vec3(0.5f), 0.0f, 8);
    FieldConfig config = smallConfig(100000);  // one region: isolate the directional learning
    config.scheme = scheme;
    Field field(unitBox(), config);
    const auto batches = syntheticBatches(target, unitBox(), 7, 150);
    field.addSamples(batches[0]);
    const FieldUpdateReport first = field.update();
    EXPECT_EQ(first.regionsFitted, 1u);
    const double firstDivergence = meanKlDivergence(field, target);
    int refits = first.refitted ? 1 : 0;
    for (size_t b = 1; b < batches.size(); ++b) {
        field.addSamples(batches[b]);
        const FieldUpdateReport report = field.update();
        refits += report.refitted ? 1 : 0;
        if (scheme == TrainingScheme::Exponential) {
            // Refits on doubling sample counts: after updates 1, 3 and 7 (150, 300, 600).
            EXPECT_EQ(report.refitted, b == 2 || b == 6) << "update " << b + 1;
        }
    }
    if (scheme == TrainingScheme::Exponential) {
        EXPECT_EQ(refits, 3);
    }
    const double lastDivergence = meanKlDivergence(field, target);
    EXPECT_LT(lastDivergence, 0.8 * firstDivergence)
        << "first " << firstDivergence << " last " << lastDivergence;
}

TEST(Field, IncrementalSchemeImproves) { expectSchemeImproves(TrainingScheme::Incremental); }
TEST(Field, ExponentialSchemeImproves) { expectSchemeImproves(TrainingScheme::Exponential); }

TEST(Field, ExponentialSchemeKeepsSamplesUntilTheRefit) {
    FieldConfig config = smallConfig(100000);
    config.scheme = TrainingScheme::Exponential;
    Field field(unitBox(), config);
    const SyntheticTarget target = makeMultiLobeTarget(2, glm::vec3(0.5f), 0.0f, 8);
    const auto batches = syntheticBatches(target, unitBox(), 3, 100);
    field.addSamples(batches[0]);
    EXPECT_EQ(field.update().keptSamples, 0u);  // refit on the first batch
    field.addSamples(batches[1]);
    const FieldUpdateReport second = field.update();
    EXPECT_FALSE(second.refitted);
    EXPECT_EQ(second.keptSamples, 100u);
    EXPECT_GE(field.sampleBufferBytes(), 100 * sizeof(TrainingSample));
    field.addSamples(batches[2]);
    EXPECT_TRUE(field.update().refitted);
}

// Integral over the sphere of the query distribution (plain, cosine and BSDF products) by a
// dense spherical Fibonacci quadrature, and sampling consistent with pdf:
// E_q[1 / q(w)] = 4 pi for w ~ q.
TEST(Field, QueryDistributionsAreNormalisedAndSampleTheirPdf) {
    const SyntheticTarget target = makeMultiLobeTarget(3, glm::vec3(0.5f), 1.5f, 4);
    Field field(unitBox(), smallConfig(1000));
    for (const auto& batch : syntheticBatches(target, unitBox(), 2, 1500)) {
        field.addSamples(batch);
        field.update();
    }
    const glm::vec3 normal = glm::normalize(glm::vec3(0.3f, -0.2f, 1.0f));
    BsdfApproximation bsdf;
    bsdf.normal = normal;
    bsdf.diffuseWeight = 0.4f;
    bsdf.glossy = VMFLobe{glm::normalize(glm::vec3(-0.5f, 0.1f, 1.0f)), 40.0f, 0.6f};
    for (const glm::vec3 x : {glm::vec3(0.1f, 0.2f, 0.3f), glm::vec3(0.9f, 0.8f, 0.5f)}) {
        for (int product = 0; product < 3; ++product) {
            GuidingDistribution distribution;
            ASSERT_TRUE(field.findDistribution(x, distribution));
            if (product == 1) distribution.applyCosineProduct(normal);
            if (product == 2) distribution.applyBsdfProduct(bsdf);
            const uint32_t n = 400000;
            double integral = 0.0;
            for (uint32_t i = 0; i < n; ++i)
                integral += distribution.pdf(sphericalFibonacciPoint(i, n));
            integral *= 4.0 * M_PI / n;
            EXPECT_NEAR(integral, 1.0, 2e-3) << "product " << product;

            // Sampling matches pdf: MC means of bounded test functions over sampled directions
            // equal their quadrature integrals against pdf (standard errors ~0.005).
            auto testFunctions = [](const glm::vec3& w) {
                return std::array<double, 5>{w.x, w.y, w.z, w.x * w.y, std::max(0.0f, w.z) * w.z};
            };
            std::array<double, 5> expected{}, sampled{};
            for (uint32_t i = 0; i < n; ++i) {
                const glm::vec3 w = sphericalFibonacciPoint(i, n);
                const auto f = testFunctions(w);
                const double weight = distribution.pdf(w) * 4.0 * M_PI / n;
                for (size_t j = 0; j < f.size(); ++j) expected[j] += weight * f[j];
            }
            const int samples = 20000;
            for (int i = 0; i < samples; ++i) {
                const glm::vec3 u(uniformFloat(9, 3 * i), uniformFloat(9, 3 * i + 1),
                                  uniformFloat(9, 3 * i + 2));
                const glm::vec3 w = distribution.sample(u);
                ASSERT_NEAR(glm::length(w), 1.0f, 1e-4f);
                ASSERT_GT(distribution.pdf(w), 0.0f);
                const auto f = testFunctions(w);
                for (size_t j = 0; j < f.size(); ++j) sampled[j] += f[j] / samples;
            }
            for (size_t j = 0; j < expected.size(); ++j)
                EXPECT_NEAR(sampled[j], expected[j], 0.03) << "product " << product << " f" << j;
        }
    }
}

TEST(Field, ScalarAndSimdQueriesAgree) {
    const SyntheticTarget target = makeMultiLobeTarget(3, glm::vec3(0.5f), 1.5f, 4);
    Field field(unitBox(), smallConfig(1000));
    field.addSamples(generateSyntheticSamples(target, unitBox(), 1500, 31));
    field.update();
    for (int i = 0; i < 200; ++i) {
        const glm::vec3 x(uniformFloat(4, 3 * i), uniformFloat(4, 3 * i + 1), uniformFloat(4, 3 * i + 2));
        const glm::vec3 w = sphericalFibonacciPoint(i, 200);
        GuidingDistribution simd, scalar;
        ASSERT_TRUE(field.findDistribution(x, simd, MixtureKernels::Simd));
        ASSERT_TRUE(field.findDistribution(x, scalar, MixtureKernels::ScalarReference));
        EXPECT_NEAR(simd.pdf(w), scalar.pdf(w), 1e-5f * scalar.pdf(w) + 1e-30f);
    }
}

// A query keeps the lobes' Eq. 6 normalisations (the region's, then the product's) so that its
// two or three pdf evaluations per vertex do not recompute them: its pdf must still be exactly
// mixturePdf of its mixture, on every SIMD level, also when the level changes after the update
// that computed the region's normalisations.
TEST(Field, QueryPdfIsMixturePdfOfItsMixtureBitForBit) {
    const SimdLevel saved = activeSimdLevel();
    const SyntheticTarget target = makeMultiLobeTarget(5, glm::vec3(0.5f), 1.5f, 4);
    Field field(unitBox(), smallConfig(1000));
    for (const auto& batch : syntheticBatches(target, unitBox(), 2, 1500)) {
        field.addSamples(batch);
        field.update();
    }
    BsdfApproximation bsdf;
    bsdf.normal = glm::normalize(glm::vec3(0.3f, -0.2f, 1.0f));
    bsdf.diffuseWeight = 0.4f;
    bsdf.glossy = VMFLobe{glm::normalize(glm::vec3(-0.5f, 0.1f, 1.0f)), 40.0f, 0.6f};
    std::vector<SimdLevel> levels = {SimdLevel::Scalar, SimdLevel::Sse4};
    if (simdLevelSupported(SimdLevel::Avx2)) levels.push_back(SimdLevel::Avx2);
    int compared = 0;
    for (SimdLevel level : levels) {
        setSimdLevel(level);
        for (int i = 0; i < 100; ++i) {
            const glm::vec3 x(uniformFloat(6, 3 * i), uniformFloat(6, 3 * i + 1),
                              uniformFloat(6, 3 * i + 2));
            for (int product = 0; product < 3; ++product) {
                GuidingDistribution distribution;
                ASSERT_TRUE(field.findDistribution(x, distribution));
                if (product == 1) distribution.applyCosineProduct(bsdf.normal);
                if (product == 2) distribution.applyBsdfProduct(bsdf);
                for (int j = 0; j < 4; ++j) {
                    const glm::vec3 w = sphericalFibonacciPoint(i * 4 + j, 400);
                    const float expected = mixturePdf(distribution.mixture(), w);
                    const float actual = distribution.pdf(w);
                    ASSERT_EQ(std::memcmp(&expected, &actual, sizeof actual), 0)
                        << simdLevelName(level) << " point " << i << " product " << product;
                    ++compared;
                }
            }
        }
    }
    setSimdLevel(saved);
    EXPECT_EQ(compared, int(levels.size()) * 100 * 3 * 4);
}

}  // namespace
}  // namespace guiding
