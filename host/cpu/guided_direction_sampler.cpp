#include "host/cpu/guided_direction_sampler.h"

#include <algorithm>
#include <cmath>

#include "host/bsdf/bsdf_components.h"
#include "host/bsdf/bsdf_math.h"
#include "host/bsdf/bsdf_shared.h"
#include "host/bsdf/fresnel.h"
#include "shaders/shared/guided_vertex_shared.h"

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


}  // namespace

float ggxReflectionKappa(float alpha) { return pg_shared::pgGgxReflectionKappa(alpha); }

bool approximateBsdf(const BsdfParams& params, const ShadingFrame& frame, glm::vec3 woLocal,
                     guiding::BsdfApproximation* out) {
    // Written once for both backends (shaders/shared/guided_vertex_shared.h).
    pg_shared::ShadingFrame sharedFrame;
    sharedFrame.s = frame.s;
    sharedFrame.t = frame.t;
    sharedFrame.n = frame.n;
    pg_shared::PgBsdfApproximation shared;
    if (!pg_shared::pgApproximateBsdf(toSharedBsdfParams(params), sharedFrame, woLocal, shared))
        return false;
    out->normal = shared.normal;
    out->diffuseWeight = shared.diffuseWeight;
    out->glossy = guiding::VMFLobe{shared.glossyMean, shared.glossyKappa, shared.glossyWeight};
    return true;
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
    return pdfWithBsdfDensity(wiWorld, bsdfPdf(params_, woLocal_, wiLocal));
}

float VertexDirectionSampler::pdfWithBsdfDensity(const glm::vec3& wiWorld, float bsdfDensity) const {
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
        // bsdf.pdf is bsdfPdf(wi): Eq. 3 adds the guide's share, a delta component keeps its
        // discrete probability.
        out->pdf = (bsdf.flags & BsdfFlags::Specular) != 0 ? bsdf.pdf
                                                           : pdfWithBsdfDensity(out->wi, bsdf.pdf);
        return out->pdf > 0.0f && std::isfinite(out->pdf);
    }

    const glm::vec3 wi = distribution_->sample(random.guide);
    if (!isFiniteVector(wi)) return false;
    out->wi = wi;
    out->wiLocal = frame_.toLocal(wi);
    out->fromGuide = true;
    float bsdfDensity = 0.0f;
    out->f = bsdfEvalPdf(params_, woLocal_, out->wiLocal, &bsdfDensity);
    out->pdf = pdfWithBsdfDensity(out->wi, bsdfDensity);
    // A direction on the far side of a reflection-only surface stays a (zero-valued) reflection.
    const bool transmission =
        out->wiLocal.z * woLocal_.z < 0.0f && !reflectionOnly(params_);
    out->flags = (transmission ? BsdfFlags::Transmission : BsdfFlags::Reflection) |
                 (bsdfFlags(params_) & (BsdfFlags::Diffuse | BsdfFlags::Glossy));
    out->etaScale = 1.0f;
    if (transmission && (params_.type == MaterialType::RoughDielectric ||
                         params_.type == MaterialType::Principled)) {
        const float etap = woLocal_.z > 0.0f ? params_.eta1 : 1.0f / params_.eta1;
        out->etaScale = etap * etap;
    }
    return out->pdf > 0.0f && std::isfinite(out->pdf);
}

}  // namespace pg
