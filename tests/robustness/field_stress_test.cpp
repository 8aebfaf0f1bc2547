// Stress test of the guiding field (guiding/field.h) with adversarial training data: 4 batches of
// 1M samples, about 1/8 of them adversarial, go through addSamples/update; after every update
// the field is queried at many points (inside the scene, on its boundary, at +-1e6 and at the
// adversarial positions themselves) and every pdf it produces -- Field::pdf, the distribution's
// pdf, the pdf of its own samples, and the same after the cosine product -- must be finite and
// non-negative. The field must count the refused samples per reason exactly as injected.
//
// Adversarial values that classifyTrainingSample ACCEPTS (and the fit must survive): denormal
// radiance and pdf, radiance 1e38 and 1e-38, pdf 1e-38 (its weight radiance/pdf overflows
// float), directions off unit length by 1e-4 (inside the 1e-3 tolerance of training_sample.cpp),
// positions at +-1e6 (far outside the scene box), denormal and +inf distances, zero radiance.
// Values it REFUSES: NaN/Inf in any field, negative radiance, pdf 0 or < 0, directions off unit
// length by 1.1e-3 (just past the 1e-3 tolerance: exactly 1e-3 is the boundary and rounds
// either way) or of length 0, distances 0, negative or negative denormal.
// A second field gets every sample at one single point (zero-extent statistics, repeated splits).
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "guiding/field.h"
#include "guiding/synthetic_samples.h"

