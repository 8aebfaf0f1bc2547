// The SSE E-step kernel (fit_estep.h) against its scalar reference: every accumulated sum
// within 1e-6 relative (signed sums relative to the lobe's weight sum, which bounds them).
#include <gtest/gtest.h>

#include <cstddef>
#include <cstring>
#include <functional>

#include "fit_test_support.h"
#include "guiding/fit_batch.h"
#include "guiding/fit_estep.h"
#include "guiding/thread_pool.h"
#include "guiding/vmm_simd.h"

namespace fit_test {
namespace {

VMFMixture randomMixture(int lobeCount, uint64_t seed) {
    const float kappas[] = {0.0f, 1e-7f, 1e-4f, 1e-2f, 1.0f, 10.0f, 100.0f, 1e3f, 1e4f};
    FitRandom random(seed);
    std::vector<VMFLobe> lobes;
    for (int k = 0; k < lobeCount; ++k) {
        const glm::vec3 mean = sphericalFibonacciPoint(static_cast<uint32_t>(k),
                                                       static_cast<uint32_t>(lobeCount));
        lobes.push_back(VMFLobe{mean, kappas[k % 9], 0.05f + random.nextFloat()});
    }
    return mixtureOf(lobes);
}

PreparedBatch randomBatch(const VMFMixture& mixture, int count, uint64_t seed) {
    auto samples = drawWeightedSamples(mixture, blurredProposal(mixture), count, seed);
    FitRandom random(seed + 1);
    for (auto& sample : samples) {
        sample.distance = 0.5f + 4.0f * random.nextFloat();
        sample.position = glm::vec3{random.nextFloat(), random.nextFloat(), random.nextFloat()};
    }
    PreparedBatch batch;
    FitReport report;
    prepareBatch(samples, glm::vec3(0.5f), true, batch, report);
    return batch;
}

void expectRelativeNear(double actual, double expected, double scale, const char* what, int k) {
    EXPECT_LE(std::fabs(actual - expected), 1e-6 * scale + 1e-30)
        << what << " of lobe " << k << ": " << actual << " vs " << expected;
}

void compareResults(const EStepResult& simd, const EStepResult& scalar, int lobeCount) {
    expectRelativeNear(simd.logLikelihood, scalar.logLikelihood,
                       std::fabs(scalar.logLikelihood) + scalar.weightSum, "log-likelihood", -1);
    expectRelativeNear(simd.weightSum, scalar.weightSum, scalar.weightSum, "weight sum", -1);
    const SufficientStatistics& a = simd.statistics;
    const SufficientStatistics& b = scalar.statistics;
    for (int k = 0; k < lobeCount; ++k) {
        const double w = b.weightSum[k];
        expectRelativeNear(a.weightSum[k], w, w, "weight", k);
        expectRelativeNear(a.directionSumX[k], b.directionSumX[k], w, "r_x", k);
        expectRelativeNear(a.directionSumY[k], b.directionSumY[k], w, "r_y", k);
        expectRelativeNear(a.directionSumZ[k], b.directionSumZ[k], w, "r_z", k);
        for (int entry = 0; entry < kSecondMomentEntries; ++entry) {
            expectRelativeNear(a.secondMoment[entry][k], b.secondMoment[entry][k], w, "moment", k);
        }
        expectRelativeNear(a.distanceWeightSum[k], b.distanceWeightSum[k], b.distanceWeightSum[k],
                           "distance weight", k);
        expectRelativeNear(a.inverseDistanceSum[k], b.inverseDistanceSum[k],
                           b.inverseDistanceSum[k], "inverse distance", k);
        expectRelativeNear(simd.splitSum[k], scalar.splitSum[k], scalar.splitSum[k], "split", k);
        expectRelativeNear(simd.splitSquareSum[k], scalar.splitSquareSum[k],
                           scalar.splitSquareSum[k], "split square", k);
    }
}

// Every SIMD kernel the CPU has against the scalar reference on `batch`.
void expectSimdKernelsMatchTheReference(const VMFMixture& mixture, const PreparedBatch& batch) {
    EStepResult scalar, sse;
    expectationStepScalar(mixture, batch, scalar);
    expectationStepSse(mixture, batch, sse);
    EXPECT_TRUE(statisticsAreFinite(sse.statistics));
    compareResults(sse, scalar, mixture.lobeCount);
    if (cpuSupportsAvx2()) {
        EStepResult wide;
        expectationStepAvx2(mixture, batch, wide);
        compareResults(wide, scalar, mixture.lobeCount);
    }
}

TEST(EStepSimd, MatchesScalarReferenceForAllLobeCounts) {
    for (int lobeCount : {1, 3, 4, 13, 16, 31, 32}) {
        SCOPED_TRACE(lobeCount);
        const VMFMixture mixture = randomMixture(lobeCount, 100 + lobeCount);
        const PreparedBatch batch = randomBatch(mixture, 1000, 7 + lobeCount);
        ASSERT_GT(batch.size(), 900u);
        EStepResult simd, scalar;
        expectationStepSse(mixture, batch, simd);
        expectationStepScalar(mixture, batch, scalar);
        compareResults(simd, scalar, lobeCount);
        // Soft assignments sum to one per sample: sum_k W_k equals the batch weight.
        EXPECT_NEAR(totalWeight(simd.statistics), simd.weightSum, 1e-5 * simd.weightSum);
        if (cpuSupportsAvx2()) {
            EStepResult wide;
            expectationStepAvx2(mixture, batch, wide);
            compareResults(wide, scalar, lobeCount);
        }
    }
}

TEST(EStepSimd, FarFromEveryConcentratedLobeStaysFinite) {
    // Two kappa = 1e6 lobes; samples on the opposite side: pi_k v_k underflows in float, the
    // log-domain kernel still assigns the samples (to the closer lobe).
    const VMFMixture mixture = mixtureOf({VMFLobe{{0, 0, 1}, 1e6f, 0.5f},
                                          VMFLobe{glm::normalize(glm::vec3(1, 0, 1)), 1e6f, 0.5f}});
    TrainingSample sample;
    sample.direction = glm::vec3(0, 0, -1);
    sample.radiance = 1.0f;
    sample.distance = std::numeric_limits<float>::infinity();
    std::vector<TrainingSample> samples(10, sample);
    PreparedBatch batch;
    FitReport report;
    prepareBatch(samples, glm::vec3(0.0f), false, batch, report);
    EStepResult simd, scalar;
    expectationStepSse(mixture, batch, simd);
    expectationStepScalar(mixture, batch, scalar);
    EXPECT_TRUE(std::isfinite(simd.logLikelihood));
    EXPECT_NEAR(totalWeight(simd.statistics), 10.0, 1e-4);
    EXPECT_TRUE(statisticsAreFinite(simd.statistics));
    EXPECT_TRUE(std::isfinite(simd.splitSum[0]) && std::isfinite(simd.splitSum[1]));
    expectSimdKernelsMatchTheReference(mixture, batch);
}

}  // namespace
}  // namespace fit_test

