// Piecewise-constant distributions on [0, 1), sampled by CDF inversion, written once for both
// backends: host/lights/piecewise_constant.cpp (PiecewiseConstant1D) calls these functions on its
// own table, the shaders on the scene's distribution buffer (shaders/include/scene_access.glsl),
// which holds the very same tables (host/vulkan/device_scene.cpp copies them).
//
// A distribution of n bins is a SceneDistribution record and 2n + 1 floats of its table, from
// record.offset on: the n bin weights (all 1 when the inputs were all 0), then the n + 1 CDF
// values cdf[0] = 0 <= ... <= cdf[n] = 1.
//
// Table access (the accessor pattern): the functions read the table only through
// pgDistributionData(index).
//   GLSL: the including shader defines `float pgDistributionData(uint index)` (reading its
//         buffer) before including this header; PG_DISTRIBUTION_TABLE_PARAM/ARG are empty.
//   C++:  every function takes the table as its first argument (`const float* table`), and the
//         accessor below reads it; no global state.
#ifndef PG_SHADERS_SHARED_PIECEWISE_CONSTANT_SHARED_H
#define PG_SHADERS_SHARED_PIECEWISE_CONSTANT_SHARED_H

#include "shaders/shared/common_subset.h"
#include "shaders/shared/precise_math.h"
#include "shaders/shared/scene_layout.h"

#ifdef __cplusplus
#define PG_DISTRIBUTION_TABLE_PARAM const float *distributionTable,
#define PG_DISTRIBUTION_TABLE_ARG distributionTable,
#else
#define PG_DISTRIBUTION_TABLE_PARAM
#define PG_DISTRIBUTION_TABLE_ARG
#endif

PG_SHARED_BEGIN

#ifdef __cplusplus
PG_FN float pgDistributionData(const float* table, uint index) { return table[index]; }
#endif

PG_FN float pgDistributionCdf(PG_DISTRIBUTION_TABLE_PARAM SceneDistribution d, uint i) {
    return pgDistributionData(PG_DISTRIBUTION_TABLE_ARG d.offset + d.count + i);
}
PG_FN float pgDistributionWeight(PG_DISTRIBUTION_TABLE_PARAM SceneDistribution d, uint bin) {
    return pgDistributionData(PG_DISTRIBUTION_TABLE_ARG d.offset + bin);
}

// The bin o with cdf[o] <= u < cdf[o + 1] (never one of zero width), clamped to [0, n - 1]: the
// position std::upper_bound finds in the n + 1 CDF values, minus one.
PG_FN int pgDistributionFindBin(PG_DISTRIBUTION_TABLE_PARAM SceneDistribution d, float u) {
    uint first = 0u;
    uint remaining = d.count + 1u;
    while (remaining > 0u) {
        const uint halfRange = remaining / 2u;
        const uint probe = first + halfRange;
        if (!(u < pgDistributionCdf(PG_DISTRIBUTION_TABLE_ARG d, probe))) {
            first = probe + 1u;
            remaining -= halfRange + 1u;
        } else {
            remaining = halfRange;
        }
    }
    return clamp(int(first) - 1, 0, int(d.count) - 1);
}

// Probability of bin `index` in pgDistributionSampleDiscrete (0 outside [0, n)).
PG_FN float pgDistributionDiscreteProbability(PG_DISTRIBUTION_TABLE_PARAM SceneDistribution d,
                                              int index) {
    if (index < 0 || index >= int(d.count)) return 0.0f;
    return pgDistributionCdf(PG_DISTRIBUTION_TABLE_ARG d, uint(index) + 1u) -
           pgDistributionCdf(PG_DISTRIBUTION_TABLE_ARG d, uint(index));
}

// Density at x in [0, 1) of pgDistributionSampleContinuous (0 outside).
PG_FN float pgDistributionPdf(PG_DISTRIBUTION_TABLE_PARAM SceneDistribution d, float x) {
    if (!(x >= 0.0f && x < 1.0f)) return 0.0f;
    const int bin = min(int(x * float(d.count)), int(d.count) - 1);
    return pgDistributionWeight(PG_DISTRIBUTION_TABLE_ARG d, uint(bin)) * d.normalizer;
}

// A bin with probability proportional to its weight; `probability` receives it, `remapped` the
// position of u within the bin, again uniform in [0, 1).
PG_FN int pgDistributionSampleDiscrete(PG_DISTRIBUTION_TABLE_PARAM SceneDistribution d, float u,
                                       PG_OUT(float) probability, PG_OUT(float) remapped) {
    const int bin = pgDistributionFindBin(PG_DISTRIBUTION_TABLE_ARG d, u);
    const float lower = pgDistributionCdf(PG_DISTRIBUTION_TABLE_ARG d, uint(bin));
    const float width = pgDistributionCdf(PG_DISTRIBUTION_TABLE_ARG d, uint(bin) + 1u) - lower;
    probability = width;
    remapped = width > 0.0f ? min((u - lower) / width, kPgOneMinusEpsilon) : 0.0f;
    return bin;
}

// x in [0, 1) with density weight[bin] * normalizer (piecewise constant); `density` and `bin`
// receive them. x stays inside the chosen bin despite rounding, so that pgDistributionPdf(x)
// reports this bin's density.
PG_FN float pgDistributionSampleContinuous(PG_DISTRIBUTION_TABLE_PARAM SceneDistribution d,
                                           float u, PG_OUT(float) density, PG_OUT(int) bin) {
    const int index = pgDistributionFindBin(PG_DISTRIBUTION_TABLE_ARG d, u);
    const float lower = pgDistributionCdf(PG_DISTRIBUTION_TABLE_ARG d, uint(index));
    const float width = pgDistributionCdf(PG_DISTRIBUTION_TABLE_ARG d, uint(index) + 1u) - lower;
    float within = width > 0.0f ? (u - lower) / width : 0.0f;
    within = clamp(within, 0.0f, kPgOneMinusEpsilon);
    density = pgDistributionWeight(PG_DISTRIBUTION_TABLE_ARG d, uint(index)) * d.normalizer;
    bin = index;
    const float size = float(d.count);
    float x = min((float(index) + within) / size, kPgOneMinusEpsilon);
    while (x > 0.0f && int(x * size) > index) x = pgNextFloatDown(x);
    while (x < 1.0f && int(x * size) < index) x = pgNextFloatUp(x);
    return x;
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_PIECEWISE_CONSTANT_SHARED_H
