// Moment-preserving merge (A.3) and PCA split (A.4).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "guiding/vmf_lobe.h"
#include "vmf_test_utils.h"

namespace guiding {
namespace {

// First moment r = pi rbar mu of a lobe (Eq. 43), in double.
glm::dvec3 firstMoment(const VMFLobe& lobe) {
    return double(lobe.weight) * kappaToMeanCosine(double(lobe.kappa)) *
           glm::normalize(glm::dvec3(lobe.mean));
}

void expectSameMoment(glm::dvec3 actual, glm::dvec3 expected, double tolerance, const char* what) {
    EXPECT_LE(glm::length(actual - expected), tolerance * std::max(1e-12, glm::length(expected)))
        << what << " actual (" << actual.x << "," << actual.y << "," << actual.z << ") expected ("
        << expected.x << "," << expected.y << "," << expected.z << ")";
}

TEST(VmfMerge, PreservesWeightAndFirstMoment) {
    std::mt19937 rng(23);
    for (float kappaA : test::stabilityKappas()) {
        for (float kappaB : {0.0f, 1e-2f, 1.0f, 1e3f, 1e6f}) {
            const glm::vec3 meanA = test::randomUnitVector(rng);
            // Nearby second mean for sharp lobes (as merge candidates are), random otherwise.
            const double spread = std::min(1.0, 3.0 / std::sqrt(std::max(1.0f, std::max(kappaA, kappaB))));
            const glm::vec3 meanB = glm::vec3(test::directionAroundAxis(glm::dvec3(meanA), spread, 2.0));
            const VMFLobe a{meanA, kappaA, 0.3f};
            const VMFLobe b{meanB, kappaB, 0.45f};
            const VMFLobe merged = mergeLobes(a, b);
            EXPECT_FLOAT_EQ(merged.weight, 0.75f);
            EXPECT_NEAR(glm::length(merged.mean), 1.0f, 1e-6f);
            expectSameMoment(firstMoment(merged), firstMoment(a) + firstMoment(b), 2e-6, "merge");
        }
    }
}

TEST(VmfMerge, IdenticalLobesKeepTheirShapeAndDegenerateCasesAreDefined) {
    for (float kappa : test::stabilityKappas()) {
        const VMFLobe lobe{glm::normalize(glm::vec3(1, 2, 3)), kappa, 0.2f};
        const VMFLobe merged = mergeLobes(lobe, lobe);
        EXPECT_FLOAT_EQ(merged.weight, 0.4f);
        if (kappa > 0.0f) {
            EXPECT_NEAR(merged.kappa / kappa, 1.0f, 2e-6f) << kappa;
        }
        EXPECT_NEAR(glm::length(merged.mean - lobe.mean), 0.0f, 1e-6f);
    }
    // Opposite equal lobes: no preferred direction left -> uniform.
    const VMFLobe opposite = mergeLobes(VMFLobe{{0, 0, 1}, 5.0f, 0.5f}, VMFLobe{{0, 0, -1}, 5.0f, 0.5f});
    EXPECT_EQ(opposite.kappa, 0.0f);
    EXPECT_FLOAT_EQ(opposite.weight, 1.0f);
    // Zero total weight.
    const VMFLobe empty = mergeLobes(VMFLobe{{0, 0, 1}, 5.0f, 0.0f}, VMFLobe{{1, 0, 0}, 9.0f, 0.0f});
    EXPECT_EQ(empty.weight, 0.0f);
    EXPECT_EQ(empty.kappa, 9.0f);
    EXPECT_EQ(mergeLobes(std::span<const VMFLobe>()).weight, 0.0f);
}

TEST(VmfMerge, ManyLobesEqualsSequentialPairwiseMerges) {
    std::mt19937 rng(2);
    std::vector<VMFLobe> lobes;
    for (int i = 0; i < 7; ++i) {
        lobes.push_back(VMFLobe{test::randomUnitVector(rng), 0.5f + 20.0f * test::uniformFloat(rng),
                                0.1f + test::uniformFloat(rng)});
    }
    VMFLobe sequential = lobes[0];
    glm::dvec3 total(0.0);
    for (size_t i = 0; i < lobes.size(); ++i) {
        if (i > 0) sequential = mergeLobes(sequential, lobes[i]);
        total += firstMoment(lobes[i]);
    }
    const VMFLobe all = mergeLobes(lobes);
    expectSameMoment(firstMoment(all), total, 1e-5, "n-ary");
    expectSameMoment(firstMoment(sequential), total, 1e-5, "sequential");
    EXPECT_NEAR(all.kappa, sequential.kappa, 1e-4f * all.kappa);
}

// Second moment of a mixture, normalised by its total weight (the statistics of A.4).
LobeDirectionStatistics mixtureStatistics(const std::vector<VMFLobe>& lobes) {
    glm::mat3 sum(0.0f);
    float weight = 0.0f;
    for (const VMFLobe& lobe : lobes) {
        sum += vmfDirectionSecondMoment(lobe);
        weight += lobe.weight;
    }
    return LobeDirectionStatistics{sum / weight};
}

TEST(VmfSplit, PcaSplitPointsToTheTwoModesAndPreservesMoments) {
    const glm::dvec3 center = glm::normalize(glm::dvec3(0.2, 0.5, 0.8));
    const glm::dvec3 separationAxis = glm::normalize(glm::cross(center, glm::dvec3(1, 0, 0)));
    for (float kappa : {5.0f, 50.0f, 1e3f, 1e5f}) {
        const double halfAngle = 4.0 / std::sqrt(double(kappa));
        const glm::vec3 modeA(std::cos(halfAngle) * center + std::sin(halfAngle) * separationAxis);
        const glm::vec3 modeB(std::cos(halfAngle) * center - std::sin(halfAngle) * separationAxis);
        const std::vector<VMFLobe> modes = {{modeA, kappa, 0.5f}, {modeB, kappa, 0.5f}};
        const VMFLobe merged = mergeLobes(modes);
        const SplitLobes split = splitLobe(merged, mixtureStatistics(modes));
        EXPECT_FLOAT_EQ(split.first.weight, 0.5f);
        EXPECT_FLOAT_EQ(split.second.weight, 0.5f);
        EXPECT_EQ(split.first.kappa, split.second.kappa);
        expectSameMoment(firstMoment(split.first) + firstMoment(split.second), firstMoment(merged),
                         1e-5, "split");
        // The two new means are mirrored about the merged mean along the modes' axis.
        const glm::dvec3 difference =
            glm::normalize(glm::dvec3(split.first.mean) - glm::dvec3(split.second.mean));
        EXPECT_GT(std::abs(glm::dot(difference, separationAxis)), 0.999) << kappa;
        EXPECT_NEAR(glm::dot(glm::dvec3(split.first.mean), glm::dvec3(merged.mean)),
                    glm::dot(glm::dvec3(split.second.mean), glm::dvec3(merged.mean)), 1e-6);
        // Each new lobe is sharper than the merged one (it explains half of the spread).
        EXPECT_GT(split.first.kappa, merged.kappa) << kappa;
    }
}

TEST(VmfSplit, DegenerateStatisticsStillGiveAMomentPreservingSplit) {
    for (float kappa : test::stabilityKappas()) {
        const VMFLobe lobe{glm::normalize(glm::vec3(-1, 0.5f, 0.1f)), kappa, 0.8f};
        const glm::mat3 onTheMean = glm::outerProduct(lobe.mean, lobe.mean);
        const LobeDirectionStatistics statistics[] = {{onTheMean},
                                                      {glm::mat3(0.0f)},
                                                      {vmfDirectionSecondMoment({lobe.mean, kappa, 1.0f})},
                                                      {glm::mat3(1.0f / 3.0f)}};
        for (const LobeDirectionStatistics& statistic : statistics) {
            const SplitLobes split = splitLobe(lobe, statistic);
            for (const VMFLobe* part : {&split.first, &split.second}) {
                ASSERT_TRUE(std::isfinite(part->kappa) && std::isfinite(part->mean.x) &&
                            std::isfinite(part->mean.y) && std::isfinite(part->mean.z));
                EXPECT_NEAR(glm::length(part->mean), 1.0f, 1e-5f);
                EXPECT_GE(part->kappa, 0.0f);
                EXPECT_LE(part->kappa, kMaxKappa);
            }
            expectSameMoment(firstMoment(split.first) + firstMoment(split.second), firstMoment(lobe),
                             2e-5, "degenerate split");
        }
    }
}

}  // namespace
}  // namespace guiding
