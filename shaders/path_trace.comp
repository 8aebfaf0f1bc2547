// The path-tracing megakernel of the Vulkan path: one invocation per pixel renders the frame's
// passes in order (sample index firstSampleIndex + p), each a camera path of the CPU path's
// estimator (host/cpu/path_tracer.cpp, mirrored step for step): NEE with MIS (power heuristic)
// for area and environment lights, delta lights by NEE alone, delta BSDF components without
// NEE, Russian roulette on throughput * etaScale (pbrt-v4), Mitsuba's max-depth semantics and
// the shading-normal side rule; with guiding, the one-sample MIS of Eq. 3 with the CPU path's
// delta rules and alpha (host/cpu/guided_direction_sampler.h); in training frames the samples
// of Eq. 9 with NEE-aware weighting (Sec. 5, Eq. 36) after the burn-in
// (host/cpu/training_path.h). Random numbers: the shared counter-based RNG with the same
// per-vertex dimensions (shaders/shared/sample_rng.h), so an unguided Vulkan image is a sample of
// the very same estimator as the CPU path's.
//
// Megakernel rather than wavefront (per-stage queues, as pbrt-v4's wavefront integrator): a
// choice, not yet measured against a wavefront build. What was measured on lavapipe: its
// traversal is bound by per-lane work (4-wide SIMD renders as fast as 8-wide), and an `if` does
// not branch (see the path loop below), so this kernel pays for all the code in its loop at
// every vertex, while a wavefront stage would run only over its own queue (per material, say).
// Against that, a wavefront moves each path's state (~200 bytes) through memory at every
// bounce: ~0.3 GB/s at 0.25 M paths/s and 3 bounces, of lavapipe's 7-8 GB/s of buffer
// bandwidth, so it is not ruled out (tools/bench_vulkan measures this kernel against its own
// traversal ceiling).
//
// Specialization constants select what is compiled in: guiding on/off, training on/off, the
// guiding product, the guiding mixture's capacity, and (scene_access.glsl) the material types, light types, textures and
// attributes the scene uses. Mitsuba's direct estimator with its sample counts is a build-time
// variant instead (cmake/pg_shaders.cmake): behind a false specialization constant its second
// copy of NEE, BSDF sampling and ray tracing still cost lavapipe 3 s per pipeline (the unguided
// Cornell box's setup: 4.6 s without it, 7.6 s with it), since lavapipe inlines every call
// before it drops the dead branches.
// Participating media and null interfaces are one too ("media", only for scenes that have
// them): free flight, medium vertices with NEE and phase sampling, and shadow rays through media
// and null interfaces, as the CPU path's volumetric path tracer (host/cpu/path_tracer.cpp).
// shader-variant: direct PG_PATH_TRACE_DIRECT_ESTIMATOR
// shader-variant: media PG_PATH_TRACE_MEDIA
#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require

#include "shaders/shared/path_tracer_layout.h"
#include "shaders/shared/guiding_layout.h"

// The guiding mixture's arrays sized to what the field and the product can need (vmm_shared.h).
layout(constant_id = PG_PATH_TRACE_MIXTURE_CAPACITY_ID) const uint kMixtureCapacity = GUIDING_MAX_LOBES;
#define PG_MIXTURE_CAPACITY kMixtureCapacity

#include "shaders/shared/sample_rng.h"
#include "shaders/include/scene_access.glsl"
#include "shaders/include/bvh_traversal.glsl"
#include "shaders/include/bsdf_rough_coating_table.glsl"
#include "shaders/shared/bsdf/dispatch.h"
#include "shaders/include/guiding_field.glsl"
#include "shaders/shared/guided_vertex_shared.h"
#include "shaders/shared/exact_sum_shared.h"
#ifdef PG_PATH_TRACE_MEDIA
#include "shaders/shared/medium_shared.h"
#endif

layout(local_size_x_id = PG_PATH_TRACE_WORKGROUP_SIZE_ID,
       local_size_x = PG_PATH_TRACE_WORKGROUP_SIZE) in;

layout(constant_id = PG_PATH_TRACE_GUIDED_ID) const bool kGuided = false;
layout(constant_id = PG_PATH_TRACE_TRAINING_ID) const bool kTraining = false;
layout(constant_id = PG_PATH_TRACE_PRODUCT_ID) const uint kGuidingProduct = PG_GUIDING_PRODUCT_COSINE;
layout(constant_id = PG_PATH_TRACE_FILM_LAYERS_ID) const uint kFilmLayers = 0u;
const bool kKeepVariance = (kFilmLayers & PG_FILM_LAYER_VARIANCE) != 0u;
const bool kKeepAlbedo = (kFilmLayers & PG_FILM_LAYER_ALBEDO) != 0u;
const bool kKeepNormal = (kFilmLayers & PG_FILM_LAYER_NORMAL) != 0u;

layout(set = 0, binding = PG_BINDING_FRAME_PARAMS, scalar) uniform FrameParamsBlock {
    FrameParams frame;
};
// The film's exact sums (exact_sum_shared.h), one plane per channel.
#define PG_FILM_PLANE(binding_, name_)                                      \
    layout(set = 0, binding = binding_, scalar) buffer name_##Block {     \
        PgExactSum name_[];                                                \
    };
PG_FILM_PLANE(PG_BINDING_FILM_COLOR, filmColorR)
PG_FILM_PLANE(PG_BINDING_FILM_COLOR_G, filmColorG)
PG_FILM_PLANE(PG_BINDING_FILM_COLOR_B, filmColorB)
PG_FILM_PLANE(PG_BINDING_FILM_SQUARES, filmSquaresR)
PG_FILM_PLANE(PG_BINDING_FILM_SQUARES_G, filmSquaresG)
PG_FILM_PLANE(PG_BINDING_FILM_SQUARES_B, filmSquaresB)
PG_FILM_PLANE(PG_BINDING_FILM_ALBEDO, filmAlbedoR)
PG_FILM_PLANE(PG_BINDING_FILM_ALBEDO_G, filmAlbedoG)
PG_FILM_PLANE(PG_BINDING_FILM_ALBEDO_B, filmAlbedoB)
PG_FILM_PLANE(PG_BINDING_FILM_NORMAL, filmNormalR)
PG_FILM_PLANE(PG_BINDING_FILM_NORMAL_G, filmNormalG)
PG_FILM_PLANE(PG_BINDING_FILM_NORMAL_B, filmNormalB)
layout(set = 0, binding = PG_BINDING_TRAINING_SAMPLES, scalar) writeonly buffer TrainingBlock {
    TrainingSampleRecord trainingRecords[];
};
layout(set = 0, binding = PG_BINDING_FRAME_COUNTERS, scalar) buffer CountersBlock {
    FrameCounters counters;
};
layout(push_constant, scalar) uniform PushBlock {
    PathTracePush push;
};

const float kInfinity = kPgInfinity;
// (bitwise, not ||: see scene_access.glsl on specialization-constant expressions)
const bool kSceneHasEnvironmentLights =
    (kSceneLightTypes & ((1u << PG_LIGHT_CONSTANT) | (1u << PG_LIGHT_ENVMAP))) != 0u;

bool isBlack(vec3 value) { return !(pgMaxComponent(value) > 0.0f); }

// (wo, wi) is usable only when it is a reflection (or a transmission) both with respect to the
// geometric normal and in the shading frame (a sampled delta direction is mirrored onto its side
// instead: continuationDirection).
bool sidesAgree(vec3 woWorld, vec3 wiWorld, vec3 ng, float woLocalZ, float wiLocalZ) {
    const bool geometricReflection = dot(woWorld, ng) * dot(wiWorld, ng) > 0.0f;
    const bool shadingReflection = woLocalZ * wiLocalZ > 0.0f;
    return geometricReflection == shadingReflection;
}

