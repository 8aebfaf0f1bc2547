// Shader-vs-CPU consistency of the BSDFs: the compute shader shaders/tests/bsdf_eval.comp runs
// the shared BSDF code (shaders/shared/bsdf/dispatch.h, compiled as GLSL) on random cases of
// every material, and the results must match the CPU path's bsdf.h functions (the same source
// compiled as C++): eval, pdf, sample (f, pdf, etaScale) within 1e-4 relative or 1e-6 absolute,
// the sampled direction within 1e-4, the same sample success, sampled flags, material flags and
// delta-selection probability. The worst case per material is printed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "host/bsdf/bsdf.h"
#include "shaders/shared/bsdf/principled.h"
#include "host/bsdf/bsdf_components.h"
#include "host/bsdf/rough_coating_tables.h"
#include "host/vulkan/command_stream.h"
#include "host/vulkan/compute_pipeline.h"
#include "host/vulkan/descriptor_set.h"
#include "host/vulkan/vulkan_buffer.h"
#include "shaders/shared/bsdf/bsdf_test_layout.h"
#include "shaders/shared/bsdf_layout.h"
#include "tests/vulkan/vulkan_test_support.h"

namespace pg::vk {
namespace {

using pg_shared::BsdfTestCase;
using pg_shared::BsdfTestPush;
using pg_shared::BsdfTestResult;

constexpr int kCasesPerMaterial = 2048;
constexpr float kRelativeTolerance = 1e-4f;
constexpr float kAbsoluteTolerance = 1e-6f;
constexpr float kDirectionTolerance = 1e-4f;

struct NamedMaterial {
    std::string name;
    BsdfParams params;
};

BsdfParams material(MaterialType type, float alphaU = 0.1f, float alphaV = 0.1f, float eta1 = 1.5f) {
    BsdfParams p;
    p.type = type;
    p.reflectance = Rgb(0.8f, 0.45f, 0.1f);
    p.specularReflectance = Rgb(0.9f, 1.0f, 0.7f);
    p.specularTransmittance = Rgb(1.0f, 0.8f, 0.95f);
    p.eta = Rgb(0.143f, 0.374f, 1.442f);  // gold
    p.k = Rgb(3.983f, 2.385f, 1.603f);
    p.eta1 = eta1;
    p.alphaU = alphaU;
    p.alphaV = alphaV;
    return p;
}

// Every material type with ordinary and extreme parameters, each one-sided and two-sided.
std::vector<NamedMaterial> testMaterials() {
    std::vector<NamedMaterial> all;
    all.push_back({"diffuse", material(MaterialType::Diffuse)});
    all.push_back({"difftrans", material(MaterialType::DiffuseTransmitter)});
    for (float exponent : {0.0f, 30.0f, 5000.0f}) {
        BsdfParams phong = material(MaterialType::Phong);
        phong.exponent = exponent;
        all.push_back({"phong_" + std::to_string(int(exponent)), phong});
    }
    for (WardVariant variant : {WardVariant::Original, WardVariant::Duer, WardVariant::Balanced}) {
        BsdfParams ward = material(MaterialType::Ward, 0.05f, 0.3f);
        ward.wardVariant = variant;
        all.push_back({"ward_" + std::to_string(int(variant)), ward});
    }
    all.push_back({"conductor", material(MaterialType::Conductor)});
    BsdfParams perfectMirror = material(MaterialType::Conductor);
    perfectMirror.eta = Rgb(0.0f);
    perfectMirror.k = Rgb(1.0f, 0.0f, 5.0f);  // k = 0, eta = 0: the perfect-reflector limit
    all.push_back({"conductor_eta0", perfectMirror});
    all.push_back({"roughconductor_0.3", material(MaterialType::RoughConductor, 0.3f, 0.3f)});
    all.push_back({"roughconductor_aniso", material(MaterialType::RoughConductor, 0.05f, 0.6f)});
    all.push_back({"roughconductor_tiny", material(MaterialType::RoughConductor, 1e-6f, 1e-4f)});
    all.push_back({"roughconductor_huge", material(MaterialType::RoughConductor, 3.0f, 1e4f)});
    all.push_back({"dielectric_1.5", material(MaterialType::Dielectric, 0.1f, 0.1f, 1.5f)});
    all.push_back({"dielectric_0.66", material(MaterialType::Dielectric, 0.1f, 0.1f, 0.66f)});
    all.push_back({"thindielectric_1.5", material(MaterialType::ThinDielectric, 0.1f, 0.1f, 1.5f)});
    all.push_back({"thindielectric_0.8", material(MaterialType::ThinDielectric, 0.1f, 0.1f, 0.8f)});
    all.push_back({"roughdielectric_1.5", material(MaterialType::RoughDielectric, 0.2f, 0.2f, 1.5f)});
    all.push_back(
        {"roughdielectric_aniso", material(MaterialType::RoughDielectric, 0.05f, 0.5f, 1.33f)});
    all.push_back({"roughdielectric_0.7", material(MaterialType::RoughDielectric, 0.3f, 0.1f, 0.7f)});
    all.push_back(
        {"roughdielectric_tiny", material(MaterialType::RoughDielectric, 1e-4f, 1e-4f, 1.5f)});
    all.push_back({"roughdielectric_huge", material(MaterialType::RoughDielectric, 3.0f, 30.0f, 1.5f)});
    all.push_back({"roughdielectric_matched",
                   material(MaterialType::RoughDielectric, 0.2f, 0.2f, 1.00005f)});
    all.push_back({"roughdielectric_eta1", material(MaterialType::RoughDielectric, 0.2f, 0.2f, 1.0f)});
    all.push_back({"plastic_1.5", material(MaterialType::Plastic, 0.1f, 0.1f, 1.5f)});
    BsdfParams nonlinearPlastic = material(MaterialType::Plastic, 0.1f, 0.1f, 1.33f);
    nonlinearPlastic.nonlinear = true;
    all.push_back({"plastic_nonlinear", nonlinearPlastic});
    all.push_back({"roughplastic_0.1", material(MaterialType::RoughPlastic, 0.1f, 0.1f, 1.5f)});
    BsdfParams nonlinearRoughPlastic = material(MaterialType::RoughPlastic, 0.3f, 0.3f, 2.0f);
    nonlinearRoughPlastic.nonlinear = true;
    all.push_back({"roughplastic_nonlinear", nonlinearRoughPlastic});
    all.push_back({"roughplastic_aniso", material(MaterialType::RoughPlastic, 0.05f, 0.4f, 1.5f)});
    all.push_back({"roughplastic_tiny", material(MaterialType::RoughPlastic, 1e-4f, 1e-4f, 1.5f)});
    all.push_back({"roughplastic_huge", material(MaterialType::RoughPlastic, 2.0f, 8.0f, 3.5f)});
    all.push_back({"roughplastic_0.8", material(MaterialType::RoughPlastic, 0.2f, 0.2f, 0.8f)});
    // The rough materials once more with the Beckmann distribution (its erf-based masking and
    // Newton-inverted visible-slope sampler).
    for (const char* name : {"roughconductor_0.3", "roughconductor_aniso", "roughconductor_tiny",
                             "roughconductor_huge", "roughdielectric_1.5", "roughdielectric_0.7",
                             "roughdielectric_huge", "roughplastic_0.1", "roughplastic_aniso",
                             "roughplastic_nonlinear"}) {
        for (size_t i = 0; i < all.size(); ++i) {
            if (all[i].name != name) continue;
            NamedMaterial beckmann = all[i];
            beckmann.name += "_beckmann";
            beckmann.params.distribution = MicrofacetDistribution::Beckmann;
            all.push_back(beckmann);
            break;
        }
    }
    // Coatings (smooth and rough, clear and absorbing, over delta, diffuse, glossy and layered
    // materials; an IOR below 1 for total internal reflection).
    auto coated = [](BsdfParams p, CoatingType type, float eta, Rgb absorption, float alpha,
                     MicrofacetDistribution distribution) {
        p.coating = type;
        p.coatingEta = eta;
        p.coatingAbsorption = absorption;
        p.coatingSpecular = Rgb(0.9f, 1.0f, 0.8f);
        p.coatingSpecularWeight = 0.4f;
        p.coatingAlpha = alpha;
        p.coatingDistribution = distribution;
        return p;
    };
    const auto beckmannDistribution = MicrofacetDistribution::Beckmann;
    all.push_back({"coating_conductor", coated(material(MaterialType::Conductor), CoatingType::Smooth,
                                               1.7f, Rgb(0.1f, 0.3f, 0.6f), 0.1f, beckmannDistribution)});
    all.push_back({"coating_diffuse", coated(material(MaterialType::Diffuse), CoatingType::Smooth,
                                             1.5f, Rgb(0.0f), 0.1f, beckmannDistribution)});
    all.push_back({"coating_roughconductor",
                   coated(material(MaterialType::RoughConductor, 0.3f, 0.3f), CoatingType::Smooth,
                          0.8f, Rgb(0.2f), 0.1f, beckmannDistribution)});
    all.push_back({"roughcoating_plastic",
                   coated(material(MaterialType::Plastic), CoatingType::Rough, 1.5f, Rgb(0.1f),
                          0.2f, beckmannDistribution)});
    all.push_back({"roughcoating_ward_ggx",
                   coated(material(MaterialType::Ward, 0.05f, 0.3f), CoatingType::Rough, 1.33f,
                          Rgb(0.0f), 0.05f, MicrofacetDistribution::Ggx)});
    // Mitsuba 3's principled: defaults, every lobe, transmission, eta < 1, anisotropy, rates.
    auto principled = [](Rgb base, pg_shared::PrincipledParams q, float eta, float anisotropic) {
        BsdfParams p;
        p.type = MaterialType::Principled;
        p.reflectance = base;
        p.eta1 = eta;
        p.principled = q;
        const glm::vec2 alphas = pg_shared::pgPrincipledAlphas(q.roughness, anisotropic);
        p.alphaU = alphas.x;
        p.alphaV = alphas.y;
        return p;
    };
    all.push_back({"principled_defaults",
                   principled(Rgb(0.5f), {0.5f, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 0, 0, 1, 1}, 1.5f, 0.0f)});
    all.push_back({"principled_all_lobes",
                   principled(Rgb(1.0f, 0.6f, 0.3f), {0.2f, 0.7f, 0.4f, 0.4f, 0.3f, 0.2f, 0.3f, 0.6f, 0.3f, 1, 1, 1, 0, 0, 1, 1},
                              1.49f, 0.5f)});
    all.push_back({"principled_glass",
                   principled(Rgb(0.9f), {0.3f, 0, 0.95f, 0, 0, 0, 0, 0, 0, 0.5f, 2, 1, 0, 0, 1, 1}, 1.5f, 0.0f)});
    all.push_back({"principled_eta_below_one",
                   principled(Rgb(0.6f, 0.2f, 0.8f), {0.6f, 0.3f, 0.5f, 0.8f, 0.9f, 1.0f, 0.7f, 1.0f, 0.6f, 2, 1, 3, 0, 0, 1, 1},
                              0.8f, 0.9f)});
    // (Not smoother: at alpha 0.001, the floor of both lobes, lavapipe's sin, cos and pow move a
    // sampled direction enough to change its density by more than the sampled tolerance; the
    // direct quantities there agree within it.)
    all.push_back({"principled_glossy",
                   principled(Rgb(0.3f), {0.15f, 1.0f, 0, 0, 0, 0, 0, 0.5f, 0.6f, 1, 1, 1, 0, 0, 1, 1}, 1.5f, 0.0f)});
    // Mitsuba 3's principledthin: defaults, every lobe with anisotropy, a glassy sheet with
    // uneven rates, eta below one, diffuse transmission alone.
    auto thin = [](Rgb base, pg_shared::PrincipledParams q, float eta) {
        BsdfParams p;
        p.type = MaterialType::PrincipledThin;
        p.reflectance = base;
        p.eta1 = eta;
        p.principled = q;
        const glm::vec2 alphas = pg_shared::pgPrincipledAlphas(q.roughness, q.anisotropic);
        p.alphaU = alphas.x;
        p.alphaV = alphas.y;
        return p;
    };
    all.push_back({"principledthin_defaults",
                   thin(Rgb(0.5f), {0.5f, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 0, 0, 1, 1}, 1.5f)});
    all.push_back({"principledthin_all_lobes",
                   thin(Rgb(0.9f, 0.5f, 0.2f),
                        {0.3f, 0, 0.6f, 0.4f, 0.5f, 0.3f, 0.4f, 0, 0, 1, 1, 1, 0.5f, 0.35f, 1, 1}, 1.33f)});
    all.push_back({"principledthin_glass",
                   thin(Rgb(0.8f), {0.2f, 0, 0.95f, 0, 0, 0, 0, 0, 0, 0.5f, 2, 1, 0, 0.2f, 1, 3}, 1.5f)});
    all.push_back({"principledthin_eta_below_one",
                   thin(Rgb(0.3f, 0.7f, 0.6f),
                        {0.6f, 0, 0.5f, 0.8f, 0.2f, 0.9f, 0.7f, 0, 0, 2, 1, 1, 0.9f, 0.6f, 3, 0.5f}, 0.8f)});
    all.push_back({"principledthin_diffuse_transmission",
                   thin(Rgb(0.7f, 0.4f, 0.9f), {0.4f, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 0, 1.0f, 1, 1}, 1.5f)});
    std::vector<NamedMaterial> withTwoSided;
    for (NamedMaterial m : all) {
        withTwoSided.push_back(m);
        m.params.twoSided = true;
        m.name += "_twosided";
        withTwoSided.push_back(m);
    }
    return withTwoSided;
}

// Random arguments: directions on both hemispheres, with grazing ones (|z| < 1e-3, some exactly
// +-0) and directions near the mirror and refracted directions of wo, where the lobes peak.
class CaseGenerator {
public:
    explicit CaseGenerator(uint64_t seed) : engine_(seed) {}

