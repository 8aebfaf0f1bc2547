#include "guiding/fit_batch.h"

#include <cfloat>
#include <cmath>

#include "guiding/parallax.h"

namespace guiding {

void prepareBatch(std::span<const TrainingSample> samples, glm::vec3 referencePoint,
                  bool parallax, PreparedBatch& batch, FitReport& report) {
    batch = PreparedBatch{};
    // Pass 1: classify, and Eq. 17 Phi = (1/N) sum L/p over the valid samples, in double.
    std::vector<uint32_t> nonZeroIndices;
    nonZeroIndices.reserve(samples.size());
    double radianceOverPdfSum = 0.0;
    for (size_t index = 0; index < samples.size(); ++index) {
        const TrainingSample& sample = samples[index];
        const SampleRejection rejection = classifyTrainingSample(sample);
        if (rejection != SampleRejection::None) {
            const auto reason = static_cast<size_t>(rejection);
            if (reason < report.rejectedSamples.size()) ++report.rejectedSamples[reason];
            continue;
        }
        ++batch.validSampleCount;
        if (sample.radiance == 0.0f) {
            ++report.zeroValuedSamples;
            continue;
        }
        radianceOverPdfSum +=
            static_cast<double>(sample.radiance) / static_cast<double>(sample.pdf);
        nonZeroIndices.push_back(static_cast<uint32_t>(index));
    }
    report.validSamples += batch.validSampleCount;
    if (nonZeroIndices.empty() || !(radianceOverPdfSum > 0.0) ||
        !std::isfinite(radianceOverPdfSum)) {
        return;
    }
    // Eq. 16: w_n = L_n / (Phi p_n) with Phi = sum / N, so the weights sum to N.
    const double inverseFlux = static_cast<double>(batch.validSampleCount) / radianceOverPdfSum;
    const size_t count = nonZeroIndices.size();
    batch.directionX.resize(count);
    batch.directionY.resize(count);
    batch.directionZ.resize(count);
    batch.weight.resize(count);
    batch.weightTimesPdf.resize(count);
    batch.inverseDistance.resize(count);
    size_t stored = 0;
    for (uint32_t index : nonZeroIndices) {
        const TrainingSample& sample = samples[index];
        const double radiance = static_cast<double>(sample.radiance);
        const double weight = radiance / static_cast<double>(sample.pdf) * inverseFlux;
        const float weightFloat = static_cast<float>(weight);
        if (!(weightFloat > 0.0f)) continue;  // underflows next to a 1e30 sample: adds nothing
        ReprojectedSample direction{glm::normalize(sample.direction), 0.0f};
        if (parallax) {
            direction = reprojectToReferencePoint(sample.position, direction.direction,
                                                  sample.distance, referencePoint);
        }
        batch.directionX[stored] = direction.direction.x;
        batch.directionY[stored] = direction.direction.y;
        batch.directionZ[stored] = direction.direction.z;
        batch.weight[stored] = weightFloat;
        // w p = L / Phi; clamped so that Eq. 22's w^2 p / V stays finite in float.
        batch.weightTimesPdf[stored] =
            static_cast<float>(std::fmin(radiance * inverseFlux, static_cast<double>(FLT_MAX)));
        batch.inverseDistance[stored] = direction.inverseDistance;
        batch.weightSum += weight;
        ++stored;
    }
    batch.directionX.resize(stored);
    batch.directionY.resize(stored);
    batch.directionZ.resize(stored);
    batch.weight.resize(stored);
    batch.weightTimesPdf.resize(stored);
    batch.inverseDistance.resize(stored);
}

}  // namespace guiding
