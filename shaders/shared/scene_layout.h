// Flat layout of a Scene on the device (host/vulkan/device_scene.h flattens it, device_scene_
// buffers.h uploads it, shaders/include/scene_access.glsl declares and reads it): geometry
// attributes, materials, textures, images, the LightSet with its sampling distributions,
// environment maps, camera and filter. Common subset of C++ and GLSL; every buffer is
// `layout(scalar)` and the C++ side static_asserts sizes and offsets below.
//
// Descriptor bindings in the megakernel's set 0 (scene range 0-19; 19 is the BSDF code's
// rough-coating table), read-only, the header a uniform buffer and the others storage buffers
// of one array each:
//    0 HEADER               SceneHeader (one): counts, camera, filter, features
//    1 MESHES               SceneMesh[meshCount]            (Scene::meshes order, all meshes)
//    2 TRIANGLES            uvec4[triangleCount]            global triangle -> (v0, v1, v2, mesh)
//    3 POSITIONS            vec3[]                          mesh m's at meshes[m].firstVertex
//    4 NORMALS              vec3[]                          at meshes[m].firstNormal
//    5 UVS                  vec2[]                          at meshes[m].firstUv
//    6 MATERIALS            SceneMaterial[materialCount]
//    7 TEXTURES             SceneTexture[]                  Scene::textures, then the defaults
//    8 IMAGES               SceneImage[imageCount]
//    9 IMAGE_PIXELS         float[]                         RGB, rows top to bottom
//   10 LIGHTS               SceneLight[lightCount]          LightSet::lights() order
//   11 ENVIRONMENT_LIGHTS   uint[environmentLightCount]     LightSet::environmentLights()
//   12 DISTRIBUTIONS        SceneDistribution[]             piecewise_constant_shared.h
//   13 DISTRIBUTION_DATA    float[]                         their tables (weights, CDF)
//   14 ENVIRONMENT_MAPS     SceneEnvironmentMap[]
//   15 FILTER_TABLE         float[filter.tableSize + 1]     FilterSampler's inverse CDF
//   16 PRINCIPLED           ScenePrincipled[]               principled materials' parameters
//   17 MEDIA                SceneMedium[mediumCount]        Scene::media order
//   18 free
//
// Global triangle numbering (the BVH's too): meshes in Scene::meshes order; a mesh contributes
// its triangles only if it has triangles and positions; global index = prefix sum of those
// meshes' triangle counts + local index (SceneMesh::firstTriangle).
//
// Features: SceneHeader::features says which material types, light types, texture kinds and
// geometry attributes the scene uses; the megakernel turns them into the specialization
// constants below (defaults: everything on) so that code for unused ones is removed.
#ifndef PG_SHADERS_SHARED_SCENE_LAYOUT_H
#define PG_SHADERS_SHARED_SCENE_LAYOUT_H

#include "shaders/shared/common_subset.h"

#define PG_SCENE_LAYOUT_VERSION 2u

#define PG_SCENE_HEADER_BINDING 0
#define PG_SCENE_MESHES_BINDING 1
#define PG_SCENE_TRIANGLES_BINDING 2
#define PG_SCENE_POSITIONS_BINDING 3
#define PG_SCENE_NORMALS_BINDING 4
#define PG_SCENE_UVS_BINDING 5
#define PG_SCENE_MATERIALS_BINDING 6
#define PG_SCENE_TEXTURES_BINDING 7
#define PG_SCENE_IMAGES_BINDING 8
#define PG_SCENE_IMAGE_PIXELS_BINDING 9
#define PG_SCENE_LIGHTS_BINDING 10
#define PG_SCENE_ENVIRONMENT_LIGHTS_BINDING 11
#define PG_SCENE_DISTRIBUTIONS_BINDING 12
#define PG_SCENE_DISTRIBUTION_DATA_BINDING 13
#define PG_SCENE_ENVIRONMENT_MAPS_BINDING 14
#define PG_SCENE_FILTER_TABLE_BINDING 15
#define PG_SCENE_PRINCIPLED_BINDING 16
#define PG_SCENE_MEDIA_BINDING 17
#define PG_SCENE_BINDING_COUNT 18  // bindings 0 .. PG_SCENE_BINDING_COUNT - 1

