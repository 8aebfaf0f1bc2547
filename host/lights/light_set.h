// All emitters of a scene as one closed, tagged set (STYLE.md 3: a switch on EmitterType, no
// virtual calls), with light selection proportional to power and the sampling routines and
// densities the path tracer's next-event estimation and MIS need.
//
// Conventions (scenes/scene.h):
//  - Area: uniform area sampling over the mesh (triangle by area, then uniform in it); emits
//    Emitter::radiance on the side of the shading normal, or both sides when twoSided. A mesh
//    that is a tessellated sphere (Mesh::analyticSphere) is sampled by solid angle from points
//    outside it (shaders/shared/sphere_light_shared.h), by area from inside.
//  - Point: intensity / distance^2. Spot: intensity * Mitsuba's falloff (1 inside the beam
//    width, linear in angle down to 0 at the cutoff).
//  - Constant: uniform environment, sampled uniformly over the sphere.
//  - Envmap: EnvironmentMap (lat-long importance sampling).
//  - Directional: irradiance arriving from -direction (a delta in direction).
// Powers (for selection) follow pbrt-v4; environment and directional lights use the scene's
// bounding sphere radius r: Phi_constant = 4 pi * pi r^2 * L, Phi_directional = pi r^2 * E.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "host/ray_offset.h"
#include "host/surface_interaction.h"
#include "host/lights/environment_map.h"
#include "host/lights/piecewise_constant.h"
#include "scenes/scene.h"
#include "shaders/shared/light_math_shared.h"
#include "shaders/shared/sphere_light_shared.h"

namespace pg {

// The shared light code (shaders/shared/light_math_shared.h) takes the same integers.
static_assert(uint32_t(EmitterType::Area) == PG_LIGHT_AREA);
static_assert(uint32_t(EmitterType::Point) == PG_LIGHT_POINT);
static_assert(uint32_t(EmitterType::Spot) == PG_LIGHT_SPOT);
static_assert(uint32_t(EmitterType::Constant) == PG_LIGHT_CONSTANT);
static_assert(uint32_t(EmitterType::Envmap) == PG_LIGHT_ENVMAP);
static_assert(uint32_t(EmitterType::Directional) == PG_LIGHT_DIRECTIONAL);
static_assert(uint32_t(EmitterType::Projector) == PG_LIGHT_PROJECTOR);
static_assert(uint32_t(kEmitterTypeCount) == PG_LIGHT_TYPE_COUNT);

// One emitter, flattened: the fields its type uses are set, the rest keep their defaults.
struct Light {
    EmitterType type = EmitterType::Area;
    uint32_t emitterIndex = 0;  // index into Scene::emitters
    Rgb emission{0.0f};  // radiance (Area, Constant), intensity (Point, Spot), irradiance (Directional)
    // Area
    uint32_t meshIndex = 0;
    float area = 0.0f;
    bool twoSided = false;
    int triangleDistribution = -1;  // index into LightSet's per-mesh triangle distributions
    bool sphere = false;  // Mesh::analyticSphere without texture: solid-angle sampling from outside
    glm::vec3 sphereCenter{0.0f};
    float sphereRadius = 0.0f;
    // Point, Spot
    glm::vec3 position{0.0f};
    ShadingFrame spotFrame;           // z = beam axis
    float cosCutoff = 0.0f, cutoffRadians = 0.0f, beamWidthRadians = 0.0f, cosBeamWidth = 1.0f;
    // Emitter::texture (Area: the radiance's texture; Spot: the projected one; Projector: the
    // irradiance) and, for a spot or projector, the rows of the inverse of toWorld's linear part
    // (world -> the light's frame) and a spot's tan(cutoff).
    TextureId texture = kNone;
    glm::vec3 spotWorldToLocal[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    float tanCutoff = 0.0f;
    // Projector (at `position`): toWorld's image of +z (not normalised, as Mitsuba uses it),
    // 1 / tan(fov_x / 2) and the texture's aspect (light_math_shared.h pgProjectorUv).
    glm::vec3 projectorAxis{0, 0, 1};
    float projectorCot = 1.0f, projectorAspect = 1.0f;
    // Directional: direction light travels (unit)
    glm::vec3 direction{0, 0, 1};
    // Envmap: index into LightSet's environment maps
    int environmentMap = -1;
};

// Mitsuba's spot falloff for the cosine of the angle to the beam axis (shaders/shared/
// light_math_shared.h pgSpotFalloff). Pure.
float spotFalloff(float cosTheta, float cutoffRadians, float beamWidthRadians);

// Is the light a delta distribution (cannot be hit by a ray; no MIS)?
inline bool isDeltaLight(EmitterType type) { return pg_shared::pgIsDeltaLight(uint32_t(type)); }
// Does the light sit at infinity (shadow rays are unbounded)?
inline bool isInfiniteLight(EmitterType type) { return pg_shared::pgIsInfiniteLight(uint32_t(type)); }

// A direction towards a light chosen by LightSet::sample, and what arrives along it.
struct LightSample {
    int lightIndex = -1;
    // Radiance arriving along wi for area/environment lights; intensity / d^2 for point and
    // spot; irradiance for directional. Contribution = f * value * |cos| / pdf.
    Rgb value{0.0f};
    glm::vec3 wi{0, 0, 1};  // unit, from the reference point towards the light
    // Solid-angle density including the selection probability; for delta lights the selection
    // probability alone.
    float pdf = 0.0f;
    bool isDelta = false;
    bool isInfinite = false;
    // The point on the light for finite lights (area: with error bound and geometric normal).
    PointWithError pointOnLight;
    glm::vec3 lightNormal{0.0f};
    bool lightHasSurface = false;
};

class LightSet {
public:
    // Builds the set for `scene` (which must outlive it). `sceneCenter`, `sceneRadius`: the
    // scene's bounding sphere (environment and directional powers). Throws std::runtime_error
    // for an emitter it cannot use (e.g. an envmap without image), naming the emitter.
    LightSet(const Scene& scene, glm::vec3 sceneCenter, float sceneRadius);

