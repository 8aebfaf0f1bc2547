// The flattened scene in a compute shader (GLSL only; the records and bindings are in
// shaders/shared/scene_layout.h, the math in the shared headers it pulls in below): buffer
// declarations at set 0, bindings 0-15, the scene's specialization constants, and the
// integrator's view of the scene, each the counterpart of a CPU function:
//
//   pgSurfaceAtBarycentrics(globalTriangle, b1, b2)  surfaceAtBarycentrics (surface_interaction.h)
//   pgResolveBsdfParams(material, at), pgEvalTexture resolveBsdfParams, evalTexture
//   pgTextureLookup(si), pgTextureLookupAtUv(uv)      SurfaceInteraction::textureLookup
//   pgSampleLight(reference, uSelect, uTriangle, uPoint, out sample)  LightSet::sample
//   pgLightOfMesh, pgAreaRadiance, pgAreaPdf         LightSet::lightOfMesh, areaRadiance, areaPdf
//   pgEnvironmentLightCount/Index, pgEnvironmentRadiance, pgEnvironmentPdf  LightSet::environment*
//   pgGenerateCameraRay(filmPosition)                CameraRayGenerator::generate
//   pgSampleFilterOffset(u)                          FilterSampler::sampleOffset
//   pgOffsetRayOrigin, pgSpawnShadowSegment(ToPoint) ray_offset.h (shared, bit-identical)
//
//   #extension GL_GOOGLE_include_directive : require
//   #extension GL_EXT_scalar_block_layout : require
//   #include "shaders/include/scene_access.glsl"
//
// Every binding is a readonly scalar storage buffer (host/vulkan/device_scene_buffers.h binds
// them). Specialization constants (ids in scene_layout.h; defaults: everything on, so an
// unspecialized pipeline renders any scene) turn off what the scene does not use; `if` tests on
// them fold to constants when the pipeline is specialized, and the dead code is dropped before
// the driver sees the module (host/vulkan/spirv_specialization.h).
#ifndef PG_SHADERS_INCLUDE_SCENE_ACCESS_GLSL
#define PG_SHADERS_INCLUDE_SCENE_ACCESS_GLSL

#include "shaders/shared/scene_layout.h"

layout(constant_id = PG_SCENE_MATERIAL_TYPES_ID) const uint kSceneMaterialTypes = 0xFFFFFFFFu;
layout(constant_id = PG_SCENE_LIGHT_TYPES_ID) const uint kSceneLightTypes = 0xFFFFFFFFu;
layout(constant_id = PG_SCENE_HAS_BITMAP_TEXTURES_ID) const bool kSceneHasBitmapTextures = true;
layout(constant_id = PG_SCENE_HAS_CHECKERBOARD_TEXTURES_ID) const bool kSceneHasCheckerboardTextures = true;
layout(constant_id = PG_SCENE_HAS_SHADING_NORMALS_ID) const bool kSceneHasShadingNormals = true;
layout(constant_id = PG_SCENE_HAS_UVS_ID) const bool kSceneHasUvs = true;
layout(constant_id = PG_SCENE_HAS_ENVMAP_ID) const bool kSceneHasEnvmap = true;
layout(constant_id = PG_SCENE_HAS_SPHERE_LIGHTS_ID) const bool kSceneHasSphereLights = true;
layout(constant_id = PG_SCENE_HAS_NORMAL_MAPS_ID) const bool kSceneHasNormalMaps = true;
layout(constant_id = PG_SCENE_HAS_BUMP_MAPS_ID) const bool kSceneHasBumpMaps = true;
layout(constant_id = PG_SCENE_HAS_ANISOTROPIC_MATERIALS_ID) const bool kSceneHasAnisotropicMaterials = true;
layout(constant_id = PG_SCENE_HAS_OPACITY_MASKS_ID) const bool kSceneHasOpacityMasks = true;
layout(constant_id = PG_SCENE_HAS_COATINGS_ID) const bool kSceneHasCoatings = true;
layout(constant_id = PG_SCENE_HAS_MESH_ATTRIBUTES_ID) const bool kSceneHasMeshAttributes = true;
// bit (1 << PG_MICROFACET_*) for each distribution a rough material uses.
layout(constant_id = PG_SCENE_MICROFACET_DISTRIBUTIONS_ID) const uint kSceneMicrofacetDistributions = 0xFFFFFFFFu;
// PG_FILTER_* of the film, or any other value: read the type from the header at run time.
layout(constant_id = PG_SCENE_FILTER_TYPE_ID) const uint kSceneFilterType = 0xFFFFFFFFu;