// The direction a path leaves a vertex in, or false when it ends there (the CPU path's
// continuationDirection): a smooth lobe's direction on the wrong side of the triangle ends the
// path, a delta lobe's is mirrored across the triangle's plane where wo is on the same side of
// both normals.
bool continuationDirection(vec3 wo, vec3 sampled, vec3 ng, float woLocalZ, float wiLocalZ,
                           bool delta, out vec3 wi) {
    wi = sampled;
    if (sidesAgree(wo, sampled, ng, woLocalZ, wiLocalZ)) return true;
    if (!delta || (dot(wo, ng) > 0.0f) != (woLocalZ > 0.0f)) return false;
    wi = pgMirrorAcrossPlane(sampled, ng);
    return sidesAgree(wo, wi, ng, woLocalZ, wiLocalZ);  // false only in the plane itself
}

// ---- Guided direction sampling of one vertex (Eq. 3) --------------------------------------

// The guiding distribution p_g of a vertex into pgMixture, as buildVertexGuidingDistribution:
// the region's warped mixture, times the clamped cosine or the BSDF approximation for
// reflection-only materials; transmissive ones get the plain mixture. (The mixture is the
// invocation's global pgMixture: passing 32 lobes between GLSL functions copies them, which
// lavapipe compiles very slowly; see vmm_shared.h.)
bool buildGuidingDistribution(vec3 position, BsdfParams params, ShadingFrame shadingFrame,
                              vec3 woLocal) {
    if (!pgBsdfHasNonDeltaComponent(params)) return false;
    if (!pgFindGuidingDistribution(position)) return false;
    if (!pgBsdfReflectionOnly(params) || kGuidingProduct == PG_GUIDING_PRODUCT_RADIANCE) return true;
    if (kGuidingProduct == PG_GUIDING_PRODUCT_BSDF) {
        PgBsdfApproximation approximation;
        if (pgApproximateBsdf(params, shadingFrame, woLocal, approximation)) {
            pgApplyBsdfProduct(approximation);
            return true;
        }
    }
    pgApplyCosineProduct(pgNormalOnOutgoingSide(shadingFrame, woLocal));
    return true;
}

// The vertex's directionSampler state: plain BSDF sampling unless `guided` (VertexDirectionSampler).
struct VertexSampler {
    bool guided;
    float alpha;             // BSDF selection probability of Eq. 3
    float deltaProbability;  // P_delta: the delta components are chosen first with it
};

// Density of Eq. 3 for a non-delta direction: alpha p_bsdf + (1 - alpha)(1 - P_delta) p_g, given
// p_bsdf = bsdfDensity (from pgBsdfEvalPdf, which computes it with the BSDF value).
float vertexPdf(VertexSampler directionSampler, float bsdfDensity, vec3 wiWorld) {
    // (Two tests, not one ||: a branch on kGuided alone is dead code in the unguided kernel
    // once the constant is baked in, spirv_specialization.h.)
    if (!kGuided) return bsdfDensity;
    if (!directionSampler.guided) return bsdfDensity;
    return directionSampler.alpha * bsdfDensity +
           (1.0f - directionSampler.alpha) * (1.0f - directionSampler.deltaProbability) * pgMixturePdf(wiWorld);
}

struct VertexDirection {
    vec3 wi;
    vec3 wiLocal;
    vec3 f;
    float pdf;
    uint flags;
    float etaScale;
    bool fromGuide;
};

bool sampleVertexDirection(VertexSampler directionSampler, BsdfParams params, ShadingFrame shadingFrame,
                           vec3 woLocal, float uComponent, vec2 uBsdf,
                           float uGuideSelect, vec3 uGuide, out VertexDirection result) {
    result.fromGuide = false;
    result.etaScale = 1.0f;
    bool useGuide = false;
    if (kGuided) {  // (as in vertexPdf: the guide's branch is dead code in the unguided kernel)
        useGuide = directionSampler.guided && uComponent >= directionSampler.deltaProbability &&
                   uGuideSelect >= directionSampler.alpha;
    }
    // The direction and p_bsdf(wi), from the BSDF's sample or from the guide; the density of
    // Eq. 3 is formed once below (one mixture evaluation in the kernel, not one per branch).
    float bsdfDensity = 0.0f;
    bool specular = false;
    if (!useGuide) {
        BsdfSample bsdf;
        if (!pgBsdfSample(params, woLocal, uComponent, uBsdf, bsdf)) return false;
        result.wiLocal = bsdf.wi;
        result.wi = normalize(pgShadingFrameToWorld(shadingFrame, bsdf.wi));
        result.f = bsdf.f;
        result.flags = bsdf.flags;
        result.etaScale = bsdf.etaScale;
        bsdfDensity = bsdf.pdf;
        specular = (bsdf.flags & PG_BSDF_SPECULAR) != 0u;
    } else {
        const vec3 wi = pgSampleMixture(uGuide);
        if (!pgIsFiniteVec3(wi)) return false;
        result.wi = wi;
        result.wiLocal = pgShadingFrameToLocal(shadingFrame, wi);
        result.fromGuide = true;
        result.f = pgBsdfEvalPdf(params, woLocal, result.wiLocal, bsdfDensity);
        // A direction on the far side of a reflection-only surface stays a (zero-valued)
        // reflection.
        const bool transmission = result.wiLocal.z * woLocal.z < 0.0f && !pgBsdfReflectionOnly(params);
        result.flags = (transmission ? PG_BSDF_TRANSMISSION : PG_BSDF_REFLECTION) |
                       (pgBsdfFlags(params) & (PG_BSDF_DIFFUSE | PG_BSDF_GLOSSY));
        if (transmission && (params.type == PG_MATERIAL_ROUGH_DIELECTRIC ||
                             params.type == PG_MATERIAL_PRINCIPLED)) {
            const float etap = woLocal.z > 0.0f ? params.eta1 : 1.0f / params.eta1;
            result.etaScale = etap * etap;
        }
    }
    // A delta component keeps its discrete probability; else Eq. 3 (vertexPdf).
    result.pdf = specular ? bsdfDensity : vertexPdf(directionSampler, bsdfDensity, result.wi);
    return result.pdf > 0.0f && pgIsFinite(result.pdf);
}

// ---- Training samples of one path (Eq. 9, Sec. 5) ---------------------------------------------

struct TrainingVertex {
    vec3 position;
    vec3 direction;
    float pdf;
    vec3 throughputAfter;     // T_{k+1}
    vec3 gatheredBefore;      // radiance the path gathered between vertex k-1 and vertex k
    vec3 emissionCorrection;  // Le * (w_train - w_path) found at the next vertex
    float distanceToNext;     // 0: the next vertex was never reached; +inf: escaped
    bool directLight;
};

TrainingVertex trainingVertices[PG_MAX_TRAINING_VERTICES];  // unused (removed) unless kTraining
uint trainingVertexCount = 0u;
bool trainingPendingNext = false;  // the last vertex waits for its next vertex
uint trainingVerticesDropped = 0u;
// Radiance gathered since the last recorded vertex (TrainingPathRecorder::addRadiance).
vec3 trainingSegment = vec3(0.0f);

void trainingAddVertex(vec3 position, vec3 direction, float pdf, vec3 throughputAfter) {
    if (trainingVertexCount >= uint(PG_MAX_TRAINING_VERTICES)) {
        // (What the path gathers from here on still counts for the vertices kept.)
        ++trainingVerticesDropped;
        trainingPendingNext = false;
        return;
    }
    TrainingVertex vertex;
    vertex.position = position;
    vertex.direction = direction;
    vertex.pdf = pdf;
    vertex.throughputAfter = throughputAfter;
    vertex.gatheredBefore = trainingSegment;
    trainingSegment = vec3(0.0f);
    vertex.emissionCorrection = vec3(0.0f);
    vertex.distanceToNext = 0.0f;
    vertex.directLight = false;
    trainingVertices[trainingVertexCount] = vertex;
    ++trainingVertexCount;
    trainingPendingNext = true;
}