namespace fit_test {
namespace {

// The responsibility of lobe 0 for one sample, in double from the same float vectors (each
// normalised in double, the angle from atan2 of the cross and dot products).
double referenceResponsibility(const VMFMixture& mixture, glm::vec3 direction) {
    const glm::dvec3 w = glm::normalize(glm::dvec3(direction));
    double exponents[2];
    for (int k = 0; k < 2; ++k) {
        const glm::dvec3 mu = glm::normalize(
            glm::dvec3(mixture.meanX[k], mixture.meanY[k], mixture.meanZ[k]));
        const double angle = std::atan2(glm::length(glm::cross(mu, w)), glm::dot(mu, w));
        const double oneMinusCos = 2.0 * std::sin(0.5 * angle) * std::sin(0.5 * angle);
        exponents[k] = std::log(double(mixture.weight[k])) +
                       vmfLogNormalization(double(mixture.kappa[k])) -
                       double(mixture.kappa[k]) * oneMinusCos;
    }
    return 1.0 / (1.0 + std::exp(exponents[1] - exponents[0]));
}

TEST(EStepPrecision, ResponsibilitiesStayAccurateAtLargeKappa) {
    // Two lobes of concentration kappa two standard deviations apart and a sample a quarter of
    // the way from the first to the second: kappa (mu . omega - 1) formed in float loses
    // kappa * 6e-8 in the exponent (0.6 at kappa 1e7, a responsibility off by 0.15); the
    // -kappa |omega - mu|^2 / 2 form keeps it to float's relative precision.
    for (float kappa : {1e5f, 1e6f, 1e7f}) {
        SCOPED_TRACE(kappa);
        const float separation = 2.0f / std::sqrt(kappa);
        auto at = [](float angle) {
            return glm::vec3(std::sin(angle), 0.0f, std::cos(angle));
        };
        const VMFMixture mixture = mixtureOf({VMFLobe{at(-0.5f * separation), kappa, 0.5f},
                                              VMFLobe{at(0.5f * separation), kappa, 0.5f}});
        for (float fraction : {0.25f, 0.4f, 0.5f}) {
            const glm::vec3 direction = at((fraction - 0.5f) * separation);
            TrainingSample sample;
            sample.position = glm::vec3(0.5f);
            sample.direction = direction;
            sample.pdf = 1.0f;
            sample.radiance = 1.0f;
            sample.distance = 1.0f;
            PreparedBatch batch;
            FitReport report;
            const std::vector<TrainingSample> samples{sample};
            prepareBatch(samples, glm::vec3(0.5f), false, batch, report);
            ASSERT_EQ(batch.size(), 1u);
            const double expected = referenceResponsibility(
                mixture, glm::vec3(batch.directionX[0], batch.directionY[0], batch.directionZ[0]));
            EStepResult scalar, sse, avx2;
            expectationStepScalar(mixture, batch, scalar);
            expectationStepSse(mixture, batch, sse);
            const double total = scalar.statistics.weightSum[0] + scalar.statistics.weightSum[1];
            EXPECT_NEAR(scalar.statistics.weightSum[0] / total, expected, 1e-4) << fraction;
            EXPECT_NEAR(sse.statistics.weightSum[0] / total, expected, 1e-4) << fraction;
            if (cpuSupportsAvx2()) {
                expectationStepAvx2(mixture, batch, avx2);
                EXPECT_NEAR(avx2.statistics.weightSum[0] / total, expected, 1e-4) << fraction;
            }
        }
    }
}

}  // namespace
}  // namespace fit_test

