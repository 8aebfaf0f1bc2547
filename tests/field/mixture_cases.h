// Random mixture cases for the tests that hold the shared mixture math (shaders/shared/
// vmm_shared.h, vmm_product_shared.h) to the library's scalar references: in C++
// (tests/field/vmm_shared_test.cpp) and on the device (tests/vulkan/guiding_consistency_test.cpp).
// A case is a parallax-aware mixture at a reference point, a query point, pdf directions, sample
// uniforms, a cosine normal and a BSDF approximation, drawn to cover the extremes: 0 to 32
// lobes, kappa 0 .. 2e7 (clamped at 1e7), distances 0, 1e-31, 1e-6 .. 1e6 and +inf, query
// points at, near and far from the reference point and exactly on a lobe's origin o_k,
// directions exactly on a warped mean and antipodal to it, near a mean at the lobe's width,
// and uniform. Deterministic for a seed.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <glm/glm.hpp>

#include "guiding/field_export.h"
#include "guiding/vmm.h"
#include "guiding/vmm_math.h"
#include "shaders/shared/guiding_test_layout.h"

namespace guiding::mixture_cases {

constexpr int kDirections = GUIDING_TEST_DIRECTIONS;
constexpr int kSamples = GUIDING_TEST_SAMPLES;

struct MixtureCase {
    VMFMixture mixture;  // lobes at the reference point, weights normalised
    glm::vec3 referencePoint{0.0f};
    glm::vec3 queryPoint{0.0f};
    bool valid = true;     // exported as a VALID region
    bool parallax = true;  // exported with parallax (warped where a distance is finite)
    std::array<glm::vec3, kDirections> directions{};
    std::array<glm::vec3, kSamples> uniforms{};
    glm::vec3 cosineNormal{0.0f, 0.0f, 1.0f};
    BsdfApproximation bsdf;
};

// The library's scalar results of one case: what the shared code must reproduce.
struct ReferenceResults {
    bool valid = false;
    VMFMixture warped, cosine, bsdf;
    std::array<float, kDirections> warpedPdf{}, cosinePdf{}, bsdfPdf{};
    std::array<glm::vec3, kSamples> warpedSamples{}, cosineSamples{}, bsdfSamples{};
};

class CaseRandom {
public:
    explicit CaseRandom(uint64_t seed) : engine_(seed) {}
    float uniform() { return std::uniform_real_distribution<float>(0.0f, 1.0f)(engine_); }
    int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(engine_); }
    bool chance(float p) { return uniform() < p; }
    float logUniform(float lo, float hi) {
        return std::exp(std::log(lo) + uniform() * (std::log(hi) - std::log(lo)));
    }
    glm::vec3 direction() {
        const float z = 1.0f - 2.0f * uniform();
        const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
        const float phi = 6.2831853f * uniform();
        return glm::normalize(glm::vec3(r * std::cos(phi), r * std::sin(phi), z));
    }
    template <class T>
    T pick(const std::vector<T>& values) { return values[integer(0, int(values.size()) - 1)]; }

private:
    std::mt19937_64 engine_;
};

inline float randomKappa(CaseRandom& random) {
    static const std::vector<float> special = {0.0f, 1e-7f, 1e-6f, 1e-3f, 0.5f, 1.0f,
                                               kClampedCosineKappa, 10.0f, 100.0f, 1e3f,
                                               1e4f, 1e5f, 1e6f, 1e7f, 2e7f};
    return random.chance(0.5f) ? random.pick(special) : random.logUniform(1e-7f, 2e7f);
}

inline float randomDistance(CaseRandom& random) {
    const float inf = std::numeric_limits<float>::infinity();
    static const std::vector<float> special = {0.0f, 1e-31f, 1e-6f, 1e-3f, 0.1f, 1.0f,
                                               10.0f, 1e3f, 1e6f, inf, inf};
    return random.chance(0.5f) ? random.pick(special) : random.logUniform(1e-6f, 1e6f);
}

