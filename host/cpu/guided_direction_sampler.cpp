#include "host/cpu/guided_direction_sampler.h"

#include <algorithm>
#include <cmath>

#include "host/bsdf/bsdf_components.h"
#include "host/bsdf/bsdf_math.h"
#include "host/bsdf/fresnel.h"

namespace pg {
namespace {

bool reflectionOnly(const BsdfParams& params) {
    return (bsdfFlags(params) & BsdfFlags::Transmission) == 0;
}

bool hasNonDeltaComponent(const BsdfParams& params) {
    return (bsdfFlags(params) & (BsdfFlags::Diffuse | BsdfFlags::Glossy)) != 0;
}

// The normal on the side wo lies (two-sided materials seen from below sample below).
glm::vec3 normalOnOutgoingSide(const ShadingFrame& frame, glm::vec3 woLocal) {
    return woLocal.z < 0.0f ? -frame.n : frame.n;
}

float positiveMean(Rgb value) { return std::max(channelMean(value), 0.0f); }

}  // namespace

float ggxReflectionKappa(float alpha) {
    const float a = std::max(alpha, kMinGgxAlpha);
    return std::min(1.0f / (2.0f * a * a), 1e4f);
}

bool approximateBsdf(const BsdfParams& params, const ShadingFrame& frame, glm::vec3 woLocal,
                     guiding::BsdfApproximation* out) {
    if (!reflectionOnly(params) || !hasNonDeltaComponent(params)) return false;
    const glm::vec3 normal = normalOnOutgoingSide(frame, woLocal);
    const float cosThetaO = std::min(std::abs(woLocal.z), 1.0f);
    // wo mirrored about the shading normal, in world space.
    const glm::vec3 mirror =
        frame.toWorld(glm::vec3(-woLocal.x, -woLocal.y, woLocal.z));
    out->normal = normal;
    out->diffuseWeight = 0.0f;
    out->glossy = guiding::VMFLobe{mirror, 0.0f, 0.0f};
    const GgxRoughness roughness = bsdfRoughness(params);
    const float alpha = std::sqrt(roughness.alphaX * roughness.alphaY);
    switch (params.type) {
        case MaterialType::Diffuse:
        case MaterialType::Plastic:  // the delta coating is chosen before guiding
            out->diffuseWeight = std::max(positiveMean(params.reflectance), 1e-3f);
            return true;
        case MaterialType::RoughConductor:
            out->glossy.kappa = ggxReflectionKappa(alpha);
            out->glossy.weight = 1.0f;
            return true;
        case MaterialType::RoughPlastic: {
            const float fresnel = fresnelDielectric(cosThetaO, params.eta1);
            out->diffuseWeight = (1.0f - fresnel) * positiveMean(params.reflectance);
            out->glossy.kappa = ggxReflectionKappa(alpha);
            out->glossy.weight = fresnel * positiveMean(params.specularReflectance);
            if (!(out->diffuseWeight + out->glossy.weight > 0.0f)) out->diffuseWeight = 1.0f;
            return true;
        }
        case MaterialType::Conductor:
        case MaterialType::Dielectric:
        case MaterialType::ThinDielectric:
        case MaterialType::RoughDielectric:
            return false;
    }
    return false;
}

bool buildVertexGuidingDistribution(const guiding::Field& field, const glm::vec3& position,
                                    const BsdfParams& params, const ShadingFrame& frame,
                                    glm::vec3 woLocal, GuidingProduct product,
                                    guiding::GuidingDistribution* out) {
    if (!hasNonDeltaComponent(params)) return false;
    if (!field.findDistribution(position, *out)) return false;
    if (!reflectionOnly(params) || product == GuidingProduct::Radiance) return true;
    if (product == GuidingProduct::Bsdf) {
        guiding::BsdfApproximation approximation;
        if (approximateBsdf(params, frame, woLocal, &approximation)) {
            out->applyBsdfProduct(approximation);
            return true;
        }
    }
    out->applyCosineProduct(normalOnOutgoingSide(frame, woLocal));
    return true;
}

VertexDirectionSampler::VertexDirectionSampler(const BsdfParams& params, const ShadingFrame& frame,
                                               glm::vec3 woLocal)
    : params_(params), frame_(frame), woLocal_(woLocal) {}

void VertexDirectionSampler::enableGuiding(const guiding::GuidingDistribution* distribution,
                                           float alpha) {
    if (distribution == nullptr || !hasNonDeltaComponent(params_)) return;
    deltaProbability_ = bsdfDeltaSelectionProbability(params_, woLocal_);
    if (!(deltaProbability_ < 1.0f)) return;
    distribution_ = distribution;
    alpha_ = std::clamp(alpha, 0.0f, 1.0f);
}

float VertexDirectionSampler::pdf(const glm::vec3& wiWorld, const glm::vec3& wiLocal) const {
    const float bsdfDensity = bsdfPdf(params_, woLocal_, wiLocal);
    if (distribution_ == nullptr) return bsdfDensity;
    return alpha_ * bsdfDensity +
           (1.0f - alpha_) * (1.0f - deltaProbability_) * distribution_->pdf(wiWorld);
}

bool VertexDirectionSampler::sample(const VertexDirectionRandom& random,
                                    VertexDirectionSample* out) const {
    const bool useGuide = distribution_ != nullptr && random.component >= deltaProbability_ &&
                          random.guideSelect >= alpha_;
    if (!useGuide) {
        BsdfSample bsdf;
        if (!bsdfSample(params_, woLocal_, random.component, random.bsdf, &bsdf)) return false;
        out->wiLocal = bsdf.wi;
        out->wi = glm::normalize(frame_.toWorld(bsdf.wi));
        out->f = bsdf.f;
        out->flags = bsdf.flags;
        out->etaScale = bsdf.etaScale;
        out->fromGuide = false;
        if ((bsdf.flags & BsdfFlags::Specular) != 0 || distribution_ == nullptr) {
            out->pdf = bsdf.pdf;
        } else {
            // bsdf.pdf is bsdfPdf(wi); add the guide's share of Eq. 3.
            out->pdf = alpha_ * bsdf.pdf +
                       (1.0f - alpha_) * (1.0f - deltaProbability_) * distribution_->pdf(out->wi);
        }
        return out->pdf > 0.0f && std::isfinite(out->pdf);
    }

    const glm::vec3 wi = distribution_->sample(random.guide);
    if (!isFiniteVector(wi)) return false;
    out->wi = wi;
    out->wiLocal = frame_.toLocal(wi);
    out->fromGuide = true;
    out->f = bsdfEval(params_, woLocal_, out->wiLocal);
    out->pdf = pdf(out->wi, out->wiLocal);
    // A direction on the far side of a reflection-only surface stays a (zero-valued) reflection.
    const bool transmission =
        out->wiLocal.z * woLocal_.z < 0.0f && !reflectionOnly(params_);
    out->flags = (transmission ? BsdfFlags::Transmission : BsdfFlags::Reflection) |
                 (bsdfFlags(params_) & (BsdfFlags::Diffuse | BsdfFlags::Glossy));
    out->etaScale = 1.0f;
    if (transmission && params_.type == MaterialType::RoughDielectric) {
        const float etap = woLocal_.z > 0.0f ? params_.eta1 : 1.0f / params_.eta1;
        out->etaScale = etap * etap;
    }
    return out->pdf > 0.0f && std::isfinite(out->pdf);
}

}  // namespace pg
