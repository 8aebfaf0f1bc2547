// Long-run memory of the guiding field: 1000 incremental training iterations with small batches
// keep the field's memory bounded by its tree size. Memory is what the field reports:
// Field::fieldMemoryBytes() (the Field object, kd-tree nodes, regions with their mixtures and
// statistics, the leaf-node table; all capacity-based) and Field::sampleBufferBytes() (queued
// and kept samples). The incremental scheme (Sec. 4.2) keeps no samples between updates, so
// per region the memory is a constant (sizeof(FieldRegion) plus two kd-tree nodes, up to the
// growth slack of std::vector), and once the tree stops growing nothing grows at all.
// tools/bench_field_memory prints the same curve for longer runs and bigger batches.
#include <algorithm>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "guiding/field.h"
#include "guiding/synthetic_samples.h"

namespace guiding {
namespace {

struct MemoryPoint {
    int iteration;
    size_t regions;
    size_t fieldBytes;
    size_t sampleBufferBytes;  // after addSamples, before update (peak)
};

TEST(FieldMemory, ThousandIncrementalIterationsStayBoundedByTreeSize) {
    PositionBounds box;
    box.lower = glm::vec3(0.0f);
    box.upper = glm::vec3(1.0f);
    FieldConfig config;
    config.threads = 2;
    config.seed = 2020;
    // Small batches split leaves every few iterations until the depth cap stops the tree at
    // (at most) 2^5 = 32 leaves; from then on only the fits change.
    config.splitSampleThreshold = 3000;
    config.maxTreeDepth = 5;
    config.scheme = TrainingScheme::Incremental;
    Field field(box, config);
    const SyntheticTarget target = makeMultiLobeTarget(3, glm::vec3(0.5f), 2.0f, 3);

    const int iterations = 1000;
    const size_t batchSize = 2048;
    std::vector<MemoryPoint> curve;
    int lastGrowthIteration = 0;
    size_t maxWorkBytes = 0;
    for (int it = 1; it <= iterations; ++it) {
        const std::vector<TrainingSample> batch = generateSyntheticSamples(
            target, box, batchSize, 17, 0.5f, uint64_t(it - 1) * batchSize);
        field.addSamples(batch);
        const size_t queuedBytes = field.sampleBufferBytes();  // peak: the batch is queued
        const FieldUpdateReport report = field.update();
        // update() consumes the queue; only the exponential scheme keeps samples. The work
        // buffers it keeps are bounded by what one batch needs (a few hundred bytes a sample).
        ASSERT_EQ(field.sampleBufferBytes(), 0u) << "iteration " << it;
        ASSERT_LE(field.workBufferBytes(), 256 * batchSize) << "iteration " << it;
        maxWorkBytes = std::max(maxWorkBytes, field.workBufferBytes());
        ASSERT_EQ(report.iteration, uint32_t(it));
        ASSERT_EQ(report.regionCount, field.regions().size());
        if (!curve.empty() && report.regionCount != curve.back().regions) lastGrowthIteration = it;
        curve.push_back({it, field.regions().size(), field.fieldMemoryBytes(), queuedBytes});
    }

    // The tree grew, and stopped growing well before the end (the depth cap).
    const size_t finalRegions = curve.back().regions;
    ASSERT_GT(finalRegions, 8u);
    ASSERT_LE(finalRegions, size_t(1) << config.maxTreeDepth);
    ASSERT_LT(lastGrowthIteration, iterations / 2) << "tree still growing: test does not test";

    // Bytes per region: constant up to std::vector's geometric growth (at most 2x slack) and the
    // fixed size of the Field object, which matters only for the single-region tree.
    const double sizeofRegion = double(sizeof(FieldRegion));
    double minPerRegion = 1e300, maxPerRegion = 0.0;
    for (const MemoryPoint& p : curve) {
        const double perRegion = double(p.fieldBytes) / double(p.regions);
        if (p.regions >= 4) {
            minPerRegion = std::min(minPerRegion, perRegion);
            maxPerRegion = std::max(maxPerRegion, perRegion);
        }
        // Hard bound: Field + per region one FieldRegion, two nodes and one index, all with at
        // most 2x capacity slack (the +1 covers the root's single node).
        const double bound = double(sizeof(Field)) +
                             2.0 * double(p.regions) *
                                 (sizeofRegion + 2.0 * sizeof(KdNode) + sizeof(uint32_t)) +
                             2.0 * sizeof(KdNode);
        ASSERT_LE(double(p.fieldBytes), bound) << "iteration " << p.iteration;
        ASSERT_GE(double(p.fieldBytes), double(p.regions) * sizeofRegion) << "iteration " << p.iteration;
        // Sample buffers hold at most one queued batch (capacity slack 2x): no accumulation.
        ASSERT_LE(p.sampleBufferBytes, 2 * batchSize * sizeof(TrainingSample))
            << "iteration " << p.iteration;
    }
    EXPECT_LE(maxPerRegion / minPerRegion, 2.0) << "bytes per region vary by more than 2x";

    // After the last growth, memory stays exactly flat through all remaining iterations.
    const MemoryPoint& atSaturation = curve[size_t(lastGrowthIteration)];  // iteration +1
    for (size_t i = size_t(lastGrowthIteration); i < curve.size(); ++i) {
        ASSERT_EQ(curve[i].regions, atSaturation.regions) << "iteration " << curve[i].iteration;
        ASSERT_EQ(curve[i].fieldBytes, atSaturation.fieldBytes) << "iteration " << curve[i].iteration;
        ASSERT_EQ(curve[i].sampleBufferBytes, atSaturation.sampleBufferBytes)
            << "iteration " << curve[i].iteration;
    }
    std::printf("tree stopped growing at iteration %d: %zu regions, %zu field bytes "
                "(%.0f bytes/region, sizeof(FieldRegion) %zu), %zu sample-buffer bytes; "
                "bytes/region range %.0f..%.0f\n",
                lastGrowthIteration, atSaturation.regions, atSaturation.fieldBytes,
                double(atSaturation.fieldBytes) / double(atSaturation.regions), sizeof(FieldRegion),
                atSaturation.sampleBufferBytes, minPerRegion, maxPerRegion);
    std::printf("update work buffers kept between iterations: at most %zu bytes (%.0f per sample "
                "of a batch)\n",
                maxWorkBytes, double(maxWorkBytes) / double(batchSize));
    // releaseWorkBuffers gives them back.
    field.releaseWorkBuffers();
    EXPECT_EQ(field.workBufferBytes(), 0u);
}

}  // namespace
}  // namespace guiding
