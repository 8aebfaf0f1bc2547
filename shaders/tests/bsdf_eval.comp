// BSDF consistency test (tests/vulkan/bsdf_consistency_test.cpp): evaluates the shared BSDF code
// (shaders/shared/bsdf/dispatch.h, the very source the CPU path runs) for one test case per
// invocation. Including dispatch.h compiles every BSDF header as GLSL.
#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require

#include "shaders/include/bsdf_rough_coating_table.glsl"
#include "shaders/shared/bsdf/bsdf_test_layout.h"
#include "shaders/shared/bsdf/dispatch.h"

layout(local_size_x = PG_BSDF_TEST_WORKGROUP_SIZE) in;

layout(set = 0, binding = PG_BSDF_TEST_CASES_BINDING, scalar) readonly buffer Cases {
    BsdfTestCase cases[];
};
layout(set = 0, binding = PG_BSDF_TEST_RESULTS_BINDING, scalar) writeonly buffer Results {
    BsdfTestResult results[];
};

layout(push_constant, scalar) uniform Push {
    BsdfTestPush push;
};

// microfacet.h's hook: every distribution is compiled in.
bool pgMicrofacetDistributionEnabled(uint distribution) { return true; }
// material_dispatch.h's hook: every material is compiled in.
bool pgBsdfMaterialEnabled(uint type) { return true; }
// coating.h's hook: coatings are compiled in.
bool pgBsdfCoatingsEnabled() { return true; }

BsdfParams paramsOf(BsdfTestCase c) {
    BsdfParams p;
    p.type = c.type;
    p.twoSided = c.twoSided != 0u;
    p.reflectance = c.reflectance;
    p.specularReflectance = c.specularReflectance;
    p.specularTransmittance = c.specularTransmittance;
    p.eta = c.eta;
    p.k = c.k;
    p.eta1 = c.eta1;
    p.alphaU = c.alphaU;
    p.alphaV = c.alphaV;
    p.nonlinear = c.nonlinear != 0u;
    p.distribution = c.distribution;
    p.exponent = c.exponent;
    p.variant = c.variant;
    p.coating = c.coating;
    p.coatingEta = c.coatingEta;
    p.coatingAbsorption = c.coatingAbsorption;
    p.coatingSpecular = c.coatingSpecular;
    p.coatingSpecularWeight = c.coatingSpecularWeight;
    p.coatingAlpha = c.coatingAlpha;
    p.coatingDistribution = c.coatingDistribution;
    p.principled = c.principled;
    return p;
}

void main() {
    const uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) return;
    const BsdfTestCase c = cases[i];
    const BsdfParams p = paramsOf(c);
    BsdfTestResult r;
    r.f = pgBsdfEval(p, c.wo, c.wi);
    r.pdf = pgBsdfPdf(p, c.wo, c.wi);
    float fusedPdf = 0.0f;
    r.fusedF = pgBsdfEvalPdf(p, c.wo, c.wi, fusedPdf);
    r.fusedPdf = fusedPdf;
    BsdfSample s;
    const bool produced = pgBsdfSample(p, c.wo, c.uComponent, c.u, s);
    r.sampleProduced = produced ? 1u : 0u;
    r.sampleWi = produced ? s.wi : vec3(0.0f);
    r.sampleF = produced ? s.f : vec3(0.0f);
    r.samplePdf = produced ? s.pdf : 0.0f;
    r.sampleFlags = produced ? s.flags : 0u;
    r.sampleEtaScale = produced ? s.etaScale : 0.0f;
    r.flags = pgBsdfFlags(p);
    r.deltaProbability = pgBsdfDeltaSelectionProbability(p, c.wo);
    r.albedo = pgBsdfAlbedo(p);
    const MicrofacetRoughness roughness = pgBsdfRoughness(p);
    r.roughnessX = roughness.alphaX;
    r.roughnessY = roughness.alphaY;
    results[i] = r;
}
