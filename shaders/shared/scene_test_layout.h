// Layouts of the scene consistency-test shaders (shaders/tests/scene_*.comp, tests/vulkan/
// scene_consistency_*.cpp): each shader reads queries[i] and writes results[i] for i < count,
// with the scene bound at bindings 0-15 (scene_layout.h). Common subset of C++ and GLSL,
// `layout(scalar)` buffers, static_asserts on the C++ side.
#ifndef PG_SHADERS_SHARED_SCENE_TEST_LAYOUT_H
#define PG_SHADERS_SHARED_SCENE_TEST_LAYOUT_H

#include "shaders/shared/common_subset.h"

#define SCENE_TEST_QUERIES_BINDING 40
#define SCENE_TEST_RESULTS_BINDING 41
#define SCENE_TEST_WORKGROUP_SIZE 64

// SceneLightSampleResult::flags, SceneRayOffsetResult bits
#define SCENE_TEST_SAMPLED 1u
#define SCENE_TEST_DELTA 2u
#define SCENE_TEST_INFINITE 4u
#define SCENE_TEST_HAS_SURFACE 8u
#define SCENE_TEST_TWO_SIDED 16u
#define SCENE_TEST_NONLINEAR 32u
#define SCENE_TEST_BECKMANN 64u

PG_SHARED_BEGIN

struct SceneTestPush {
    uint count;
};

// scene_surface.comp: pgSurfaceAtBarycentrics.
struct SceneSurfaceQuery {
    uint globalTriangle;
    float b1;
    float b2;
};
struct SceneSurfaceResult {
    vec3 point;
    vec3 error;
    vec3 geometricNormal;
    vec3 shadingNormal;
    vec2 uv;
    uint meshIndex;
    uint triangleIndex;
};

// scene_material.comp: pgEvalTexture(texture, uv), pgResolveBsdfParams(material, uv) and
// pgBlendedMaterial(material, uv, pick).
struct SceneMaterialQuery {
    uint texture;
    uint material;
    vec2 uv;
    float pick;
    uint globalTriangle;  // the point's triangle (mesh attributes), or PG_SCENE_NONE
    vec2 barycentric;
};
struct SceneMaterialResult {
    vec3 texture;
    vec3 reflectance;
    vec3 specularReflectance;
    vec3 specularTransmittance;
    vec3 eta;
    vec3 k;
    float eta1;
    float alphaU;
    float alphaV;
    uint type;
    uint flags;  // SCENE_TEST_TWO_SIDED | SCENE_TEST_NONLINEAR | SCENE_TEST_BECKMANN
    float exponent;
    uint variant;
    uint blended;
};

// scene_light_sample.comp: pgSampleLight.
struct SceneLightSampleQuery {
    vec3 reference;
    float uSelect;
    float uTriangle;
    vec2 uPoint;
};
struct SceneLightSampleResult {
    uint flags;  // SCENE_TEST_SAMPLED | DELTA | INFINITE | HAS_SURFACE
    int lightIndex;
    int triangle;
    float pdf;
    vec3 value;
    vec3 wi;
    vec3 pointOnLight;
    vec3 pointError;
    vec3 lightNormal;
};

// scene_light_eval.comp: pgAreaRadiance / pgAreaPdf at a point of an area light seen from a
// reference point, and pgEnvironmentRadiance / pgEnvironmentPdf of an environment light.
struct SceneLightEvalQuery {
    uint areaLight;         // PG_SCENE_NONE: skip the area part
    uint globalTriangle;    // a triangle of the area light's mesh
    vec2 barycentrics;
    vec3 reference;
    uint environmentLight;  // PG_SCENE_NONE: skip the environment part
    vec3 direction;         // unit
};
struct SceneLightEvalResult {
    vec3 areaRadiance;      // towards the reference point
    float areaPdf;
    vec3 environmentRadiance;
    float environmentPdf;
};

// scene_camera.comp: pgGenerateCameraRay and pgSampleFilterOffset.
struct SceneCameraQuery {
    vec2 filmPosition;
    vec2 u;
};
struct SceneCameraResult {
    vec3 origin;
    vec3 direction;
    float tMin;
    vec2 filterOffset;
};

// scene_ray_offset.comp: pgOffsetRayOrigin, pgSpawnShadowSegment(ToPoint), pgShadingFrame.
struct SceneRayOffsetQuery {
    vec3 point;
    vec3 error;
    vec3 normal;     // unit geometric normal at point
    vec3 direction;
    vec3 otherPoint;
    vec3 otherError;
    vec3 otherNormal;
};
struct SceneRayOffsetResult {
    vec3 origin;          // pgOffsetRayOrigin(point, normal, direction)
    vec3 segmentOrigin;   // pgSpawnShadowSegment(point, normal, other, otherNormal)
    vec3 segmentDirection;
    float segmentTMax;
    vec3 pointSegmentOrigin;  // pgSpawnShadowSegmentToPoint(point, normal, otherPoint)
    vec3 pointSegmentDirection;
    vec3 frameS;          // pgShadingFrameFromNormal(normal)
    vec3 frameT;
    vec3 local;           // pgShadingFrameToLocal(frame, direction)
};

PG_SHARED_END

#ifdef __cplusplus
#include <cstddef>
namespace pg_shared {
static_assert(sizeof(SceneSurfaceQuery) == 12);
static_assert(sizeof(SceneSurfaceResult) == 4 * 12 + 8 + 8);
static_assert(offsetof(SceneSurfaceResult, uv) == 48);
static_assert(sizeof(SceneMaterialQuery) == 32);
static_assert(sizeof(SceneMaterialResult) == 6 * 12 + 8 * 4);
static_assert(offsetof(SceneMaterialResult, eta1) == 72);
static_assert(sizeof(SceneLightSampleQuery) == 28);
static_assert(sizeof(SceneLightSampleResult) == 16 + 5 * 12);
static_assert(offsetof(SceneLightSampleResult, value) == 16);
static_assert(sizeof(SceneLightEvalQuery) == 44);
static_assert(offsetof(SceneLightEvalQuery, reference) == 16);
static_assert(offsetof(SceneLightEvalQuery, direction) == 32);
static_assert(sizeof(SceneLightEvalResult) == 32);
static_assert(sizeof(SceneCameraQuery) == 16);
static_assert(sizeof(SceneCameraResult) == 36);
static_assert(sizeof(SceneRayOffsetQuery) == 84);
static_assert(sizeof(SceneRayOffsetResult) == 8 * 12 + 4);
static_assert(offsetof(SceneRayOffsetResult, segmentTMax) == 36);
}  // namespace pg_shared
#endif

#endif  // PG_SHADERS_SHARED_SCENE_TEST_LAYOUT_H