void trainingSetNextVertex(float distanceToNext, vec3 emissionCorrection, bool directLight) {
    if (!trainingPendingNext || trainingVertexCount == 0u) return;
    // Whole-struct access (each dynamically indexed member access is costly to compile).
    TrainingVertex vertex = trainingVertices[trainingVertexCount - 1u];
    vertex.distanceToNext = distanceToNext;
    vertex.emissionCorrection = emissionCorrection;
    vertex.directLight = directLight;
    trainingVertices[trainingVertexCount - 1u] = vertex;
    trainingPendingNext = false;
}

// incidentRadianceEstimate (training_path.h): per channel (after / T + correction), 0 where the
// throughput channel is 0, clamped to >= 0.
vec3 incidentRadianceEstimate(vec3 radianceAfter, vec3 throughputAfter, vec3 emissionCorrection) {
    vec3 estimate = vec3(0.0f);
    for (int c = 0; c < 3; ++c) {
        const float t = throughputAfter[c];
        if (!(t > 0.0f)) continue;
        estimate[c] = max(radianceAfter[c] / t + emissionCorrection[c], 0.0f);
    }
    return estimate;
}

// The path's samples (TrainingPathRecorder::finishPath): the radiance after vertex k summed
// backwards from what each segment gathered (no final - before cancellation).
void trainingFinishPath(uint pixelIndex, uint pass) {
    vec3 after = trainingSegment;
    for (uint i = trainingVertexCount; i > 0u; --i) {
        const uint k = i - 1u;
        const TrainingVertex vertex = trainingVertices[k];
        const vec3 estimate =
            incidentRadianceEstimate(after, vertex.throughputAfter, vertex.emissionCorrection);
        after += vertex.gatheredBefore;
        if (!(vertex.distanceToNext > 0.0f)) continue;  // its ray was never traced
        const uint slot = atomicAdd(counters.trainingSamples, 1u);
        if (slot >= frame.trainingCapacity) continue;  // counted: the host reports the overflow
        TrainingSampleRecord record;
        record.position = vertex.position;
        record.direction = vertex.direction;
        record.pdf = vertex.pdf;
        record.radiance = pgLuminance(estimate);
        record.distanceToNext = vertex.distanceToNext;
        record.flags = vertex.directLight ? 1u : 0u;  // guiding::TrainingSampleFlags::DirectLight
        record.pixelIndex = pixelIndex;
        record.passAndVertex = (pass << 8u) | k;
        trainingRecords[slot] = record;
    }
    trainingVertexCount = 0u;
    trainingPendingNext = false;
    trainingSegment = vec3(0.0f);
}

// ---- Counters ----------------------------------------------------------------------------------

uint rayCount = 0u;
uint vertexCount = 0u;
uint guidableVertexCount = 0u;
uint guidedVertexCount = 0u;
uint nonFiniteCount = 0u;

// ---- The path loop ------------------------------------------------------------------------
//
// Each invocation runs its frame's passes as one loop. An iteration is one vertex of the current
// path: trace its extension ray, shade what it found (emission, NEE: a shadow ray), trace the
// shadow ray, then sample the next direction. A lane whose path ended starts its next pass at
// once (path regeneration), so lanes do not wait for the longest path of their SIMD group. The
// estimator is the CPU path's step for step (host/cpu/path_tracer.cpp), in the same order:
// the shadow ray is traced before the next direction is sampled, so radiance recorded for
// training includes that vertex's NEE, as on the CPU.
//
// Why this shape, on lavapipe: llvmpipe compiles a shader to SIMD code in which an `if` does
// not branch: both sides run under an execution mask, whatever the lanes decide (only loops
// stop, when no lane is left in them). So the cost of an iteration is all the code in it, and
// what matters is how often each piece of code runs: here the shading of a vertex and its
// direction sampling are written once and run once per vertex. (An earlier state machine that
// traced one ray per iteration, extension or shadow, at a single call site ran all the shading
// code twice per vertex, and its direction sampling, inlined at two call sites, four times.)

// The current path.
uint pathPass;                 // pass within the frame
SampleRngState pathRng;
bool pathMisWeighted;          // NEE-aware training weighting of direct light
vec3 pathRadiance;
vec3 pathThroughput;
float pathEtaScale;
bool pathPreviousWasDelta;     // the camera counts as a delta "bounce": no MIS at depth 0
float pathPreviousBsdfPdf;
vec3 pathPreviousPoint;
int pathDepth;                 // index of the vertex being found / shaded (0 = first hit)
vec3 pathAlbedo;               // first hit (0 if the ray escapes)
vec3 pathNormal;
// The pending extension ray.
vec3 rayOrigin;
vec3 rayDirection;
float rayTMin;
float rayTMax;
// The NEE shadow ray of the current vertex (from its offset origin, tMin 0) and what it adds
// when unoccluded; then the vertex whose next direction is sampled after it.
bool hasShadowRay;
vec3 shadowOrigin;
vec3 shadowDirection;
float shadowTMax;
vec3 shadowContribution;
SurfaceInteraction vertexSurface;
BsdfParams vertexParams;
ShadingFrame vertexFrame;
vec3 vertexWoLocal;
VertexSampler vertexSampler;
vec3 rayDirectionIn;  // the direction of the extension ray that found the current vertex
float rayTravelled;   // distance along the extension ray before the masked surfaces it passed
uint pathMaskHits;    // hits on masked surfaces so far (alpha-test sample dimensions)
uint pathCrossingsInRow;  // masked surfaces passed since the last vertex
#ifdef PG_PATH_TRACE_MEDIA
// (Null interfaces with Mitsuba 0.6's semantics count depth without being vertices: the first
// vertex is not always at depth 0.)
bool pathFirstVertex;  // no surface or medium vertex yet (albedo and normal layers)
uint pathMedium;       // the medium the current ray travels in (into MEDIA), or PG_SCENE_NONE
uint pathSegment;      // ray segments through media so far (free-flight sample dimensions)
// The current vertex is a scattering event in pathMedium at vertexMediumPoint (else a surface).
bool vertexInMedium;
vec3 vertexMediumPoint;
// The medium the shadow ray starts in and the null interfaces it may cross (-1: any).
uint shadowMedium;
int shadowNullBudget;
#endif

#ifdef PG_PATH_TRACE_MEDIA
// The null interfaces a shadow ray from the vertex at `depth` may cross (the CPU path's
// shadowNullBudget): with Mitsuba 0.6's semantics each counts as a vertex, so maxDepth - depth
// - 2 of them; else any (-1).
int shadowNullBudgetAt(int depth) {
    if ((frame.flags & PG_FRAME_NULL_INTERFACES_COUNT_DEPTH) == 0u || frame.maxDepth < 0) return -1;
    return max(frame.maxDepth - depth - 2, 0);
}
#endif

// Whether the vertex being shaded is the path's first (its albedo and normal are the layers').
bool atFirstVertex() {
#ifdef PG_PATH_TRACE_MEDIA
    return pathFirstVertex;
#else
    return pathDepth == 0;
#endif
}

// The path added `radiance` to its estimate (and, training, to its current segment).
void gatherRadiance(vec3 radiance) {
    pathRadiance += radiance;
    if (kTraining) trainingSegment += radiance;
}

