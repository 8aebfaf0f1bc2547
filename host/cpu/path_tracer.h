// Unidirectional path tracer (radiance from the camera): next-event estimation with multiple
// importance sampling (power heuristic) for area and environment lights, delta lights by NEE
// alone, delta BSDF components without NEE, Russian roulette on throughput * etaScale
// (pbrt-v4), and Mitsuba's max-depth semantics (1: emission seen directly; -1: unbounded).
//
// Shading normals: the BSDF works in the frame of the shading normal; a direction whose side
// of the geometric surface disagrees with its side in the shading frame (reflection vs
// transmission) carries nothing, in NEE and in BSDF sampling alike (pbrt-v3's rule), so
// interpolated normals cannot leak light through a surface.
//
// Participating media (homogeneous, Scene::media): the camera ray starts in the camera's
// medium; a surface with interior/exterior media changes it for the ray that leaves it (the
// side the direction points to); a null interface (a mesh without material) is passed
// straight through and counts no depth (Mitsuba 3's volpath; 0.6's semantics on request,
// PathTracerSettings::nullInterfacesCountDepth). In a medium every ray segment
// samples a free-flight distance (host/media/homogeneous_medium.h); a scattering event is a
// path vertex that counts towards max depth and Russian roulette like a surface vertex, takes
// NEE weighted by the phase function (MIS against phase sampling) and continues with a
// phase-function sample. Shadow rays pass null interfaces, multiplying the transmittance of
// every medium on the way; any other surface blocks them. Medium vertices are never guided
// and make no training samples; a surface vertex's training sample records the distance to
// the next vertex, medium or surface.
//
// Opacity masks (Material::opacity, Mitsuba's `mask`): a hit passes with probability
// 1 - opacity (shaders/shared/opacity_mask_shared.h), counting no depth; shadow rays are
// attenuated by 1 - opacity.
//
// Random numbers: each path vertex owns a fixed block of sample dimensions (see
// PathDimensions), so every decision uses the same number whatever strategy is on.
//
// Mitsuba's `direct` integrator (PathTracerSettings::directEmitterSamples / directBsdfSamples):
// with one sample of each it is this tracer at max depth 2; with other counts the first surface
// vertex takes that many light and BSDF samples and the path ends there (directLighting).
//
// Guiding (optional, PathGuiding): at every vertex with a non-delta component and a fitted
// region, directions come from the one-sample MIS of Eq. 3 (guided_direction_sampler.h) and
// MIS against light sampling uses that combined density; with a TrainingPathRecorder the path
// also yields training samples (training_path.h). Without guiding the tracer is plain BSDF
// sampling, bit-identical to a tracer that knows nothing of guiding.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "guiding/field.h"
#include "guiding/training_sample.h"
#include "host/bsdf/bsdf.h"
#include "host/camera_ray.h"
#include "host/cpu/embree_scene.h"
#include "host/cpu/training_path.h"
#include "host/guiding_options.h"
#include "host/lights/light_set.h"
#include "host/render_options.h"
#include "host/rng.h"
#include "host/surface_interaction.h"
#include "scenes/scene.h"

