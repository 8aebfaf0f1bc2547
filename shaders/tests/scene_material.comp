// Scene consistency test (tests/vulkan/scene_consistency_test.cpp): a texture and a material at
// a uv (and at a point of a triangle, for mesh attributes), pgEvalTexture, pgResolveBsdfParams
// and pgBlendedMaterial (shaders/shared/scene_test_layout.h).
#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require

#include "shaders/include/scene_access.glsl"
#include "shaders/shared/scene_test_layout.h"

layout(local_size_x = SCENE_TEST_WORKGROUP_SIZE) in;
layout(push_constant, scalar) uniform Push {
    SceneTestPush push;
};
layout(set = 0, binding = SCENE_TEST_QUERIES_BINDING, scalar) readonly buffer Queries {
    SceneMaterialQuery queries[];
};
layout(set = 0, binding = SCENE_TEST_RESULTS_BINDING, scalar) writeonly buffer Results {
    SceneMaterialResult results[];
};

void main() {
    const uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) return;
    const SceneMaterialQuery q = queries[i];
    TextureLookup at = pgTextureLookupAtUv(q.uv);
    if (q.globalTriangle != PG_SCENE_NONE) {
        at.meshIndex = pgTriangleMesh(q.globalTriangle);
        at.triangleIndex = q.globalTriangle - pgSceneMeshes[at.meshIndex].firstTriangle;
        at.barycentric = q.barycentric;
    }
    const BsdfParams p = pgResolveBsdfParams(q.material, at);
    SceneMaterialResult r;
    r.texture = pgEvalTexture(q.texture, at);
    r.reflectance = p.reflectance;
    r.specularReflectance = p.specularReflectance;
    r.specularTransmittance = p.specularTransmittance;
    r.eta = p.eta;
    r.k = p.k;
    r.eta1 = p.eta1;
    r.alphaU = p.alphaU;
    r.alphaV = p.alphaV;
    r.type = p.type;
    r.flags = (p.twoSided ? SCENE_TEST_TWO_SIDED : 0u) | (p.nonlinear ? SCENE_TEST_NONLINEAR : 0u) |
              (p.distribution == PG_MICROFACET_BECKMANN ? SCENE_TEST_BECKMANN : 0u);
    r.exponent = p.exponent;
    r.variant = p.variant;
    r.blended = pgBlendedMaterial(q.material, at, q.pick);
    results[i] = r;
}
