// The scene in the device layout of shaders/shared/scene_layout.h: every record array the
// path-tracing megakernel reads at bindings 0-15 (geometry attributes, materials, textures,
// images, the LightSet with its distributions, environment maps, camera and filter), ready for
// upload (device_scene_buffers.h). Pure CPU, no Vulkan.
//
// The sampling tables are the CPU path's own: the light selection, the area lights' triangle
// distributions and the environment maps' 2D distributions are copied from a LightSet, the
// Gaussian filter table from a FilterSampler and the camera from a CameraRayGenerator, so the
// shaders sample exactly what the CPU samples (tests/vulkan/scene_consistency_test.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scenes/scene.h"
#include "shaders/shared/scene_layout.h"

namespace pg {

class CameraRayGenerator;
class FilterSampler;
class LightSet;

struct DeviceSceneData {
    pg_shared::SceneHeader header{};                       // HEADER (counts, camera, filter, features)
    std::vector<pg_shared::SceneMesh> meshes;              // MESHES, one per Scene mesh
    std::vector<glm::uvec4> triangles;                     // TRIANGLES: (v0, v1, v2, mesh) per global triangle
    std::vector<glm::vec3> positions;                      // POSITIONS
    std::vector<glm::vec3> normals;                        // NORMALS
    std::vector<glm::vec2> uvs;                            // UVS
    std::vector<pg_shared::SceneMaterial> materials;       // MATERIALS, one per Scene material
    std::vector<pg_shared::SceneTexture> textures;         // TEXTURES: Scene's, then the defaults
    std::vector<pg_shared::SceneImage> images;             // IMAGES, one per Scene image
    std::vector<float> imagePixels;                        // IMAGE_PIXELS
    std::vector<pg_shared::SceneLight> lights;             // LIGHTS, LightSet::lights() order
    std::vector<uint32_t> environmentLights;               // ENVIRONMENT_LIGHTS
    std::vector<pg_shared::SceneDistribution> distributions;  // DISTRIBUTIONS
    std::vector<float> distributionData;                   // DISTRIBUTION_DATA
    std::vector<pg_shared::SceneEnvironmentMap> environmentMaps;  // ENVIRONMENT_MAPS
    std::vector<pg_shared::ScenePrincipled> principled;           // PRINCIPLED
    std::vector<pg_shared::SceneMedium> media;                     // MEDIA
    std::vector<float> filterTable;                        // FILTER_TABLE (Gaussian only)

    // What the scene uses (the megakernel's specialization constants come from it).
    const pg_shared::SceneFeatures& features() const { return header.features; }
};

// Flattens `scene` for a film of width x height pixels, with the LightSet, camera and filter
// sampler the CPU path would build for it (scene bounds from computeSceneBounds). Throws what
// LightSet throws for emitters it cannot use, and std::runtime_error naming the mesh when a
// count exceeds 32 bits.
DeviceSceneData flattenScene(const Scene& scene, int width, int height);

// Flattens `scene` with the given CPU-side objects (which must have been made for it).
DeviceSceneData flattenScene(const Scene& scene, const LightSet& lights,
                             const CameraRayGenerator& camera, const FilterSampler& filter);

// The filter record of `filter`, the Gaussian's constants computed in double precision.
pg_shared::SceneFilter makeSceneFilter(const FilterSampler& filter);

// One record array of DeviceSceneData: what it is, where it binds and its bytes.
struct DeviceSceneTable {
    const char* name;  // "positions", "lights", ...
    uint32_t binding;  // PG_SCENE_*_BINDING
    const void* data;  // nullptr when empty
    size_t bytes;
};

// All PG_SCENE_BINDING_COUNT tables in binding order (the header first).
std::vector<DeviceSceneTable> deviceSceneTables(const DeviceSceneData& data);

// One line naming what the scene uses, e.g. "materials diffuse, roughplastic; lights area,
// envmap; textures bitmap; vertex normals, uvs; filter gaussian".
std::string describeSceneFeatures(const pg_shared::SceneFeatures& features);

}  // namespace pg
