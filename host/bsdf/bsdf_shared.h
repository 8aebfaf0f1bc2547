// Conversions between the CPU path's BSDF types (host/bsdf/bsdf.h) and the shared ones the
// BSDF math is written in (shaders/shared/bsdf_params.h, shaders/shared/bsdf/dispatch.h): plain
// member copies, so that the CPU path evaluates exactly the code the shaders run.
#pragma once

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

inline pg_shared::BsdfParams toSharedBsdfParams(const BsdfParams& params) {
    pg_shared::BsdfParams shared;
    shared.type = uint32_t(params.type);
    shared.twoSided = params.twoSided;
    shared.reflectance = params.reflectance;
    shared.specularReflectance = params.specularReflectance;
    shared.specularTransmittance = params.specularTransmittance;
    shared.eta = params.eta;
    shared.k = params.k;
    shared.eta1 = params.eta1;
    shared.alphaU = params.alphaU;
    shared.alphaV = params.alphaV;
    shared.distribution = uint32_t(params.distribution);
    shared.exponent = params.exponent;
    shared.variant = uint32_t(params.wardVariant);
    shared.nonlinear = params.nonlinear;
    shared.coating = uint32_t(params.coating);
    shared.coatingEta = params.coatingEta;
    shared.coatingAbsorption = params.coatingAbsorption;
    shared.coatingSpecular = params.coatingSpecular;
    shared.coatingSpecularWeight = params.coatingSpecularWeight;
    shared.coatingAlpha = params.coatingAlpha;
    shared.coatingDistribution = uint32_t(params.coatingDistribution);
    shared.principled = params.principled;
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