namespace fit_test {
namespace {

// The E-step and prepareBatch split a batch into chunks of kEStepChunkSize samples whose sums
// are added in chunk order, so that a big region's E-step runs on several threads (Field): on
// a thread pool they must give exactly what they give in one thread, for every kernel.
ChunkParallelFor poolParallelFor(ThreadPool& pool) {
    return [&pool](size_t count, const std::function<void(size_t)>& body) {
        pool.parallelFor(count, body);
    };
}

std::vector<TrainingSample> chunkedSamples(const VMFMixture& mixture, int count, uint64_t seed) {
    auto samples = drawWeightedSamples(mixture, blurredProposal(mixture), count, seed);
    FitRandom random(seed + 1);
    for (auto& sample : samples) {
        sample.distance = 0.5f + 4.0f * random.nextFloat();
        sample.position = glm::vec3{random.nextFloat(), random.nextFloat(), random.nextFloat()};
    }
    samples[5].radiance = 0.0f;  // counted in N, not stored
    samples[70000 % count].pdf = -1.0f;  // rejected
    return samples;
}

void expectBitIdentical(const EStepResult& a, const EStepResult& b) {
    EXPECT_EQ(std::memcmp(&a.statistics, &b.statistics, offsetof(SufficientStatistics, lobeCount)),
              0);
    EXPECT_EQ(std::memcmp(a.splitSum, b.splitSum, sizeof a.splitSum), 0);
    EXPECT_EQ(std::memcmp(a.splitSquareSum, b.splitSquareSum, sizeof a.splitSquareSum), 0);
    EXPECT_EQ(a.logLikelihood, b.logLikelihood);
    EXPECT_EQ(a.weightSum, b.weightSum);
}

TEST(EStepChunks, ThreadedChunksGiveTheSequentialResultForEveryKernel) {
    const VMFMixture mixture = randomMixture(13, 5);
    const std::vector<TrainingSample> samples = chunkedSamples(mixture, 3 * 16384 + 1000, 9);
    ThreadPool pool(3);
    PreparedBatch sequential, threaded;
    FitReport sequentialReport, threadedReport;
    prepareBatch(samples, glm::vec3(0.5f), true, sequential, sequentialReport);
    prepareBatch(samples, glm::vec3(0.5f), true, threaded, threadedReport, poolParallelFor(pool));
    ASSERT_GT(sequential.size(), 3 * kEStepChunkSize);
    EXPECT_EQ(sequential.directionX, threaded.directionX);
    EXPECT_EQ(sequential.weight, threaded.weight);
    EXPECT_EQ(sequential.weightTimesPdf, threaded.weightTimesPdf);
    EXPECT_EQ(sequential.inverseDistance, threaded.inverseDistance);
    EXPECT_EQ(sequential.weightSum, threaded.weightSum);
    EXPECT_EQ(sequential.validSampleCount, threaded.validSampleCount);
    EXPECT_EQ(sequentialReport.rejectedSamples, threadedReport.rejectedSamples);
    EXPECT_EQ(sequentialReport.zeroValuedSamples, 1u);
    EXPECT_EQ(threadedReport.zeroValuedSamples, 1u);
    ASSERT_TRUE(threaded.parallelFor);

    using Kernel = void (*)(const VMFMixture&, const PreparedBatch&, EStepResult&);
    std::vector<Kernel> kernels{expectationStepScalar, expectationStepSse};
    if (cpuSupportsAvx2()) kernels.push_back(expectationStepAvx2);
    EStepResult scalar;
    expectationStepScalar(mixture, sequential, scalar);
    for (Kernel kernel : kernels) {
        EStepResult one, many;
        kernel(mixture, sequential, one);
        kernel(mixture, threaded, many);
        expectBitIdentical(one, many);
        compareResults(many, scalar, mixture.lobeCount);  // SIMD within 1e-6 over many chunks
    }
}

// Samples whose every lobe exponent lies below -80 take the double path of the sample factors
// inside a register of ordinary samples: each kernel keeps the two kinds apart.
TEST(EStepChunks, FarSamplesAmongOrdinaryOnesMatchTheReference) {
    const VMFMixture mixture = mixtureOf({VMFLobe{{0, 0, 1}, 1e6f, 0.5f},
                                          VMFLobe{glm::normalize(glm::vec3(1, 0, 1)), 1e4f, 0.5f}});
    std::vector<TrainingSample> samples;
    for (int i = 0; i < 203; ++i) {
        TrainingSample sample;
        const float angle = (i % 3 == 0) ? 3.0f : 0.01f * static_cast<float>(i % 7);
        sample.direction = glm::vec3(std::sin(angle), 0.0f, std::cos(angle));
        if (i % 3 == 0) sample.direction = glm::vec3(0.0f, -1.0f, 0.0f);  // far from both
        sample.radiance = 1.0f + static_cast<float>(i % 5);
        sample.pdf = 0.5f;
        sample.distance = std::numeric_limits<float>::infinity();
        samples.push_back(sample);
    }
    PreparedBatch batch;
    FitReport report;
    prepareBatch(samples, glm::vec3(0.0f), false, batch, report);
    ASSERT_EQ(batch.size(), 203u);
    expectSimdKernelsMatchTheReference(mixture, batch);
}

}  // namespace
}  // namespace fit_test
