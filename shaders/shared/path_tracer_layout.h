// Layout of the path-tracing megakernel's own inputs and outputs (shaders/path_trace.comp,
// host/vulkan/vulkan_backend.cpp): the frame parameters, the film accumulation buffers, the
// training-sample records the device appends (Eq. 9) and the frame counters. Bindings 30-44 of the
// megakernel's descriptor set (0-19 scene, 20-24 BVH, 25-29 guiding field). Common subset of C++
// and GLSL; buffers use layout(scalar).
#ifndef PG_SHADERS_SHARED_PATH_TRACER_LAYOUT_H
#define PG_SHADERS_SHARED_PATH_TRACER_LAYOUT_H

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

namespace path_tracer_layout {
using uint = uint32_t;
using vec3 = glm::vec3;
#endif

#define PG_BINDING_FRAME_PARAMS 30      // uniform buffer: FrameParams
// The film: exact sums (shaders/shared/exact_sum_shared.h), one plane PgExactSum[width *
// height] per channel (R at the binding named here, G and B at the two of ..._G / ..._B), so
// that a binding holds 28 bytes per pixel (devices with a 128 MiB maxStorageBufferRange, as
// lavapipe, take 4.8 megapixels). The optional layers are bound (to a minimal buffer) always
// and written only when kept.
#define PG_BINDING_FILM_COLOR 31        // the samples
#define PG_BINDING_FILM_ALBEDO 32       // first-hit albedo, when kept
#define PG_BINDING_FILM_NORMAL 33       // first-hit shading normal, when kept
#define PG_BINDING_TRAINING_SAMPLES 34  // storage: TrainingSampleRecord[trainingCapacity]
#define PG_BINDING_FRAME_COUNTERS 35    // storage: FrameCounters (zeroed before every frame)
#define PG_BINDING_FILM_SQUARES 36      // the samples' squares, when the variance is kept
#define PG_BINDING_FILM_COLOR_G 37
#define PG_BINDING_FILM_COLOR_B 38
#define PG_BINDING_FILM_SQUARES_G 39
#define PG_BINDING_FILM_SQUARES_B 40
#define PG_BINDING_FILM_ALBEDO_G 41
#define PG_BINDING_FILM_ALBEDO_B 42
#define PG_BINDING_FILM_NORMAL_G 43
#define PG_BINDING_FILM_NORMAL_B 44

// Workgroup size of the megakernel (one invocation per pixel; multiple of 8 for lavapipe's
// subgroups) and its specialization constant id.
#define PG_PATH_TRACE_WORKGROUP_SIZE 128
#define PG_PATH_TRACE_WORKGROUP_SIZE_ID 0
// Specialization constants of the megakernel's variants (ids 1-9; the scene's are 10-29).
#define PG_PATH_TRACE_GUIDED_ID 1    // bool: guide with the field (Eq. 3)
#define PG_PATH_TRACE_TRAINING_ID 2  // bool: record training samples, leave the film alone
#define PG_PATH_TRACE_PRODUCT_ID 3   // uint: PG_GUIDING_PRODUCT_*
// uint: lobes of the guiding mixture arrays (PG_MIXTURE_CAPACITY, vmm_shared.h), 1..32: the
// field's most lobes per region times the BSDF product's 2, at most GUIDING_MAX_LOBES.
#define PG_PATH_TRACE_MIXTURE_CAPACITY_ID 4
// uint: the film layers beyond the color that the film keeps, PG_FILM_LAYER_* bits (compiled
// in only when kept: on llvmpipe a masked-off `if` still costs its code).
#define PG_PATH_TRACE_FILM_LAYERS_ID 5
#define PG_FILM_LAYER_VARIANCE 1u  // the squares of the color
#define PG_FILM_LAYER_ALBEDO 2u    // first-hit albedo
#define PG_FILM_LAYER_NORMAL 4u    // first-hit shading normal

// Most training vertices one path keeps (paths beyond it drop their deeper samples, counted in
// FrameCounters::trainingVerticesDropped).
#define PG_MAX_TRAINING_VERTICES 32

// FrameParams::flags
#define PG_FRAME_TRAINING 1u          // record training samples; do not touch the film
#define PG_FRAME_GUIDED 2u            // guide with the uploaded field (valid regions only)
#define PG_FRAME_RUSSIAN_ROULETTE 4u
#define PG_FRAME_HIDE_EMITTERS 8u     // Mitsuba's hide_emitters: no emission at depth 0
// Mitsuba 0.6's volpath: each null interface crossed counts as a vertex for the max depth (the
// shader's media variant).
#define PG_FRAME_NULL_INTERFACES_COUNT_DEPTH 16u

// FrameParams::strategy: LightingStrategy (host/render_options.h), same integers.
#define PG_STRATEGY_NEE_MIS 0u
#define PG_STRATEGY_BSDF_ONLY 1u
#define PG_STRATEGY_LIGHT_ONLY 2u

// FrameParams::guidingProduct: GuidingProduct (host/guiding_options.h), same integers.
#define PG_GUIDING_PRODUCT_RADIANCE 0u
#define PG_GUIDING_PRODUCT_COSINE 1u
#define PG_GUIDING_PRODUCT_BSDF 2u

struct FrameParams {
    uint width;
    uint height;
    uint seedWord;               // pg::foldSeed(seed)
    uint firstSampleIndex;       // pass p of the frame uses sample index firstSampleIndex + p
    uint passCount;              // passes of this frame (each invocation renders them in order)
    uint padding2;
    int maxDepth;                // Mitsuba semantics; -1 unbounded
    uint russianRouletteDepth;
    uint flags;                  // PG_FRAME_*
    uint strategy;               // PG_STRATEGY_*
    uint misWeightedFromSampleIndex;  // training: NEE-aware weighting from this sample index
    uint trainingCapacity;       // records the training buffer holds
    float bsdfSelectionProbability;   // alpha of Eq. 3
    uint guidingProduct;         // PG_GUIDING_PRODUCT_* (the pipeline's specialization decides)
    // Mitsuba's `direct` (at maxDepth 2): light and BSDF samples at the first vertex; other than
    // 1 and 1 the direct estimator renders (PathTracer::directLighting on the CPU path).
    uint directEmitterSamples;
    uint directBsdfSamples;
};

// Push constants of one dispatch: a frame may split the film into several dispatches (at most
// maxComputeWorkGroupCount[0] workgroups each).
struct PathTracePush {
    uint firstPixel;  // this dispatch renders pixels firstPixel .. firstPixel + pixelCount - 1
    uint pixelCount;
};

// One training sample (guiding::TrainingSample) with the key that restores the CPU path's
// order (pass, then pixel, then vertex along the path) after the atomic append.
struct TrainingSampleRecord {
    vec3 position;
    vec3 direction;
    float pdf;
    float radiance;     // luminance of the incident radiance estimate
    float distanceToNext;  // +inf: the ray escaped
    uint flags;         // guiding::TrainingSampleFlags
    uint pixelIndex;
    uint passAndVertex; // (pass within the frame) << 8 | vertex index along the path
};

// 64-bit counters as (low, high) words: a shader adds with atomicAdd on the low word and
// carries into the high word when the low word wrapped.
struct FrameCounters {
    uint trainingSamples;        // records appended (may exceed trainingCapacity)
    uint trainingVerticesDropped;  // vertices beyond PG_MAX_TRAINING_VERTICES
    uint raysLow;
    uint raysHigh;
    uint verticesLow;
    uint verticesHigh;
    uint nonFiniteSamples;
    uint guidableVerticesLow;
    uint guidableVerticesHigh;
    uint guidedVerticesLow;
    uint guidedVerticesHigh;
    uint padding;
};

#ifdef __cplusplus
static_assert(sizeof(FrameParams) == 64);
static_assert(offsetof(FrameParams, maxDepth) == 24);
static_assert(offsetof(FrameParams, bsdfSelectionProbability) == 48);
static_assert(sizeof(PathTracePush) == 8);
static_assert(sizeof(TrainingSampleRecord) == 48);
static_assert(offsetof(TrainingSampleRecord, pdf) == 24);
static_assert(offsetof(TrainingSampleRecord, flags) == 36);
static_assert(offsetof(TrainingSampleRecord, passAndVertex) == 44);
static_assert(sizeof(FrameCounters) == 48);
static_assert(offsetof(FrameCounters, nonFiniteSamples) == 24);
}  // namespace path_tracer_layout
#endif

#endif  // PG_SHADERS_SHARED_PATH_TRACER_LAYOUT_H
