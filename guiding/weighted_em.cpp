#include "guiding/weighted_em.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>

#include "guiding/vmf_lobe.h"

namespace guiding {
namespace {

// Eq. 14-15 and 37 for one lobe: mean direction, kappa from the MAP mean cosine.
//   weightFraction: pi'_k (after the weight prior).
void estimateLobeShape(const SufficientStatistics& combined, int k, double weightFraction,
                       double sampleCount, const FitConfig& config, VMFMixture& mixture) {
    const double lobeWeight = combined.weightSum[k];
    const glm::dvec3 resultant = directionSum(combined, k);
    const double resultantLength = glm::length(resultant);
    // Eq. 14: 1 - rbar_k, clamped to [0, 1] (|r_k| <= W_k up to rounding).
    double oneMinusMeanCosine = 1.0;
    if (lobeWeight > 0.0 && std::isfinite(lobeWeight)) {
        oneMinusMeanCosine = std::clamp((lobeWeight - resultantLength) / lobeWeight, 0.0, 1.0);
    }
    // Eq. 37 on 1 - rbar: (1 - rbar') = ((1 - rbar) pi' N + (1 - rbar_prior) N_prior) / (...).
    const double virtualSamples = weightFraction * sampleCount;
    const double priorSamples = static_cast<double>(config.priorSampleCount);
    const double priorOneMinus = 1.0 - static_cast<double>(config.meanCosinePrior);
    const double denominator = virtualSamples + priorSamples;
    if (denominator > 0.0) {
        oneMinusMeanCosine =
            (oneMinusMeanCosine * virtualSamples + priorOneMinus * priorSamples) / denominator;
    }
    mixture.kappa[k] = static_cast<float>(oneMinusMeanCosineToKappa(oneMinusMeanCosine));
    // Eq. 15: mu_k = r_k / |r_k| (kept when there is no resultant).
    if (resultantLength > 0.0 && std::isfinite(resultantLength)) {
        const glm::dvec3 mean = resultant / resultantLength;
        mixture.meanX[k] = static_cast<float>(mean.x);
        mixture.meanY[k] = static_cast<float>(mean.y);
        mixture.meanZ[k] = static_cast<float>(mean.z);
    }
    // Eq. 34: harmonic mean distance (no finite-distance sample -> +inf; no data -> kept).
    if (!config.parallax) {
        mixture.distance[k] = std::numeric_limits<float>::infinity();
    } else if (combined.distanceWeightSum[k] > 0.0) {
        const double inverse = combined.inverseDistanceSum[k] / combined.distanceWeightSum[k];
        const double distance = inverse > 0.0 ? 1.0 / inverse : HUGE_VAL;
        mixture.distance[k] = distance < static_cast<double>(FLT_MAX)
                                  ? static_cast<float>(distance)
                                  : std::numeric_limits<float>::infinity();
    }
}

}  // namespace

void maximizationStep(const SufficientStatistics& combined, double sampleCount,
                      const FitConfig& config, VMFMixture& mixture) {
    const int lobeCount = mixture.lobeCount;
    const double total = totalWeight(combined);
    if (!(total > 0.0) || !std::isfinite(total)) return;
    const double weightPrior = static_cast<double>(config.weightPrior);
    const double priorNormalization = 1.0 + lobeCount * weightPrior;
    double weightSum = 0.0;
    double weights[kMaxLobes];
    for (int k = 0; k < lobeCount; ++k) {
        // Eq. 16 then the MAP weight of Eq. 37.
        const double fraction = combined.weightSum[k] / total;
        weights[k] = (fraction + weightPrior) / priorNormalization;
        weightSum += weights[k];
    }
    for (int k = 0; k < lobeCount; ++k) {
        const double weight = weights[k] / weightSum;  // exactly normalised in double
        mixture.weight[k] = static_cast<float>(weight);
        estimateLobeShape(combined, k, weight, sampleCount, config, mixture);
    }
}

void partialMaximizationStep(const SufficientStatistics& combined, double sampleCount,
                             const FitConfig& config, std::span<const int> lobes,
                             VMFMixture& mixture) {
    double sharedWeight = 0.0;
    double statisticsWeight = 0.0;
    for (int k : lobes) {
        sharedWeight += static_cast<double>(mixture.weight[k]);
        statisticsWeight += combined.weightSum[k];
    }
    if (!(statisticsWeight > 0.0) || !std::isfinite(statisticsWeight)) return;
    // Weight prior inside the group (Eq. 37 restricted to the updated lobes).
    const double weightPrior = static_cast<double>(config.weightPrior);
    const double priorNormalization = 1.0 + static_cast<double>(lobes.size()) * weightPrior;
    for (int k : lobes) {
        const double fraction = combined.weightSum[k] / statisticsWeight;
        const double weight = sharedWeight * (fraction + weightPrior) / priorNormalization;
        mixture.weight[k] = static_cast<float>(weight);
        estimateLobeShape(combined, k, weight, sampleCount, config, mixture);
    }
}

bool logLikelihoodConverged(double previous, double current, const FitConfig& config) {
    const double scale = std::max(std::fabs(previous), 1.0);
    return std::fabs(current - previous) <=
           static_cast<double>(config.relativeLogLikelihoodThreshold) * scale;
}

int runIncrementalEmSteps(VMFMixture& mixture, const SufficientStatistics& prior,
                          double sampleCount, const PreparedBatch& batch, const FitConfig& config,
                          int steps, EStepResult& current) {
    steps = std::max(steps, 1);
    SufficientStatistics combined;
    for (int step = 0; step < steps; ++step) {
        expectationStep(mixture, batch, current);
        combined = prior;  // Eq. 29
        combined.lobeCount = mixture.lobeCount;
        addStatistics(combined, current.statistics);
        maximizationStep(combined, sampleCount, config, mixture);
    }
    return steps;
}

int runWeightedEm(VMFMixture& mixture, const SufficientStatistics& prior, double sampleCount,
                  const PreparedBatch& batch, const FitConfig& config,
                  std::span<const int> partialLobes, int maxIterations, EStepResult& current) {
    expectationStep(mixture, batch, current);
    auto meanLogLikelihood = [](const EStepResult& result) {
        return result.weightSum > 0.0 ? result.logLikelihood / result.weightSum : 0.0;
    };
    double previous = meanLogLikelihood(current);
    SufficientStatistics combined;
    int iterations = 0;
    while (iterations < maxIterations) {
        // Eq. 29: statistics of the earlier batches plus those of this batch.
        combined = prior;
        combined.lobeCount = mixture.lobeCount;
        addStatistics(combined, current.statistics);
        if (partialLobes.empty()) {
            maximizationStep(combined, sampleCount, config, mixture);
        } else {
            partialMaximizationStep(combined, sampleCount, config, partialLobes, mixture);
        }
        ++iterations;
        expectationStep(mixture, batch, current);
        const double now = meanLogLikelihood(current);
        // A partial wEM only changes the likelihood of the samples its lobes hold: the change
        // is measured relative to their share of the batch weight.
        double share = 1.0;
        if (!partialLobes.empty() && current.weightSum > 0.0) {
            double groupWeight = 0.0;
            for (int k : partialLobes) groupWeight += current.statistics.weightSum[k];
            share = std::clamp(groupWeight / current.weightSum, 1e-6, 1.0);
        }
        if (logLikelihoodConverged(previous / share, now / share, config)) break;
        previous = now;
    }
    return iterations;
}

}  // namespace guiding