// The hooks of the shared BSDF headers: material types no mesh may shade with
// (material_dispatch.h), coatings in a scene without them (coating.h) and microfacet
// distributions no rough material uses (microfacet.h) are compiled out of the BSDFs. Macros, not
// functions, so that each guard is a specialization-constant expression where it is tested: the
// branch it guards, and every function only that branch calls, are dead code once the constants
// are baked in (host/vulkan/spirv_specialization.h), before any inlining.
#define pgBsdfMaterialEnabled(type) ((kSceneMaterialTypes & (1u << (type))) != 0u)
#define pgBsdfCoatingsEnabled() kSceneHasCoatings
#define pgMicrofacetDistributionEnabled(distribution) \
    ((kSceneMicrofacetDistributions & (1u << (distribution))) != 0u)

#include "shaders/shared/bsdf_params.h"
#include "shaders/shared/bsdf/principled.h"
#include "shaders/shared/bsdf/principled_thin.h"

// (Derived constants use only bitwise operations: glslang emits && and ?: between specialization
// constants as control flow, which is invalid SPIR-V outside a function.)
const bool kSceneHasAreaLights = (kSceneLightTypes & (1u << PG_LIGHT_AREA)) != 0u;
const bool kSceneHasPointLights = (kSceneLightTypes & (1u << PG_LIGHT_POINT)) != 0u;
const bool kSceneHasSpotLights = (kSceneLightTypes & (1u << PG_LIGHT_SPOT)) != 0u;
const bool kSceneHasConstantLights = (kSceneLightTypes & (1u << PG_LIGHT_CONSTANT)) != 0u;
const bool kSceneHasDirectionalLights = (kSceneLightTypes & (1u << PG_LIGHT_DIRECTIONAL)) != 0u;
const bool kSceneHasProjectorLights = (kSceneLightTypes & (1u << PG_LIGHT_PROJECTOR)) != 0u;
const bool kSceneHasBlendMaterials = (kSceneMaterialTypes & (1u << PG_MATERIAL_BLEND)) != 0u;

