// The direction sampling of one path vertex with guiding (paper Eq. 3 and Sec. 5):
//
//   p(wi | x, wo) = (1 - alpha) p_g(wi | x, wo) + alpha p_fs(wi | x, wo)
//
// combined by one-sample MIS, where p_g is the region's warped mixture (Eq. 31-32), optionally
// times the clamped cosine (Eq. 4 right) or a BSDF approximation (Eq. 5), and p_fs is BSDF
// importance sampling. Materials with a delta component first choose it with the BSDF's own
// selection probability P_delta ("Materials, Mirrors and Glass", Sec. 5); only the non-delta
// remainder is guided. The density of a non-delta direction is therefore
//
//   p(wi) = alpha * bsdfPdf(wi) + (1 - alpha) * (1 - P_delta) * p_g(wi)
//
// (bsdfPdf already includes the factor 1 - P_delta of choosing the non-delta components), and a
// delta direction keeps its discrete probability P_delta. Without a fitted distribution (or
// with guiding off) the sampler is plain BSDF sampling, bit-identical to the unguided tracer.
//
// Everything here is pure: no tracing, no field mutation.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "guiding/field.h"
#include "host/bsdf/bsdf.h"
#include "host/guiding_options.h"
#include "host/surface_interaction.h"

namespace pg {

// The two-lobe BSDF x cosine approximation of Sec. 5 for `params` seen from woLocal, in world
// space (frame: the shading frame). Returns false for materials the approximation does not
// cover (transmission, or no non-delta component), leaving `out` unspecified.
//   diffuse part: weight = diffuse albedo (times the coating's 1 - F for rough plastic), lobe
//                 around the normal on wo's side;
//   glossy part (rough conductor, rough plastic coating): weight = Fresnel-weighted specular
//                 albedo, mean = wo mirrored about the shading normal, kappa =
//                 ggxReflectionKappa(alpha).
bool approximateBsdf(const BsdfParams& params, const ShadingFrame& frame, glm::vec3 woLocal,
                     guiding::BsdfApproximation* out);

// Concentration of a vMF that approximates the distribution of mirror directions of a GGX
// surface with roughness alpha around the perfect reflection: half vectors spread with
// variance ~ alpha^2 / 2 per axis, reflection doubles angles (variance 2 alpha^2), and a vMF
// with kappa has variance 1 / kappa: kappa = 1 / (2 alpha^2), clamped to [0, 1e4].
float ggxReflectionKappa(float alpha);

// Builds the guiding distribution p_g of a vertex: the field's warped mixture at `position`
// times the product `product` asks for (Cosine and Bsdf only for reflection-only materials;
// transmissive ones get the plain mixture, whose support covers both hemispheres). Returns
// false when the field has no fitted mixture there or the BSDF has no non-delta component.
bool buildVertexGuidingDistribution(const guiding::Field& field, const glm::vec3& position,
                                    const BsdfParams& params, const ShadingFrame& frame,
                                    glm::vec3 woLocal, GuidingProduct product,
                                    guiding::GuidingDistribution* out);

// One sampled direction (BSDF conventions of bsdf.h: f without cosine; for a delta component
// f is the delta weight / |cos| and pdf its discrete probability).
struct VertexDirectionSample {
    glm::vec3 wi{0.0f};       // world space, unit
    glm::vec3 wiLocal{0.0f};  // shading frame
    Rgb f{0.0f};
    float pdf = 0.0f;         // density of Eq. 3 (non-delta) or discrete probability (delta)
    uint32_t flags = 0;       // BsdfFlags of what was sampled (Diffuse|Glossy for a guided one)
    float etaScale = 1.0f;    // (eta_o/eta_i)^2 of a refraction (Russian roulette)
    bool fromGuide = false;   // the direction was drawn from p_g
};

// The random numbers of one vertex's direction choice.
struct VertexDirectionRandom {
    float component = 0.0f;        // BSDF component choice (and the delta choice)
    glm::vec2 bsdf{0.0f};          // within the BSDF component
    float guideSelect = 0.0f;      // < 1 - alpha: use p_g
    glm::vec3 guide{0.0f};         // within p_g (GuidingDistribution::sample)
};

class VertexDirectionSampler {
public:
    // Plain BSDF sampling of `params` at a vertex with shading frame `frame`, seen from woLocal.
    VertexDirectionSampler(const BsdfParams& params, const ShadingFrame& frame, glm::vec3 woLocal);

    // Turns on Eq. 3 with guiding distribution `distribution` (must outlive the sampler) and
    // BSDF selection probability alpha in (0, 1]. Ignored for materials without a non-delta
    // component.
    void enableGuiding(const guiding::GuidingDistribution* distribution, float alpha);
    bool guided() const { return distribution_ != nullptr; }

    // Draws a direction; false when none is produced (the path ends).
    bool sample(const VertexDirectionRandom& random, VertexDirectionSample* out) const;

    // Density of Eq. 3 for a non-delta direction (world and shading-frame forms of the same
    // direction): what MIS against light sampling must use.
    float pdf(const glm::vec3& wiWorld, const glm::vec3& wiLocal) const;
    // The same given bsdfDensity = bsdfPdf(wiLocal) (from bsdfEvalPdf, which computes it with
    // the BSDF value).
    float pdfWithBsdfDensity(const glm::vec3& wiWorld, float bsdfDensity) const;

private:
    const BsdfParams& params_;
    const ShadingFrame& frame_;
    glm::vec3 woLocal_;
    const guiding::GuidingDistribution* distribution_ = nullptr;
    float alpha_ = 1.0f;
    float deltaProbability_ = 0.0f;
};

}  // namespace pg
