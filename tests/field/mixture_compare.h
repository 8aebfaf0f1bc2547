// Comparison of shared-code results (C++ or shader) with the library's scalar references, for
// the mixture cases of mixture_cases.h: per-quantity worst errors, tolerances, and lobe matching
// that tolerates the order of product lobes whose weights tie within rounding.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "guiding/vmm.h"
#include "guiding/vmm_math.h"
#include "shaders/shared/vmm_shared.h"
#include "tests/field/mixture_cases.h"

namespace guiding::mixture_cases {

// Worst error of one quantity: error = |got - want| / max(|want|, floor), i.e. relative above
// floor = absoluteTolerance / tolerance and absolute (scaled) below it, so a comparison passes
// if |got - want| <= max(tolerance |want|, absoluteTolerance).
struct ErrorTracker {
    std::string name;
    double tolerance;
    double floor;
    double worst = 0.0;
    std::string worstWhere = "-";
    size_t comparisons = 0;
    size_t failures = 0;
    size_t slackened = 0;   // comparisons with a conditioning allowance
    double worstRaw = 0.0;  // largest |got - want|
    std::vector<std::string> firstFailures;

    ErrorTracker(std::string n, double relativeTolerance, double absoluteTolerance)
        : name(std::move(n)), tolerance(relativeTolerance),
          floor(absoluteTolerance / relativeTolerance) {}

    // slack: an absolute allowance on top of the tolerance, for ill-conditioned comparisons.
    static double error(double got, double want, double floor, double tolerance, double slack = 0.0) {
        if (got == want) return 0.0;
        if (!std::isfinite(got) || !std::isfinite(want)) return std::numeric_limits<double>::infinity();
        return std::abs(got - want) / (std::max(std::abs(want), floor) + slack / tolerance);
    }
    bool passes(double got, double want) const { return error(got, want, floor, tolerance) <= tolerance; }