    float uniform() { return float(engine_() >> 40) * (1.0f / 16777216.0f); }

    glm::vec3 sphere() {
        const float z = 1.0f - 2.0f * uniform();
        return onCircle(z);
    }
    glm::vec3 grazing() {
        const float choice = uniform();
        float z = (2.0f * uniform() - 1.0f) * 1e-3f;
        if (choice < 0.1f) z = 0.0f;
        else if (choice < 0.2f) z = -0.0f;
        return onCircle(z);
    }
    // Normalised w + a random offset of length 10^[-4, -0.5].
    glm::vec3 near(glm::vec3 w) {
        const float scale = std::pow(10.0f, -4.0f + 3.5f * uniform());
        return glm::normalize(w + scale * sphere());
    }

    BsdfTestCase next(const BsdfParams& params) {
        const float kind = uniform();
        glm::vec3 wo, wi;
        if (kind < 0.4f) {
            wo = sphere();
            wi = sphere();
        } else if (kind < 0.55f) {
            wo = grazing();
            wi = sphere();
        } else if (kind < 0.7f) {
            wo = sphere();
            wi = grazing();
        } else if (kind < 0.85f) {
            wo = sphere();
            wi = near(glm::vec3(-wo.x, -wo.y, wo.z));
        } else {
            wo = sphere();
            wi = near(refracted(wo, params.eta1));
        }
        BsdfTestCase c{};
        c.type = uint32_t(params.type);
        c.twoSided = params.twoSided ? 1u : 0u;
        c.nonlinear = params.nonlinear ? 1u : 0u;
        c.eta1 = params.eta1;
        c.reflectance = params.reflectance;
        c.specularReflectance = params.specularReflectance;
        c.specularTransmittance = params.specularTransmittance;
        c.eta = params.eta;
        c.k = params.k;
        c.alphaU = params.alphaU;
        c.alphaV = params.alphaV;
        c.distribution = uint32_t(params.distribution);
        c.exponent = params.exponent;
        c.variant = uint32_t(params.wardVariant);
        c.coating = uint32_t(params.coating);
        c.coatingEta = params.coatingEta;
        c.coatingAbsorption = params.coatingAbsorption;
        c.coatingSpecular = params.coatingSpecular;
        c.coatingSpecularWeight = params.coatingSpecularWeight;
        c.coatingAlpha = params.coatingAlpha;
        c.coatingDistribution = uint32_t(params.coatingDistribution);
        c.principled = params.principled;
        c.wo = wo;
        c.wi = wi;
        c.uComponent = uniform();
        const float u0 = uniform();
        c.u = glm::vec2(u0, uniform());
        return c;
    }

private:
    glm::vec3 onCircle(float z) {
        const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
        const float phi = 6.2831853f * uniform();
        return glm::vec3(r * std::cos(phi), r * std::sin(phi), z);
    }
    // Refraction of wo through the shading normal (or -wo under total internal reflection).
    static glm::vec3 refracted(glm::vec3 wo, float eta) {
        const float etap = wo.z > 0.0f ? eta : 1.0f / eta;
        const float sin2 = (1.0f - wo.z * wo.z) / (etap * etap);
        if (sin2 >= 1.0f) return -wo;
        const float cosT = std::sqrt(1.0f - sin2);
        return glm::vec3(-wo.x / etap, -wo.y / etap, wo.z > 0.0f ? -cosT : cosT);
    }

