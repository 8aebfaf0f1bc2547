// Small scenes built in code for the renderer's tests, and image statistics they share.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "host/render_scene.h"
#include "scenes/scene.h"

namespace pg::test {

// A diffuse material with constant reflectance; returns its index.
int32_t addDiffuseMaterial(Scene& scene, Rgb reflectance, bool twoSided = true);

// Appends a planar quad (corners in order) to `scene` as a two-triangle mesh whose geometric
// normal is cross(c1 - c0, c2 - c0). Returns the mesh index.
int32_t addQuad(Scene& scene, const glm::vec3& c0, const glm::vec3& c1, const glm::vec3& c2,
                const glm::vec3& c3, int32_t material, const char* name);

// Appends a quad like addQuad, but wound so that its geometric normal points towards
// `towards` (e.g. the inside of a box).
int32_t addQuadFacing(Scene& scene, const glm::vec3& c0, const glm::vec3& c1, const glm::vec3& c2,
                      const glm::vec3& c3, const glm::vec3& towards, int32_t material,
                      const char* name);

// The six walls of the axis-aligned box [lower, upper] (one mesh per wall, in the order -x, +x,
// -y, +y, -z, +z), facing inwards, or outwards when `outward`. Returns the first mesh index.
int32_t addClosedBox(Scene& scene, const glm::vec3& lower, const glm::vec3& upper,
                     int32_t material, bool outward = false);

// Attaches an area emitter of `radiance` to mesh `mesh`.
void makeAreaLight(Scene& scene, int32_t mesh, Rgb radiance, bool twoSided = false);

// Appends a tessellated sphere (48 x 96 quads) of `radius` around `center` with a black one-sided
// diffuse material and an area emitter of `radiance`; `analytic`: flagged as a Mitsuba sphere
// (Mesh::analyticSphere), so its light is sampled by solid angle. Returns the mesh index.
int32_t addSphereLight(Scene& scene, const glm::vec3& center, float radius, Rgb radiance,
                       bool analytic, bool twoSided = false);

// A camera at `position` looking at `target` (Mitsuba lookat: columns left, up, dir).
Camera lookAtCamera(const glm::vec3& position, const glm::vec3& target, const glm::vec3& up,
                    float fovDegrees);

// A grey (0.5) diffuse floor over [-3, 3]^2 at z = 0 lit by a point light of intensity 1 at
// (0, 0, 2): the scene of the tests that look at direct light through something in between.
void addFloorUnderPointLight(Scene& scene);

// A uniform environment (constant emitter) of `radiance`.
void addSky(Scene& scene, Rgb radiance);

// A black quad over [-3, 3]^2 at z = 0 emitting radiance 1 upwards (+z).
void addFloorLight(Scene& scene);

// An orthographic camera at (0, 0, height) looking down -z, its film 2 x 2 units wide.
Camera orthographicCameraLookingDown(float height);

// A square film of `size` pixels with a box filter (one pixel per sample, no footprint).
void useBoxFilter(Scene& scene, int size);

// A small closed box (2 x 2 x 2, centred at the origin) with a coloured left/right wall, a
// ceiling light and the camera in the open front: a Cornell box of a few triangles.
Scene makeSmallCornellBox(int width, int height);

// Applies p -> scale * p + offset to every vertex, the camera and point/spot light positions
// (near clip scaled too), so the image stays the same.
void transformScene(Scene& scene, float scale, const glm::vec3& offset);

// Renders with a fixed seed and the given spp / threads (other options default).
RenderResult renderWith(const Scene& scene, int spp, int threads, uint64_t seed,
                        const RenderOptions& base = RenderOptions{});

// Mean of all channels of all pixels.
double imageMean(const std::vector<float>& rgb);
// Per-channel means over all pixels and their standard errors, from the variance layer (which
// the render must have kept: RenderOptions::computeVariance).
struct ChannelMeans {
    double mean[3] = {0, 0, 0};
    double standardError[3] = {0, 0, 0};
};
ChannelMeans channelMeans(const RenderResult& result);
// The paper's relMSE (per channel (ref - x)^2 / (ref (ref + 2e) + e^2), e = 1e-3, summed over
// channels, mean over pixels), without outlier removal.
double relativeMse(const std::vector<float>& test, const std::vector<float>& reference);
// True when every value is finite.
bool allFinite(const std::vector<float>& values);

// Mean over all channels of all pixels and its standard error, from the variance layer
// (RenderOptions::computeVariance must have been set). Pixels are independent and so are a
// pixel's samples (the guiding field is fixed during render passes): Var = sum Var_i / N^2.
struct MeanWithError {
    double mean = 0.0;
    double standardError = 0.0;
};
MeanWithError imageMeanWithError(const RenderResult& result);

}  // namespace pg::test
