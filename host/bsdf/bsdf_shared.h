// Conversions between the CPU path's BSDF types (host/bsdf/bsdf.h) and the shared ones the
// BSDF math is written in (shaders/shared/bsdf_params.h, shaders/shared/bsdf/dispatch.h): plain
// copies, so that the CPU path evaluates exactly the code the shaders run.
#pragma once

#include <cstddef>
#include <cstring>
#include <type_traits>

#include "host/bsdf/bsdf.h"
#include "shaders/shared/bsdf_params.h"

namespace pg {

static_assert(uint32_t(MaterialType::Diffuse) == PG_MATERIAL_DIFFUSE);
static_assert(uint32_t(MaterialType::Conductor) == PG_MATERIAL_CONDUCTOR);
static_assert(uint32_t(MaterialType::RoughConductor) == PG_MATERIAL_ROUGH_CONDUCTOR);
static_assert(uint32_t(MaterialType::Dielectric) == PG_MATERIAL_DIELECTRIC);
static_assert(uint32_t(MaterialType::ThinDielectric) == PG_MATERIAL_THIN_DIELECTRIC);
static_assert(uint32_t(MaterialType::RoughDielectric) == PG_MATERIAL_ROUGH_DIELECTRIC);
static_assert(uint32_t(MaterialType::Plastic) == PG_MATERIAL_PLASTIC);
static_assert(uint32_t(MaterialType::RoughPlastic) == PG_MATERIAL_ROUGH_PLASTIC);
static_assert(uint32_t(MaterialType::DiffuseTransmitter) == PG_MATERIAL_DIFFUSE_TRANSMITTER);
static_assert(uint32_t(MaterialType::Phong) == PG_MATERIAL_PHONG);
static_assert(uint32_t(MaterialType::Ward) == PG_MATERIAL_WARD);
static_assert(uint32_t(MaterialType::Blend) == PG_MATERIAL_BLEND);
static_assert(uint32_t(MaterialType::Principled) == PG_MATERIAL_PRINCIPLED);
static_assert(uint32_t(MaterialType::PrincipledThin) == PG_MATERIAL_PRINCIPLED_THIN);
static_assert(uint32_t(kMaterialTypeCount) == PG_MATERIAL_TYPE_COUNT);
static_assert(uint32_t(CoatingType::None) == PG_COATING_NONE);
static_assert(uint32_t(CoatingType::Smooth) == PG_COATING_SMOOTH);
static_assert(uint32_t(CoatingType::Rough) == PG_COATING_ROUGH);
static_assert(uint32_t(WardVariant::Original) == PG_WARD_ORIGINAL);
static_assert(uint32_t(WardVariant::Duer) == PG_WARD_DUER);
static_assert(uint32_t(WardVariant::Balanced) == PG_WARD_BALANCED);
static_assert(BsdfFlags::Reflection == PG_BSDF_REFLECTION);
static_assert(BsdfFlags::Transmission == PG_BSDF_TRANSMISSION);
static_assert(BsdfFlags::Diffuse == PG_BSDF_DIFFUSE);
static_assert(BsdfFlags::Glossy == PG_BSDF_GLOSSY);
static_assert(BsdfFlags::Specular == PG_BSDF_SPECULAR);

// The two BsdfParams have the same members in the same order with the same types (the enums
// are uint32_t holding the PG_* values asserted above), so the conversion copies the struct
// whole. (Member by member, the copy's narrow stores were read back at once by the shared
// functions' by-value parameter with wide loads, which cannot be forwarded from them: perf put
// 2.2% of a guided render pass of a diffuse scene in bsdfDeltaSelectionProbability, which
// returns 0 there.)
static_assert(sizeof(BsdfParams) == sizeof(pg_shared::BsdfParams));
static_assert(std::is_standard_layout_v<BsdfParams> &&
              std::is_standard_layout_v<pg_shared::BsdfParams>);
#define PG_SAME_OFFSET(host, shared) \
    static_assert(offsetof(BsdfParams, host) == offsetof(pg_shared::BsdfParams, shared))
PG_SAME_OFFSET(type, type);
PG_SAME_OFFSET(twoSided, twoSided);
PG_SAME_OFFSET(reflectance, reflectance);
PG_SAME_OFFSET(specularReflectance, specularReflectance);
PG_SAME_OFFSET(specularTransmittance, specularTransmittance);
PG_SAME_OFFSET(eta, eta);
PG_SAME_OFFSET(k, k);
PG_SAME_OFFSET(eta1, eta1);
PG_SAME_OFFSET(alphaU, alphaU);
PG_SAME_OFFSET(alphaV, alphaV);
PG_SAME_OFFSET(distribution, distribution);
PG_SAME_OFFSET(exponent, exponent);
PG_SAME_OFFSET(wardVariant, variant);
PG_SAME_OFFSET(nonlinear, nonlinear);
PG_SAME_OFFSET(coating, coating);
PG_SAME_OFFSET(coatingEta, coatingEta);
PG_SAME_OFFSET(coatingAbsorption, coatingAbsorption);
PG_SAME_OFFSET(coatingSpecular, coatingSpecular);
PG_SAME_OFFSET(coatingSpecularWeight, coatingSpecularWeight);
PG_SAME_OFFSET(coatingAlpha, coatingAlpha);
PG_SAME_OFFSET(coatingDistribution, coatingDistribution);
PG_SAME_OFFSET(principled, principled);
#undef PG_SAME_OFFSET

inline pg_shared::BsdfParams toSharedBsdfParams(const BsdfParams& params) {
    pg_shared::BsdfParams shared;
    std::memcpy(&shared, &params, sizeof shared);
    return shared;
}

inline BsdfSample fromSharedBsdfSample(const pg_shared::BsdfSample& shared) {
    BsdfSample sample;
    sample.wi = shared.wi;
    sample.f = shared.f;
    sample.pdf = shared.pdf;
    sample.flags = shared.flags;
    sample.etaScale = shared.etaScale;
    return sample;
}

}  // namespace pg