layout(set = 0, binding = PG_SCENE_HEADER_BINDING, scalar) uniform PgSceneHeaderBlock {
    SceneHeader pgScene;
};
layout(set = 0, binding = PG_SCENE_MESHES_BINDING, scalar) readonly buffer PgSceneMeshBlock {
    SceneMesh pgSceneMeshes[];
};
layout(set = 0, binding = PG_SCENE_TRIANGLES_BINDING, scalar) readonly buffer PgSceneTriangleBlock {
    uvec4 pgSceneTriangles[];  // xyz: mesh-local vertex indices, w: mesh index
};
layout(set = 0, binding = PG_SCENE_POSITIONS_BINDING, scalar) readonly buffer PgScenePositionBlock {
    vec3 pgScenePositions[];
};
layout(set = 0, binding = PG_SCENE_NORMALS_BINDING, scalar) readonly buffer PgSceneNormalBlock {
    vec3 pgSceneNormals[];
};
layout(set = 0, binding = PG_SCENE_UVS_BINDING, scalar) readonly buffer PgSceneUvBlock {
    vec2 pgSceneUvs[];
};
layout(set = 0, binding = PG_SCENE_MATERIALS_BINDING, scalar) readonly buffer PgSceneMaterialBlock {
    SceneMaterial pgSceneMaterials[];
};
layout(set = 0, binding = PG_SCENE_TEXTURES_BINDING, scalar) readonly buffer PgSceneTextureBlock {
    SceneTexture pgSceneTextures[];
};
layout(set = 0, binding = PG_SCENE_IMAGES_BINDING, scalar) readonly buffer PgSceneImageBlock {
    SceneImage pgSceneImages[];
};
layout(set = 0, binding = PG_SCENE_IMAGE_PIXELS_BINDING, scalar) readonly buffer PgScenePixelBlock {
    float pgSceneImagePixels[];
};
layout(set = 0, binding = PG_SCENE_LIGHTS_BINDING, scalar) readonly buffer PgSceneLightBlock {
    SceneLight pgSceneLights[];
};
layout(set = 0, binding = PG_SCENE_ENVIRONMENT_LIGHTS_BINDING, scalar) readonly buffer PgSceneEnvironmentLightBlock {
    uint pgSceneEnvironmentLights[];
};
layout(set = 0, binding = PG_SCENE_DISTRIBUTIONS_BINDING, scalar) readonly buffer PgSceneDistributionBlock {
    SceneDistribution pgSceneDistributions[];
};
layout(set = 0, binding = PG_SCENE_DISTRIBUTION_DATA_BINDING, scalar) readonly buffer PgSceneDistributionDataBlock {
    float pgSceneDistributionData[];
};
layout(set = 0, binding = PG_SCENE_ENVIRONMENT_MAPS_BINDING, scalar) readonly buffer PgSceneEnvironmentMapBlock {
    SceneEnvironmentMap pgSceneEnvironmentMaps[];
};
layout(set = 0, binding = PG_SCENE_FILTER_TABLE_BINDING, scalar) readonly buffer PgSceneFilterTableBlock {
    float pgSceneFilterTable[];
};
layout(set = 0, binding = PG_SCENE_PRINCIPLED_BINDING, scalar) readonly buffer PgScenePrincipledBlock {
    ScenePrincipled pgScenePrincipled[];
};
layout(set = 0, binding = PG_SCENE_MEDIA_BINDING, scalar) readonly buffer PgSceneMediaBlock {
    SceneMedium pgSceneMedia[];
};

// The accessors the shared headers read their tables through.
float pgDistributionData(uint index) { return pgSceneDistributionData[index]; }
vec3 pgImagePixel(uint firstFloat, int width, int x, int y) {
    const uint index = firstFloat + 3u * (uint(y) * uint(width) + uint(x));
    return vec3(pgSceneImagePixels[index], pgSceneImagePixels[index + 1u],
                pgSceneImagePixels[index + 2u]);
}
float pgFilterTable(uint index) { return pgSceneFilterTable[index]; }

#include "shaders/shared/blend_shared.h"
#include "shaders/shared/camera_shared.h"
#include "shaders/shared/filter_shared.h"
#include "shaders/shared/light_math_shared.h"
#include "shaders/shared/normal_map_shared.h"
#include "shaders/shared/opacity_mask_shared.h"
#include "shaders/shared/piecewise_constant_shared.h"
#include "shaders/shared/ray_offset_shared.h"
#include "shaders/shared/sampling_shared.h"
#include "shaders/shared/shading_frame.h"
#include "shaders/shared/surface_shared.h"
#include "shaders/shared/sphere_light_shared.h"
#include "shaders/shared/texture_shared.h"

// ---- Geometry -------------------------------------------------------------------------------