// Specialization constant ids (10-29 are the scene's). Masks have bit (1 << type).
#define PG_SCENE_MATERIAL_TYPES_ID 10       // uint: PG_MATERIAL_* used by some mesh
#define PG_SCENE_LIGHT_TYPES_ID 11          // uint: PG_LIGHT_* in the LightSet
#define PG_SCENE_HAS_BITMAP_TEXTURES_ID 12  // bool: a material slot uses a bitmap texture
#define PG_SCENE_HAS_CHECKERBOARD_TEXTURES_ID 13
#define PG_SCENE_HAS_SHADING_NORMALS_ID 14  // bool: a mesh has vertex normals
#define PG_SCENE_HAS_UVS_ID 15              // bool: a mesh has vertex uvs
#define PG_SCENE_HAS_ENVMAP_ID 16           // bool: an Envmap light exists
#define PG_SCENE_FILTER_TYPE_ID 17          // uint: PG_FILTER_* of the film
#define PG_SCENE_MICROFACET_DISTRIBUTIONS_ID \
    18  // uint: bit (1 << PG_MICROFACET_*) of rough materials
#define PG_SCENE_HAS_SPHERE_LIGHTS_ID 19    // bool: an area light is an analytic sphere
#define PG_SCENE_HAS_NORMAL_MAPS_ID 20      // bool: a material has a normal map
#define PG_SCENE_HAS_BUMP_MAPS_ID 21        // bool: a material has a bump map
#define PG_SCENE_HAS_ANISOTROPIC_MATERIALS_ID 22  // bool: a material is anisotropic
#define PG_SCENE_HAS_OPACITY_MASKS_ID 23    // bool: a material has an opacity mask
#define PG_SCENE_HAS_COATINGS_ID 24         // bool: a material has a coating (coating.h)
#define PG_SCENE_HAS_MESH_ATTRIBUTES_ID 25  // bool: a texture of a mesh is a mesh_attribute

// CameraProjection (scenes/scene.h), same integers.
#define PG_CAMERA_PERSPECTIVE 0u
#define PG_CAMERA_ORTHOGRAPHIC 1u

// SceneFeatures::flags
#define PG_SCENE_FEATURE_BITMAP_TEXTURES 1u
#define PG_SCENE_FEATURE_CHECKERBOARD_TEXTURES 2u
#define PG_SCENE_FEATURE_SHADING_NORMALS 4u
#define PG_SCENE_FEATURE_UVS 8u
#define PG_SCENE_FEATURE_ENVMAP 16u
#define PG_SCENE_FEATURE_ENVIRONMENT 32u  // a Constant or Envmap light: escaped rays see light
#define PG_SCENE_FEATURE_GGX 64u          // a rough material with the GGX distribution
#define PG_SCENE_FEATURE_BECKMANN 128u    // a rough material with the Beckmann distribution
#define PG_SCENE_FEATURE_SPHERE_LIGHTS 256u  // an area light sampled by solid angle (a sphere)
#define PG_SCENE_FEATURE_NORMAL_MAPS 512u    // a material of a mesh has a normal map
#define PG_SCENE_FEATURE_BUMP_MAPS 1024u     // a material of a mesh has a bump map
#define PG_SCENE_FEATURE_ANISOTROPIC 2048u   // a material of a mesh is anisotropic (isAnisotropic)
#define PG_SCENE_FEATURE_OPACITY_MASKS 4096u  // a material of a mesh has an opacity mask
#define PG_SCENE_FEATURE_COATINGS 8192u       // a material of a mesh has a coating
#define PG_SCENE_FEATURE_MESH_ATTRIBUTES 16384u  // a texture of a mesh is a mesh_attribute