    void add(double got, double want, const std::string& where, double slack = 0.0) {
        const double e = error(got, want, floor, tolerance, slack);
        ++comparisons;
        if (slack > 0.1 * tolerance * floor) ++slackened;
        worstRaw = std::max(worstRaw, std::abs(got - want));
        if (e > worst || comparisons == 1) {
            worst = std::max(worst, e);
            char text[160];
            std::snprintf(text, sizeof text, " (got %.9g, want %.9g, slack %.3g)", got, want, slack);
            worstWhere = where + text;
        }
        if (!(e <= tolerance)) {
            ++failures;
            if (firstFailures.size() < 8) {
                char text[200];
                std::snprintf(text, sizeof text, ": got %.9g want %.9g (error %.3g)", got, want, e);
                firstFailures.push_back(where + text);
            }
        }
    }
    // |got - want| of unit vectors, absolute (tolerance + slack).
    void addDirection(glm::vec3 got, glm::vec3 want, const std::string& where, double slack = 0.0) {
        const glm::dvec3 difference = glm::dvec3(got) - glm::dvec3(want);
        add(std::sqrt(glm::dot(difference, difference)), 0.0, where, slack);
    }
    std::string summary() const {
        char line[256];
        std::snprintf(line, sizeof line,
                      "%-26s worst %.3g (tol %.3g; largest |difference| %.3g), %zu compared (%zu with "
                      "conditioning slack), %zu failed, at ",
                      name.c_str(), worst, tolerance, worstRaw, comparisons, slackened, failures);
        std::string text = line + worstWhere;
        for (const std::string& failure : firstFailures) text += "\n      " + failure;
        return text;
    }
};

// Trackers of the lobes of one kind of mixture.
struct LobeTrackers {
    ErrorTracker weight, kappa, mean, distance;
    size_t tieSwaps = 0;      // lobes matched at another rank (weights tie within rounding)
    size_t boundaryTies = 0;  // mixtures where a tie decided which lobe was merged
    size_t negligibleLobes = 0;  // lobes with both weights <= kNegligibleWeight
    explicit LobeTrackers(const std::string& kind, double tolerance = 1e-4)
        : weight(kind + " weight", tolerance, 1e-7), kappa(kind + " kappa", tolerance, 1e-6),
          mean(kind + " mean", tolerance, tolerance), distance(kind + " distance", tolerance, 1e-30) {}
    bool ok() const {
        return weight.failures + kappa.failures + mean.failures + distance.failures == 0;
    }
    std::string summary() const {
        return weight.summary() + "\n" + kappa.summary() + "\n" + mean.summary() + "\n" +
               distance.summary() + "\n  tie swaps " + std::to_string(tieSwaps) +
               ", merge-boundary ties " + std::to_string(boundaryTies) +
               ", negligible-weight lobes (weight only) " + std::to_string(negligibleLobes);
    }
};

inline pg_shared::PgVmfLobe libraryLobe(const VMFMixture& mixture, int k) {
    return pg_shared::pgMakeVmfLobe(glm::vec3(mixture.meanX[k], mixture.meanY[k], mixture.meanZ[k]),
                                    mixture.kappa[k], mixture.weight[k], mixture.distance[k]);
}

// Normalised weights at or below this are negligible: such a lobe adds at most ~1e-24 to any
// density (C(kappa) <= 1.6e6), and devices that flush denormals to zero (lavapipe does) turn
// the product weights behind them into 0. Only their weight is compared, and their order among
// each other is free.
constexpr double kNegligibleWeight = 1e-30;

inline bool negligible(const pg_shared::PgVmfLobe& got, const pg_shared::PgVmfLobe& want) {
    return got.weight <= kNegligibleWeight && want.weight <= kNegligibleWeight;
}

inline bool lobesMatch(const LobeTrackers& t, const pg_shared::PgVmfLobe& got,
                       const pg_shared::PgVmfLobe& want) {
    if (negligible(got, want)) return true;
    const glm::vec3 d = got.mean - want.mean;
    return t.weight.passes(got.weight, want.weight) && t.kappa.passes(got.kappa, want.kappa) &&
           std::sqrt(glm::dot(d, d)) <= t.mean.tolerance &&
           t.distance.passes(got.distance, want.distance);
}

inline void recordLobe(LobeTrackers& t, const pg_shared::PgVmfLobe& got,
                       const pg_shared::PgVmfLobe& want, const std::string& where) {
    t.weight.add(got.weight, want.weight, where);
    if (negligible(got, want)) {
        ++t.negligibleLobes;
        return;
    }
    t.kappa.add(got.kappa, want.kappa, where);
    t.mean.addDirection(got.mean, want.mean, where);
    t.distance.add(got.distance, want.distance, where);
}

// Result of comparing one mixture.
struct MixtureMatch {
    bool sameOrder = true;   // every lobe matched at its own rank
    bool comparable = true;  // the mixtures represent the same lobes (no boundary tie)
};

// Compares `got` lobe by lobe with `want`. mergedLane >= 0: that lane is a merge of the lobes
// beyond the kept ones (BSDF product with K*M > 32) and goes to `merged`, the others to
// `kept`. A kept lobe that does not match at its rank is matched against the other kept lobes
// of equal weight (a tie broken the other way); if the only candidate is the lightest kept
// lobe's weight, a tie decided what was merged, and the merged lobe is not compared.
inline MixtureMatch compareMixture(const pg_shared::PgVmfMixture& got, const VMFMixture& want,
                                   LobeTrackers& kept, LobeTrackers* merged, int mergedLane,
                                   ErrorTracker& count, const std::string& where) {
    MixtureMatch match;
    count.add(double(got.lobeCount), double(want.lobeCount), where + " lobe count");
    if (int(got.lobeCount) != want.lobeCount) {
        match.comparable = false;
        return match;
    }
    const int keptCount = mergedLane >= 0 ? mergedLane : want.lobeCount;
    for (int k = 0; k < keptCount; ++k) {
        const std::string lobeWhere = where + " lobe " + std::to_string(k);
        const pg_shared::PgVmfLobe wantLobe = libraryLobe(want, k);
        if (lobesMatch(kept, got.lobes[k], wantLobe)) {
            recordLobe(kept, got.lobes[k], wantLobe, lobeWhere);
            continue;
        }
        int other = -1;
        for (int j = 0; j < keptCount && other < 0; ++j)
            if (j != k && lobesMatch(kept, got.lobes[k], libraryLobe(want, j))) other = j;
        if (other >= 0) {
            ++kept.tieSwaps;
            match.sameOrder = false;
            recordLobe(kept, got.lobes[k], libraryLobe(want, other), lobeWhere + " (tie)");
            continue;
        }
        const double lightest = want.weight[keptCount - 1];
        if (mergedLane >= 0 && std::abs(got.lobes[k].weight - lightest) <= 1e-5 * lightest + kNegligibleWeight) {
            match.sameOrder = false;
            match.comparable = false;
            continue;  // a lobe the reference merged (tie at the boundary)
        }
        recordLobe(kept, got.lobes[k], wantLobe, lobeWhere);
    }
    if (mergedLane >= 0) {
        if (match.comparable) {
            recordLobe(*merged, got.lobes[mergedLane], libraryLobe(want, mergedLane),
                       where + " merged lobe");
        } else {
            ++kept.boundaryTies;
        }
    }
    return match;
}

// True if u selects within `margin` (relative to the total weight) of a boundary between two
// positive-weight lobes of the weight CDF of `mixture`, where rounding may pick the neighbour.
inline bool nearCdfBoundary(const VMFMixture& mixture, float u, double margin = 1e-5) {
    double total = 0.0;
    int lastPositive = -1;
    for (int k = 0; k < mixture.lobeCount; ++k) {
        if (mixture.weight[k] > 0.0f) lastPositive = k;
        total += std::max(0.0f, mixture.weight[k]);
    }
    double cumulative = 0.0;
    for (int k = 0; k < lastPositive; ++k) {
        if (!(mixture.weight[k] > 0.0f)) continue;
        cumulative += mixture.weight[k];
        if (std::abs(double(u) * total - cumulative) <= margin * total) return true;
    }
    return false;
}

// What the shared code produced for one case (C++ twins or shader).
struct SharedResults {
    bool valid = false;
    pg_shared::PgVmfMixture warped, cosine, bsdf;
    std::array<float, kDirections> warpedPdf{}, cosinePdf{}, bsdfPdf{};
    std::array<glm::vec3, kSamples> warpedSamples{}, cosineSamples{}, bsdfSamples{};
};

struct CaseTrackers {
    LobeTrackers warped{"warped"}, cosine{"cosine product"}, bsdf{"bsdf product"},
        merged{"bsdf merged"};
    ErrorTracker valid{"region valid", 1e-4, 1e-4};
    ErrorTracker count{"lobe count", 1e-4, 1e-4};
    ErrorTracker warpedPdf{"warped pdf", 1e-4, 1e-7};
    ErrorTracker cosinePdf{"cosine product pdf", 1e-4, 1e-7};
    ErrorTracker bsdfPdf{"bsdf product pdf", 1e-4, 1e-7};
    ErrorTracker warpedSample{"warped sample", 1e-4, 1e-4};
    ErrorTracker productSample{"product sample", 1e-4, 1e-4};
    size_t skippedProductSamples = 0;  // near a CDF boundary, or lobes in another order
    size_t mergedMixtures = 0;
    size_t denormalProducts = 0;  // products not compared: every weight a float denormal