namespace pg {

// Sample dimensions (shaders/shared/sample_rng.h, shared with the Vulkan path): the camera uses
// kCameraFilter; vertex k (0 = first hit) uses kFirstVertex + k * kPerVertex + the offsets
// below; guiding decisions of vertex k use kGuidingFirstVertex + k * kGuidingPerVertex + offset.
namespace PathDimensions {
enum : uint32_t {
    kCameraFilter = PG_DIM_CAMERA_FILTER,
    kFirstVertex = PG_DIM_FIRST_VERTEX,
    kLightSelect = PG_DIM_LIGHT_SELECT,
    kLightTriangle = PG_DIM_LIGHT_TRIANGLE,
    kLightPoint = PG_DIM_LIGHT_POINT,
    kBsdfComponent = PG_DIM_BSDF_COMPONENT,
    kBsdfDirection = PG_DIM_BSDF_DIRECTION,
    kRussianRoulette = PG_DIM_RUSSIAN_ROULETTE,
    kPerVertex = PG_DIM_PER_VERTEX,
    kGuidingFirstVertex = PG_DIM_GUIDING_FIRST_VERTEX,
    kGuideSelect = PG_DIM_GUIDE_SELECT,
    kGuideDirection = PG_DIM_GUIDE_DIRECTION,
    kGuideDirectionZ = PG_DIM_GUIDE_DIRECTION_Z,
    kGuidingPerVertex = PG_DIM_GUIDING_PER_VERTEX,
    kMediumFirstSegment = PG_DIM_MEDIUM_FIRST_SEGMENT,
    kMaskFirstHit = PG_DIM_MASK_FIRST_HIT,
    kBlendFirstVertex = PG_DIM_BLEND_FIRST_VERTEX,
};
}

struct PathTracerSettings {
    int maxDepth = -1;              // Mitsuba semantics; -1 unbounded, 0 renders black
    bool russianRoulette = true;
    int russianRouletteDepth = 5;   // RR applies once depth (vertices so far) >= this
    LightingStrategy strategy = LightingStrategy::NeeMis;
    // Mitsuba 0.6's volpath: a null interface crossed is a vertex for max depth (no NEE, no
    // Russian roulette), and a shadow ray from vertex k may cross at most maxDepth - k - 2 of
    // them (its `interactions` budget). Else (Mitsuba 3) they count nothing.
    bool nullInterfacesCountDepth = false;
    // Mitsuba's hide_emitters: no emission where the camera ray itself (depth 0) ends.
    bool hideEmitters = false;
    // Mitsuba's `direct` integrator: at max depth 2, light and BSDF samples at the first hit.
    // 1 and 1 is the path tracer's own estimator; other counts take the direct estimator.
    int directEmitterSamples = 1;
    int directBsdfSamples = 1;
    bool usesDirectEstimator() const {
        return pg::usesDirectEstimator(maxDepth, directEmitterSamples, directBsdfSamples);
    }
};

// Counters of one worker thread.
struct PathCounters {
    uint64_t rays = 0;      // intersection + occlusion queries
    uint64_t vertices = 0;  // surface hits and medium scattering events
    uint64_t nonFiniteSamples = 0;
    uint64_t guidableVertices = 0;  // vertices that had a guiding distribution
    uint64_t guidedVertices = 0;    // of which took their direction from it
};

// Guiding of one trace() call. The field is read only (no update while paths are traced).
struct PathGuiding {
    const guiding::Field* field = nullptr;  // null: plain BSDF sampling
    GuidingProduct product = GuidingProduct::Cosine;
    float bsdfSelectionProbability = 0.5f;  // alpha of Eq. 3
    // Training: receives this path's vertices; its samples are appended to trainingSamples.
    TrainingPathRecorder* recorder = nullptr;
    std::vector<guiding::TrainingSample>* trainingSamples = nullptr;
    // NEE-aware training past the burn-in (Sec. 5): direct light enters the samples times the
    // MIS weight w_path; otherwise unweighted.
    bool misWeightedDirectLight = false;
};

// Collects traced rays up to a limit (the benchmark's ray set).
struct RayRecorder {
    std::vector<RecordedRay> rays;
    size_t limit = 0;
    void add(const glm::vec3& origin, const glm::vec3& direction, float tMin, float tMax,
             bool occlusion) {
        if (rays.size() < limit) rays.push_back(RecordedRay{origin, direction, tMin, tMax, occlusion});
    }
};

// What one camera path returns.
struct PathResult {
    Rgb radiance{0.0f};
    Rgb albedo{0.0f};       // first hit (0 if the ray escapes)
    glm::vec3 normal{0.0f}; // first hit's shading normal, world space (0 if the ray escapes)
};

class PathTracer {
public:
    // All references must outlive the tracer. Throws std::runtime_error when a mesh with
    // triangles has no valid material.
    PathTracer(const Scene& scene, const EmbreeScene& embree, const LightSet& lights,
               const PathTracerSettings& settings);