// SceneMesh::flags, SceneMaterial::flags, SceneLight::flags
#define PG_MESH_HAS_NORMALS 1u
#define PG_MESH_HAS_UVS 2u
#define PG_MESH_IN_BVH 4u  // has triangles and positions: its triangles are numbered globally
#define PG_MATERIAL_TWO_SIDED 1u
#define PG_MATERIAL_NONLINEAR 2u
#define PG_MATERIAL_BECKMANN 4u  // the rough materials' distribution (else GGX)
#define PG_MATERIAL_ANISOTROPIC 8u  // isAnisotropic: the shading frame's s follows dp/du
#define PG_MATERIAL_BLEND_WEIGHT_AVERAGE 16u  // Blend: Material::blendWeightIsAverage
#define PG_MATERIAL_COATING_BECKMANN 32u  // the rough coating's distribution (else GGX)
#define PG_LIGHT_TWO_SIDED 1u
#define PG_LIGHT_SPHERE 2u  // Area: a sphere (centre in position, sphereRadius), cone-sampled

#define PG_SCENE_NONE 0xFFFFFFFFu  // "no index" in the uint fields below

// TextureType / TextureFilter / TextureWrap (scenes/scene.h), same integers.
#define PG_TEXTURE_CONSTANT 0u
#define PG_TEXTURE_BITMAP 1u
#define PG_TEXTURE_CHECKERBOARD 2u
#define PG_TEXTURE_MESH_ATTRIBUTE 3u  // `image`: the attribute's slot; color0: its scale
#define PG_TEXTURE_FILTER_NEAREST 0u
#define PG_TEXTURE_FILTER_BILINEAR 1u
#define PG_TEXTURE_WRAP_REPEAT 0u
#define PG_TEXTURE_WRAP_MIRROR 1u
#define PG_TEXTURE_WRAP_CLAMP 2u
// SceneImage::kind: a bitmap, or a mesh attribute's values as RGB (one "pixel" per vertex or
// per triangle; one-float attributes repeated in the three channels).
#define PG_IMAGE_BITMAP 0u
#define PG_IMAGE_VERTEX_ATTRIBUTE 1u
#define PG_IMAGE_FACE_ATTRIBUTE 2u

// EmitterType (scenes/scene.h), same integers.
#define PG_LIGHT_AREA 0u
#define PG_LIGHT_POINT 1u
#define PG_LIGHT_SPOT 2u
#define PG_LIGHT_CONSTANT 3u
#define PG_LIGHT_ENVMAP 4u
#define PG_LIGHT_DIRECTIONAL 5u
#define PG_LIGHT_PROJECTOR 6u
#define PG_LIGHT_TYPE_COUNT 7u

// FilterType (scenes/scene.h), same integers.
#define PG_FILTER_BOX 0u
#define PG_FILTER_TENT 1u
#define PG_FILTER_GAUSSIAN 2u

PG_SHARED_BEGIN

// The camera of one film size (scalar layout, 80 bytes; part of SceneHeader). The tangents come
// from Camera::fieldOfView on the host (std::tan, std::atan), so both sides use the same floats.
// An orthographic camera keeps in tanHalfFovX / Y the camera-space half extent of the film
// (Mitsuba's: 1 along x, height / width along y).
struct SceneCamera {
    vec3 origin;          // camera position, world space
    float tanHalfFovX;    // tan of half the horizontal field of view (orthographic: half width)
    vec3 cameraToWorldX;  // columns of the linear part of Camera::cameraToWorld
    float tanHalfFovY;
    vec3 cameraToWorldY;
    float nearClip;       // camera-space z of the near clip plane
    vec3 cameraToWorldZ;
    float filmWidth;      // pixels
    float filmHeight;     // pixels
    float farClip;        // camera-space z of the far clip plane (+inf: none)
    uint projection;      // PG_CAMERA_PERSPECTIVE or PG_CAMERA_ORTHOGRAPHIC
    float padding2;
};

// The film's reconstruction filter (scalar layout, 48 bytes; part of SceneHeader). The Gaussian
// constants are computed in double precision on the host (device_scene.cpp) and rounded.
struct SceneFilter {
    uint type;                // PG_FILTER_*
    float radius;             // pixels
    float stddev;             // Gaussian
    uint tableSize;           // Gaussian: N; the table holds x(u = i / N), i = 0..N
    float erfcScale;          // s sqrt(pi / 2): integral of g = erfcScale * erf(x / (sqrt(2) s))
    float erfcArgumentScale;  // 1 / (sqrt(2) s)
    float erfcAtRadius;       // erfc(r / (sqrt(2) s))
    float weightAtRadius;     // g(r) = exp(-r^2 / (2 s^2)), subtracted so the weight ends at 0
    float halfMass;           // L(0): the mass of one half
    float negativeHalfInverseVariance;  // -1 / (2 s^2)
    float padding0;
    float padding1;
};