// Scene mesh of a global triangle.
uint pgTriangleMesh(uint globalTriangle) { return pgSceneTriangles[globalTriangle].w; }
// Material (into pgSceneMaterials) of a scene mesh.
uint pgMaterialOfMesh(uint meshIndex) { return pgSceneMeshes[meshIndex].material; }
// The medium a ray crossing mesh meshIndex (geometric normal ng) along `direction` travels in
// afterwards (the CPU path's mediumAfterSurface); `current` when the mesh bounds no medium.
uint pgMediumAfterSurface(uint meshIndex, vec3 ng, vec3 direction, uint current) {
    const SceneMesh mesh = pgSceneMeshes[meshIndex];
    if (mesh.interiorMedium == PG_SCENE_NONE && mesh.exteriorMedium == PG_SCENE_NONE) return current;
    return dot(direction, ng) < 0.0f ? mesh.interiorMedium : mesh.exteriorMedium;
}

// The vertex uvs of `triangle` (a SCENE_TRIANGLES entry) of `mesh`; false (and zeros) when the
// mesh has none.
bool pgTriangleUvs(SceneMesh mesh, uvec4 triangle, out vec2 uv0, out vec2 uv1, out vec2 uv2) {
    uv0 = vec2(0.0f);
    uv1 = vec2(0.0f);
    uv2 = vec2(0.0f);
    const bool hasUvs = kSceneHasUvs && (mesh.flags & PG_MESH_HAS_UVS) != 0u;
    if (hasUvs) {
        uv0 = pgSceneUvs[mesh.firstUv + triangle.x];
        uv1 = pgSceneUvs[mesh.firstUv + triangle.y];
        uv2 = pgSceneUvs[mesh.firstUv + triangle.z];
    }
    return hasUvs;
}

// The surface at barycentrics (1 - b1 - b2, b1, b2) of global triangle `globalTriangle`, exactly
// as surfaceAtBarycentrics computes it (meshIndex and the mesh-local triangleIndex set).
SurfaceInteraction pgSurfaceAtBarycentrics(uint globalTriangle, float b1, float b2) {
    const uvec4 triangle = pgSceneTriangles[globalTriangle];
    const SceneMesh mesh = pgSceneMeshes[triangle.w];
    const vec3 p0 = pgScenePositions[mesh.firstVertex + triangle.x];
    const vec3 p1 = pgScenePositions[mesh.firstVertex + triangle.y];
    const vec3 p2 = pgScenePositions[mesh.firstVertex + triangle.z];
    const bool hasNormals = kSceneHasShadingNormals && (mesh.flags & PG_MESH_HAS_NORMALS) != 0u;
    vec3 n0 = vec3(0.0f), n1 = vec3(0.0f), n2 = vec3(0.0f);
    if (hasNormals) {
        n0 = pgSceneNormals[mesh.firstNormal + triangle.x];
        n1 = pgSceneNormals[mesh.firstNormal + triangle.y];
        n2 = pgSceneNormals[mesh.firstNormal + triangle.z];
    }
    vec2 uv0, uv1, uv2;
    const bool hasUvs = pgTriangleUvs(mesh, triangle, uv0, uv1, uv2);
    SurfaceInteraction si =
        pgInterpolateSurface(p0, p1, p2, hasNormals, n0, n1, n2, hasUvs, uv0, uv1, uv2, b1, b2);
    si.meshIndex = triangle.w;
    si.triangleIndex = globalTriangle - mesh.firstTriangle;
    return si;
}

// dp/du and dp/dv of the triangle of `si`, as triangleUvDerivatives (surface_interaction.h).
void pgSurfaceUvDerivatives(SurfaceInteraction si, out vec3 dpdu, out vec3 dpdv) {
    const SceneMesh mesh = pgSceneMeshes[si.meshIndex];
    const uvec4 triangle = pgSceneTriangles[mesh.firstTriangle + si.triangleIndex];
    const vec3 p0 = pgScenePositions[mesh.firstVertex + triangle.x];
    const vec3 p1 = pgScenePositions[mesh.firstVertex + triangle.y];
    const vec3 p2 = pgScenePositions[mesh.firstVertex + triangle.z];
    vec2 uv0, uv1, uv2;
    const bool hasUvs = pgTriangleUvs(mesh, triangle, uv0, uv1, uv2);
    pgTriangleUvDerivatives(p0, p1, p2, hasUvs, uv0, uv1, uv2, dpdu, dpdv);
}