namespace guiding {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kDenormal = 1e-40f;  // below FLT_MIN (1.18e-38)

// One kind of adversarial sample: how it alters a valid sample and what the field should say.
struct AdversarialCase {
    const char* name;
    SampleRejection expected;
    void (*apply)(TrainingSample&);
};

const std::vector<AdversarialCase>& adversarialCases() {
    static const std::vector<AdversarialCase> cases = {
        // --- accepted --------------------------------------------------------------------
        {"denormal radiance", SampleRejection::None, [](TrainingSample& s) { s.radiance = kDenormal; }},
        {"denormal pdf", SampleRejection::None, [](TrainingSample& s) { s.pdf = kDenormal; }},
        {"radiance 1e38", SampleRejection::None, [](TrainingSample& s) { s.radiance = 1e38f; }},
        {"radiance 1e-38", SampleRejection::None, [](TrainingSample& s) { s.radiance = 1e-38f; }},
        {"pdf 1e-38", SampleRejection::None, [](TrainingSample& s) { s.pdf = 1e-38f; }},
        {"radiance 1e38 pdf 1e-38", SampleRejection::None,
         [](TrainingSample& s) { s.radiance = 1e38f; s.pdf = 1e-38f; }},
        {"direction longer by 1e-4", SampleRejection::None,
         [](TrainingSample& s) { s.direction *= 1.0f + 1e-4f; }},
        {"direction shorter by 1e-4", SampleRejection::None,
         [](TrainingSample& s) { s.direction *= 1.0f - 1e-4f; }},
        {"position +1e6", SampleRejection::None,
         [](TrainingSample& s) { s.position = glm::vec3(1e6f, 1e6f, 1e6f); }},
        {"position -1e6", SampleRejection::None,
         [](TrainingSample& s) { s.position = glm::vec3(-1e6f, 0.5f, -1e6f); }},
        {"position +-1e6 x only", SampleRejection::None,
         [](TrainingSample& s) { s.position.x = (s.position.y > 0.0f) ? 1e6f : -1e6f; }},
        {"denormal distance", SampleRejection::None, [](TrainingSample& s) { s.distance = kDenormal; }},
        {"infinite distance", SampleRejection::None, [](TrainingSample& s) { s.distance = kInf; }},
        {"zero radiance", SampleRejection::None, [](TrainingSample& s) { s.radiance = 0.0f; }},
        // --- refused ---------------------------------------------------------------------
        {"NaN position", SampleRejection::NonFiniteValue, [](TrainingSample& s) { s.position.y = kNaN; }},
        {"Inf position", SampleRejection::NonFiniteValue, [](TrainingSample& s) { s.position.z = -kInf; }},
        {"NaN direction", SampleRejection::NonFiniteValue, [](TrainingSample& s) { s.direction.x = kNaN; }},
        {"Inf direction", SampleRejection::NonFiniteValue, [](TrainingSample& s) { s.direction.z = kInf; }},
        {"NaN pdf", SampleRejection::NonFiniteValue, [](TrainingSample& s) { s.pdf = kNaN; }},
        {"Inf pdf", SampleRejection::NonFiniteValue, [](TrainingSample& s) { s.pdf = kInf; }},
        {"NaN radiance", SampleRejection::NonFiniteValue, [](TrainingSample& s) { s.radiance = kNaN; }},
        {"Inf radiance", SampleRejection::NonFiniteValue, [](TrainingSample& s) { s.radiance = kInf; }},
        {"NaN distance", SampleRejection::NonFiniteValue, [](TrainingSample& s) { s.distance = kNaN; }},
        {"negative radiance", SampleRejection::NegativeRadiance, [](TrainingSample& s) { s.radiance = -1.0f; }},
        {"negative denormal radiance", SampleRejection::NegativeRadiance,
         [](TrainingSample& s) { s.radiance = -kDenormal; }},
        {"zero pdf", SampleRejection::NonPositivePdf, [](TrainingSample& s) { s.pdf = 0.0f; }},
        {"negative pdf", SampleRejection::NonPositivePdf, [](TrainingSample& s) { s.pdf = -0.5f; }},
        {"direction longer by 1.1e-3", SampleRejection::NonUnitDirection,
         [](TrainingSample& s) { s.direction *= 1.0f + 1.1e-3f; }},
        {"direction shorter by 1.1e-3", SampleRejection::NonUnitDirection,
         [](TrainingSample& s) { s.direction *= 1.0f - 1.1e-3f; }},
        {"zero direction", SampleRejection::NonUnitDirection,
         [](TrainingSample& s) { s.direction = glm::vec3(0.0f); }},
        {"zero distance", SampleRejection::NonPositiveDistance, [](TrainingSample& s) { s.distance = 0.0f; }},
        {"negative distance", SampleRejection::NonPositiveDistance, [](TrainingSample& s) { s.distance = -2.0f; }},
        {"negative denormal distance", SampleRejection::NonPositiveDistance,
         [](TrainingSample& s) { s.distance = -kDenormal; }},
        {"negative infinite distance", SampleRejection::NonPositiveDistance,
         [](TrainingSample& s) { s.distance = -kInf; }},
    };
    return cases;
}

PositionBounds sceneBox() {
    PositionBounds box;
    box.lower = glm::vec3(-1.0f);
    box.upper = glm::vec3(1.0f);
    return box;
}

// Every `kAdversarialStride`-th sample of a batch is adversarial, cycling through the cases.
constexpr size_t kAdversarialStride = 8;

// A batch of valid synthetic samples (parallax target) with adversarial ones mixed in; adds
// what was injected, per expected rejection reason, to `injected`.
std::vector<TrainingSample> adversarialBatch(const SyntheticTarget& target, size_t count,
                                             uint64_t batchIndex, SampleRejectionCounts& injected) {
    std::vector<TrainingSample> samples =
        generateSyntheticSamples(target, sceneBox(), count, 4242, 0.5f, batchIndex * count);
    const auto& cases = adversarialCases();
    for (size_t i = 0, caseIndex = batchIndex; i < samples.size(); i += kAdversarialStride) {
        const AdversarialCase& c = cases[caseIndex++ % cases.size()];
        c.apply(samples[i]);
        EXPECT_EQ(classifyTrainingSample(samples[i]), c.expected) << c.name;
        injected.add(c.expected);
    }
    return samples;
}

// Query points: a grid over (and a bit beyond) the scene box, the corners, +-1e6 and the
// positions of accepted adversarial samples.
std::vector<glm::vec3> queryPoints() {
    std::vector<glm::vec3> points;
    const int n = 7;
    for (int x = 0; x < n; ++x)
        for (int y = 0; y < n; ++y)
            for (int z = 0; z < n; ++z)
                points.push_back(glm::vec3(-1.2f) + 2.4f * glm::vec3(x, y, z) / float(n - 1));
    for (float a : {-1.0f, 1.0f})
        for (float b : {-1.0f, 1.0f})
            for (float c : {-1.0f, 1.0f}) {
                points.push_back(glm::vec3(a, b, c));
                points.push_back(1e6f * glm::vec3(a, b, c));
                points.push_back(glm::vec3(1e6f * a, 0.0f, 0.0f));
            }
    points.push_back(glm::vec3(-1e6f, 0.5f, -1e6f));
    points.push_back(glm::vec3(0.0f));
    points.push_back(glm::vec3(kDenormal, -kDenormal, 0.0f));
    return points;
}

struct QueryTally {
    size_t pointsWithDistribution = 0;
    size_t pdfsChecked = 0;
};

bool finiteNonNegative(float v) { return std::isfinite(v) && v >= 0.0f; }

// Checks every pdf the field and its distributions give at `points`.
void checkQueries(const Field& field, const std::vector<glm::vec3>& points, QueryTally& tally,
                  const std::string& label) {
    const glm::vec3 probeDirections[] = {
        {0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0},
        glm::normalize(glm::vec3(1, 1, 1)), glm::normalize(glm::vec3(-1, 2, -3))};
    for (size_t p = 0; p < points.size(); ++p) {
        const glm::vec3& x = points[p];
        const std::string where = label + " point " + std::to_string(p) + " (" +
                                  std::to_string(x.x) + ", " + std::to_string(x.y) + ", " +
                                  std::to_string(x.z) + ")";
        for (const glm::vec3& w : probeDirections) {
            const float pdf = field.pdf(x, w);
            ASSERT_TRUE(finiteNonNegative(pdf)) << where << ": Field::pdf = " << pdf;
            ++tally.pdfsChecked;
        }
        GuidingDistribution distribution;
        if (!field.findDistribution(x, distribution)) continue;
        ++tally.pointsWithDistribution;
        const VMFMixture& m = distribution.mixture();
        ASSERT_GT(m.lobeCount, 0) << where;
        for (int k = 0; k < m.lobeCount; ++k) {
            ASSERT_TRUE(finiteNonNegative(m.weight[k]) && finiteNonNegative(m.kappa[k]) &&
                        std::isfinite(m.meanX[k]) && std::isfinite(m.meanY[k]) &&
                        std::isfinite(m.meanZ[k]))
                << where << ": lobe " << k << " weight " << m.weight[k] << " kappa " << m.kappa[k];
        }
        GuidingDistribution product = distribution;
        product.applyCosineProduct(glm::normalize(glm::vec3(0.3f, -0.4f, 0.866f)));
        for (const GuidingDistribution* d : {&distribution, &product}) {
            const char* kind = (d == &distribution) ? "plain" : "cosine product";
            for (const glm::vec3& w : probeDirections) {
                const float pdf = d->pdf(w);
                ASSERT_TRUE(finiteNonNegative(pdf)) << where << " " << kind << " pdf " << pdf;
                ++tally.pdfsChecked;
            }
            for (int s = 0; s < 16; ++s) {
                const glm::vec3 u(((s * 7 + 3) % 16 + 0.5f) / 16.0f, ((s * 5 + 1) % 16 + 0.5f) / 16.0f,
                                  (s + 0.5f) / 16.0f);
                const glm::vec3 w = d->sample(u);
                ASSERT_TRUE(std::isfinite(w.x) && std::isfinite(w.y) && std::isfinite(w.z))
                    << where << " " << kind << " sample " << s;
                ASSERT_NEAR(glm::length(w), 1.0f, 1e-3f) << where << " " << kind;
                const float pdf = d->pdf(w);
                ASSERT_TRUE(std::isfinite(pdf) && pdf > 0.0f)
                    << where << " " << kind << ": pdf of own sample " << pdf;
                ++tally.pdfsChecked;
            }
        }
    }
}

TEST(FieldStress, AdversarialMillionsOfSamplesKeepEveryPdfFiniteAndCountRejections) {
    FieldConfig config;
    config.threads = 2;
    config.seed = 99;
    Field field(sceneBox(), config);
    const SyntheticTarget target = makeMultiLobeTarget(4, glm::vec3(0.0f), 3.0f, 5);

    const int batches = 4;
    const size_t batchSize = 1000000;
    std::vector<glm::vec3> points = queryPoints();
    SampleRejectionCounts injectedTotal;
    QueryTally tally;
    for (int b = 0; b < batches; ++b) {
        SampleRejectionCounts injected;
        const std::vector<TrainingSample> batch = adversarialBatch(target, batchSize, b, injected);
        field.addSamples(batch);
        const FieldUpdateReport report = field.update();
        injectedTotal.add(injected);
        for (int r = 1; r < kSampleRejectionReasonCount; ++r) {
            EXPECT_EQ(report.rejected.byReason[r], injected.byReason[r])
                << "batch " << b << ": " << sampleRejectionName(static_cast<SampleRejection>(r));
        }
        EXPECT_EQ(report.samplesUsed, batchSize - injected.total()) << "batch " << b;
        EXPECT_GT(report.validRegionCount, 0u) << "batch " << b;
        std::printf("batch %d: %llu used, rejected: %s; %zu regions (%zu valid), %u split\n", b,
                    (unsigned long long)report.samplesUsed, report.rejected.describe().c_str(),
                    report.regionCount, report.validRegionCount, report.regionsSplit);
        checkQueries(field, points, tally, "batch " + std::to_string(b));
        if (HasFatalFailure()) return;
    }
    for (int r = 0; r < kSampleRejectionReasonCount; ++r)
        EXPECT_EQ(field.totalRejected().byReason[r], injectedTotal.byReason[r]) << "reason " << r;
    // Every reason was exercised.
    for (int r = 1; r < kSampleRejectionReasonCount; ++r) EXPECT_GT(injectedTotal.byReason[r], 0u);
    EXPECT_GT(tally.pointsWithDistribution, points.size());  // not only empty regions queried
    std::printf("%zu pdfs checked, %zu queries found a distribution\n", tally.pdfsChecked,
                tally.pointsWithDistribution);
}

TEST(FieldStress, AllSamplesInOnePointSplitBoundedAndQueryFinite) {
    FieldConfig config;
    config.threads = 2;
    config.seed = 7;
    config.splitSampleThreshold = 4096;  // many split attempts on zero-extent statistics
    Field field(sceneBox(), config);
    const SyntheticTarget target = makeMultiLobeTarget(3, glm::vec3(0.0f), 0.0f, 11);
    const glm::vec3 point(0.25f, -0.125f, 0.5f);
    const size_t batchSize = 250000;
    for (int b = 0; b < 2; ++b) {
        std::vector<TrainingSample> batch =
            generateSyntheticSamples(target, sceneBox(), batchSize, 31, 0.5f, b * batchSize);
        for (TrainingSample& s : batch) {
            s.position = point;
            s.radiance = std::max(s.radiance, 1e-3f);  // all non-zero: every leaf wants to split
        }
        field.addSamples(batch);
        const FieldUpdateReport report = field.update();
        EXPECT_EQ(report.samplesUsed, batchSize);
        EXPECT_EQ(report.rejected.total(), 0u);
        std::printf("one point, batch %d: %zu regions (%zu valid), %u split\n", b,
                    report.regionCount, report.validRegionCount, report.regionsSplit);
    }
    for (const FieldRegion& region : field.regions())
        EXPECT_LE(region.depth, config.maxTreeDepth);
    // The tree cannot grow by more than one leaf per depth level below the point.
    EXPECT_LE(field.regions().size(), size_t(2) * config.maxTreeDepth + 1);
    GuidingDistribution distribution;
    ASSERT_TRUE(field.findDistribution(point, distribution));
    std::vector<glm::vec3> points = queryPoints();
    points.push_back(point);
    points.push_back(point + glm::vec3(1e-7f));
    QueryTally tally;
    checkQueries(field, points, tally, "one point");
}

}  // namespace
}  // namespace guiding