// One piecewise-constant distribution (shaders/shared/piecewise_constant_shared.h samples it).
struct SceneDistribution {
    uint offset;       // first float of its table: n weights, then n + 1 CDF values
    uint count;        // n >= 1 bins
    float integral;    // mean of the input weights (0 when all were 0)
    float normalizer;  // 1 / mean of the stored weights
};

// What the scene uses (device_scene.cpp: only what materials and lights reference counts).
struct SceneFeatures {
    uint materialTypes;  // bit (1 << PG_MATERIAL_*)
    uint lightTypes;     // bit (1 << PG_LIGHT_*)
    uint flags;          // PG_SCENE_FEATURE_*
    uint filterType;     // PG_FILTER_*
};

struct SceneHeader {
    uint layoutVersion;  // PG_SCENE_LAYOUT_VERSION
    uint meshCount;
    uint triangleCount;  // global triangles (meshes with PG_MESH_IN_BVH)
    uint materialCount;
    uint textureCount;
    uint imageCount;
    uint lightCount;
    uint environmentLightCount;
    uint lightSelection;  // distribution of the light choice by power (valid when lightCount > 0)
    uint mediumCount;
    uint cameraMedium;    // the medium the camera sits in (into MEDIA), or PG_SCENE_NONE
    uint padding2;
    SceneFeatures features;
    SceneCamera camera;
    SceneFilter pixelFilter;
};

struct SceneMesh {
    uint firstTriangle;  // global index of its triangle 0 (PG_MESH_IN_BVH), else PG_SCENE_NONE
    uint triangleCount;
    uint firstVertex;    // into POSITIONS
    uint vertexCount;
    uint firstNormal;    // into NORMALS (PG_MESH_HAS_NORMALS), else PG_SCENE_NONE
    uint firstUv;        // into UVS (PG_MESH_HAS_UVS), else PG_SCENE_NONE
    uint material;       // into MATERIALS, or PG_SCENE_NONE: a null interface (Mitsuba's
                         // `null` bsdf), which rays pass straight through
    uint light;          // the area light on this mesh (into LIGHTS), or PG_SCENE_NONE
    uint flags;          // PG_MESH_*
    // Its mesh attributes, one IMAGES entry per slot of Scene::meshAttributeNames from here
    // (PG_IMAGE_*_ATTRIBUTE, or an empty bitmap where it lacks that attribute); PG_SCENE_NONE
    // when the scene has no mesh_attribute textures.
    uint firstAttributeImage;
    // The media on either side (into MEDIA; Mesh::interiorMedium, exteriorMedium): interior
    // opposite the geometric normal. Both PG_SCENE_NONE: crossing it keeps the medium.
    uint interiorMedium;
    uint exteriorMedium;
};

// A homogeneous participating medium (scenes/scene.h Medium; shaders/shared/medium_shared.h).
struct SceneMedium {
    vec3 sigmaS;  // scattering coefficient per unit length
    float g;      // Henyey-Greenstein mean cosine
    vec3 sigmaT;  // extinction: sigmaA + sigmaS
    uint phase;   // PG_PHASE_*
};

