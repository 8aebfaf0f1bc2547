// Shared helpers of the BSDF tests: parameter sets for every material, directions from
// angles, a fixed-seed random number source.
#pragma once

#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>
#include <random>
#include <string>

#include "host/bsdf/bsdf.h"

namespace pg::test {

inline constexpr float kTestPi = 3.14159265358979323846f;

// Unit direction with polar angle theta (from +z) and azimuth phi.
inline glm::vec3 directionFromAngles(float theta, float phi) {
    return glm::vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                     std::cos(theta));
}

// Unit direction from cos(theta) and phi.
inline glm::vec3 directionFromCosine(float cosTheta, float phi) {
    const float sinTheta = std::sqrt(std::max(0.0f, 1.0f - cosTheta * cosTheta));
    return glm::vec3(sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta);
}

// Deterministic uniform numbers in [0, 1).
class TestRandom {
public:
    explicit TestRandom(uint64_t seed) : engine_(seed) {}
    float uniform() {
        // 24 random mantissa bits: exactly representable, strictly below 1.
        return float(engine_() >> 40) * (1.0f / 16777216.0f);
    }
    glm::vec2 uniform2() {
        const float a = uniform();
        return glm::vec2(a, uniform());
    }

private:
    std::mt19937_64 engine_;
};

inline BsdfParams diffuseParams(Rgb reflectance) {
    BsdfParams p;
    p.type = MaterialType::Diffuse;
    p.reflectance = reflectance;
    return p;
}

// Gold-like conductor (RGB eta, k of Au) unless given.
inline BsdfParams conductorParams(bool rough, float alphaU, float alphaV,
                                  Rgb eta = Rgb(0.143f, 0.374f, 1.442f),
                                  Rgb k = Rgb(3.983f, 2.385f, 1.603f)) {
    BsdfParams p;
    p.type = rough ? MaterialType::RoughConductor : MaterialType::Conductor;
    p.eta = eta;
    p.k = k;
    p.alphaU = alphaU;
    p.alphaV = alphaV;
    return p;
}

inline BsdfParams dielectricParams(MaterialType type, float eta, float alphaU = 0.1f,
                                   float alphaV = 0.1f) {
    BsdfParams p;
    p.type = type;
    p.eta1 = eta;
    p.alphaU = alphaU;
    p.alphaV = alphaV;
    return p;
}

inline BsdfParams plasticParams(bool rough, Rgb reflectance, float eta, float alpha = 0.1f,
                                bool nonlinear = false) {
    BsdfParams p;
    p.type = rough ? MaterialType::RoughPlastic : MaterialType::Plastic;
    p.reflectance = reflectance;
    p.eta1 = eta;
    p.alphaU = alpha;
    p.alphaV = alpha;
    p.nonlinear = nonlinear;
    return p;
}

// Mitsuba 0.6's difftrans with the given transmittance.
inline BsdfParams diffuseTransmitterParams(Rgb transmittance) {
    BsdfParams p;
    p.type = MaterialType::DiffuseTransmitter;
    p.specularTransmittance = transmittance;
    return p;
}

// Mitsuba 0.6's phong (diffuse 0.5, specular 0.2 unless given).
inline BsdfParams phongParams(float exponent, Rgb diffuse = Rgb(0.5f), Rgb specular = Rgb(0.2f)) {
    BsdfParams p;
    p.type = MaterialType::Phong;
    p.exponent = exponent;
    p.reflectance = diffuse;
    p.specularReflectance = specular;
    return p;
}

// Mitsuba 0.6's ward.
inline BsdfParams wardParams(WardVariant variant, float alphaU, float alphaV,
                             Rgb diffuse = Rgb(0.5f), Rgb specular = Rgb(0.2f)) {
    BsdfParams p;
    p.type = MaterialType::Ward;
    p.wardVariant = variant;
    p.alphaU = alphaU;
    p.alphaV = alphaV;
    p.reflectance = diffuse;
    p.specularReflectance = specular;
    return p;
}

// The same material with the Beckmann distribution (the helpers above make GGX).
inline BsdfParams beckmann(BsdfParams p) {
    p.distribution = MicrofacetDistribution::Beckmann;
    return p;
}

// `p` under a dielectric layer of relative IOR eta absorbing `absorption` (sigmaA * thickness),
// smooth or rough (alpha, Beckmann as Mitsuba's roughcoating defaults), as resolveBsdfParams
// makes it.
inline BsdfParams coated(BsdfParams p, CoatingType type, float eta, Rgb absorption = Rgb(0.0f),
                         float alpha = 0.1f) {
    p.coating = type;
    p.coatingEta = eta;
    p.coatingAbsorption = absorption;
    p.coatingSpecular = Rgb(1.0f);
    const Rgb through = glm::exp(-2.0f * absorption);
    p.coatingSpecularWeight = 1.0f / ((through.x + through.y + through.z) / 3.0f + 1.0f);
    p.coatingAlpha = alpha;
    p.coatingDistribution = MicrofacetDistribution::Beckmann;
    return p;
}

inline bool isFiniteRgb(Rgb c) {
    return std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z);
}

// Monte Carlo estimate of the directional albedo E[f |cos| / pdf] over bsdfSample, with every
// refraction's weight multiplied by etaScale (the "importance" view in which a lossless
// interface conserves energy). Failed samples count as zero.
inline Rgb estimateAlbedo(const BsdfParams& params, glm::vec3 wo, int sampleCount, uint64_t seed,
                          bool applyEtaScale = true) {
    TestRandom random(seed);
    double sum[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < sampleCount; ++i) {
        const float uc = random.uniform();
        const glm::vec2 u = random.uniform2();
        BsdfSample s;
        if (!bsdfSample(params, wo, uc, u, &s)) continue;
        Rgb w = s.f * (std::abs(s.wi.z) / s.pdf);
        if (applyEtaScale) w *= s.etaScale;
        for (int c = 0; c < 3; ++c) sum[c] += double(w[c]);
    }
    return Rgb(float(sum[0] / sampleCount), float(sum[1] / sampleCount),
               float(sum[2] / sampleCount));
}

}  // namespace pg::test