void startPath(uint pixelIndex, uint x, uint y, uint pass) {
    const uint sampleIndex = frame.firstSampleIndex + pass;
    pathPass = pass;
    pathRng = pgMakeSampleRng(frame.seedWord, pixelIndex, sampleIndex);
    pathMisWeighted = kTraining && sampleIndex >= frame.misWeightedFromSampleIndex;
    pathRadiance = vec3(0.0f);
    trainingSegment = vec3(0.0f);
    pathThroughput = vec3(1.0f);
    pathEtaScale = 1.0f;
    pathPreviousWasDelta = true;
    pathPreviousBsdfPdf = 0.0f;
    pathPreviousPoint = vec3(0.0f);
    pathDepth = 0;
    pathAlbedo = vec3(0.0f);
    pathNormal = vec3(0.0f);
    rayTravelled = 0.0f;
    pathMaskHits = 0u;
    pathCrossingsInRow = 0u;
#ifdef PG_PATH_TRACE_MEDIA
    pathFirstVertex = true;
    pathMedium = pgScene.cameraMedium;
    pathSegment = 0u;
#endif
    const vec2 offset = pgSampleFilterOffset(pgRandom2D(pathRng, PG_DIM_CAMERA_FILTER));
    const vec2 filmPosition = vec2(float(x) + 0.5f + offset.x, float(y) + 0.5f + offset.y);
    const CameraRay cameraRay = pgGenerateCameraRay(filmPosition);
    rayOrigin = cameraRay.origin;
    rayDirection = cameraRay.direction;
    rayTMin = cameraRay.tMin;
    rayTMax = cameraRay.tMax;
}

// MIS weight of emission found by the ray that led here (0 when NEE alone counts it).
float emissionWeight(float lightPdf) {
    if (pathPreviousWasDelta || frame.strategy == PG_STRATEGY_BSDF_ONLY) return 1.0f;
    if (frame.strategy == PG_STRATEGY_LIGHT_ONLY) return 0.0f;
    return pgPowerHeuristic(pathPreviousBsdfPdf, lightPdf);
}

// The extension ray escaped: environment emission. The path ends.
void processMiss() {
    vec3 correction = vec3(0.0f);
    bool direct = false;
    const bool hidden = pathDepth == 0 && (frame.flags & PG_FRAME_HIDE_EMITTERS) != 0u;
    const uint environmentCount =
        kSceneHasEnvironmentLights && !hidden ? pgEnvironmentLightCount() : 0u;
    for (uint e = 0u; e < environmentCount; ++e) {
        const uint lightIndex = pgEnvironmentLightIndex(e);
        const vec3 emitted = pgEnvironmentRadiance(lightIndex, rayDirection);
        if (isBlack(emitted)) continue;
        const float weight =
            emissionWeight(pathPreviousWasDelta ? 0.0f : pgEnvironmentPdf(lightIndex, rayDirection));
        gatherRadiance(pathThroughput * emitted * weight);
        if (kTraining) {
            correction += emitted * (pathMisWeighted ? 0.0f : 1.0f - weight);
            direct = true;
        }
    }
    if (kTraining) trainingSetNextVertex(kInfinity, correction, direct);
}

// Russian roulette on throughput * etaScale (pbrt-v4), once depth + 1 vertices exist: whether
// the path survives it at the current vertex (sample dimensions of that vertex).
bool survivesRussianRoulette(uint dimension) {
    if ((frame.flags & PG_FRAME_RUSSIAN_ROULETTE) == 0u ||
        pathDepth + 1 < int(frame.russianRouletteDepth))
        return true;
    const float rrThroughput = pgMaxComponent(pathThroughput * pathEtaScale);
    if (rrThroughput >= 1.0f) return true;
    const float terminate = max(0.0f, 1.0f - rrThroughput);
    if (pgRandom1D(pathRng, dimension + PG_DIM_RUSSIAN_ROULETTE) < terminate) return false;
    pathThroughput /= 1.0f - terminate;
    return true;
}

#ifdef PG_PATH_TRACE_MEDIA
// The extension ray scattered in pathMedium at `distance` (the free flight): a medium vertex,
// its NEE sample weighted by the phase function (hasShadowRay and the shadow ray when it can
// contribute). Returns false when the path ends here.
bool processMediumEvent(float distance) {
    if (kTraining) trainingSetNextVertex(rayTravelled + distance, vec3(0.0f), false);
    rayTravelled = 0.0f;
    pathCrossingsInRow = 0u;
    ++vertexCount;
    const SceneMedium medium = pgSceneMedia[pathMedium];
    const vec3 point = rayOrigin + distance * rayDirection;
    if (pathFirstVertex) {  // the albedo layer: the single-scattering albedo
        pathFirstVertex = false;
        if (kKeepAlbedo) {
            for (int c = 0; c < 3; ++c)
                pathAlbedo[c] = medium.sigmaT[c] > 0.0f ? medium.sigmaS[c] / medium.sigmaT[c] : 0.0f;
        }
    }
    if (frame.maxDepth >= 0 && pathDepth + 1 >= frame.maxDepth) return false;
    if (isBlack(pathThroughput) || !pgIsFiniteVec3(pathThroughput)) return false;
    vertexInMedium = true;
    vertexMediumPoint = point;
    rayDirectionIn = rayDirection;

    // Next-event estimation weighted by the phase function.
    const uint dimension = PG_DIM_FIRST_VERTEX + uint(pathDepth) * PG_DIM_PER_VERTEX;
    PgLightSample light;
    const bool sampled = pgSampleLight(point, pgRandom1D(pathRng, dimension + PG_DIM_LIGHT_SELECT),
                                       pgRandom1D(pathRng, dimension + PG_DIM_LIGHT_TRIANGLE),
                                       pgRandom2D(pathRng, dimension + PG_DIM_LIGHT_POINT), light);
    if (!sampled || !(light.isDelta || frame.strategy != PG_STRATEGY_BSDF_ONLY)) return true;
    const float phaseDensity = pgPhaseValue(medium.phase, medium.g, dot(rayDirection, light.wi));
    if (!(phaseDensity > 0.0f)) return true;
    shadowOrigin = point;
    shadowDirection = light.wi;
    shadowTMax = kInfinity;
    if (!light.isInfinite) {
        PointWithError exact;
        exact.point = point;
        exact.error = vec3(0.0f);
        const ShadowSegment segment =
            light.lightHasSurface
                ? pgSpawnShadowSegment(exact, light.wi, light.pointOnLight, light.lightNormal)
                : pgSpawnShadowSegmentToPoint(exact, light.wi, light.pointOnLight.point);
        shadowOrigin = segment.origin;
        shadowDirection = segment.direction;
        shadowTMax = segment.tMax;
    }
    float weight = 1.0f;
    if (!light.isDelta && frame.strategy == PG_STRATEGY_NEE_MIS)
        weight = pgPowerHeuristic(light.pdf, phaseDensity);
    shadowContribution = pathThroughput * light.value * (phaseDensity * weight / light.pdf);
    shadowMedium = pathMedium;
    shadowNullBudget = shadowNullBudgetAt(pathDepth);
    hasShadowRay = true;
    return true;
}

// The next direction from the phase function at the medium vertex (value / pdf = 1), then
// Russian roulette. Returns false when the path ends here.
bool continueFromMediumVertex() {
    const SceneMedium medium = pgSceneMedia[pathMedium];
    const uint dimension = PG_DIM_FIRST_VERTEX + uint(pathDepth) * PG_DIM_PER_VERTEX;
    float phasePdf = 0.0f;
    const vec3 wi = pgSamplePhase(medium.phase, medium.g, rayDirectionIn,
                                  pgRandom2D(pathRng, dimension + PG_DIM_BSDF_DIRECTION), phasePdf);
    if (!(phasePdf > 0.0f)) return false;
    pathPreviousWasDelta = false;
    pathPreviousBsdfPdf = phasePdf;
    pathPreviousPoint = vertexMediumPoint;
    rayOrigin = vertexMediumPoint;
    rayDirection = wi;
    rayTMin = 0.0f;
    rayTMax = kInfinity;
    if (!survivesRussianRoulette(dimension)) return false;
    ++pathDepth;
    return true;
}
#endif

