// Layouts of the guiding consistency-test shaders (shaders/tests/guiding_*.comp,
// tests/vulkan/guiding_consistency_test.cpp), in the common subset like guiding_layout.h. The
// field itself is bound at the guiding bindings 25-28 of guiding_layout.h; these are the test
// inputs and outputs at bindings 0-3 (storage buffers, std430-compatible: vec4 and uvec4 only).
#ifndef PG_SHADERS_SHARED_GUIDING_TEST_LAYOUT_H
#define PG_SHADERS_SHARED_GUIDING_TEST_LAYOUT_H

#include "shaders/shared/guiding_layout.h"

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

namespace guiding_test_layout {
using uint = uint32_t;
using uvec4 = glm::uvec4;
using vec4 = glm::vec4;
using guiding_layout::GuidingLobe;
#endif

#define GUIDING_TEST_WORKGROUP_SIZE 64
#define GUIDING_TEST_DIRECTIONS 8  // pdf directions per mixture case
#define GUIDING_TEST_SAMPLES 4     // sample uniforms per mixture case

// guiding_mixture_ops.comp: case i loads region i of the bound field at queryPoint
// (pgLoadGuidingRegion: lobes + warp), then evaluates, samples and forms both products.
#define GUIDING_TEST_CASES_BINDING 0
#define GUIDING_TEST_MIXTURES_BINDING 1
#define GUIDING_TEST_VALUES_BINDING 2
struct GuidingTestCase {
    vec4 queryPoint;                            // xyz
    vec4 directions[GUIDING_TEST_DIRECTIONS];   // xyz: unit direction
    vec4 uniforms[GUIDING_TEST_SAMPLES];        // xyz: the three uniforms of pgSampleMixture
    vec4 cosineNormal;                          // xyz: normal of pgProductWithCosine
    vec4 bsdfNormalAndDiffuse;                  // xyz: PgBsdfApproximation.normal, w: diffuseWeight
    vec4 bsdfGlossyMeanAndKappa;                // xyz: glossyMean, w: glossyKappa
    vec4 bsdfGlossyWeight;                      // x: glossyWeight
};
// The three mixtures of a case (warped, cosine product, BSDF product), lobes in GuidingLobe form.
struct GuidingTestMixtures {
    GuidingLobe warped[GUIDING_MAX_LOBES];
    GuidingLobe cosine[GUIDING_MAX_LOBES];
    GuidingLobe bsdf[GUIDING_MAX_LOBES];
    uvec4 counts;  // x, y, z: lobe counts of warped, cosine, bsdf; w: 1 if the region loaded
};
struct GuidingTestValues {
    vec4 warpedPdf[GUIDING_TEST_DIRECTIONS / 4];  // pgMixturePdf of the warped mixture
    vec4 cosinePdf[GUIDING_TEST_DIRECTIONS / 4];
    vec4 bsdfPdf[GUIDING_TEST_DIRECTIONS / 4];
    vec4 warpedSamples[GUIDING_TEST_SAMPLES];     // xyz: pgSampleMixture of the warped mixture
    vec4 cosineSamples[GUIDING_TEST_SAMPLES];
    vec4 bsdfSamples[GUIDING_TEST_SAMPLES];
};
struct GuidingTestPush {
    uint caseCount;
};

// guiding_kdtree_lookup*.comp: point i -> leaf node, region, and the field's pdf at
// (point, direction) (pgFindGuidingDistribution + pgMixturePdf; 0 where not guided).
#define GUIDING_TEST_POINTS_BINDING 0
#define GUIDING_TEST_LOOKUPS_BINDING 1
struct GuidingTestPoint {
    vec4 position;   // xyz
    vec4 direction;  // xyz: unit
};
struct GuidingTestLookup {
    uint leafNode;
    uint region;
    float pdf;
    uint guided;  // 1 if pgFindGuidingDistribution returned true
};

#ifdef __cplusplus
static_assert(sizeof(GuidingTestCase) == 16 * (GUIDING_TEST_DIRECTIONS + GUIDING_TEST_SAMPLES + 5));
static_assert(offsetof(GuidingTestCase, uniforms) == 16 * (1 + GUIDING_TEST_DIRECTIONS));
static_assert(sizeof(GuidingTestMixtures) == 3 * 32 * GUIDING_MAX_LOBES + 16);
static_assert(offsetof(GuidingTestMixtures, counts) == 3 * 32 * GUIDING_MAX_LOBES);
static_assert(sizeof(GuidingTestValues) == 16 * (3 * GUIDING_TEST_DIRECTIONS / 4 + 3 * GUIDING_TEST_SAMPLES));
static_assert(sizeof(GuidingTestPush) == 4);
static_assert(sizeof(GuidingTestPoint) == 32);
static_assert(sizeof(GuidingTestLookup) == 16);
static_assert(offsetof(GuidingTestLookup, pdf) == 8);
}  // namespace guiding_test_layout
#endif

#endif  // PG_SHADERS_SHARED_GUIDING_TEST_LAYOUT_H
