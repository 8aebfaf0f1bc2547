#include "guiding/vmf_lobe.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "guiding/sphere_utils.h"

namespace guiding {

namespace {

constexpr double kPiDouble = 3.14159265358979323846;
constexpr double kLogFourPi = 2.53102424696929373;  // log(4 pi)
constexpr double kLogTwoPi = 1.83787706640934548;   // log(2 pi)

// Concentration sanitised to [0, kMaxKappa] (NaN -> 0).
double clampKappa(double kappa) {
    if (!(kappa > 0.0)) return 0.0;
    return std::min(kappa, double(kMaxKappa));
}

// log of the normalisation of the *unshifted* form C(k) exp(k mu.w), i.e.
// log(k / (4 pi sinh k)) = log C_Eq6(k) - k. Finite for every k >= 0.
double logUnshiftedNormalization(double kappa) { return vmfLogNormalization(kappa) - kappa; }

// log of the integral of exp(eta . w) over S^2 for |eta| = k: log(4 pi sinh k / k).
double logIntegralOfExponential(double k) { return -logUnshiftedNormalization(k); }

glm::dvec3 toDouble(glm::vec3 v) { return glm::dvec3(v.x, v.y, v.z); }

glm::dvec3 normalizedOrZ(glm::dvec3 v) {
    const double length = std::sqrt(glm::dot(v, v));
    if (!(length > 0.0) || !std::isfinite(length)) return glm::dvec3(0.0, 0.0, 1.0);
    return v / length;
}

float toFiniteFloat(double value) {
    if (!(value == value)) return 0.0f;
    return float(std::clamp(value, -double(FLT_MAX), double(FLT_MAX)));
}

// rbar(kappa) / kappa, the per-axis tangent variance of a vMF lobe (limit 1/3 at kappa 0).
double meanCosineOverKappa(double kappa) {
    if (kappa < 1e-2) {
        const double k2 = kappa * kappa;
        return 1.0 / 3.0 - k2 / 45.0 + 2.0 * k2 * k2 / 945.0;
    }
    return kappaToMeanCosine(kappa) / kappa;
}

// Derivative of Eq. 43: d rbar / d kappa = 1/k^2 - 1/sinh^2 k (series for small k).
double meanCosineDerivative(double kappa) {
    if (kappa < 1e-2) {
        const double k2 = kappa * kappa;
        return 1.0 / 3.0 - k2 / 15.0 + 2.0 * k2 * k2 / 189.0;
    }
    if (kappa > 300.0) return 1.0 / (kappa * kappa);
    const double sinhK = std::sinh(kappa);
    return 1.0 / (kappa * kappa) - 1.0 / (sinhK * sinhK);
}

}  // namespace

// ---- Evaluation -----------------------------------------------------------------------------

double vmfNormalization(double kappa) {
    kappa = clampKappa(kappa);
    // Eq. 6: k / (2 pi (1 - exp(-2k))) = (1/(4 pi)) * 2k / (1 - exp(-2k)) -> 1/(4 pi) (1 + k).
    if (kappa < 1e-8) return (1.0 + kappa) / (4.0 * kPiDouble);
    return kappa / (2.0 * kPiDouble * -std::expm1(-2.0 * kappa));
}

float vmfNormalization(float kappa) {
    if (!(kappa > 0.0f)) return kInvFourPi;
    kappa = std::min(kappa, kMaxKappa);
    if (kappa < 1e-6f) return kInvFourPi * (1.0f + kappa);
    return kappa / (2.0f * kPi * -std::expm1(-2.0f * kappa));
}

double vmfLogNormalization(double kappa) {
    kappa = clampKappa(kappa);
    if (kappa < 1e-8) return -kLogFourPi + kappa;
    return std::log(kappa) - kLogTwoPi - std::log(-std::expm1(-2.0 * kappa));
}

double vmfPdf(double kappa, double cosTheta) {
    kappa = clampKappa(kappa);
    cosTheta = std::clamp(cosTheta, -1.0, 1.0);
    return vmfNormalization(kappa) * std::exp(kappa * (cosTheta - 1.0));
}

float vmfPdf(float kappa, float cosTheta) {
    kappa = (kappa > 0.0f) ? std::min(kappa, kMaxKappa) : 0.0f;
    cosTheta = std::clamp(cosTheta, -1.0f, 1.0f);
    const float exponent = kappa * (cosTheta - 1.0f);
    if (!(exponent > kMinPdfExponent)) return 0.0f;
    return vmfNormalization(kappa) * std::exp(exponent);
}

float vmfPdf(const VMFLobe& lobe, glm::vec3 direction) {
    const float kappa = (lobe.kappa > 0.0f) ? std::min(lobe.kappa, kMaxKappa) : 0.0f;
    // 1 - mu.w = |w - mu|^2 / 2 for unit vectors: no cancellation near the mean.
    const glm::vec3 difference = direction - lobe.mean;
    const float oneMinusCos =
        std::min(2.0f, 0.5f * (difference.x * difference.x + difference.y * difference.y +
                               difference.z * difference.z));
    const float exponent = -(kappa * oneMinusCos);
    if (!(exponent > kMinPdfExponent)) return 0.0f;
    return vmfNormalization(kappa) * std::exp(exponent);
}

float vmfEvaluate(const VMFLobe& lobe, glm::vec3 direction) {
    return lobe.weight * vmfPdf(lobe, direction);
}

// ---- Sampling -------------------------------------------------------------------------------

float sampleVMFOneMinusCosine(float kappa, float u) {
    u = std::clamp(u, 0.0f, 1.0f);
    if (!(kappa > 0.0f)) return 2.0f * u;
    kappa = std::min(kappa, kMaxKappa);
    // Jakob 2012 with u -> 1 - u: w - 1 = log(1 - u + u exp(-2k)) / k.
    float wMinusOne;
    if (kappa < 1.0f) {
        wMinusOne = std::log1p(u * std::expm1(-2.0f * kappa)) / kappa;
    } else {
        wMinusOne = std::log((1.0f - u) + u * std::exp(-2.0f * kappa)) / kappa;
    }
    if (!(wMinusOne >= -2.0f)) wMinusOne = -2.0f;  // also catches -inf from log(0)
    return std::min(2.0f, std::max(0.0f, -wMinusOne));
}

float sampleVMFCosine(float kappa, float u) {
    return std::clamp(1.0f - sampleVMFOneMinusCosine(kappa, u), -1.0f, 1.0f);
}

glm::vec3 sampleVMF(glm::vec3 mean, float kappa, glm::vec2 u) {
    const float oneMinusCos = sampleVMFOneMinusCosine(kappa, u.x);
    // sin^2 = 1 - w^2 = (1 - w)(1 + w), formed from 1 - w to keep precision near the mean.
    const float sinTheta = safeSqrt(oneMinusCos * (2.0f - oneMinusCos));
    const float cosTheta = 1.0f - oneMinusCos;
    const float phi = 2.0f * kPi * std::clamp(u.y, 0.0f, 1.0f);
    const OrthonormalBasis frame = buildOrthonormalBasis(safeNormalize(mean));
    return frame.toWorld(sphericalDirection(sinTheta, cosTheta, phi));
}

// ---- Mean cosine <-> concentration ------------------------------------------------------------

double meanCosineToKappa(double rbar) {
    if (!(rbar > 0.0)) return 0.0;
    if (rbar >= 1.0) return kMaxKappa;
    // Eq. 15 (Banerjee et al. 2005).
    const double kappa = rbar * (3.0 - rbar * rbar) / ((1.0 - rbar) * (1.0 + rbar));
    return std::min(kappa, double(kMaxKappa));
}

float meanCosineToKappa(float rbar) { return float(meanCosineToKappa(double(rbar))); }

double oneMinusMeanCosineToKappa(double oneMinusRbar) {
    if (!(oneMinusRbar > 0.0)) return kMaxKappa;
    if (oneMinusRbar >= 1.0) return 0.0;
    const double rbar = 1.0 - oneMinusRbar;
    const double kappa = rbar * (3.0 - rbar * rbar) / (oneMinusRbar * (2.0 - oneMinusRbar));
    return std::min(kappa, double(kMaxKappa));
}

double kappaToMeanCosine(double kappa) {
    kappa = clampKappa(kappa);
    if (kappa < 1e-2) {
        // coth k - 1/k = k/3 - k^3/45 + 2k^5/945 - ...
        const double k2 = kappa * kappa;
        return kappa * (1.0 / 3.0 - k2 * (1.0 / 45.0 - k2 * (2.0 / 945.0)));
    }
    // Eq. 43 with coth k = 1 + 2 / expm1(2k).
    return 1.0 + 2.0 / std::expm1(2.0 * kappa) - 1.0 / kappa;
}

float kappaToMeanCosine(float kappa) { return float(kappaToMeanCosine(double(kappa))); }

double kappaToOneMinusMeanCosine(double kappa) {
    kappa = clampKappa(kappa);
    if (kappa < 1.0) return 1.0 - kappaToMeanCosine(kappa);
    return 1.0 / kappa - 2.0 / std::expm1(2.0 * kappa);
}

double oneMinusMeanCosineToKappaExact(double oneMinusRbar) {
    if (!(oneMinusRbar > 0.0)) return kMaxKappa;
    if (oneMinusRbar >= 1.0) return 0.0;
    // For kappa > 20, 2/expm1(2k) < 1e-17: 1 - rbar = 1/kappa to double precision.
    if (oneMinusRbar < 0.05) return std::min(1.0 / oneMinusRbar, double(kMaxKappa));
    const double rbar = 1.0 - oneMinusRbar;
    double kappa = oneMinusMeanCosineToKappa(oneMinusRbar);
    // Newton on rbar(k) - rbar; rbar(k) is increasing and concave, so from any start the
    // iterates approach the root from below after one step. Kept positive.
    for (int iteration = 0; iteration < 30; ++iteration) {
        const double residual = kappaToMeanCosine(kappa) - rbar;
        const double step = residual / meanCosineDerivative(kappa);
        const double next = std::max(kappa - step, 0.5 * kappa);
        if (std::abs(next - kappa) <= 1e-14 * kappa) {
            kappa = next;
            break;
        }
        kappa = next;
    }
    return std::min(kappa, double(kMaxKappa));
}

double meanCosineToKappaExact(double rbar) {
    if (!(rbar > 0.0)) return 0.0;
    if (rbar >= 1.0) return kMaxKappa;
    if (rbar < 1e-3) {
        // Invert k/3 - k^3/45 + 2k^5/945: k = 3r + 9r^3/5 + O(r^5) to first order, then Newton.
        double kappa = 3.0 * rbar * (1.0 + 0.6 * rbar * rbar);
        for (int iteration = 0; iteration < 3; ++iteration) {
            kappa -= (kappaToMeanCosine(kappa) - rbar) / meanCosineDerivative(kappa);
        }
        return std::max(kappa, 0.0);
    }
    return oneMinusMeanCosineToKappaExact(1.0 - rbar);
}

glm::mat3 vmfDirectionSecondMoment(const VMFLobe& lobe) {
    const double kappa = clampKappa(lobe.kappa);
    const double tangentVariance = meanCosineOverKappa(kappa);  // E[(t.w)^2] per tangent axis
    const double axialMoment = 1.0 - 2.0 * tangentVariance;     // E[(mu.w)^2]
    const glm::dvec3 mean = normalizedOrZ(toDouble(lobe.mean));
    const glm::dmat3 projector = glm::outerProduct(mean, mean);
    const glm::dmat3 moment =
        tangentVariance * (glm::dmat3(1.0) - projector) + axialMoment * projector;
    return glm::mat3(moment * double(lobe.weight));
}

// ---- Product and inverse --------------------------------------------------------------------

ScaledVMFLobe vmfProduct(const VMFLobe& a, const VMFLobe& b) {
    const double kappaA = clampKappa(a.kappa);
    const double kappaB = clampKappa(b.kappa);
    const glm::dvec3 meanA = normalizedOrZ(toDouble(a.mean));
    const glm::dvec3 meanB = normalizedOrZ(toDouble(b.mean));
    // Eq. 39: kappa_ab = |k_a mu_a + k_b mu_b|, mu_ab = (k_a mu_a + k_b mu_b) / kappa_ab.
    const glm::dvec3 eta = kappaA * meanA + kappaB * meanB;
    const double kappaAB = std::sqrt(glm::dot(eta, eta));
    ScaledVMFLobe product;
    const glm::dvec3 meanAB = (kappaAB > 0.0) ? eta / kappaAB : meanA;
    product.mean = glm::vec3(meanAB);
    product.kappa = float(std::min(kappaAB, double(kMaxKappa)));
    // Eq. 40 in log form: v_a v_b = C_a C_b exp(eta.w - k_a - k_b)
    //   = [C_a C_b / C_ab exp(k_ab - k_a - k_b)] v_ab.
    product.logScale = vmfLogNormalization(kappaA) + vmfLogNormalization(kappaB) -
                       vmfLogNormalization(kappaAB) + (kappaAB - kappaA - kappaB);
    product.scale = toFiniteFloat(std::exp(product.logScale));
    return product;
}

VMFLobe vmfWeightedProduct(const VMFLobe& a, const VMFLobe& b) {
    const ScaledVMFLobe product = vmfProduct(a, b);
    const double weight = double(a.weight) * double(b.weight) * std::exp(product.logScale);
    return VMFLobe{product.mean, product.kappa, toFiniteFloat(weight)};
}

VMFLobe vmfWeightedProductFloat(const VMFLobe& a, const VMFLobe& b) {
    const float kappaA = (a.kappa > 0.0f) ? std::min(a.kappa, kMaxKappa) : 0.0f;
    const float kappaB = (b.kappa > 0.0f) ? std::min(b.kappa, kMaxKappa) : 0.0f;
    // Eq. 39.
    const glm::vec3 eta = kappaA * a.mean + kappaB * b.mean;
    const float kappaAB = std::sqrt(glm::dot(eta, eta));
    const glm::vec3 meanAB = (kappaAB > 0.0f) ? eta / kappaAB : a.mean;
    // Eq. 40: s = C_a C_b / C_ab exp(k_ab - k_a - k_b), where
    // (k_a + k_b)^2 - k_ab^2 = k_a k_b |mu_a - mu_b|^2 gives the exponent without cancellation.
    const glm::vec3 meanDifference = a.mean - b.mean;
    const float kappaSum = kappaA + kappaB + kappaAB;
    const float exponent =
        (kappaSum > 0.0f)
            ? -(kappaA * kappaB) * glm::dot(meanDifference, meanDifference) / kappaSum
            : 0.0f;
    const float scale = vmfNormalization(kappaA) * vmfNormalization(kappaB) /
                        vmfNormalization(kappaAB) * std::exp(exponent);
    float weight = a.weight * b.weight * scale;
    if (!(weight <= FLT_MAX)) weight = (weight > 0.0f) ? FLT_MAX : 0.0f;  // overflow or NaN
    return VMFLobe{meanAB, std::min(kappaAB, kMaxKappa), weight};
}

float vmfProductIntegral(const VMFLobe& a, const VMFLobe& b) { return vmfProduct(a, b).scale; }

ScaledVMFLobe vmfInverse(const VMFLobe& lobe) {
    const double kappa = clampKappa(lobe.kappa);
    ScaledVMFLobe inverse;
    inverse.mean = -lobe.mean;
    inverse.kappa = float(kappa);
    // Eq. 41: 1/v = (4 pi sinh k / k)^2 v(-mu): log S = -2 log(k / (4 pi sinh k)).
    inverse.logScale = -2.0 * logUnshiftedNormalization(kappa);
    inverse.scale = toFiniteFloat(std::exp(inverse.logScale));
    return inverse;
}

double vmfLogProductRatioIntegral(const VMFLobe& a, const VMFLobe& b, const VMFLobe& c) {
    const double kappaA = clampKappa(a.kappa);
    const double kappaB = clampKappa(b.kappa);
    const double kappaC = clampKappa(c.kappa);
    const glm::dvec3 eta = kappaA * normalizedOrZ(toDouble(a.mean)) +
                           kappaB * normalizedOrZ(toDouble(b.mean)) -
                           kappaC * normalizedOrZ(toDouble(c.mean));
    const double etaLength = std::sqrt(glm::dot(eta, eta));
    return logUnshiftedNormalization(kappaA) + logUnshiftedNormalization(kappaB) -
           logUnshiftedNormalization(kappaC) + logIntegralOfExponential(etaLength);
}

// ---- Merge and split ---------------------------------------------------------------------------

VMFLobe mergeLobes(std::span<const VMFLobe> lobes) {
    double totalWeight = 0.0;
    glm::dvec3 firstMoment(0.0);  // Eq. 42-43: r = sum pi rbar mu
    const VMFLobe* heaviest = nullptr;
    const VMFLobe* sharpest = nullptr;
    for (const VMFLobe& lobe : lobes) {
        const double weight = (lobe.weight > 0.0f && std::isfinite(lobe.weight)) ? lobe.weight : 0.0;
        totalWeight += weight;
        firstMoment += weight * kappaToMeanCosine(clampKappa(lobe.kappa)) *
                       normalizedOrZ(toDouble(lobe.mean));
        if (!heaviest || weight > heaviest->weight) heaviest = &lobe;
        if (!sharpest || clampKappa(lobe.kappa) > clampKappa(sharpest->kappa)) sharpest = &lobe;
    }
    if (!heaviest) return VMFLobe{{0.0f, 0.0f, 1.0f}, 0.0f, 0.0f};
    if (!(totalWeight > 0.0)) {
        return VMFLobe{sharpest->mean, float(clampKappa(sharpest->kappa)), 0.0f};
    }
    const double firstMomentLength = std::sqrt(glm::dot(firstMoment, firstMoment));
    if (!(firstMomentLength > 1e-300)) {
        return VMFLobe{heaviest->mean, 0.0f, toFiniteFloat(totalWeight)};
    }
    const double meanCosine = std::min(firstMomentLength / totalWeight, 1.0);
    // In double, 1 - rbar keeps ~9 significant digits even at kMaxKappa (1 - rbar = 1e-7).
    const double kappa = meanCosineToKappaExact(meanCosine);
    return VMFLobe{glm::vec3(firstMoment / firstMomentLength), float(kappa),
                   toFiniteFloat(totalWeight)};
}

VMFLobe mergeLobes(const VMFLobe& a, const VMFLobe& b) {
    const VMFLobe pair[2] = {a, b};
    return mergeLobes(std::span<const VMFLobe>(pair, 2));
}

float chiSquareMergeCost(const VMFLobe& a, const VMFLobe& b, const VMFLobe& merged) {
    const double weightA = std::max(0.0, double(a.weight));
    const double weightB = std::max(0.0, double(b.weight));
    const double weightMerged = double(merged.weight);
    if (!(weightMerged > 0.0)) return 0.0f;
    // Eq. 27: each term is pi_x pi_y * integral(v_x v_y / v_merged).
    const double logAA = vmfLogProductRatioIntegral(a, a, merged);
    const double logAB = vmfLogProductRatioIntegral(a, b, merged);
    const double logBB = vmfLogProductRatioIntegral(b, b, merged);
    const double largestLog = std::max({logAA, logAB, logBB});
    if (largestLog > 700.0) return FLT_MAX;
    const double sum = weightA * weightA * std::exp(logAA) +
                       2.0 * weightA * weightB * std::exp(logAB) +
                       weightB * weightB * std::exp(logBB);
    const double cost = sum / weightMerged - weightMerged;
    if (!(cost > 0.0)) return 0.0f;
    return toFiniteFloat(cost);
}

float chiSquareMergeCost(const VMFLobe& a, const VMFLobe& b) {
    return chiSquareMergeCost(a, b, mergeLobes(a, b));
}

SplitLobes splitLobe(const VMFLobe& lobe, const LobeDirectionStatistics& statistics) {
    const double kappa = clampKappa(lobe.kappa);
    const glm::vec3 meanFloat = glm::vec3(normalizedOrZ(toDouble(lobe.mean)));
    const OrthonormalBasis frame = buildOrthonormalBasis(meanFloat);
    const glm::dvec3 mean = toDouble(meanFloat);
    const glm::dvec3 tangent = normalizedOrZ(toDouble(frame.tangent));
    const glm::dvec3 bitangent = normalizedOrZ(toDouble(frame.bitangent));

    // Tangent-plane covariance T^T M T (A.4).
    const glm::dmat3 moment(statistics.secondMoment);
    const double cxx = glm::dot(tangent, moment * tangent);
    const double cxy = 0.5 * (glm::dot(tangent, moment * bitangent) +
                              glm::dot(bitangent, moment * tangent));
    const double cyy = glm::dot(bitangent, moment * bitangent);
    // Largest eigenvalue and eigenvector of [[cxx, cxy], [cxy, cyy]].
    const double halfTrace = 0.5 * (cxx + cyy);
    const double halfDifference = 0.5 * (cxx - cyy);
    const double radius = std::sqrt(halfDifference * halfDifference + cxy * cxy);
    double lambda = halfTrace + radius;
    glm::dvec2 axis = (halfDifference >= 0.0) ? glm::dvec2(1.0, 0.0) : glm::dvec2(0.0, 1.0);
    if (std::abs(cxy) > 1e-300) {
        axis = glm::dvec2(lambda - cyy, cxy);
        const double axisLength = std::sqrt(glm::dot(axis, axis));
        axis = (axisLength > 0.0) ? axis / axisLength : glm::dvec2(1.0, 0.0);
    }
    if (!(lambda > 1e-12) || !std::isfinite(lambda)) {
        lambda = meanCosineOverKappa(kappa);  // the lobe's own tangent variance
        axis = glm::dvec2(1.0, 0.0);
    }
    const glm::dvec3 axisWorld = axis.x * tangent + axis.y * bitangent;

    // Offset of the new means: +- v1 sqrt(lambda1) / 2 in the tangent plane.
    double offset = 0.5 * std::sqrt(lambda);
    const double oneMinusMeanCosine = kappaToOneMinusMeanCosine(kappa);
    // 1 - mu.mu_i for a tangent offset o: 1 - 1/sqrt(1 + o^2) = o^2 / (h (1 + h)), h = sqrt(1+o^2).
    auto oneMinusCosOfOffset = [](double o) {
        const double h = std::sqrt(1.0 + o * o);
        return o * o / (h * (1.0 + h));
    };
    if (oneMinusCosOfOffset(offset) >= oneMinusMeanCosine) {
        // Shorten the offset so that 1 - mu.mu_i = (1 - rbar) / 2 (keeps rbar_i < 1).
        const double target = 0.5 * oneMinusMeanCosine;  // = 1 - c, c = 1/sqrt(1 + o^2)
        const double c = 1.0 - target;
        offset = std::sqrt(std::max(0.0, 1.0 / (c * c) - 1.0));
    }
    const double oneMinusCos = oneMinusCosOfOffset(offset);
    const double cosOffset = 1.0 - oneMinusCos;
    const glm::dvec3 meanI = normalizedOrZ(mean + offset * axisWorld);
    const glm::dvec3 meanJ = normalizedOrZ(2.0 * mean * glm::dot(mean, meanI) - meanI);  // Eq. 45
    // Eq. 46: rbar_i = rbar_k / (mu_k . mu_i); as 1 - rbar_i = ((1 - rbar_k) - (1 - c)) / c.
    const double oneMinusMeanCosineSplit = (oneMinusMeanCosine - oneMinusCos) / cosOffset;
    const float kappaSplit = float(oneMinusMeanCosineToKappaExact(oneMinusMeanCosineSplit));
    const float halfWeight = 0.5f * lobe.weight;
    return SplitLobes{VMFLobe{glm::vec3(meanI), kappaSplit, halfWeight},
                      VMFLobe{glm::vec3(meanJ), kappaSplit, halfWeight}};
}

}  // namespace guiding