// Where a texture is looked up (TextureLookup, scenes/scene.h): the surface uv and, for mesh
// attributes, the point's mesh (PG_SCENE_NONE: not on a surface), mesh-local triangle and
// barycentrics (b1, b2).
struct TextureLookup {
    vec2 uv;
    uint meshIndex;
    uint triangleIndex;
    vec2 barycentric;
};
TextureLookup pgTextureLookup(SurfaceInteraction si) {
    return TextureLookup(si.uv, si.meshIndex, si.triangleIndex, si.barycentric);
}
TextureLookup pgTextureLookupAtUv(vec2 uv) {
    return TextureLookup(uv, PG_SCENE_NONE, 0u, vec2(0.0f));
}

vec2 pgEvalTextureLuminanceGradient(uint textureIndex, vec2 uv);

vec3 pgEvalTexture(uint textureIndex, TextureLookup at);

// Whether material `materialIndex` has an opacity mask, and its opacity at `at` (as
// materialOpacity: 1 without a mask).
bool pgMaterialIsMasked(uint materialIndex) {
    return kSceneHasOpacityMasks && pgSceneMaterials[materialIndex].opacityTexture != PG_SCENE_NONE;
}
float pgMaterialOpacity(uint materialIndex, TextureLookup at) {
    if (!pgMaterialIsMasked(materialIndex)) return 1.0f;
    return pgMaskOpacity(pgEvalTexture(pgSceneMaterials[materialIndex].opacityTexture, at));
}

// The material a hit on material `materialIndex` shades with, as blendedMaterial: itself, or for a
// blend the leaf its weights at `at` pick for the uniform number u in [0, 1).
uint pgBlendedMaterial(uint materialIndex, TextureLookup at, float u) {
    if (!kSceneHasBlendMaterials) return materialIndex;
    for (int level = 0; level < PG_MAX_BLEND_DEPTH; ++level) {
        const SceneMaterial m = pgSceneMaterials[materialIndex];
        if (m.type != PG_MATERIAL_BLEND) break;
        const float weight = pgBlendWeight(pgEvalTexture(m.blendWeightTexture, at),
                                           (m.flags & PG_MATERIAL_BLEND_WEIGHT_AVERAGE) != 0u);
        materialIndex = pgBlendPicksSecond(weight, u) ? m.blendSecond : m.blendFirst;
    }
    return materialIndex;
}

// The shading frame the BSDF of material `materialIndex` sees at `si`, as materialShadingFrame:
// around the shading normal, its normal map's normal or its bump map's.
ShadingFrame pgMaterialShadingFrame(uint materialIndex, SurfaceInteraction si) {
    if (kSceneHasNormalMaps || kSceneHasBumpMaps || kSceneHasAnisotropicMaterials) {
        const SceneMaterial m = pgSceneMaterials[materialIndex];
        const bool normalMapped = kSceneHasNormalMaps && m.normalMapTexture != PG_SCENE_NONE;
        const bool bumpMapped = kSceneHasBumpMaps && m.bumpMapTexture != PG_SCENE_NONE;
        const bool anisotropic =
            kSceneHasAnisotropicMaterials && (m.flags & PG_MATERIAL_ANISOTROPIC) != 0u;
        if (normalMapped || bumpMapped || anisotropic) {
            vec3 dpdu, dpdv;
            pgSurfaceUvDerivatives(si, dpdu, dpdv);
            if (!normalMapped && !bumpMapped) return pgTangentFrame(si.shadingNormal, dpdu);
            if (normalMapped) {
                return pgNormalMappedFrame(si.shadingNormal, dpdu,
                                           pgEvalTexture(m.normalMapTexture, pgTextureLookup(si)));
            }
            return pgBumpMappedFrame(si.shadingNormal, si.geometricNormal, dpdu, dpdv,
                                     m.bumpScale * pgEvalTextureLuminanceGradient(m.bumpMapTexture, si.uv));
        }
    }
    return pgShadingFrameFromNormal(si.shadingNormal);
}

