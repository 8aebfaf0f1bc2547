// bsdf.h on top of the shared BSDF code (shaders/shared/bsdf/dispatch.h), which the compute
// shaders run too: the CPU path converts its parameters and calls the very same functions.
#include "host/bsdf/bsdf.h"
#include "host/bsdf/bsdf_components.h"
#include "host/bsdf/bsdf_shared.h"
#include "shaders/shared/bsdf/dispatch.h"

namespace pg {

uint32_t bsdfFlags(const BsdfParams& params) {
    return pg_shared::pgBsdfFlags(toSharedBsdfParams(params));
}

Rgb bsdfEval(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi) {
    return pg_shared::pgBsdfEval(toSharedBsdfParams(params), wo, wi);
}

float bsdfPdf(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi) {
    return pg_shared::pgBsdfPdf(toSharedBsdfParams(params), wo, wi);
}

Rgb bsdfEvalPdf(const BsdfParams& params, glm::vec3 wo, glm::vec3 wi, float* pdf) {
    return pg_shared::pgBsdfEvalPdf(toSharedBsdfParams(params), wo, wi, *pdf);
}

bool bsdfSample(const BsdfParams& params, glm::vec3 wo, float uComponent, glm::vec2 u,
                BsdfSample* out) {
    pg_shared::BsdfSample sample;
    if (!pg_shared::pgBsdfSample(toSharedBsdfParams(params), wo, uComponent, u, sample))
        return false;
    *out = fromSharedBsdfSample(sample);
    return true;
}

float bsdfDeltaSelectionProbability(const BsdfParams& params, glm::vec3 wo) {
    return pg_shared::pgBsdfDeltaSelectionProbability(toSharedBsdfParams(params), wo);
}

Rgb bsdfAlbedo(const BsdfParams& params) {
    return pg_shared::pgBsdfAlbedo(toSharedBsdfParams(params));
}

float plasticSpecularProbability(const BsdfParams& params, float cosThetaO) {
    return pg_shared::pgPlasticSpecularProbability(toSharedBsdfParams(params), cosThetaO);
}

MicrofacetRoughness bsdfRoughness(const BsdfParams& params) {
    return pg_shared::pgBsdfRoughness(toSharedBsdfParams(params));
}

}  // namespace pg