// Samples the next direction of the current vertex (after its NEE) and makes it the pending
// extension ray. Returns false when the path ends here.
bool continueFromVertex() {
#ifdef PG_PATH_TRACE_MEDIA
    if (vertexInMedium) return continueFromMediumVertex();
#endif
    const SurfaceInteraction si = vertexSurface;
    const vec3 ng = si.geometricNormal;
    const vec3 wo = -rayDirectionIn;
    const uint dimension = PG_DIM_FIRST_VERTEX + uint(pathDepth) * PG_DIM_PER_VERTEX;
    const float uComponent = pgRandom1D(pathRng, dimension + PG_DIM_BSDF_COMPONENT);
    const vec2 uBsdf = pgRandom2D(pathRng, dimension + PG_DIM_BSDF_DIRECTION);
    float uGuideSelect = 0.0f;
    vec3 uGuide = vec3(0.0f);
    if (kGuided) {  // (on its own: see vertexPdf)
        if (vertexSampler.guided) {
            const uint guideDimension =
                PG_DIM_GUIDING_FIRST_VERTEX + uint(pathDepth) * PG_DIM_GUIDING_PER_VERTEX;
            uGuideSelect = pgRandom1D(pathRng, guideDimension + PG_DIM_GUIDE_SELECT);
            const vec2 uv = pgRandom2D(pathRng, guideDimension + PG_DIM_GUIDE_DIRECTION);
            uGuide = vec3(uv.x, uv.y, pgRandom1D(pathRng, guideDimension + PG_DIM_GUIDE_DIRECTION_Z));
        }
    }
    VertexDirection next;
    if (!sampleVertexDirection(vertexSampler, vertexParams, vertexFrame, vertexWoLocal, uComponent,
                               uBsdf, uGuideSelect, uGuide, next))
        return false;
    if (!(next.pdf > 0.0f)) return false;
    vec3 wi;
    if (!continuationDirection(wo, next.wi, ng, vertexWoLocal.z, next.wiLocal.z,
                               (next.flags & PG_BSDF_SPECULAR) != 0u, wi))
        return false;
    pathThroughput *= next.f * (abs(next.wiLocal.z) / next.pdf);
    if (isBlack(pathThroughput) || !pgIsFiniteVec3(pathThroughput)) return false;
    if (next.fromGuide) ++guidedVertexCount;
    pathPreviousWasDelta = (next.flags & PG_BSDF_SPECULAR) != 0u;
    pathPreviousBsdfPdf = next.pdf;
    pathPreviousPoint = si.position.point;
    pathEtaScale *= next.etaScale;
#ifdef PG_PATH_TRACE_MEDIA
    pathMedium = pgMediumAfterSurface(si.meshIndex, ng, wi, pathMedium);
#endif

    rayOrigin = pgOffsetRayOrigin(si.position, ng, wi);
    rayDirection = wi;
    rayTMin = 0.0f;
    rayTMax = kInfinity;

    if (!survivesRussianRoulette(dimension)) return false;
    // The ray will be traced: a training sample for a non-delta direction (Eq. 9).
    if (kTraining) {
        if (pathPreviousWasDelta) {
            trainingPendingNext = false;
        } else {
            trainingAddVertex(si.position.point, wi, next.pdf, pathThroughput);
        }
    }
    ++pathDepth;
    return true;
}

// Masked surfaces (and null interfaces) one ray may pass in a row before the path is given up
// (the CPU path's limit).
#define PG_MAX_MASK_CROSSINGS 100

// The extension ray hit a surface with an opacity mask (opacity_mask_shared.h), or with media a
// null interface: whether it passes (the ray goes on from behind the surface, in the medium on
// the far side; no vertex, and no depth but for a null interface with Mitsuba 0.6's semantics).
// `ended`: it passed too many in a row, or a counted null interface reached the max depth: the
// path ends.
bool passMaskedSurface(PgHit hit, out bool ended) {
    ended = false;
    const SurfaceInteraction si = pgSurfaceAtBarycentrics(hit.triangle, hit.u, hit.v);
    const uint material = pgMaterialOfMesh(si.meshIndex);
#ifdef PG_PATH_TRACE_MEDIA
    const bool nullInterface = material == PG_SCENE_NONE;
    if (!nullInterface) {
#endif
    if (!pgMaterialIsMasked(material)) return false;
    const float u = pgRandom1D(pathRng, PG_DIM_MASK_FIRST_HIT + pathMaskHits++);
    if (!pgMaskLetsThrough(pgMaterialOpacity(material, pgTextureLookup(si)), u)) return false;
#ifdef PG_PATH_TRACE_MEDIA
    }
#endif
    if (++pathCrossingsInRow > PG_MAX_MASK_CROSSINGS) {
        ended = true;
        return true;
    }
#ifdef PG_PATH_TRACE_MEDIA
    const bool countsDepth =
        nullInterface && (frame.flags & PG_FRAME_NULL_INTERFACES_COUNT_DEPTH) != 0u;
    if (countsDepth && frame.maxDepth >= 0 && pathDepth + 1 >= frame.maxDepth) {
        ended = true;
        return true;
    }
    pathMedium = pgMediumAfterSurface(si.meshIndex, si.geometricNormal, rayDirection, pathMedium);
    if (countsDepth) ++pathDepth;
#endif
    rayTravelled += hit.t;
    rayOrigin = pgOffsetRayOrigin(si.position, si.geometricNormal, rayDirection);
    rayTMin = 0.0f;
    rayTMax -= hit.t;  // a camera ray's far clip stays where it was
    return true;
}

#ifdef PG_PATH_TRACE_MEDIA
// What reaches the end of the shadow ray from `origin` in `medium` (the CPU path's
// shadowTransmittance): the media's transmittance along it, times 1 - opacity of each masked
// surface; 0 at an opaque one, or at the null interface after `nullBudget` of them (-1: any).
vec3 shadowTransmittanceThroughMedia(vec3 origin, vec3 direction, float tMax, uint medium,
                                     int nullBudget) {
    vec3 transmittance = vec3(1.0f);
    const float directionLength = length(direction);
    int nullsCrossed = 0;
    for (int crossing = 0; crossing <= PG_MAX_MASK_CROSSINGS; ++crossing) {
        ++rayCount;
        PgHit hit;
        const bool found = pgTrace(origin, direction, 0.0f, tMax, false, hit);
        const float reach = found ? hit.t : tMax;
        if (medium != PG_SCENE_NONE)
            transmittance *= pgMediumTransmittance(pgSceneMedia[medium].sigmaT, reach * directionLength);
        if (!found) return transmittance;
        const SurfaceInteraction si = pgSurfaceAtBarycentrics(hit.triangle, hit.u, hit.v);
        const uint material = pgMaterialOfMesh(si.meshIndex);
        const bool nullInterface = material == PG_SCENE_NONE;
        if (!nullInterface && !pgMaterialIsMasked(material)) return vec3(0.0f);  // opaque
        if (nullInterface && nullsCrossed++ == nullBudget) return vec3(0.0f);
        if (!nullInterface) transmittance *= 1.0f - pgMaterialOpacity(material, pgTextureLookup(si));
        if (isBlack(transmittance)) return vec3(0.0f);
        medium = pgMediumAfterSurface(si.meshIndex, si.geometricNormal, direction, medium);
        origin = pgOffsetRayOrigin(si.position, si.geometricNormal, direction);
        tMax -= hit.t;  // the end point stays where it was (+inf stays +inf)
    }
    return vec3(0.0f);
}

#endif

