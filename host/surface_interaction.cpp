#include "host/surface_interaction.h"

#include <utility>

#include "scenes/instances.h"
#include "shaders/shared/blend_shared.h"
#include "shaders/shared/normal_map_shared.h"
#include "shaders/shared/opacity_mask_shared.h"
#include "shaders/shared/surface_shared.h"

namespace pg {
namespace {

// A triangle's corners as the world sees them: positions, normals and uvs of the mesh's
// vertices, carried by the instance when there is one (instancePoint, instanceNormal: the bits
// flattenInstances writes), corners 1 and 2 swapped for a mirroring instance (the winding its
// flattened copy has).
struct WorldTriangle {
    glm::vec3 p[3];
    glm::vec3 n[3]{glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f)};
    glm::vec2 uv[3]{glm::vec2(0.0f), glm::vec2(0.0f), glm::vec2(0.0f)};
    bool hasNormals = false;
    bool hasUvs = false;
    bool swapped = false;  // corners 1 and 2 exchanged (barycentrics b1, b2 likewise)
    // Bound on how far the instance's rounding moves the corners from where Embree, which
    // intersects the group's own triangle with the ray taken into group space, sees them.
    glm::vec3 placementError{0.0f};
};

WorldTriangle worldTriangle(const Scene& scene, uint32_t meshIndex, uint32_t triangleIndex,
                            int32_t instanceIndex) {
    const Mesh& mesh = scene.meshes[meshIndex];
    const glm::uvec3 corners = mesh.triangles[triangleIndex];
    WorldTriangle triangle;
    triangle.hasNormals = !mesh.normals.empty();
    triangle.hasUvs = !mesh.uvs.empty();
    for (int c = 0; c < 3; ++c) {
        triangle.p[c] = mesh.positions[corners[c]];
        if (triangle.hasNormals) triangle.n[c] = mesh.normals[corners[c]];
        if (triangle.hasUvs) triangle.uv[c] = mesh.uvs[corners[c]];
    }
    if (instanceIndex == kNone) return triangle;
    const Instance& instance = scene.instances[size_t(instanceIndex)];
    // pbrt-v4's bound for a transformed point, gamma(3) (|M| |p| + |t|) per axis, taken at the
    // largest corner and doubled: once for the corners' transform here, once for Embree's of
    // the ray into group space.
    const glm::mat3 absLinear(glm::abs(glm::vec3(instance.toWorld[0])),
                              glm::abs(glm::vec3(instance.toWorld[1])),
                              glm::abs(glm::vec3(instance.toWorld[2])));
    const glm::vec3 largest = glm::max(glm::abs(triangle.p[0]),
                                       glm::max(glm::abs(triangle.p[1]), glm::abs(triangle.p[2])));
    triangle.placementError =
        2.0f * errorGamma(3) * (absLinear * largest + glm::abs(glm::vec3(instance.toWorld[3])));
    for (int c = 0; c < 3; ++c) {
        triangle.p[c] = instancePoint(instance, triangle.p[c]);
        if (triangle.hasNormals) triangle.n[c] = instanceNormal(instance, triangle.n[c]);
    }
    if (instance.mirrors) {
        std::swap(triangle.p[1], triangle.p[2]);
        std::swap(triangle.n[1], triangle.n[2]);
        std::swap(triangle.uv[1], triangle.uv[2]);
        triangle.swapped = true;
    }
    return triangle;
}

}  // namespace

SurfaceInteraction surfaceAtBarycentrics(const Scene& scene, uint32_t meshIndex,
                                         uint32_t triangleIndex, float b1, float b2,
                                         int32_t instanceIndex) {
    pg_shared::SurfaceInteraction shared;
    glm::vec3 placementError(0.0f);
    if (instanceIndex == kNone) {
        // A world-space mesh: its vertices as they are (no copies on the integrator's hot path).
        const Mesh& mesh = scene.meshes[meshIndex];
        const glm::uvec3 corners = mesh.triangles[triangleIndex];
        const bool hasNormals = !mesh.normals.empty();
        const bool hasUvs = !mesh.uvs.empty();
        const glm::vec3 noNormal(0.0f);
        const glm::vec2 noUv(0.0f);
        shared = pg_shared::pgInterpolateSurface(
            mesh.positions[corners.x], mesh.positions[corners.y], mesh.positions[corners.z],
            hasNormals, hasNormals ? mesh.normals[corners.x] : noNormal,
            hasNormals ? mesh.normals[corners.y] : noNormal,
            hasNormals ? mesh.normals[corners.z] : noNormal, hasUvs,
            hasUvs ? mesh.uvs[corners.x] : noUv, hasUvs ? mesh.uvs[corners.y] : noUv,
            hasUvs ? mesh.uvs[corners.z] : noUv, b1, b2);
    } else {
        const WorldTriangle t = worldTriangle(scene, meshIndex, triangleIndex, instanceIndex);
        const float w1 = t.swapped ? b2 : b1, w2 = t.swapped ? b1 : b2;
        shared = pg_shared::pgInterpolateSurface(t.p[0], t.p[1], t.p[2], t.hasNormals, t.n[0],
                                                 t.n[1], t.n[2], t.hasUvs, t.uv[0], t.uv[1],
                                                 t.uv[2], w1, w2);
        placementError = t.placementError;
    }

    SurfaceInteraction si;
    si.meshIndex = meshIndex;
    si.triangleIndex = triangleIndex;
    si.instanceIndex = instanceIndex;
    si.position.point = shared.position.point;
    si.position.error = shared.position.error + placementError;
    si.geometricNormal = shared.geometricNormal;
    si.shadingNormal = shared.shadingNormal;
    si.uv = shared.uv;
    si.barycentric = glm::vec2(b1, b2);
    return si;
}

void triangleUvDerivatives(const Scene& scene, uint32_t meshIndex, uint32_t triangleIndex,
                           int32_t instanceIndex, glm::vec3* dpdu, glm::vec3* dpdv) {
    const WorldTriangle t = worldTriangle(scene, meshIndex, triangleIndex, instanceIndex);
    pg_shared::pgTriangleUvDerivatives(t.p[0], t.p[1], t.p[2], t.hasUvs, t.uv[0], t.uv[1], t.uv[2],
                                       *dpdu, *dpdv);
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
    triangleUvDerivatives(scene, si.meshIndex, si.triangleIndex, si.instanceIndex, &dpdu, &dpdv);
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