    // Radiance along `ray` for the sample whose random numbers `rng` gives. `recorder`
    // (optional) receives every ray traced; `guiding` (optional) turns on guided sampling and
    // training-sample recording. Non-finite results are replaced by 0 and counted.
    PathResult trace(const Ray& ray, const SampleRng& rng, PathCounters* counters,
                     RayRecorder* recorder, const PathGuiding* guiding = nullptr) const;

private:
    // What reaches the end of a shadow ray (origin + t * direction, t in [0, tMax]) that starts
    // in `medium`: 1 or 0 (occluded) without media, null interfaces and masks, else the
    // transmittance through the media, null interfaces and masked surfaces (1 - opacity) it
    // crosses, 0 at any other surface or past `nullBudget` null interfaces (< 0: any number).
    Rgb shadowTransmittance(const glm::vec3& origin, const glm::vec3& direction, float tMax,
                            int32_t medium, int nullBudget, PathCounters* counters,
                            RayRecorder* recorder) const;
    // Russian roulette on throughput * etaScale (pbrt-v4) at the vertex at `depth` (whose
    // sample dimensions start at `dimension`), once depth + 1 vertices exist: false when the
    // path ends, else `throughput` is divided by the survival probability.
    bool survivesRussianRoulette(const SampleRng& rng, uint32_t dimension, int depth,
                                 float etaScale, Rgb* throughput) const;
    // The null interfaces a shadow ray from the vertex at `depth` may cross (-1: any number).
    int shadowNullBudget(int depth) const;

    // A light sample at surface point `si` of `mesh` (shading `frame`, seen from wo / woLocal,
    // the path at `depth` in `medium`): the BSDF times |cos| towards it (`f`), the BSDF's density
    // there (for MIS) and the transmittance of its shadow ray. False where it carries nothing:
    // the geometric and shading normals disagree on its side, the BSDF is black there, or the
    // shadow ray is blocked.
    struct SurfaceLightSample {
        Rgb f{0.0f};
        float bsdfDensity = 0.0f;
        Rgb transmittance{0.0f};
    };
    bool traceSurfaceLightSample(const SurfaceInteraction& si, const Mesh& mesh,
                                 const ShadingFrame& frame, const glm::vec3& wo,
                                 const glm::vec3& woLocal, const BsdfParams& params,
                                 const LightSample& light, int32_t medium, int depth,
                                 PathCounters* counters, RayRecorder* recorder,
                                 SurfaceLightSample* out) const;

    // Mitsuba's direct estimator at the first surface vertex (direct_lighting.cpp; settings_.
    // usesDirectEstimator()): what directEmitterSamples light samples and directBsdfSamples BSDF
    // samples gather towards wo, each technique averaged over its count and weighted by the
    // power heuristic of count-weighted densities (Veach's multi-sample MIS).
    Rgb directLighting(const SurfaceInteraction& si, const Mesh& mesh, const BsdfParams& params,
                       const ShadingFrame& frame, const glm::vec3& wo, int32_t medium,
                       const SampleRng& rng, PathCounters* counters, RayRecorder* recorder) const;
    // The emission a BSDF sample of the direct estimator finds along wi from `si`: an area light
    // or, escaping, the environment, weighted by the power heuristic of bsdfPdf * bsdfFraction
    // against the light's density * emitterFraction (1 for a delta component); through null
    // interfaces and masked surfaces (times 1 - opacity), as shadow rays pass them.
    Rgb directEmissionAlong(const SurfaceInteraction& si, const glm::vec3& wi, float bsdfPdf,
                            bool delta, float bsdfFraction, float emitterFraction,
                            PathCounters* counters, RayRecorder* recorder) const;

    const Scene& scene_;
    const EmbreeScene& embree_;
    const LightSet& lights_;
    PathTracerSettings settings_;
    bool passThrough_ = false;  // the scene has media, null interfaces or opacity masks
};

}  // namespace pg