// What reaches the end of the shadow ray: 1 or 0 (occluded), and through masked surfaces
// 1 - opacity each (the CPU path's shadowTransmittance without media).
float shadowTransmittance(vec3 origin, vec3 direction, float tMax) {
    PgHit hit;
    if (!kSceneHasOpacityMasks) {
        ++rayCount;
        return pgTrace(origin, direction, 0.0f, tMax, true, hit) ? 0.0f : 1.0f;
    }
    float transmittance = 1.0f;
    for (int crossing = 0; crossing <= PG_MAX_MASK_CROSSINGS; ++crossing) {
        ++rayCount;
        if (!pgTrace(origin, direction, 0.0f, tMax, false, hit)) return transmittance;
        const SurfaceInteraction si = pgSurfaceAtBarycentrics(hit.triangle, hit.u, hit.v);
        const uint material = pgMaterialOfMesh(si.meshIndex);
        if (!pgMaterialIsMasked(material)) return 0.0f;
        transmittance *= 1.0f - pgMaterialOpacity(material, pgTextureLookup(si));
        if (!(transmittance > 0.0f)) return 0.0f;
        origin = pgOffsetRayOrigin(si.position, si.geometricNormal, direction);
        tMax -= hit.t;
    }
    return 0.0f;
}

// The shadow ray from surface point `si` towards light sample `light` (tMin 0): from the offset
// origin along wi for an infinite light, else the segment to the light's point (the CPU path's
// PathTracer::traceSurfaceLightSample).
ShadowSegment shadowSegmentToLight(SurfaceInteraction si, PgLightSample light) {
    const vec3 ng = si.geometricNormal;
    if (light.isInfinite) {
        ShadowSegment segment;
        segment.origin = pgOffsetRayOrigin(si.position, ng, light.wi);
        segment.direction = light.wi;
        segment.tMax = kInfinity;
        return segment;
    }
    return light.lightHasSurface
               ? pgSpawnShadowSegment(si.position, ng, light.pointOnLight, light.lightNormal)
               : pgSpawnShadowSegmentToPoint(si.position, ng, light.pointOnLight.point);
}

#ifdef PG_PATH_TRACE_DIRECT_ESTIMATOR
// The emission a BSDF sample of the direct estimator finds along wi from `si`, as the CPU
// path's PathTracer::directEmissionAlong: an area light or, escaping, the environment, weighted
// by the power heuristic of bsdfPdf * bsdfFraction against the light's density * emitterFraction
// (1 for a delta lobe), through masked surfaces (times 1 - opacity) as shadow rays pass them.
vec3 directEmissionAlong(SurfaceInteraction si, vec3 wi, float bsdfPdf, bool delta,
                         float bsdfFraction, float emitterFraction) {
    vec3 origin = pgOffsetRayOrigin(si.position, si.geometricNormal, wi);
    vec3 transmittance = vec3(1.0f);
    for (int crossing = 0; crossing <= PG_MAX_MASK_CROSSINGS; ++crossing) {
        PgHit hit;
        ++rayCount;
        if (!pgTrace(origin, wi, 0.0f, kInfinity, false, hit)) {
            vec3 emitted = vec3(0.0f);
            const uint environmentCount = kSceneHasEnvironmentLights ? pgEnvironmentLightCount() : 0u;
            for (uint e = 0u; e < environmentCount; ++e) {
                const uint lightIndex = pgEnvironmentLightIndex(e);
                const vec3 value = pgEnvironmentRadiance(lightIndex, wi);
                if (isBlack(value)) continue;
                const float weight = delta ? 1.0f : pgPowerHeuristic(bsdfPdf * bsdfFraction,
                                                                     pgEnvironmentPdf(lightIndex, wi) * emitterFraction);
                emitted += value * weight;
            }
            return transmittance * emitted;
        }
        const SurfaceInteraction at = pgSurfaceAtBarycentrics(hit.triangle, hit.u, hit.v);
        const uint material = pgMaterialOfMesh(at.meshIndex);
        if (pgMaterialIsMasked(material)) {
            transmittance *= 1.0f - pgMaterialOpacity(material, pgTextureLookup(at));
            if (isBlack(transmittance)) return vec3(0.0f);
            origin = pgOffsetRayOrigin(at.position, at.geometricNormal, wi);
            continue;
        }
        const int light = kSceneHasAreaLights ? pgLightOfMesh(at.meshIndex) : -1;
        if (light < 0) return vec3(0.0f);
        const vec3 emitted = pgAreaRadiance(uint(light), at, -wi);
        if (isBlack(emitted)) return vec3(0.0f);
        const float weight = delta ? 1.0f : pgPowerHeuristic(bsdfPdf * bsdfFraction,
                                                             pgAreaPdf(uint(light), si.position.point, at) * emitterFraction);
        return transmittance * emitted * weight;
    }
    return vec3(0.0f);
}

// Mitsuba's direct estimator at the first vertex (frame.directEmitterSamples light samples and
// frame.directBsdfSamples BSDF samples, as the CPU path's PathTracer::directLighting, with the
// same sample dimensions): what they gather towards wo.
vec3 directLighting(SurfaceInteraction si, BsdfParams params, ShadingFrame shadingFrame, vec3 wo) {
    const uint emitterSamples = frame.directEmitterSamples;
    const uint bsdfSamples = frame.directBsdfSamples;
    const float emitterFraction = float(emitterSamples) / float(emitterSamples + bsdfSamples);
    const float bsdfFraction = float(bsdfSamples) / float(emitterSamples + bsdfSamples);
    const vec3 ng = si.geometricNormal;
    const vec3 woLocal = pgShadingFrameToLocal(shadingFrame, wo);
    vec3 radiance = vec3(0.0f);
    if ((pgBsdfFlags(params) & (PG_BSDF_DIFFUSE | PG_BSDF_GLOSSY)) != 0u) {
        for (uint k = 0u; k < emitterSamples; ++k) {
            const uint dimension = PG_DIM_FIRST_VERTEX + k * PG_DIM_PER_VERTEX;
            PgLightSample light;
            if (!pgSampleLight(si.position.point, pgRandom1D(pathRng, dimension + PG_DIM_LIGHT_SELECT),
                               pgRandom1D(pathRng, dimension + PG_DIM_LIGHT_TRIANGLE),
                               pgRandom2D(pathRng, dimension + PG_DIM_LIGHT_POINT), light))
                continue;
            const vec3 wiLocal = pgShadingFrameToLocal(shadingFrame, light.wi);
            if (!sidesAgree(wo, light.wi, ng, woLocal.z, wiLocal.z)) continue;
            float bsdfDensity = 0.0f;
            const vec3 f = pgBsdfEvalPdf(params, woLocal, wiLocal, bsdfDensity) * abs(wiLocal.z);
            if (isBlack(f)) continue;
            const ShadowSegment segment = shadowSegmentToLight(si, light);
            const float transmittance = shadowTransmittance(segment.origin, segment.direction, segment.tMax);
            if (!(transmittance > 0.0f)) continue;
            const float weight = light.isDelta ? 1.0f
                                               : pgPowerHeuristic(light.pdf * emitterFraction,
                                                                  bsdfDensity * bsdfFraction);
            radiance += f * light.value * (weight / (light.pdf * float(emitterSamples))) * transmittance;
        }
    }
    VertexSampler unguided;
    unguided.guided = false;
    unguided.alpha = 1.0f;
    unguided.deltaProbability = 0.0f;
    for (uint k = 0u; k < bsdfSamples; ++k) {
        const uint dimension = PG_DIM_FIRST_VERTEX + k * PG_DIM_PER_VERTEX;
        VertexDirection next;
        if (!sampleVertexDirection(unguided, params, shadingFrame, woLocal,
                                   pgRandom1D(pathRng, dimension + PG_DIM_BSDF_COMPONENT),
                                   pgRandom2D(pathRng, dimension + PG_DIM_BSDF_DIRECTION), 0.0f,
                                   vec3(0.0f), next) ||
            !(next.pdf > 0.0f))
            continue;
        const bool delta = (next.flags & PG_BSDF_SPECULAR) != 0u;
        vec3 wi;
        if (!continuationDirection(wo, next.wi, ng, woLocal.z, next.wiLocal.z, delta, wi)) continue;
        const vec3 weight = next.f * (abs(next.wiLocal.z) / (next.pdf * float(bsdfSamples)));
        if (isBlack(weight) || !pgIsFiniteVec3(weight)) continue;
        radiance += weight * directEmissionAlong(si, wi, next.pdf, delta, bsdfFraction, emitterFraction);
    }
    return radiance;
}
#endif  // PG_PATH_TRACE_DIRECT_ESTIMATOR