// Material parameters as resolveBsdfParams (host/bsdf/bsdf_params.cpp) makes them, with every
// texture slot an index (slots the Scene leaves empty point at default constant textures).
struct SceneMaterial {
    uint type;                          // PG_MATERIAL_*
    uint flags;                         // PG_MATERIAL_*
    uint reflectanceTexture;            // into TEXTURES
    uint specularReflectanceTexture;
    uint specularTransmittanceTexture;
    vec3 eta;                           // conductor complex IOR
    vec3 k;
    float eta1;                         // intIor / extIor, as resolveBsdfParams computes it
    float alphaU;                       // clamped as resolveBsdfParams clamps
    float alphaV;
    float exponent;                     // Phong, as resolveBsdfParams makes it
    uint variant;                       // Ward: PG_WARD_*
    uint normalMapTexture;              // into TEXTURES, or PG_SCENE_NONE (Material::normalMap)
    uint bumpMapTexture;                // into TEXTURES, or PG_SCENE_NONE (Material::bumpMap)
    float bumpScale;                    // Material::bumpScale
    uint opacityTexture;                // into TEXTURES, or PG_SCENE_NONE (Material::opacity)
    // PG_MATERIAL_BLEND: Material::blendWeight (into TEXTURES) and blendMaterials (into
    // MATERIALS); PG_SCENE_NONE for other types.
    uint blendWeightTexture;
    uint blendFirst;
    uint blendSecond;
    // Material::coating: PG_COATING_* and the layer's fields as resolveBsdfParams reads them
    // (the distribution in flags: PG_MATERIAL_COATING_BECKMANN); textures into TEXTURES, the
    // absorption PG_SCENE_NONE for none.
    uint coating;
    float coatingEta;        // intIor / extIor, as resolveBsdfParams computes it
    float coatingThickness;  // clamped to >= 0
    uint coatingSigmaATexture;
    uint coatingSpecularTexture;
    float coatingAlpha;      // clamped as resolveBsdfParams clamps
    // PG_MATERIAL_PRINCIPLED: its record in PRINCIPLED (base_color is reflectanceTexture, eta
    // eta1); PG_SCENE_NONE for other types.
    uint principled;
};

// A principled material's scalar textures (into TEXTURES; PG_SCENE_NONE: Mitsuba's default, as
// resolveBsdfParams reads Material::principled) and sampling rates.
struct ScenePrincipled {
    uint roughnessTexture;
    uint anisotropicTexture;
    uint metallicTexture;
    uint specTransTexture;
    uint specTintTexture;
    uint sheenTexture;
    uint sheenTintTexture;
    uint flatnessTexture;
    uint clearcoatTexture;
    uint clearcoatGlossTexture;
    float diffuseRate;
    float specularRate;
    float clearcoatRate;
    // PG_MATERIAL_PRINCIPLED_THIN: diff_trans and eta (PG_SCENE_NONE: 0 and 1.5), and the
    // transmission lobes' sampling rates.
    uint diffTransTexture;
    uint etaTexture;
    float specTransRate;
    float diffTransRate;
};

struct SceneTexture {
    uint type;    // PG_TEXTURE_CONSTANT / BITMAP / CHECKERBOARD
    uint image;   // bitmap: into IMAGES
    uint filterMode;  // PG_TEXTURE_FILTER_*
    uint wrapMode;    // PG_TEXTURE_WRAP_*
    vec3 color0;  // constant: its value; checkerboard: color0
    vec3 color1;  // checkerboard: color1
    // st = uvColumn0 * u + uvColumn1 * v + uvColumn2: the first two rows of Texture::uvTransform.
    vec2 uvColumn0;
    vec2 uvColumn1;
    vec2 uvColumn2;
};

struct SceneImage {
    uint width;
    uint height;
    uint firstFloat;  // into IMAGE_PIXELS: pixel (x, y) at firstFloat + 3 (y width + x)
    uint kind;        // PG_IMAGE_*; attributes: `width` values, height 1
};

// One Light of the LightSet (host/lights/light_set.h), with the fields its type uses.
struct SceneLight {
    uint type;              // PG_LIGHT_*
    uint flags;             // PG_LIGHT_TWO_SIDED, PG_LIGHT_SPHERE
    uint mesh;              // Area: Scene mesh index
    uint distribution;      // Area: its triangle distribution (DISTRIBUTIONS)
    vec3 emission;          // radiance (Area, Constant), intensity (Point, Spot), irradiance
    float area;             // Area: total area
    vec3 position;          // Point, Spot; Area with PG_LIGHT_SPHERE: the sphere's centre
    float cosCutoff;        // Spot
    vec3 direction;         // Spot: beam axis; Directional: direction of travel (unit)
    float cosBeamWidth;     // Spot
    float cutoffRadians;    // Spot
    float beamWidthRadians; // Spot
    uint environmentMap;    // Envmap: into ENVIRONMENT_MAPS
    float selectionProbability;  // LightSet::selectionProbability (as the CDF gives it)
    float sphereRadius;     // Area with PG_LIGHT_SPHERE: the sphere's radius
    uint texture;           // Area: radiance texture; Spot: projected texture (into TEXTURES)
                            // or PG_SCENE_NONE
    vec3 worldToLocal0;     // Spot with a texture: rows of world -> the light's frame
    vec3 worldToLocal1;
    vec3 worldToLocal2;
    float tanCutoff;        // Spot with a texture
    float projectorCot;     // Projector: 1 / tan(fov_x / 2) (its frame: worldToLocal, `direction`
    float projectorAspect;  // the unnormalised image of +z); the irradiance texture's w / h
};