// A unit direction at angle `angle` from unit `axis` (random azimuth).
inline glm::vec3 directionNear(CaseRandom& random, glm::vec3 axis, float angle) {
    glm::vec3 side = glm::cross(axis, random.direction());
    if (!(glm::dot(side, side) > 1e-12f)) side = glm::cross(axis, glm::vec3(1.0f, 0.0f, 0.0f));
    side = glm::normalize(side);
    return glm::normalize(axis * std::cos(angle) + side * std::sin(angle));
}

inline glm::vec3 laneMean(const VMFMixture& mixture, int k) {
    return glm::vec3(mixture.meanX[k], mixture.meanY[k], mixture.meanZ[k]);
}

// Whether a case's region is warped when loaded (the export's PARALLAX flag).
inline bool caseIsWarped(const MixtureCase& c) {
    if (!c.parallax) return false;
    for (int k = 0; k < c.mixture.lobeCount; ++k)
        if (std::isfinite(c.mixture.distance[k])) return true;
    return false;
}

inline VMFMixture warpedReference(const MixtureCase& c) {
    return caseIsWarped(c) ? warpMixtureScalar(c.mixture, c.referencePoint, c.queryPoint)
                           : c.mixture;
}

inline MixtureCase makeMixtureCase(CaseRandom& random, int index) {
    MixtureCase c;
    // Lobes: 0 .. 32, many above 16 so that the BSDF product must merge (K * 2 > 32).
    const int lobeCount = index % 97 == 5 ? 0
                          : random.chance(0.35f) ? random.integer(17, kMaxLobes)
                                                 : random.integer(1, kMaxLobes);
    c.mixture.lobeCount = lobeCount;
    for (int k = 0; k < lobeCount; ++k) {
        glm::vec3 mean = random.direction();
        if (k > 0 && random.chance(0.1f)) mean = laneMean(c.mixture, random.integer(0, k - 1));
        if (k > 0 && random.chance(0.05f)) mean = -laneMean(c.mixture, random.integer(0, k - 1));
        const float weight = random.chance(0.05f) ? 0.0f : random.logUniform(1e-4f, 1.0f);
        const float kappa = randomKappa(random);
        const float distance = randomDistance(random);
        setLobe(c.mixture, k, VMFLobe{mean, kappa, weight}, distance);
    }
    normalizeWeights(c.mixture);
    c.valid = index % 101 != 7;
    c.parallax = random.chance(0.85f);
    // Reference and query points: at, near, far, on a lobe's origin o_k = p + mu_k d_k.
    const float extent = random.chance(0.1f) ? 1e5f : 100.0f;
    // Braced initialisers (and named steps below) fix the order of the random draws: function
    // arguments and operator operands are evaluated in an unspecified order (GCC and clang
    // differ), which would give the two compilers different cases.
    c.referencePoint = extent * (2.0f * glm::vec3{random.uniform(), random.uniform(), random.uniform()} - 1.0f);
    const int where = random.integer(0, 9);
    if (where == 0) {
        c.queryPoint = c.referencePoint;
    } else if (where == 1 && lobeCount > 0 && std::isfinite(c.mixture.distance[0])) {
        c.queryPoint = c.referencePoint + laneMean(c.mixture, 0) * c.mixture.distance[0];
    } else if (where == 2) {
        const glm::vec3 direction = random.direction();
        c.queryPoint = c.referencePoint + direction * random.logUniform(1e5f, 1e7f);
    } else {
        const glm::vec3 direction = random.direction();
        c.queryPoint = c.referencePoint + direction * random.logUniform(1e-6f, 1e3f);
    }
    // Directions, relative to the warped lobes the library computes.
    const VMFMixture warped = warpedReference(c);
    const int anchor = lobeCount > 0 ? random.integer(0, lobeCount - 1) : 0;
    const int other = lobeCount > 0 ? random.integer(0, lobeCount - 1) : 0;
    const glm::vec3 onMean = lobeCount > 0 ? laneMean(warped, anchor) : random.direction();
    auto width = [&](int k) {
        return std::min(1.5f, 1.0f / std::sqrt(std::max(warped.kappa[k], 1e-6f)));
    };
    c.directions[0] = onMean;
    c.directions[1] = -onMean;
    c.directions[2] = directionNear(random, glm::normalize(onMean), random.uniform() * 3.0f * width(anchor));
    c.directions[3] = directionNear(random, glm::normalize(laneMean(warped, other)),
                                    random.uniform() * 3.0f * width(other));
    c.directions[4] = random.direction();
    c.directions[5] = random.direction();
    c.directions[6] = random.chance(0.5f) ? glm::vec3(0.0f, 0.0f, -1.0f) : glm::vec3(1.0f, 0.0f, 0.0f);
    c.directions[7] = lobeCount > 0 ? laneMean(c.mixture, other) : random.direction();
    // Sample uniforms, with the ends of [0, 1) now and then.
    for (glm::vec3& u : c.uniforms) u = glm::vec3{random.uniform(), random.uniform(), random.uniform()};
    if (index % 7 == 0) c.uniforms[0] = glm::vec3(0.0f);
    if (index % 11 == 0) c.uniforms[1] = glm::vec3(1.0f - 0x1p-24f);
    // Product inputs: normals sometimes unnormalised or zero (the fallback (0,0,1)).
    c.cosineNormal = random.direction();
    c.cosineNormal *= random.chance(0.1f) ? 3.0f : 1.0f;
    if (index % 89 == 3) c.cosineNormal = glm::vec3(0.0f);
    c.bsdf.normal = random.direction();
    c.bsdf.diffuseWeight = random.chance(0.75f) ? random.logUniform(1e-3f, 1.0f) : 0.0f;
    c.bsdf.glossy.mean = random.direction();
    c.bsdf.glossy.kappa = random.chance(0.5f) ? random.pick(std::vector<float>{0.0f, 1.0f, 10.0f, 100.0f, 1e3f, 1e4f})
                                             : random.logUniform(1e-2f, 1e4f);
    c.bsdf.glossy.weight = random.chance(0.7f) ? random.logUniform(1e-3f, 1.0f) : 0.0f;
    return c;
}