// ---- Materials and textures ----------------------------------------------------------------

// d/du and d/dv of the luminance of texture `textureIndex` at uv, as
// evalTextureLuminanceGradient (bilinear bitmaps only; 0 otherwise).
vec2 pgEvalTextureLuminanceGradient(uint textureIndex, vec2 uv) {
    const SceneTexture t = pgSceneTextures[textureIndex];
    if (!kSceneHasBitmapTextures || t.type != PG_TEXTURE_BITMAP) return vec2(0.0f);
    precise vec2 st = t.uvColumn0 * uv.x + t.uvColumn1 * uv.y + t.uvColumn2;
    const SceneImage image = pgSceneImages[t.image];
    vec3 dds, ddt;
    pgBitmapGradient(image.firstFloat, int(image.width), int(image.height), t.filterMode,
                     t.wrapMode, st, dds, ddt);
    const float hs = pgHeightLuminance(dds);
    const float ht = pgHeightLuminance(ddt);
    // st = uvColumn0 u + uvColumn1 v + uvColumn2.
    return vec2(hs * t.uvColumn0.x + ht * t.uvColumn0.y, hs * t.uvColumn1.x + ht * t.uvColumn1.y);
}

// Mesh attribute texture `t` at `at`, as evalMeshAttribute (scenes/texture.cpp): the slot's image
// of the point's mesh holds the values, per vertex (interpolated) or per triangle.
vec3 pgEvalMeshAttribute(SceneTexture t, TextureLookup at) {
    if (at.meshIndex == PG_SCENE_NONE) return vec3(0.0f);
    const SceneMesh mesh = pgSceneMeshes[at.meshIndex];
    if (mesh.firstAttributeImage == PG_SCENE_NONE) return vec3(0.0f);
    const SceneImage image = pgSceneImages[mesh.firstAttributeImage + t.image];
    const int width = int(image.width);
    if (image.kind == PG_IMAGE_FACE_ATTRIBUTE) {
        if (at.triangleIndex >= image.width) return vec3(0.0f);
        return pgImagePixel(image.firstFloat, width, int(at.triangleIndex), 0) * t.color0.x;
    }
    if (image.kind != PG_IMAGE_VERTEX_ATTRIBUTE) return vec3(0.0f);
    const uvec4 corners = pgSceneTriangles[mesh.firstTriangle + at.triangleIndex];
    return pgInterpolateMeshAttribute(pgImagePixel(image.firstFloat, width, int(corners.x), 0),
                                      pgImagePixel(image.firstFloat, width, int(corners.y), 0),
                                      pgImagePixel(image.firstFloat, width, int(corners.z), 0),
                                      at.barycentric) *
           t.color0.x;
}

// Texture `textureIndex` (into pgSceneTextures) at `at`, as evalTexture.
vec3 pgEvalTexture(uint textureIndex, TextureLookup at) {
    const SceneTexture t = pgSceneTextures[textureIndex];
    if (t.type == PG_TEXTURE_CONSTANT) return t.color0;
    if (kSceneHasMeshAttributes && t.type == PG_TEXTURE_MESH_ATTRIBUTE) return pgEvalMeshAttribute(t, at);
    const vec2 uv = at.uv;
    // precise: u and v terms cancel for transformed uvs far outside [0, 1], and a fused multiply-
    // add moves st by a fraction of a texel there (measured: 5e-5 relative next to a bright texel).
    precise vec2 st = t.uvColumn0 * uv.x + t.uvColumn1 * uv.y + t.uvColumn2;
    if (kSceneHasCheckerboardTextures && t.type == PG_TEXTURE_CHECKERBOARD) {
        return pgCheckerboardIsColor0(st) ? t.color0 : t.color1;
    }
    if (kSceneHasBitmapTextures && t.type == PG_TEXTURE_BITMAP) {
        const SceneImage image = pgSceneImages[t.image];
        return pgBitmapLookup(image.firstFloat, int(image.width), int(image.height), t.filterMode,
                              t.wrapMode, st);
    }
    return vec3(0.0f);
}

