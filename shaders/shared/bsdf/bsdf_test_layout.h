// Layout of the BSDF consistency test (shaders/tests/bsdf_eval.comp,
// tests/vulkan/bsdf_consistency_test.cpp): one BsdfTestCase in, one BsdfTestResult out per
// invocation, scalar buffers (a vec3 after a float starts at the next 4 bytes, as glm::vec3 does
// in C++; the static_asserts pin it). The rough-coating table sits at its scene binding
// PG_BINDING_ROUGH_COATING_TABLE (shaders/shared/bsdf_layout.h).
#ifndef PG_SHADERS_SHARED_BSDF_BSDF_TEST_LAYOUT_H
#define PG_SHADERS_SHARED_BSDF_BSDF_TEST_LAYOUT_H

#include "shaders/shared/bsdf_params.h"
#include "shaders/shared/common_subset.h"

#define PG_BSDF_TEST_CASES_BINDING 0    // readonly BsdfTestCase[]
#define PG_BSDF_TEST_RESULTS_BINDING 1  // writeonly BsdfTestResult[]
#define PG_BSDF_TEST_WORKGROUP_SIZE 64

PG_SHARED_BEGIN

// A material (the members of BsdfParams; bools as 0 / 1) and the arguments of one evaluation.
struct BsdfTestCase {
    uint type;       // PG_MATERIAL_*
    uint twoSided;   // 0 or 1
    uint nonlinear;  // 0 or 1
    float eta1;
    vec3 reflectance;
    vec3 specularReflectance;
    vec3 specularTransmittance;
    vec3 eta;
    vec3 k;
    float alphaU;
    float alphaV;
    vec3 wo;
    vec3 wi;            // for eval and pdf
    vec2 u;             // for sample
    float uComponent;   // for sample
    uint distribution;  // PG_MICROFACET_*
    float exponent;     // Phong
    uint variant;       // Ward: PG_WARD_*
    uint coating;       // PG_COATING_* and the coating's fields of BsdfParams
    float coatingEta;
    vec3 coatingAbsorption;
    vec3 coatingSpecular;
    float coatingSpecularWeight;
    float coatingAlpha;
    uint coatingDistribution;
    PrincipledParams principled;  // PG_MATERIAL_PRINCIPLED
};

// What the shader computed: pgBsdfEval / pgBsdfPdf at (wo, wi), pgBsdfSample(wo, uComponent,
// u) (the sample's members are 0 when it failed), pgBsdfFlags, pgBsdfDeltaSelectionProbability
// at wo, pgBsdfAlbedo and pgBsdfRoughness, and the fused pgBsdfEvalPdf at (wo, wi).
struct BsdfTestResult {
    vec3 f;
    float pdf;
    vec3 sampleWi;
    float samplePdf;
    vec3 sampleF;
    float sampleEtaScale;
    uint sampleProduced;  // 0 or 1
    uint sampleFlags;
    uint flags;
    float deltaProbability;
    vec3 albedo;
    float roughnessX;
    float roughnessY;
    vec3 fusedF;      // pgBsdfEvalPdf's value
    float fusedPdf;   // and its density
};

struct BsdfTestPush {
    uint count;
};

PG_SHARED_END

#ifdef __cplusplus
#include <cstddef>
static_assert(sizeof(pg_shared::BsdfTestCase) == 176 + 64);
static_assert(offsetof(pg_shared::BsdfTestCase, principled) == 176);
static_assert(offsetof(pg_shared::BsdfTestCase, coatingAbsorption) == 140);
static_assert(offsetof(pg_shared::BsdfTestCase, reflectance) == 16);
static_assert(offsetof(pg_shared::BsdfTestCase, alphaU) == 76);
static_assert(offsetof(pg_shared::BsdfTestCase, wo) == 84);
static_assert(offsetof(pg_shared::BsdfTestCase, u) == 108);
static_assert(offsetof(pg_shared::BsdfTestCase, uComponent) == 116);
static_assert(sizeof(pg_shared::BsdfTestResult) == 100);
static_assert(offsetof(pg_shared::BsdfTestResult, fusedF) == 84);
static_assert(offsetof(pg_shared::BsdfTestResult, fusedPdf) == 96);
static_assert(offsetof(pg_shared::BsdfTestResult, sampleWi) == 16);
static_assert(offsetof(pg_shared::BsdfTestResult, sampleF) == 32);
static_assert(offsetof(pg_shared::BsdfTestResult, sampleProduced) == 48);
static_assert(offsetof(pg_shared::BsdfTestResult, albedo) == 64);
static_assert(offsetof(pg_shared::BsdfTestResult, roughnessY) == 80);
static_assert(sizeof(pg_shared::BsdfTestPush) == 4);
#endif

#endif  // PG_SHADERS_SHARED_BSDF_BSDF_TEST_LAYOUT_H