// The extension ray found a vertex: its emission and its NEE sample (hasShadowRay and the
// shadow ray when the sample can contribute). Returns false when the path ends here (max depth);
// otherwise the caller traces the shadow ray and then samples the next direction.
bool processHit(PgHit hit) {
    const SurfaceInteraction si = pgSurfaceAtBarycentrics(hit.triangle, hit.u, hit.v);
    const vec3 wo = -rayDirection;
    const vec3 ng = si.geometricNormal;
    ++vertexCount;
    pathCrossingsInRow = 0u;

    // Emission of an area light at this vertex.
    const bool hidden = pathDepth == 0 && (frame.flags & PG_FRAME_HIDE_EMITTERS) != 0u;
    const int areaLight = kSceneHasAreaLights && !hidden ? pgLightOfMesh(si.meshIndex) : -1;
    vec3 trainingCorrection = vec3(0.0f);
    bool directLight = false;
    if (areaLight >= 0) {
        const vec3 emitted = pgAreaRadiance(uint(areaLight), si, wo);
        if (!isBlack(emitted)) {
            const float weight = emissionWeight(
                pathPreviousWasDelta ? 0.0f : pgAreaPdf(uint(areaLight), pathPreviousPoint, si));
            gatherRadiance(pathThroughput * emitted * weight);
            if (kTraining) {
                trainingCorrection = emitted * (pathMisWeighted ? 0.0f : 1.0f - weight);
                directLight = true;
            }
        }
    }
    if (kTraining) trainingSetNextVertex(rayTravelled + hit.t, trainingCorrection, directLight);
    rayTravelled = 0.0f;

    // A blended material picks the material this vertex shades with.
    uint material = pgMaterialOfMesh(si.meshIndex);
    if (kSceneHasBlendMaterials) {
        material = pgBlendedMaterial(
            material, pgTextureLookup(si), pgRandom1D(pathRng, PG_DIM_BLEND_FIRST_VERTEX + uint(pathDepth)));
    }
    const BsdfParams params = pgResolveBsdfParams(material, pgTextureLookup(si));
    if (kKeepAlbedo && atFirstVertex()) pathAlbedo = pgBsdfAlbedo(params);
    if (kKeepNormal && atFirstVertex()) pathNormal = si.shadingNormal;
#ifdef PG_PATH_TRACE_MEDIA
    pathFirstVertex = false;
    vertexInMedium = false;
#endif

    // Mitsuba's max depth: a vertex at index `depth` may only add paths of depth + 2
    // segments (NEE or a further bounce) while depth + 1 < maxDepth.
    if (frame.maxDepth >= 0 && pathDepth + 1 >= frame.maxDepth) return false;

    const ShadingFrame shadingFrame = pgMaterialShadingFrame(material, si);
#ifdef PG_PATH_TRACE_DIRECT_ESTIMATOR
    if (frame.maxDepth == 2 &&
        (frame.directEmitterSamples != 1u || frame.directBsdfSamples != 1u)) {
        // Mitsuba's direct with its sample counts: all light from this vertex, and the path ends.
        gatherRadiance(pathThroughput * directLighting(si, params, shadingFrame, wo));
        return false;
    }
#endif
    const vec3 woLocal = pgShadingFrameToLocal(shadingFrame, wo);
    const uint flags = pgBsdfFlags(params);
    const bool hasSmoothComponent = (flags & (PG_BSDF_DIFFUSE | PG_BSDF_GLOSSY)) != 0u;
    const uint dimension = PG_DIM_FIRST_VERTEX + uint(pathDepth) * PG_DIM_PER_VERTEX;

    // The direction sampler of this vertex: Eq. 3 where the field has a fitted region.
    VertexSampler directionSampler;
    directionSampler.guided = false;
    directionSampler.alpha = 1.0f;
    directionSampler.deltaProbability = 0.0f;
    if (kGuided) {  // (on its own: see vertexPdf)
        if (hasSmoothComponent &&
            buildGuidingDistribution(si.position.point, params, shadingFrame, woLocal)) {
            const float deltaProbability = pgBsdfDeltaSelectionProbability(params, woLocal);
            if (deltaProbability < 1.0f) {
                directionSampler.guided = true;
                directionSampler.alpha = clamp(frame.bsdfSelectionProbability, 0.0f, 1.0f);
                directionSampler.deltaProbability = deltaProbability;
                ++guidableVertexCount;
            }
        }
    }
    vertexSurface = si;
    vertexParams = params;
    vertexFrame = shadingFrame;
    vertexWoLocal = woLocal;
    vertexSampler = directionSampler;
    rayDirectionIn = rayDirection;

    // Next-event estimation: a shadow ray to trace next, if the sample can contribute.
    if (hasSmoothComponent) {
        PgLightSample light;
        const bool sampled = pgSampleLight(
            si.position.point, pgRandom1D(pathRng, dimension + PG_DIM_LIGHT_SELECT),
            pgRandom1D(pathRng, dimension + PG_DIM_LIGHT_TRIANGLE),
            pgRandom2D(pathRng, dimension + PG_DIM_LIGHT_POINT), light);
        const bool useSample =
            sampled && (light.isDelta || frame.strategy != PG_STRATEGY_BSDF_ONLY);
        if (useSample) {
            const vec3 wiLocal = pgShadingFrameToLocal(shadingFrame, light.wi);
            if (sidesAgree(wo, light.wi, ng, woLocal.z, wiLocal.z)) {
                float bsdfDensity = 0.0f;  // for MIS: value and density in one call
                const vec3 f = pgBsdfEvalPdf(params, woLocal, wiLocal, bsdfDensity) * abs(wiLocal.z);
                if (!isBlack(f)) {
                    const ShadowSegment segment = shadowSegmentToLight(si, light);
                    shadowOrigin = segment.origin;
                    shadowDirection = segment.direction;
                    shadowTMax = segment.tMax;
                    float weight = 1.0f;
                    if (!light.isDelta && frame.strategy == PG_STRATEGY_NEE_MIS) {
                        weight = pgPowerHeuristic(light.pdf,
                                                  vertexPdf(directionSampler, bsdfDensity, light.wi));
                    }
                    shadowContribution = pathThroughput * f * light.value * (weight / light.pdf);
#ifdef PG_PATH_TRACE_MEDIA
                    shadowMedium = pgMediumAfterSurface(si.meshIndex, ng, light.wi, pathMedium);
                    shadowNullBudget = shadowNullBudgetAt(pathDepth);
#endif
                    hasShadowRay = true;
                }
            }
        }
    }
    return true;
}

// What the free flight of an extension ray did (sampleFreeFlight).
#define PG_FLIGHT_REACHED 0u    // the ray reached what it found (or escaped): its weight applied
#define PG_FLIGHT_SCATTERED 1u  // a scattering event before it
#define PG_FLIGHT_ABSORBED 2u   // the throughput is 0: the path ends
// Surfaces a ray may pass: masked ones, and with media null interfaces.
#ifdef PG_PATH_TRACE_MEDIA
const bool kPassesSurfaces = true;
#else
const bool kPassesSurfaces = kSceneHasOpacityMasks;
#endif