// A principled scalar as resolveBsdfParams reads it (pgPrincipledScalar of the texture).
float pgPrincipledScalarTexture(uint texture, TextureLookup at, float fallback) {
    return texture == PG_SCENE_NONE ? fallback : pgPrincipledScalar(pgEvalTexture(texture, at));
}

// resolveBsdfParams' principled fields (resolvePrincipled).
void pgResolvePrincipled(ScenePrincipled m, TextureLookup at, inout BsdfParams p) {
    p.principled.roughness = pgPrincipledScalarTexture(m.roughnessTexture, at, 0.5f);
    p.principled.metallic = pgPrincipledScalarTexture(m.metallicTexture, at, 0.0f);
    p.principled.specTrans = pgPrincipledScalarTexture(m.specTransTexture, at, 0.0f);
    p.principled.specTint = pgPrincipledScalarTexture(m.specTintTexture, at, 0.0f);
    p.principled.sheen = pgPrincipledScalarTexture(m.sheenTexture, at, 0.0f);
    p.principled.sheenTint = pgPrincipledScalarTexture(m.sheenTintTexture, at, 0.0f);
    p.principled.flatness = pgPrincipledScalarTexture(m.flatnessTexture, at, 0.0f);
    p.principled.clearcoat = pgPrincipledScalarTexture(m.clearcoatTexture, at, 0.0f);
    p.principled.clearcoatGloss = pgPrincipledScalarTexture(m.clearcoatGlossTexture, at, 0.0f);
    p.principled.diffuseRate = m.diffuseRate;
    p.principled.specularRate = m.specularRate;
    p.principled.clearcoatRate = m.clearcoatRate;
    p.principled.anisotropic = pgPrincipledScalarTexture(m.anisotropicTexture, at, 0.0f);
    const vec2 alphas = pgPrincipledAlphas(p.principled.roughness, p.principled.anisotropic);
    p.alphaU = alphas.x;
    p.alphaV = alphas.y;
    p.distribution = PG_MICROFACET_GGX;
    // Hook guards in a branch of their own (see shaders/shared/bsdf/dispatch.h).
    if (pgBsdfMaterialEnabled(PG_MATERIAL_PRINCIPLED_THIN)) {
        if (p.type == PG_MATERIAL_PRINCIPLED_THIN) {
            p.principled.diffTrans = 0.5f * pgPrincipledScalarTexture(m.diffTransTexture, at, 0.0f);
            p.principled.specTransRate = m.specTransRate;
            p.principled.diffTransRate = m.diffTransRate;
            p.eta1 = pgPrincipledThinEta(pgPrincipledScalarTexture(m.etaTexture, at, 1.5f));
        }
    }
}

