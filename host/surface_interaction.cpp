#include "host/surface_interaction.h"

#include "shaders/shared/normal_map_shared.h"
#include "shaders/shared/blend_shared.h"
#include "shaders/shared/opacity_mask_shared.h"
#include "shaders/shared/surface_shared.h"

namespace pg {

SurfaceInteraction surfaceAtBarycentrics(const Scene& scene, uint32_t meshIndex,
                                         uint32_t triangleIndex, float b1, float b2) {
    const Mesh& mesh = scene.meshes[meshIndex];
    const glm::uvec3 triangle = mesh.triangles[triangleIndex];
    const bool hasNormals = !mesh.normals.empty();
    const bool hasUvs = !mesh.uvs.empty();
    const glm::vec3 noNormal(0.0f);
    const glm::vec2 noUv(0.0f);
    const pg_shared::SurfaceInteraction shared = pg_shared::pgInterpolateSurface(
        mesh.positions[triangle.x], mesh.positions[triangle.y], mesh.positions[triangle.z],
        hasNormals, hasNormals ? mesh.normals[triangle.x] : noNormal,
        hasNormals ? mesh.normals[triangle.y] : noNormal,
        hasNormals ? mesh.normals[triangle.z] : noNormal, hasUvs,
        hasUvs ? mesh.uvs[triangle.x] : noUv, hasUvs ? mesh.uvs[triangle.y] : noUv,
        hasUvs ? mesh.uvs[triangle.z] : noUv, b1, b2);

    SurfaceInteraction si;
    si.meshIndex = meshIndex;
    si.triangleIndex = triangleIndex;
    si.position.point = shared.position.point;
    si.position.error = shared.position.error;
    si.geometricNormal = shared.geometricNormal;
    si.shadingNormal = shared.shadingNormal;
    si.uv = shared.uv;
    si.barycentric = glm::vec2(b1, b2);
    return si;
}

void triangleUvDerivatives(const Scene& scene, uint32_t meshIndex, uint32_t triangleIndex,
                           glm::vec3* dpdu, glm::vec3* dpdv) {
    const Mesh& mesh = scene.meshes[meshIndex];
    const glm::uvec3 triangle = mesh.triangles[triangleIndex];
    const bool hasUvs = !mesh.uvs.empty();
    const glm::vec2 noUv(0.0f);
    pg_shared::pgTriangleUvDerivatives(mesh.positions[triangle.x], mesh.positions[triangle.y],
                                       mesh.positions[triangle.z], hasUvs,
                                       hasUvs ? mesh.uvs[triangle.x] : noUv,
                                       hasUvs ? mesh.uvs[triangle.y] : noUv,
                                       hasUvs ? mesh.uvs[triangle.z] : noUv, *dpdu, *dpdv);
}

float materialOpacity(const Scene& scene, const Material& material, const TextureLookup& at) {
    if (material.opacity == kNone) return 1.0f;
    return pg_shared::pgMaskOpacity(evalTexture(scene, material.opacity, at));
}

static_assert(kMaxBlendDepth == PG_MAX_BLEND_DEPTH);

const Material& blendedMaterial(const Scene& scene, const Material& material,
                                const TextureLookup& at, float u) {
    const Material* current = &material;
    for (int level = 0; level < kMaxBlendDepth && current->type == MaterialType::Blend; ++level) {
        const float weight = pg_shared::pgBlendWeight(evalTexture(scene, current->blendWeight, at),
                                                      current->blendWeightIsAverage);
        const bool second = pg_shared::pgBlendPicksSecond(weight, u);
        current = &scene.materials[size_t(current->blendMaterials[second ? 1 : 0])];
    }
    return *current;
}

ShadingFrame materialShadingFrame(const Scene& scene, const Material& material,
                                  const SurfaceInteraction& si) {
    const bool mapped = material.normalMap != kNone || material.bumpMap != kNone;
    if (!mapped && !isAnisotropic(material)) return ShadingFrame::fromNormal(si.shadingNormal);
    glm::vec3 dpdu, dpdv;
    triangleUvDerivatives(scene, si.meshIndex, si.triangleIndex, &dpdu, &dpdv);
    if (!mapped) return ShadingFrame::fromShared(pg_shared::pgTangentFrame(si.shadingNormal, dpdu));
    if (material.normalMap != kNone) {
        return ShadingFrame::fromShared(pg_shared::pgNormalMappedFrame(
            si.shadingNormal, dpdu, evalTexture(scene, material.normalMap, si.textureLookup())));
    }
    return ShadingFrame::fromShared(pg_shared::pgBumpMappedFrame(
        si.shadingNormal, si.geometricNormal, dpdu, dpdv,
        material.bumpScale * evalTextureLuminanceGradient(scene, material.bumpMap, si.uv)));
}

}  // namespace pg