    std::mt19937_64 engine_;
};

// What the CPU computes for a case, in the shader's result layout.
BsdfTestResult cpuResult(const BsdfParams& params, const BsdfTestCase& c) {
    BsdfTestResult r{};
    r.f = bsdfEval(params, c.wo, c.wi);
    r.pdf = bsdfPdf(params, c.wo, c.wi);
    float fusedPdf = 0.0f;
    const Rgb fused = bsdfEvalPdf(params, c.wo, c.wi, &fusedPdf);
    r.fusedF = glm::vec3(fused.x, fused.y, fused.z);
    r.fusedPdf = fusedPdf;
    BsdfSample s;
    if (bsdfSample(params, c.wo, c.uComponent, c.u, &s)) {
        r.sampleProduced = 1;
        r.sampleWi = s.wi;
        r.sampleF = s.f;
        r.samplePdf = s.pdf;
        r.sampleFlags = s.flags;
        r.sampleEtaScale = s.etaScale;
    }
    r.flags = bsdfFlags(params);
    r.deltaProbability = bsdfDeltaSelectionProbability(params, c.wo);
    r.albedo = bsdfAlbedo(params);
    const MicrofacetRoughness roughness = bsdfRoughness(params);
    r.roughnessX = roughness.alphaX;
    r.roughnessY = roughness.alphaY;
    return r;
}

// Agreement of one group of quantities (the direct ones: eval, pdf, flags, delta probability,
// albedo, roughness at given arguments; or those of the sample) over one material's cases.
struct Agreement {
    double worstScore = 0.0;     // difference / allowed difference: <= 1 passes
    double worstRelative = 0.0;  // |a - b| / max(|a|, |b|) where |a - b| > 1e-6
    std::string worstWhat;       // quantity and case of worstScore
};

// Everything compared for one material.
struct MaterialAgreement {
    Agreement direct;
    Agreement sampled;
    double worstDirection = 0.0;  // |wi_gpu - wi_cpu| of samples both sides produced
    int discreteMismatches = 0;   // sample success, sampled flags, material flags
    std::string firstMismatch;
    int produced = 0;             // samples produced on both sides
};

std::string describeCase(size_t index, const BsdfTestCase& c) {
    char text[256];
    std::snprintf(text, sizeof(text),
                  "case %zu: wo (%.9g, %.9g, %.9g) wi (%.9g, %.9g, %.9g) uc %.9g u (%.9g, %.9g)",
                  index, c.wo.x, c.wo.y, c.wo.z, c.wi.x, c.wi.y, c.wi.z, c.uComponent, c.u.x,
                  c.u.y);
    return text;
}

// Compares one value: allowed is 1e-4 relative or 1e-6 absolute, plus `allowance` (the part of
// a sampled value's difference that the sampled direction's difference explains).
void compareValue(const char* what, float gpu, float cpu, double allowance, size_t index,
                  const BsdfTestCase& c, Agreement* agreement) {
    double score;
    if (!std::isfinite(gpu) || !std::isfinite(cpu)) {
        score = (std::isnan(gpu) && std::isnan(cpu)) || gpu == cpu ? 0.0 : INFINITY;
    } else {
        const double difference = std::abs(double(gpu) - double(cpu));
        const double magnitude = std::max(std::abs(double(gpu)), std::abs(double(cpu)));
        score = difference / (std::max(double(kRelativeTolerance) * magnitude,
                                       double(kAbsoluteTolerance)) +
                              allowance);
        if (difference > kAbsoluteTolerance)
            agreement->worstRelative = std::max(agreement->worstRelative, difference / magnitude);
    }
    if (score > agreement->worstScore) {
        agreement->worstScore = score;
        char text[160];
        std::snprintf(text, sizeof(text), "%s gpu %.9g cpu %.9g, ", what, gpu, cpu);
        agreement->worstWhat = text + describeCase(index, c);
    }
}

void compareRgb(const char* what, glm::vec3 gpu, glm::vec3 cpu, glm::dvec3 allowance,
                size_t index, const BsdfTestCase& c, Agreement* agreement) {
    for (int channel = 0; channel < 3; ++channel)
        compareValue(what, gpu[channel], cpu[channel], allowance[channel], index, c, agreement);
}

void compareDiscrete(const char* what, uint32_t gpu, uint32_t cpu, size_t index,
                     const BsdfTestCase& c, MaterialAgreement* agreement) {
    if (gpu == cpu) return;
    if (agreement->discreteMismatches++ == 0)
        agreement->firstMismatch = std::string(what) + " gpu " + std::to_string(gpu) + " cpu " +
                                   std::to_string(cpu) + ", " + describeCase(index, c);
}

// How fast the CPU sample's f, pdf and etaScale change with its direction: the largest
// |change| / |wi change| over perturbations of u by +-2^-20 that keep the sampled component.
// The shader's cos/sin (and the compiler's rounding) move the sampled direction by a few ulps;
// near a near-delta lobe's peak or the horizon that moves f and pdf by far more than 1e-4
// relative (D of alpha = 1e-4 changes by ~4/alpha per unit of wm; Malley's z = sqrt(1 - r^2)
// loses digits near the horizon). Those slopes times the measured direction difference are
// what the sample's values may differ by on top of the 1e-4.
struct SampleSlopes {
    glm::dvec3 f{0.0};
    double pdf = 0.0;
    double etaScale = 0.0;
};

SampleSlopes sampleSlopes(const BsdfParams& params, const BsdfTestCase& c, const BsdfSample& at) {
    SampleSlopes slopes;
    constexpr float kStep = 1.0f / 1048576.0f;
    const glm::vec2 steps[4] = {{kStep, 0.0f}, {-kStep, 0.0f}, {0.0f, kStep}, {0.0f, -kStep}};
    for (glm::vec2 step : steps) {
        const glm::vec2 u = glm::clamp(c.u + step, glm::vec2(0.0f), glm::vec2(0.99999994f));
        BsdfSample moved;
        if (!bsdfSample(params, c.wo, c.uComponent, u, &moved) || moved.flags != at.flags) continue;
        const double distance = glm::length(glm::dvec3(moved.wi) - glm::dvec3(at.wi));
        if (!(distance > 0.0)) continue;
        slopes.f = glm::max(slopes.f, glm::abs(glm::dvec3(moved.f) - glm::dvec3(at.f)) / distance);
        slopes.pdf = std::max(slopes.pdf, std::abs(double(moved.pdf) - double(at.pdf)) / distance);
        slopes.etaScale = std::max(
            slopes.etaScale, std::abs(double(moved.etaScale) - double(at.etaScale)) / distance);
    }
    return slopes;
}

MaterialAgreement compareResults(const std::vector<BsdfTestCase>& cases,
                                 const std::vector<BsdfTestResult>& gpuResults,
                                 const BsdfParams& params, size_t first, size_t count) {
    MaterialAgreement agreement;
    const glm::dvec3 none(0.0);
    for (size_t i = first; i < first + count; ++i) {
        const BsdfTestCase& c = cases[i];
        const BsdfTestResult& gpu = gpuResults[i];
        const BsdfTestResult cpu = cpuResult(params, c);
        Agreement& direct = agreement.direct;
        compareRgb("eval", gpu.f, cpu.f, none, i, c, &direct);
        compareValue("pdf", gpu.pdf, cpu.pdf, 0.0, i, c, &direct);
        compareRgb("fused eval", gpu.fusedF, cpu.f, none, i, c, &direct);
        compareValue("fused pdf", gpu.fusedPdf, cpu.pdf, 0.0, i, c, &direct);
        compareDiscrete("flags", gpu.flags, cpu.flags, i, c, &agreement);
        compareValue("deltaProbability", gpu.deltaProbability, cpu.deltaProbability, 0.0, i, c,
                     &direct);
        compareRgb("albedo", gpu.albedo, cpu.albedo, none, i, c, &direct);
        compareValue("roughnessX", gpu.roughnessX, cpu.roughnessX, 0.0, i, c, &direct);
        compareValue("roughnessY", gpu.roughnessY, cpu.roughnessY, 0.0, i, c, &direct);
        compareDiscrete("sampleProduced", gpu.sampleProduced, cpu.sampleProduced, i, c,
                        &agreement);
        if (!gpu.sampleProduced || !cpu.sampleProduced) continue;
        ++agreement.produced;
        compareDiscrete("sampleFlags", gpu.sampleFlags, cpu.sampleFlags, i, c, &agreement);
        const double direction = glm::length(glm::dvec3(gpu.sampleWi) - glm::dvec3(cpu.sampleWi));
        agreement.worstDirection = std::max(agreement.worstDirection, direction);
        BsdfSample cpuSample;
        cpuSample.wi = cpu.sampleWi;
        cpuSample.f = cpu.sampleF;
        cpuSample.pdf = cpu.samplePdf;
        cpuSample.flags = cpu.sampleFlags;
        cpuSample.etaScale = cpu.sampleEtaScale;
        const SampleSlopes slopes = sampleSlopes(params, c, cpuSample);
        Agreement& sampled = agreement.sampled;
        compareRgb("sample.f", gpu.sampleF, cpu.sampleF, slopes.f * direction, i, c, &sampled);
        compareValue("sample.pdf", gpu.samplePdf, cpu.samplePdf, slopes.pdf * direction, i, c,
                     &sampled);
        compareValue("sample.etaScale", gpu.sampleEtaScale, cpu.sampleEtaScale,
                     slopes.etaScale * direction, i, c, &sampled);
    }
    return agreement;
}

class BsdfConsistencyTest : public test::VulkanTest {};

TEST_F(BsdfConsistencyTest, ShaderMatchesCpuForEveryMaterial) {
    const std::vector<NamedMaterial> materials = testMaterials();
    std::vector<BsdfTestCase> cases;
    CaseGenerator generator(20240611);
    for (const NamedMaterial& m : materials)
        for (int i = 0; i < kCasesPerMaterial; ++i) cases.push_back(generator.next(m.params));
    const uint32_t count = uint32_t(cases.size());

    ComputePipelineDescription description;
    description.shader = "tests/bsdf_eval.comp";
    description.bindings = {{PG_BSDF_TEST_CASES_BINDING, DescriptorKind::StorageBuffer},
                            {PG_BSDF_TEST_RESULTS_BINDING, DescriptorKind::StorageBuffer},
                            {PG_BINDING_ROUGH_COATING_TABLE, DescriptorKind::StorageBuffer}};
    description.pushConstantSize = sizeof(BsdfTestPush);
    ComputePipeline pipeline(context(), description);

    const std::span<const float> table = roughCoatingTableData();
    ASSERT_EQ(table.size(), size_t(PG_ROUGH_COATING_TABLE_SIZE));
    constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    VulkanBuffer caseBuffer(context(), cases.size() * sizeof(BsdfTestCase), kStorage,
                            VulkanMemoryKind::HostUpload);
    VulkanBuffer resultBuffer(context(), cases.size() * sizeof(BsdfTestResult), kStorage,
                              VulkanMemoryKind::HostReadback);
    VulkanBuffer tableBuffer(context(), table.size_bytes(), kStorage, VulkanMemoryKind::DeviceLocal);
    caseBuffer.uploadValues<BsdfTestCase>(cases);
    tableBuffer.uploadValues<float>(table);
    DescriptorSet set(pipeline);
    set.bindBuffer(PG_BSDF_TEST_CASES_BINDING, caseBuffer)
        .bindBuffer(PG_BSDF_TEST_RESULTS_BINDING, resultBuffer)
        .bindBuffer(PG_BINDING_ROUGH_COATING_TABLE, tableBuffer);
    CommandStream stream(context());
    stream.dispatch(pipeline, set, BsdfTestPush{count},
                    (count + PG_BSDF_TEST_WORKGROUP_SIZE - 1) / PG_BSDF_TEST_WORKGROUP_SIZE);
    stream.submitAndWait();
    const std::vector<BsdfTestResult> gpuResults =
        resultBuffer.downloadValues<BsdfTestResult>(cases.size());

    // Per material: worst relative difference of the direct quantities and of the sampled ones,
    // the sampled ones' worst score (1 = at the tolerance, direction-explained part included),
    // the worst sampled-direction distance, and the worst case.
    std::printf("%-32s %9s %9s %9s %9s %9s %7s  %s\n", "material", "rel", "score", "samp-rel",
                "samp-score", "direction", "samples", "worst sampled case");
    for (size_t m = 0; m < materials.size(); ++m) {
        SCOPED_TRACE(materials[m].name);
        const MaterialAgreement agreement =
            compareResults(cases, gpuResults, materials[m].params, m * kCasesPerMaterial,
                           kCasesPerMaterial);
        std::printf("%-32s %9.2g %9.2g %9.2g %9.2g %9.2g %7d  %s\n", materials[m].name.c_str(),
                    agreement.direct.worstRelative, agreement.direct.worstScore,
                    agreement.sampled.worstRelative, agreement.sampled.worstScore,
                    agreement.worstDirection, agreement.produced,
                    agreement.sampled.worstWhat.c_str());
        EXPECT_LE(agreement.direct.worstScore, 1.0) << agreement.direct.worstWhat;
        // Beckmann's sampled values and directions get twice the allowance: its visible-slope
        // inversion is ill-conditioned in float near the largest visible slope (the CDF's
        // derivative vanishes there, so one ulp of the CDF near 1 moves the slope by
        // ~sqrt(ulp)), and lavapipe's exp in that CDF differs from libm's by up to 30 ulp
        // (worst measured: score 1.01 at a grazing wo and u = 0.99997, direction 1.5e-4 at
        // alpha 3 x 30; every direct quantity keeps the plain tolerance).
        const bool beckmann = materials[m].params.distribution == MicrofacetDistribution::Beckmann &&
                              isRoughMaterial(materials[m].params.type);
        EXPECT_LE(agreement.sampled.worstScore, beckmann ? 2.0 : 1.0) << agreement.sampled.worstWhat;
        EXPECT_LE(agreement.worstDirection, beckmann ? 2.0f * kDirectionTolerance : kDirectionTolerance);
        EXPECT_EQ(agreement.discreteMismatches, 0) << agreement.firstMismatch;
        EXPECT_GT(agreement.produced, kCasesPerMaterial / 200) << "too few samples to compare";
    }
}

}  // namespace
}  // namespace pg::vk