// Material `materialIndex` with its textures evaluated at `at`, as resolveBsdfParams.
BsdfParams pgResolveBsdfParams(uint materialIndex, TextureLookup at) {
    const SceneMaterial m = pgSceneMaterials[materialIndex];
    BsdfParams p;
    p.type = m.type;
    p.twoSided = (m.flags & PG_MATERIAL_TWO_SIDED) != 0u;
    p.reflectance = pgEvalTexture(m.reflectanceTexture, at);
    p.specularReflectance = pgEvalTexture(m.specularReflectanceTexture, at);
    p.specularTransmittance = pgEvalTexture(m.specularTransmittanceTexture, at);
    p.eta = m.eta;
    p.k = m.k;
    p.eta1 = m.eta1;
    p.alphaU = m.alphaU;
    p.alphaV = m.alphaV;
    p.nonlinear = (m.flags & PG_MATERIAL_NONLINEAR) != 0u;
    p.exponent = m.exponent;
    p.variant = m.variant;
    p.distribution = (m.flags & PG_MATERIAL_BECKMANN) != 0u ? PG_MICROFACET_BECKMANN : PG_MICROFACET_GGX;
    p.coating = PG_COATING_NONE;
    p.coatingEta = 1.5f;
    p.coatingAbsorption = vec3(0.0f);
    p.coatingSpecular = vec3(1.0f);
    p.coatingSpecularWeight = 0.5f;
    p.coatingAlpha = 0.1f;
    p.coatingDistribution = PG_MICROFACET_BECKMANN;
    bool coated = false;
    if (kSceneHasCoatings) coated = m.coating != PG_COATING_NONE;
    if (coated) {
        p.coating = m.coating;
        p.coatingEta = m.coatingEta;
        if (m.coatingSigmaATexture != PG_SCENE_NONE)
            p.coatingAbsorption = pgEvalTexture(m.coatingSigmaATexture, at) * m.coatingThickness;
        p.coatingSpecular = pgEvalTexture(m.coatingSpecularTexture, at);
        p.coatingSpecularWeight = pgCoatingSpecularSamplingWeight(p.coatingAbsorption);
        p.coatingAlpha = m.coatingAlpha;
        p.coatingDistribution = (m.flags & PG_MATERIAL_COATING_BECKMANN) != 0u
                                    ? PG_MICROFACET_BECKMANN
                                    : PG_MICROFACET_GGX;
    }
    p.principled = PrincipledParams(0.5f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f, 1.0f, 1.0f,
                                    0.0f, 0.0f, 1.0f, 1.0f);
    bool principled = false;
    if (pgBsdfMaterialEnabled(PG_MATERIAL_PRINCIPLED)) principled = m.type == PG_MATERIAL_PRINCIPLED;
    if (pgBsdfMaterialEnabled(PG_MATERIAL_PRINCIPLED_THIN))
        principled = principled || m.type == PG_MATERIAL_PRINCIPLED_THIN;
    if (principled) pgResolvePrincipled(pgScenePrincipled[m.principled], at, p);
    return p;
}

// ---- Camera and film -------------------------------------------------------------------------

// The primary ray through film position `filmPosition` (pixels, (0, 0) top-left), as
// CameraRayGenerator::generate; tMax is unbounded.
CameraRay pgGenerateCameraRay(vec2 filmPosition) {
    return pgCameraRayThrough(pgScene.camera, filmPosition);
}

// One axis of FilterSampler::sample1D (see filter_shared.h for the Gaussian's accuracy).
float pgSampleFilterOffset1D(float u) {
    const uint type = kSceneFilterType <= PG_FILTER_GAUSSIAN ? kSceneFilterType
                                                              : pgScene.pixelFilter.type;
    if (type == PG_FILTER_BOX) return pgSampleBoxFilter1D(pgScene.pixelFilter.radius, u);
    if (type == PG_FILTER_TENT) return pgSampleTentFilter1D(pgScene.pixelFilter.radius, u);
    return pgSampleGaussianFilter1D(pgScene.pixelFilter, u);
}

// Offset of a camera sample from the pixel centre, in pixels (FilterSampler::sampleOffset).
vec2 pgSampleFilterOffset(vec2 u) {
    return vec2(pgSampleFilterOffset1D(u.x), pgSampleFilterOffset1D(u.y));
}

// Light sampling and evaluation (reads the buffers above, uses pgSurfaceAtBarycentrics).
#include "shaders/include/scene_lights.glsl"

#endif  // PG_SHADERS_INCLUDE_SCENE_ACCESS_GLSL
