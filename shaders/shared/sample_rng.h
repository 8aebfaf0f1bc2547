// Counter-based random numbers of the path tracers, written once for both backends: every value
// is a pure function of (seed word, pixel index, sample index, dimension), so a sample's random
// numbers do not depend on which thread, invocation or frame renders it, and the CPU and Vulkan
// paths draw the very same numbers. The hash is Jarzynski & Olano's pcg4d ("Hash Functions for
// GPU Rendering", JCGT 2020): 32-bit integer operations only.
//
// Sample dimensions: the camera uses PG_DIM_CAMERA_FILTER; vertex k (0 = first hit) uses
// PG_DIM_FIRST_VERTEX + k * PG_DIM_PER_VERTEX + the offsets below; guiding decisions of vertex
// k use PG_DIM_GUIDING_FIRST_VERTEX + k * PG_DIM_GUIDING_PER_VERTEX + offset, a range of their
// own, so turning guiding on changes no other decision's number. The free-flight distance of
// the path's ray segment j through a medium uses PG_DIM_MEDIUM_FIRST_SEGMENT + j
// (2D: channel, distance), a third range; the alpha test of the path's j-th hit on a surface
// with an opacity mask uses PG_DIM_MASK_FIRST_HIT + j, a fourth; the pick of a blended
// material at vertex k (blend_shared.h) uses PG_DIM_BLEND_FIRST_VERTEX + k, a fifth.
#ifndef PG_SHADERS_SHARED_SAMPLE_RNG_H
#define PG_SHADERS_SHARED_SAMPLE_RNG_H

#include "shaders/shared/common_subset.h"

#define PG_DIM_CAMERA_FILTER 0u    // 2D
#define PG_DIM_FIRST_VERTEX 1u
#define PG_DIM_LIGHT_SELECT 0u     // 1D
#define PG_DIM_LIGHT_TRIANGLE 1u   // 1D
#define PG_DIM_LIGHT_POINT 2u      // 2D
#define PG_DIM_BSDF_COMPONENT 3u   // 1D
#define PG_DIM_BSDF_DIRECTION 4u   // 2D
#define PG_DIM_RUSSIAN_ROULETTE 5u // 1D
#define PG_DIM_PER_VERTEX 6u
#define PG_DIM_GUIDING_FIRST_VERTEX 1048576u  // 1 << 20
#define PG_DIM_GUIDE_SELECT 0u         // 1D: guide or BSDF (Eq. 3)
#define PG_DIM_GUIDE_DIRECTION 1u      // 2D + the 1D below: the mixture sample's three numbers
#define PG_DIM_GUIDE_DIRECTION_Z 2u
#define PG_DIM_GUIDING_PER_VERTEX 3u
#define PG_DIM_MEDIUM_FIRST_SEGMENT 2097152u  // 1 << 21
#define PG_DIM_MASK_FIRST_HIT 4194304u        // 1 << 22 (1D)
#define PG_DIM_BLEND_FIRST_VERTEX 8388608u    // 1 << 23 (1D)

PG_SHARED_BEGIN

// pcg4d: a bijective mix of four 32-bit words. Pure.
PG_FN uvec4 pgPcg4d(uvec4 v) {
    v = v * 1664525u + 1013904223u;
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    v = v ^ (v >> 16u);
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    return v;
}

// Maps the top 24 bits of a word to [0, 1) exactly (every result is representable).
PG_FN float pgUintToUnitFloat(uint bits) { return float(bits >> 8u) * 5.9604644775390625e-8f; }

// The random numbers of one camera sample (seedWord: the render seed folded to 32 bits on the
// host, pg::foldSeed).
struct SampleRngState {
    uint pixelIndex;   // y * width + x
    uint sampleIndex;  // 0..spp-1 (training passes first)
    uint seedWord;
};

PG_FN SampleRngState pgMakeSampleRng(uint seedWord, uint pixelIndex, uint sampleIndex) {
    SampleRngState state;
    state.pixelIndex = pixelIndex;
    state.sampleIndex = sampleIndex;
    state.seedWord = seedWord;
    return state;
}

PG_FN uvec4 pgSampleHash(SampleRngState state, uint dimension) {
    return pgPcg4d(uvec4(state.pixelIndex, state.sampleIndex, dimension, state.seedWord));
}

// One uniform number in [0, 1) for `dimension`.
PG_FN float pgRandom1D(SampleRngState state, uint dimension) {
    return pgUintToUnitFloat(pgSampleHash(state, dimension).x);
}

// Two independent uniform numbers in [0, 1)^2 for `dimension` (one hash, two words).
PG_FN vec2 pgRandom2D(SampleRngState state, uint dimension) {
    const uvec4 h = pgSampleHash(state, dimension);
    return vec2(pgUintToUnitFloat(h.x), pgUintToUnitFloat(h.y));
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_SAMPLE_RNG_H
