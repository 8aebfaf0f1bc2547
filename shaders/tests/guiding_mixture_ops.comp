// Consistency test of the shared mixture math on the device (tests/vulkan/
// guiding_consistency_test.cpp): case i loads region i of the bound field warped to its query
// point (pgLoadGuidingRegion), evaluates the pdf at the case's directions, samples it with the
// case's uniforms, and forms the cosine and BSDF products, evaluating and sampling those too.
// Loops are [[dont_unroll]]: on lavapipe each unrolled copy of the mixture code costs seconds of
// compile time.
// Layouts: shaders/shared/guiding_test_layout.h.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "shaders/include/guiding_field.glsl"
#include "shaders/shared/guiding_test_layout.h"

layout(local_size_x = GUIDING_TEST_WORKGROUP_SIZE) in;

layout(set = 0, binding = GUIDING_TEST_CASES_BINDING, std430) readonly buffer CasesBlock {
    GuidingTestCase cases[];
};
layout(set = 0, binding = GUIDING_TEST_MIXTURES_BINDING, std430) writeonly buffer MixturesBlock {
    GuidingTestMixtures mixtures[];
};
layout(set = 0, binding = GUIDING_TEST_VALUES_BINDING, std430) writeonly buffer ValuesBlock {
    GuidingTestValues values[];
};
layout(push_constant) uniform PushBlock { GuidingTestPush push; };

GuidingLobe packLobe(PgVmfLobe lobe) {
    GuidingLobe packed;
    packed.meanAndKappa = vec4(lobe.mean, lobe.kappa);
    packed.weightAndDistance = vec4(lobe.weight, lobe.distance, 0.0, 0.0);
    return packed;
}

// pgMixture's pdf at the case's directions and its samples with the case's uniforms, into
// component `which` (0 warped, 1 cosine, 2 bsdf) of values[index].
void evaluateAndSample(uint index, uint which) {
    [[dont_unroll]] for (uint d = 0u; d < uint(GUIDING_TEST_DIRECTIONS); ++d) {
        const float pdf = pgMixturePdf(cases[index].directions[d].xyz);
        if (which == 0u) values[index].warpedPdf[d / 4u][d % 4u] = pdf;
        if (which == 1u) values[index].cosinePdf[d / 4u][d % 4u] = pdf;
        if (which == 2u) values[index].bsdfPdf[d / 4u][d % 4u] = pdf;
    }
    [[dont_unroll]] for (uint s = 0u; s < uint(GUIDING_TEST_SAMPLES); ++s) {
        const vec4 direction = vec4(pgSampleMixture(cases[index].uniforms[s].xyz), 0.0);
        if (which == 0u) values[index].warpedSamples[s] = direction;
        if (which == 1u) values[index].cosineSamples[s] = direction;
        if (which == 2u) values[index].bsdfSamples[s] = direction;
    }
}

// pgMixture's lobes into component `which` of mixtures[index] (padding beyond the count).
void storeMixture(uint index, uint which) {
    [[dont_unroll]] for (uint k = 0u; k < uint(GUIDING_MAX_LOBES); ++k) {
        const GuidingLobe lobe = packLobe(k < pgMixture.lobeCount ? pgMixture.lobes[k] : pgPaddingVmfLobe());
        if (which == 0u) mixtures[index].warped[k] = lobe;
        if (which == 1u) mixtures[index].cosine[k] = lobe;
        if (which == 2u) mixtures[index].bsdf[k] = lobe;
    }
}

void main() {
    const uint index = gl_GlobalInvocationID.x;
    if (index >= push.caseCount) return;
    const vec3 queryPoint = cases[index].queryPoint.xyz;
    uvec4 counts = uvec4(0u);

    // The three mixtures one after the other in pgMixture (the products work in place).
    [[dont_unroll]] for (uint which = 0u; which < 3u; ++which) {
        const bool loaded = pgLoadGuidingRegion(index, queryPoint);
        counts.w = loaded ? 1u : 0u;
        if (which == 1u) pgApplyCosineProduct(cases[index].cosineNormal.xyz);
        if (which == 2u) {
            PgBsdfApproximation bsdf;
            bsdf.normal = cases[index].bsdfNormalAndDiffuse.xyz;
            bsdf.diffuseWeight = cases[index].bsdfNormalAndDiffuse.w;
            bsdf.glossyMean = cases[index].bsdfGlossyMeanAndKappa.xyz;
            bsdf.glossyKappa = cases[index].bsdfGlossyMeanAndKappa.w;
            bsdf.glossyWeight = cases[index].bsdfGlossyWeight.x;
            pgApplyBsdfProduct(bsdf);
        }
        counts[which] = pgMixture.lobeCount;
        storeMixture(index, which);
        evaluateAndSample(index, which);
    }
    mixtures[index].counts = counts;
}