// An EnvironmentMap: its image, the PiecewiseConstant2D over it (a marginal over rows and one
// conditional per row, consecutive) and the local <-> world rotation as columns.
struct SceneEnvironmentMap {
    uint image;             // into IMAGES
    uint marginal;          // DISTRIBUTIONS index of the marginal (height bins)
    uint firstConditional;  // DISTRIBUTIONS index of row 0's conditional (width bins each)
    float scale;            // radiance scale
    vec3 localToWorld0;
    vec3 localToWorld1;
    vec3 localToWorld2;
    vec3 worldToLocal0;
    vec3 worldToLocal1;
    vec3 worldToLocal2;
};

PG_SHARED_END

#ifdef __cplusplus
#include <cstddef>
namespace pg_shared {
static_assert(sizeof(SceneFeatures) == 16);
static_assert(sizeof(SceneCamera) == 80);
static_assert(offsetof(SceneCamera, cameraToWorldZ) == 48);
static_assert(offsetof(SceneCamera, filmHeight) == 64);
static_assert(sizeof(SceneFilter) == 48);
static_assert(offsetof(SceneFilter, negativeHalfInverseVariance) == 36);
static_assert(sizeof(SceneHeader) == 48 + 16 + 80 + 48);
static_assert(offsetof(SceneHeader, features) == 48);
static_assert(offsetof(SceneHeader, camera) == 64);
static_assert(offsetof(SceneHeader, pixelFilter) == 144);
static_assert(sizeof(SceneMesh) == 48);
static_assert(offsetof(SceneMesh, interiorMedium) == 40);
static_assert(sizeof(SceneMedium) == 32);
static_assert(offsetof(SceneMedium, sigmaT) == 16);
static_assert(offsetof(SceneMesh, flags) == 32);
static_assert(sizeof(SceneMaterial) == 120);
static_assert(offsetof(SceneMaterial, principled) == 116);
static_assert(sizeof(ScenePrincipled) == 68);
static_assert(offsetof(SceneMaterial, coatingAlpha) == 112);
static_assert(offsetof(SceneMaterial, blendWeightTexture) == 80);
static_assert(offsetof(SceneMaterial, eta) == 20);
static_assert(offsetof(SceneMaterial, k) == 32);
static_assert(offsetof(SceneMaterial, eta1) == 44);
static_assert(sizeof(SceneTexture) == 64);
static_assert(offsetof(SceneTexture, color0) == 16);
static_assert(offsetof(SceneTexture, uvColumn0) == 40);
static_assert(offsetof(SceneTexture, uvColumn2) == 56);
static_assert(sizeof(SceneImage) == 16);
static_assert(sizeof(SceneLight) == 136);
static_assert(offsetof(SceneLight, worldToLocal0) == 88);
static_assert(offsetof(SceneLight, emission) == 16);
static_assert(offsetof(SceneLight, position) == 32);
static_assert(offsetof(SceneLight, direction) == 48);
static_assert(offsetof(SceneLight, selectionProbability) == 76);
static_assert(sizeof(SceneDistribution) == 16);
static_assert(sizeof(SceneEnvironmentMap) == 16 + 6 * 12);
static_assert(offsetof(SceneEnvironmentMap, worldToLocal0) == 16 + 36);
}  // namespace pg_shared
#endif

#endif  // PG_SHADERS_SHARED_SCENE_LAYOUT_H
