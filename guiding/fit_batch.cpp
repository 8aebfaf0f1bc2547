#include "guiding/fit_batch.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "guiding/fit_estep.h"
#include "guiding/parallax.h"

namespace guiding {
namespace {

// What pass 1 learns about one chunk of kEStepChunkSize input samples. Its valid samples with
// radiance > 0 (their indices, in input order, and L / p) are the batch's work arrays from the
// chunk's first sample on: nonZeroCount of them.
struct ChunkCensus {
    size_t nonZeroCount = 0;
    double radianceOverPdfSum = 0.0;
    uint64_t validCount = 0;
    uint64_t zeroValuedCount = 0;
    std::array<uint64_t, kSampleRejectionKinds> rejected{};
    size_t firstStored = 0;  // where the chunk's samples go in the batch (prefix of the counts)
    size_t stored = 0;       // how many it stored (weights that underflow are dropped)
    double weightSum = 0.0;
};

}  // namespace

void prepareBatch(std::span<const TrainingSample> samples, glm::vec3 referencePoint,
                  bool parallax, PreparedBatch& batch, FitReport& report,
                  const ChunkParallelFor& parallelFor) {
    for (std::vector<float>* column : {&batch.directionX, &batch.directionY, &batch.directionZ,
                                       &batch.weight, &batch.weightTimesPdf,
                                       &batch.inverseDistance}) {
        column->clear();
    }
    batch.validSampleCount = 0;
    batch.weightSum = 0.0;
    batch.parallelFor = parallelFor;
    batch.workIndices.resize(samples.size());
    batch.workRatios.resize(samples.size());
    // The work is split into chunks of kEStepChunkSize input samples whose double sums are
    // added in chunk order, so the batch is the same on any number of threads.
    const size_t chunkCount = (samples.size() + kEStepChunkSize - 1) / kEStepChunkSize;
    std::vector<ChunkCensus> chunks(chunkCount);
    auto chunkBegin = [](size_t c) { return c * kEStepChunkSize; };
    auto chunkEnd = [&](size_t c) { return std::min(samples.size(), (c + 1) * kEStepChunkSize); };
    // Pass 1: classify, and Eq. 17 Phi = (1/N) sum L/p over the valid samples, in double.
    runChunkItems(parallelFor, chunkCount, [&](size_t c) {
        ChunkCensus& census = chunks[c];
        uint32_t* nonZeroIndices = batch.workIndices.data() + chunkBegin(c);
        double* radianceOverPdf = batch.workRatios.data() + chunkBegin(c);
        for (size_t index = chunkBegin(c); index < chunkEnd(c); ++index) {
            const TrainingSample& sample = samples[index];
            const SampleRejection rejection = classifyTrainingSample(sample);
            if (rejection != SampleRejection::None) {
                const auto reason = static_cast<size_t>(rejection);
                if (reason < census.rejected.size()) ++census.rejected[reason];
                continue;
            }
            ++census.validCount;
            if (sample.radiance == 0.0f) {
                ++census.zeroValuedCount;
                continue;
            }
            const double ratio =
                static_cast<double>(sample.radiance) / static_cast<double>(sample.pdf);
            census.radianceOverPdfSum += ratio;
            radianceOverPdf[census.nonZeroCount] = ratio;
            nonZeroIndices[census.nonZeroCount] = static_cast<uint32_t>(index);
            ++census.nonZeroCount;
        }
    });
    double radianceOverPdfSum = 0.0;
    size_t nonZeroCount = 0;
    for (ChunkCensus& census : chunks) {
        for (size_t reason = 0; reason < census.rejected.size(); ++reason)
            report.rejectedSamples[reason] += census.rejected[reason];
        report.zeroValuedSamples += census.zeroValuedCount;
        batch.validSampleCount += census.validCount;
        radianceOverPdfSum += census.radianceOverPdfSum;
        census.firstStored = nonZeroCount;
        nonZeroCount += census.nonZeroCount;
    }
    report.validSamples += batch.validSampleCount;
    if (nonZeroCount == 0 || !(radianceOverPdfSum > 0.0) || !std::isfinite(radianceOverPdfSum)) {
        return;
    }
    // Eq. 16: w_n = L_n / (Phi p_n) with Phi = sum / N, so the weights sum to N.
    const double inverseFlux = static_cast<double>(batch.validSampleCount) / radianceOverPdfSum;
    batch.directionX.resize(nonZeroCount);
    batch.directionY.resize(nonZeroCount);
    batch.directionZ.resize(nonZeroCount);
    batch.weight.resize(nonZeroCount);
    batch.weightTimesPdf.resize(nonZeroCount);
    batch.inverseDistance.resize(nonZeroCount);
    // Pass 2: weights and reprojected directions, each chunk from its prefix offset on.
    runChunkItems(parallelFor, chunkCount, [&](size_t c) {
        ChunkCensus& census = chunks[c];
        const uint32_t* nonZeroIndices = batch.workIndices.data() + chunkBegin(c);
        const double* radianceOverPdf = batch.workRatios.data() + chunkBegin(c);
        size_t slot = census.firstStored;
        for (size_t i = 0; i < census.nonZeroCount; ++i) {
            const TrainingSample& sample = samples[nonZeroIndices[i]];
            const double weight = radianceOverPdf[i] * inverseFlux;
            const float weightFloat = static_cast<float>(weight);
            if (!(weightFloat > 0.0f)) continue;  // underflows next to a 1e30 sample: adds nothing
            ReprojectedSample direction{glm::normalize(sample.direction), 0.0f};
            if (parallax) {
                direction = reprojectToReferencePoint(sample.position, direction.direction,
                                                      sample.distance, referencePoint);
            }
            batch.directionX[slot] = direction.direction.x;
            batch.directionY[slot] = direction.direction.y;
            batch.directionZ[slot] = direction.direction.z;
            batch.weight[slot] = weightFloat;
            // w p = L / Phi; clamped so that Eq. 22's w^2 p / V stays finite in float.
            batch.weightTimesPdf[slot] = static_cast<float>(std::fmin(
                static_cast<double>(sample.radiance) * inverseFlux, static_cast<double>(FLT_MAX)));
            batch.inverseDistance[slot] = direction.inverseDistance;
            census.weightSum += weight;
            ++slot;
        }
        census.stored = slot - census.firstStored;
    });
    // Close the gaps left by dropped weights (rare) and add the chunks' weight sums in order.
    size_t stored = 0;
    for (const ChunkCensus& census : chunks) {
        batch.weightSum += census.weightSum;
        if (stored != census.firstStored) {
            for (std::vector<float>* column :
                 {&batch.directionX, &batch.directionY, &batch.directionZ, &batch.weight,
                  &batch.weightTimesPdf, &batch.inverseDistance}) {
                std::copy_n(column->begin() + census.firstStored, census.stored,
                            column->begin() + stored);
            }
        }
        stored += census.stored;
    }
    for (std::vector<float>* column : {&batch.directionX, &batch.directionY, &batch.directionZ,
                                       &batch.weight, &batch.weightTimesPdf,
                                       &batch.inverseDistance}) {
        column->resize(stored);
    }
}

}  // namespace guiding