    bool empty() const { return lights_.empty(); }
    const std::vector<Light>& lights() const { return lights_; }
    // Probability that sample() picks light `lightIndex`.
    float selectionProbability(int lightIndex) const;
    // Index of the area light attached to mesh `meshIndex`, or -1.
    int lightOfMesh(uint32_t meshIndex) const {
        return meshIndex < lightOfMesh_.size() ? lightOfMesh_[meshIndex] : -1;
    }
    // Indices of the lights a ray that leaves the scene sees (Constant, Envmap).
    const std::vector<int>& environmentLights() const { return environmentLights_; }

    // Picks a light by power (uSelect) and a point / direction on it (uTriangle, uPoint) as
    // seen from `reference`. Returns false when nothing could be sampled (no lights, zero
    // value or a sample on the light's back side).
    bool sample(const glm::vec3& reference, float uSelect, float uTriangle, glm::vec2 uPoint,
                LightSample* out) const;

    // Radiance an area light emits from surface point `hit` towards `wo` (unit, away from the
    // light).
    Rgb areaRadiance(int lightIndex, const SurfaceInteraction& hit, const glm::vec3& wo) const;
    // Solid-angle density with which sample() from `reference` would produce the point `hit` on
    // area light `lightIndex` (selection probability included).
    float areaPdf(int lightIndex, const glm::vec3& reference, const SurfaceInteraction& hit) const;

    // Radiance environment light `lightIndex` sends along -direction (i.e. seen looking along
    // `direction`, unit).
    Rgb environmentRadiance(int lightIndex, const glm::vec3& direction) const;
    // Solid-angle density with which sample() produces `direction` from light `lightIndex`
    // (selection probability included).
    float environmentPdf(int lightIndex, const glm::vec3& direction) const;

    // What the Vulkan path uploads (host/vulkan/device_scene.h): the light selection by power,
    // the area lights' triangle distributions (index: Light::triangleDistribution) and the
    // environment maps (index: Light::environmentMap).
    const PiecewiseConstant1D& selectionDistribution() const { return selection_; }
    const PiecewiseConstant1D& triangleDistribution(int distributionIndex) const {
        return triangleDistributions_[size_t(distributionIndex)];
    }
    const EnvironmentMap& environmentMap(int mapIndex) const {
        return *environmentMaps_[size_t(mapIndex)];
    }

private:
    const Scene* scene_;
    std::vector<Light> lights_;
    std::vector<PiecewiseConstant1D> triangleDistributions_;
    std::vector<std::unique_ptr<EnvironmentMap>> environmentMaps_;
    std::vector<int> lightOfMesh_;
    std::vector<int> environmentLights_;
    PiecewiseConstant1D selection_;
};

}  // namespace pg