    bool ok() const {
        const ErrorTracker* plain[] = {&valid, &count, &warpedPdf, &cosinePdf, &bsdfPdf,
                                       &warpedSample, &productSample};
        for (const ErrorTracker* t : plain)
            if (t->failures > 0) return false;
        return warped.ok() && cosine.ok() && bsdf.ok() && merged.ok();
    }
    std::string summary() const {
        return valid.summary() + "\n" + count.summary() + "\n" + warped.summary() + "\n" +
               warpedPdf.summary() + "\n" + warpedSample.summary() + "\n" + cosine.summary() +
               "\n" + cosinePdf.summary() + "\n" + bsdf.summary() + "\n" + merged.summary() +
               "\n" + bsdfPdf.summary() + "\n" + productSample.summary() +
               "\n  product samples skipped " + std::to_string(skippedProductSamples) +
               ", mixtures with a merged lobe " + std::to_string(mergedMixtures) +
               ", products whose weights are all float denormals (not compared) " +
               std::to_string(denormalProducts);
    }
};

// True when every unnormalised product weight of `mixture`'s lobes with the factor lobes is a
// float denormal (below FLT_MIN) and at least one is not zero: the library keeps such weights
// and normalises them, while a device that flushes denormals to zero (lavapipe does; Vulkan
// allows it unless shaderDenormPreserveFloat32) sees only zeros and takes the product's fallback
// (the factor lobes). Both are the documented behaviour of their arithmetic; such products are
// not compared.
inline bool productWeightsAllDenormal(const VMFMixture& mixture, const std::vector<VMFLobe>& factors) {
    bool anyNonZero = false;
    for (int k = 0; k < std::clamp(mixture.lobeCount, 0, kMaxLobes); ++k) {
        VMFLobe lobe = getLobe(mixture, k);
        lobe.weight = (lobe.weight > 0.0f && std::isfinite(lobe.weight)) ? lobe.weight : 0.0f;
        for (const VMFLobe& factor : factors) {
            const float weight = vmfWeightedProductFloat(lobe, factor).weight;
            if (weight >= std::numeric_limits<float>::min()) return false;
            if (weight > 0.0f) anyNonZero = true;
        }
    }
    return anyNonZero;
}

inline glm::vec3 unitOrZ(glm::vec3 v) {
    const float length = glm::length(v);
    return length > 0.0f && std::isfinite(length) ? v / length : glm::vec3(0.0f, 0.0f, 1.0f);
}

inline std::vector<VMFLobe> bsdfFactorLobes(const BsdfApproximation& bsdf) {
    std::vector<VMFLobe> lobes;
    auto positive = [](float w) { return w > 0.0f && std::isfinite(w); };
    if (positive(bsdf.diffuseWeight))
        lobes.push_back(VMFLobe{unitOrZ(bsdf.normal), kClampedCosineKappa, bsdf.diffuseWeight});
    if (positive(bsdf.glossy.weight))
        lobes.push_back(VMFLobe{unitOrZ(bsdf.glossy.mean), bsdf.glossy.kappa, bsdf.glossy.weight});
    return lobes;
}

inline int activeBsdfLobeCount(const BsdfApproximation& bsdf) {
    auto positive = [](float w) { return w > 0.0f && std::isfinite(w); };
    return (positive(bsdf.diffuseWeight) ? 1 : 0) + (positive(bsdf.glossy.weight) ? 1 : 0);
}

// Conditioning of a sampled direction: sampleVMF forms 1 - cos(theta) in float, with absolute
// rounding up to ~1e-6 near 2 (on the far hemisphere, which broad lobes reach: log1p / log of
// arguments that differ by ulps between implementations), and sin(theta) =
// sqrt((1 - cos)(1 + cos)) turns that into a direction error of up to ~sqrt(2e-6) at the
// antipode. Returns |sin(theta') - sin(theta)| for 1 - cos(theta') = 1 - cos(theta) -+ 2e-6
// (plus the 2e-6 along the mean) for the sample `direction` drawn from `mixture` with u; 0 on
// the near hemisphere, where 1 - cos keeps its relative precision.
inline double sampleSlack(const VMFMixture& mixture, glm::vec3 u, glm::vec3 direction) {
    constexpr double kOneMinusCosRounding = 2e-6;
    glm::dvec3 mean(0.0, 0.0, 1.0);
    if (mixture.lobeCount > 0) {
        const int k = selectLobe(mixture, u.x);
        mean = glm::normalize(glm::dvec3(mixture.meanX[k], mixture.meanY[k], mixture.meanZ[k]));
    }
    const double oneMinusCos = 1.0 - std::clamp(glm::dot(mean, glm::dvec3(direction)), -1.0, 1.0);
    if (oneMinusCos <= 1.0) return 0.0;
    auto sinOf = [](double x) {
        x = std::clamp(x, 0.0, 2.0);
        return std::sqrt(std::max(0.0, x * (2.0 - x)));
    };
    const double sinTheta = sinOf(oneMinusCos);
    return kOneMinusCosRounding + std::max(std::abs(sinOf(oneMinusCos - kOneMinusCosRounding) - sinTheta),
                                           std::abs(sinOf(oneMinusCos + kOneMinusCosRounding) - sinTheta));
}

inline void compareCase(const MixtureCase& c, const ReferenceResults& want, const SharedResults& got,
                        CaseTrackers& t, size_t index) {
    const std::string where = "case " + std::to_string(index);
    t.valid.add(got.valid ? 1.0 : 0.0, want.valid ? 1.0 : 0.0, where);
    if (!want.valid || !got.valid) return;
    compareMixture(got.warped, want.warped, t.warped, nullptr, -1, t.count, where + " warped");
    for (int d = 0; d < kDirections; ++d)
        t.warpedPdf.add(got.warpedPdf[d], want.warpedPdf[d], where + " direction " + std::to_string(d));
    for (int s = 0; s < kSamples; ++s)
        t.warpedSample.addDirection(got.warpedSamples[s], want.warpedSamples[s],
                                    where + " sample " + std::to_string(s),
                                    sampleSlack(want.warped, c.uniforms[s], want.warpedSamples[s]));

    const bool cosineDenormal = productWeightsAllDenormal(
        want.warped, {VMFLobe{unitOrZ(c.cosineNormal), kClampedCosineKappa, 1.0f}});
    const bool bsdfDenormal = productWeightsAllDenormal(want.warped, bsdfFactorLobes(c.bsdf));
    t.denormalProducts += (cosineDenormal ? 1 : 0) + (bsdfDenormal ? 1 : 0);
    MixtureMatch cosine{false, false};  // (not compared: pdfs and samples skipped too)
    if (!cosineDenormal)
        cosine = compareMixture(got.cosine, want.cosine, t.cosine, nullptr, -1, t.count, where + " cosine");
    const int productCount = want.warped.lobeCount * activeBsdfLobeCount(c.bsdf);
    const int mergedLane = (productCount > kMaxLobes && want.bsdf.lobeCount == kMaxLobes) ? kMaxLobes - 1 : -1;
    if (mergedLane >= 0 && !bsdfDenormal) ++t.mergedMixtures;
    MixtureMatch bsdf{false, false};
    if (!bsdfDenormal)
        bsdf = compareMixture(got.bsdf, want.bsdf, t.bsdf, &t.merged, mergedLane, t.count, where + " bsdf");
    for (int d = 0; d < kDirections; ++d) {
        const std::string at = where + " direction " + std::to_string(d);
        if (cosine.comparable) t.cosinePdf.add(got.cosinePdf[d], want.cosinePdf[d], at);
        if (bsdf.comparable) t.bsdfPdf.add(got.bsdfPdf[d], want.bsdfPdf[d], at);
    }
    for (int s = 0; s < kSamples; ++s) {
        const std::string at = where + " sample " + std::to_string(s);
        const float u = c.uniforms[s].x;
        if (cosine.sameOrder && !nearCdfBoundary(want.cosine, u))
            t.productSample.addDirection(got.cosineSamples[s], want.cosineSamples[s], at + " cosine",
                                         sampleSlack(want.cosine, c.uniforms[s], want.cosineSamples[s]));
        else
            ++t.skippedProductSamples;
        if (bsdf.sameOrder && !nearCdfBoundary(want.bsdf, u))
            t.productSample.addDirection(got.bsdfSamples[s], want.bsdfSamples[s], at + " bsdf",
                                         sampleSlack(want.bsdf, c.uniforms[s], want.bsdfSamples[s]));
        else
            ++t.skippedProductSamples;
    }
}

}  // namespace guiding::mixture_cases
