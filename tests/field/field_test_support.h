// Helpers shared by the field tests: small synthetic fields and exact comparisons.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "guiding/field.h"
#include "guiding/field_io.h"
#include "guiding/synthetic_samples.h"

namespace guiding::field_test {

inline PositionBounds unitBox(float size = 1.0f) {
    PositionBounds box;
    box.lower = glm::vec3(0.0f);
    box.upper = glm::vec3(size);
    return box;
}

// A configuration small enough for unit tests: splits after `splitThreshold` non-zero samples.
inline FieldConfig smallConfig(uint64_t splitThreshold = 1500, int threads = 1) {
    FieldConfig config;
    config.splitSampleThreshold = splitThreshold;
    config.threads = threads;
    config.seed = 1234;
    return config;
}

// `batches` batches of `batchSize` samples of `target` in `box`, keyed so that batch b differs.
inline std::vector<std::vector<TrainingSample>> syntheticBatches(const SyntheticTarget& target,
                                                                 const PositionBounds& box,
                                                                 int batches, size_t batchSize,
                                                                 uint64_t seed = 77) {
    std::vector<std::vector<TrainingSample>> result;
    for (int b = 0; b < batches; ++b)
        result.push_back(generateSyntheticSamples(target, box, batchSize, seed, 0.5f,
                                                  static_cast<uint64_t>(b) * batchSize));
    return result;
}

// The synthetic radiance underflows to 0 far from narrow lobes; tests that count non-zero
// samples (the split rule) lift it to a small positive value.
inline std::vector<TrainingSample> withPositiveRadiance(std::vector<TrainingSample> samples) {
    for (TrainingSample& sample : samples) sample.radiance = std::max(sample.radiance, 1e-4f);
    return samples;
}

// The file image without the header (whose thread count may legitimately differ): compares
// everything that determines results.
inline std::vector<uint8_t> fieldImage(const Field& field) { return serializeField(field); }

}  // namespace guiding::field_test