inline std::vector<MixtureCase> makeMixtureCases(size_t count, uint64_t seed) {
    CaseRandom random(seed);
    std::vector<MixtureCase> cases;
    cases.reserve(count);
    for (size_t i = 0; i < count; ++i) cases.push_back(makeMixtureCase(random, int(i)));
    return cases;
}

inline ReferenceResults referenceResults(const MixtureCase& c) {
    ReferenceResults r;
    r.valid = c.valid;
    if (!c.valid) return r;
    r.warped = warpedReference(c);
    r.cosine = productWithCosineScalar(r.warped, c.cosineNormal);
    r.bsdf = productWithBsdfApproximationScalar(r.warped, c.bsdf);
    for (int d = 0; d < kDirections; ++d) {
        r.warpedPdf[d] = mixturePdfScalar(r.warped, c.directions[d]);
        r.cosinePdf[d] = mixturePdfScalar(r.cosine, c.directions[d]);
        r.bsdfPdf[d] = mixturePdfScalar(r.bsdf, c.directions[d]);
    }
    for (int s = 0; s < kSamples; ++s) {
        r.warpedSamples[s] = sampleMixture(r.warped, c.uniforms[s]);
        r.cosineSamples[s] = sampleMixture(r.cosine, c.uniforms[s]);
        r.bsdfSamples[s] = sampleMixture(r.bsdf, c.uniforms[s]);
    }
    return r;
}

// The cases as a field export: region i = case i (a one-leaf tree), for pgLoadGuidingRegion.
inline FieldExport exportCases(const std::vector<MixtureCase>& cases) {
    FieldExport exported;
    exported.header.layoutVersion = GUIDING_LAYOUT_VERSION;
    exported.nodes.push_back({GUIDING_NODE_LEAF, 0.0f, 0u, 0u});
    exported.header.nodeCount = 1;
    for (const MixtureCase& c : cases)
        appendExportedRegion(exported, c.mixture, c.referencePoint, c.valid, c.parallax);
    return exported;
}

}  // namespace guiding::mixture_cases