#ifdef PG_PATH_TRACE_MEDIA
// Free flight of the extension ray through the medium it travels in, up to `reach` (the hit's
// distance, +inf when it escaped): the throughput takes the sample's weight; `distance`: where
// it scattered.
uint sampleFreeFlight(float reach, out float distance) {
    distance = reach;
    if (pathMedium == PG_SCENE_NONE) return PG_FLIGHT_REACHED;
    const SceneMedium medium = pgSceneMedia[pathMedium];
    const vec2 u = pgRandom2D(pathRng, PG_DIM_MEDIUM_FIRST_SEGMENT + pathSegment++);
    const PgMediumDistanceSample freeFlight =
        pgSampleMediumDistance(medium.sigmaS, medium.sigmaT, reach, u.x, u.y);
    pathThroughput *= freeFlight.weight;
    if (freeFlight.scattered) {
        distance = freeFlight.distance;
        return PG_FLIGHT_SCATTERED;
    }
    if (!isBlack(pathThroughput)) return PG_FLIGHT_REACHED;
    if (kTraining) trainingSetNextVertex(rayTravelled + reach, vec3(0.0f), false);
    return PG_FLIGHT_ABSORBED;
}
#endif

// Adds `value` to the 64-bit counter (low, high) of FrameCounters: carries when low wrapped.
#define PG_ADD_WIDE(low, high, value)                          \
    if ((value) != 0u) {                                        \
        const uint previous = atomicAdd(counters.low, (value)); \
        if (previous + (value) < previous) atomicAdd(counters.high, 1u); \
    }

void main() {
    const uint invocation = gl_GlobalInvocationID.x;
    if (invocation >= push.pixelCount) return;
    const uint pixelIndex = push.firstPixel + invocation;
    const uint x = pixelIndex % frame.width;
    const uint y = pixelIndex / frame.width;
    // The pixel's film sums, in registers for the whole frame (exact_sum_shared.h: adding a
    // pass is order-independent, so frames and shards give the same bits).
    PgExactSum colorR, colorG, colorB, squareR, squareG, squareB;
    PgExactSum albedoR, albedoG, albedoB, normalR, normalG, normalB;
    if (!kTraining) {
        colorR = filmColorR[pixelIndex];
        colorG = filmColorG[pixelIndex];
        colorB = filmColorB[pixelIndex];
        if (kKeepVariance) {
            squareR = filmSquaresR[pixelIndex];
            squareG = filmSquaresG[pixelIndex];
            squareB = filmSquaresB[pixelIndex];
        }
        if (kKeepAlbedo) {
            albedoR = filmAlbedoR[pixelIndex];
            albedoG = filmAlbedoG[pixelIndex];
            albedoB = filmAlbedoB[pixelIndex];
        }
        if (kKeepNormal) {
            normalR = filmNormalR[pixelIndex];
            normalG = filmNormalG[pixelIndex];
            normalB = filmNormalB[pixelIndex];
        }
    }

    // Mitsuba: max depth 0 renders nothing (no ray is traced).
    const bool tracing = frame.maxDepth != 0;
    uint pass = 0u;
    if (tracing) startPath(pixelIndex, x, y, 0u);
    while (pass < frame.passCount) {
        bool pathEnded = !tracing;
        if (tracing) {
            // The extension ray (closest hit) and what it found.
            PgHit hit;
            const bool found = pgTrace(rayOrigin, rayDirection, rayTMin, rayTMax, false, hit);
            ++rayCount;
            hasShadowRay = false;
            bool atVertex = false;
            bool maskEnded = false;
            uint flight = PG_FLIGHT_REACHED;
#ifdef PG_PATH_TRACE_MEDIA
            float scatterDistance = 0.0f;
            flight = sampleFreeFlight(found ? hit.t : kInfinity, scatterDistance);
            if (flight == PG_FLIGHT_SCATTERED) atVertex = processMediumEvent(scatterDistance);
#endif
            if (flight != PG_FLIGHT_REACHED) {
                // (scattered: the medium vertex above; absorbed: the path ends)
            } else if (!found) {
                processMiss();
            } else if (kPassesSurfaces && passMaskedSurface(hit, maskEnded)) {
                if (!maskEnded) continue;  // the ray goes on behind the surface
            } else {
                atVertex = processHit(hit);
            }
            // The vertex's NEE shadow ray (any hit, or through masks and media), then its next
            // direction.
            if (hasShadowRay) {
#ifdef PG_PATH_TRACE_MEDIA
                const vec3 transmittance = shadowTransmittanceThroughMedia(
                    shadowOrigin, shadowDirection, shadowTMax, shadowMedium, shadowNullBudget);
                if (!isBlack(transmittance)) gatherRadiance(shadowContribution * transmittance);
#else
                const float transmittance =
                    shadowTransmittance(shadowOrigin, shadowDirection, shadowTMax);
                if (transmittance > 0.0f) gatherRadiance(shadowContribution * transmittance);
#endif
            }
            pathEnded = !(atVertex && continueFromVertex());
        }
        if (!pathEnded) continue;

        // The path of pass `pass` is complete: its samples and its film update.
        if (kTraining) {  // (on its own: see vertexPdf)
            if (tracing) trainingFinishPath(pixelIndex, pass);
        }
        vec3 radiance = tracing ? pathRadiance : vec3(0.0f);
        if (!pgIsFiniteVec3(radiance)) {
            ++nonFiniteCount;
            radiance = vec3(0.0f);
        }
        if (!kTraining) {
            // The film's exact sums (FilmAccumulator::addPass): order-independent, so the same
            // samples give the same bits however passes are split into frames or shards.
            pgExactSumAdd(colorR, radiance.x);
            pgExactSumAdd(colorG, radiance.y);
            pgExactSumAdd(colorB, radiance.z);
            if (kKeepVariance) {
                pgExactSumAddSquare(squareR, radiance.x);
                pgExactSumAddSquare(squareG, radiance.y);
                pgExactSumAddSquare(squareB, radiance.z);
            }
            if (kKeepAlbedo) {
                // (Non-finite first-hit values count as 0, as on the CPU: FilmAccumulator.)
                const vec3 albedo = tracing && pgIsFiniteVec3(pathAlbedo) ? pathAlbedo : vec3(0.0f);
                pgExactSumAdd(albedoR, albedo.x);
                pgExactSumAdd(albedoG, albedo.y);
                pgExactSumAdd(albedoB, albedo.z);
            }
            if (kKeepNormal) {
                const vec3 normal = tracing && pgIsFiniteVec3(pathNormal) ? pathNormal : vec3(0.0f);
                pgExactSumAdd(normalR, normal.x);
                pgExactSumAdd(normalG, normal.y);
                pgExactSumAdd(normalB, normal.z);
            }
        }
        ++pass;
        if (tracing && pass < frame.passCount) startPath(pixelIndex, x, y, pass);
    }
    if (!kTraining) {
        filmColorR[pixelIndex] = colorR;
        filmColorG[pixelIndex] = colorG;
        filmColorB[pixelIndex] = colorB;
        if (kKeepVariance) {
            filmSquaresR[pixelIndex] = squareR;
            filmSquaresG[pixelIndex] = squareG;
            filmSquaresB[pixelIndex] = squareB;
        }
        if (kKeepAlbedo) {
            filmAlbedoR[pixelIndex] = albedoR;
            filmAlbedoG[pixelIndex] = albedoG;
            filmAlbedoB[pixelIndex] = albedoB;
        }
        if (kKeepNormal) {
            filmNormalR[pixelIndex] = normalR;
            filmNormalG[pixelIndex] = normalG;
            filmNormalB[pixelIndex] = normalB;
        }
    }

    PG_ADD_WIDE(raysLow, raysHigh, rayCount)
    PG_ADD_WIDE(verticesLow, verticesHigh, vertexCount)
    PG_ADD_WIDE(guidableVerticesLow, guidableVerticesHigh, guidableVertexCount)
    PG_ADD_WIDE(guidedVerticesLow, guidedVerticesHigh, guidedVertexCount)
    if (nonFiniteCount != 0u) atomicAdd(counters.nonFiniteSamples, nonFiniteCount);
    if (kTraining) {
        if (trainingVerticesDropped != 0u)
            atomicAdd(counters.trainingVerticesDropped, trainingVerticesDropped);
    }
}
