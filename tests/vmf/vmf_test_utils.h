// Shared helpers of the vMF tests: an independent long-double reference of Eq. 6, quadrature
// on the sphere (spherical Fibonacci for broad functions, Gauss-Legendre polar panels around an
// axis for narrow lobes) and a chi-square goodness-of-fit test for direction samplers.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include <glm/glm.hpp>

#include "guiding/sphere_utils.h"

namespace guiding::test {

constexpr double kPiLong = 3.14159265358979323846;

// The kappa values every stability test sweeps (issue 3).
inline const std::vector<float>& stabilityKappas() {
    static const std::vector<float> kappas = {0.0f, 1e-7f, 1e-4f, 1e-2f, 1.0f,
                                              10.0f, 1e3f, 1e4f, 1e5f, 1e6f};
    return kappas;
}

// Eq. 6 in long double, written independently of the library (no expm1): for kappa = 0 the
// uniform density.
inline long double referenceVmfPdf(long double kappa, long double cosTheta) {
    if (kappa == 0.0L) return 1.0L / (4.0L * kPiLong);
    return kappa / (2.0L * kPiLong * (1.0L - std::exp(-2.0L * kappa))) *
           std::exp(kappa * (cosTheta - 1.0L));
}

// Reference mean cosine coth(k) - 1/k in long double (series below 1e-3).
inline long double referenceMeanCosine(long double kappa) {
    if (kappa < 1e-3L) return kappa / 3.0L - kappa * kappa * kappa / 45.0L;
    if (kappa > 40.0L) return 1.0L - 1.0L / kappa;  // coth - 1 < 1e-34
    return std::cosh(kappa) / std::sinh(kappa) - 1.0L / kappa;
}

// Unit direction at polar angle theta / azimuth phi in the frame around `axis` (double).
// The axis is renormalised in double (float-rounded unit vectors are off by ~6e-8, which
// matters for kappa >= 1e5).
inline glm::dvec3 directionAroundAxis(glm::dvec3 axis, double theta, double phi) {
    axis = glm::normalize(axis);
    const OrthonormalBasis frame = buildOrthonormalBasis(glm::vec3(axis));
    const glm::dvec3 tangent = glm::normalize(glm::dvec3(frame.tangent));
    const glm::dvec3 bitangent = glm::normalize(glm::cross(axis, tangent));
    return std::sin(theta) * (std::cos(phi) * tangent + std::sin(phi) * bitangent) +
           std::cos(theta) * axis;
}

// n-point Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n).
struct GaussLegendre {
    std::vector<double> nodes;
    std::vector<double> weights;
    explicit GaussLegendre(int n) {
        for (int i = 0; i < n; ++i) {
            double x = std::cos(kPiLong * (i + 0.75) / (n + 0.5));
            double derivative = 1.0;
            for (int iteration = 0; iteration < 100; ++iteration) {
                double p0 = 1.0, p1 = x;
                for (int k = 2; k <= n; ++k) {
                    const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                    p0 = p1;
                    p1 = p2;
                }
                derivative = n * (x * p1 - p0) / (x * x - 1.0);
                const double step = p1 / derivative;
                x -= step;
                if (std::abs(step) < 1e-16) break;
            }
            nodes.push_back(x);
            weights.push_back(2.0 / ((1.0 - x * x) * derivative * derivative));
        }
    }
};

// Integral over S^2 by the n-point spherical Fibonacci rule (equal weights 4 pi / n).
inline double fibonacciIntegral(const std::function<double(glm::vec3)>& f, uint32_t n) {
    double sum = 0.0;
    for (uint32_t i = 0; i < n; ++i) sum += f(sphericalFibonacciPoint(i, n));
    return sum * 4.0 * kPiLong / n;
}

// Integral over S^2 in polar coordinates around `axis`: theta panels that double in width from
// `angularScale` / 16 up to pi (12-point Gauss-Legendre each), `phiCount` equally spaced
// azimuths (periodic trapezoid rule). Accurate for functions concentrated within a few
// angularScale of the axis (e.g. a vMF lobe of kappa ~ 1/angularScale^2) and for smooth broad
// ones alike. f receives a double-precision unit direction.
// thetaStart > 0 integrates only the cap complement theta in [thetaStart, pi].
inline double polarIntegral(const std::function<double(glm::dvec3)>& f, glm::dvec3 axis,
                            double angularScale, int phiCount = 64, double thetaStart = 0.0) {
    static const GaussLegendre rule(12);
    std::vector<double> edges = {thetaStart};
    double width = std::min(angularScale, kPiLong) / 16.0;
    while (edges.back() < kPiLong) {
        edges.push_back(std::min(kPiLong, edges.back() + width));
        width *= 2.0;
    }
    double total = 0.0;
    for (size_t panel = 0; panel + 1 < edges.size(); ++panel) {
        const double center = 0.5 * (edges[panel] + edges[panel + 1]);
        const double half = 0.5 * (edges[panel + 1] - edges[panel]);
        for (size_t node = 0; node < rule.nodes.size(); ++node) {
            const double theta = center + half * rule.nodes[node];
            double ring = 0.0;
            for (int p = 0; p < phiCount; ++p) {
                const double phi = 2.0 * kPiLong * (p + 0.5) / phiCount;
                ring += f(directionAroundAxis(axis, theta, phi));
            }
            total += rule.weights[node] * half * std::sin(theta) * ring * 2.0 * kPiLong / phiCount;
        }
    }
    return total;
}

// Result of a chi-square goodness-of-fit test.
struct ChiSquareResult {
    double statistic = 0.0;
    int degreesOfFreedom = 0;
    double pValue = 0.0;
    double expectedTotal = 0.0;  // sum of expected probabilities (should be ~1)
};

// Upper tail of the chi-square distribution, Wilson-Hilferty normal approximation (accurate
// to a few percent of the p-value for dof >= 10, which is all a pass/fail threshold needs).
inline double chiSquareUpperTail(double statistic, int degreesOfFreedom) {
    const double k = degreesOfFreedom;
    const double z =
        (std::cbrt(statistic / k) - (1.0 - 2.0 / (9.0 * k))) / std::sqrt(2.0 / (9.0 * k));
    return 0.5 * std::erfc(z / std::sqrt(2.0));
}

// Chi-square test of a direction sampler against a density. Bins: thetaBins x phiBins cells in
// the frame around `axis` for theta in [0, thetaMax], plus one cell for theta > thetaMax (if
// thetaMax < pi). Expected counts integrate `pdf` per cell with 6x6 Gauss-Legendre points;
// cells expecting fewer than 5 samples are pooled (as in pbrt-v4's tests).
inline ChiSquareResult chiSquareTest(const std::function<glm::vec3(std::mt19937&)>& sampler,
                                     const std::function<double(glm::dvec3)>& pdf,
                                     glm::dvec3 axis, double thetaMax, int thetaBins,
                                     int phiBins, int sampleCount, uint32_t seed) {
    thetaMax = std::min(thetaMax, kPiLong);
    axis = glm::normalize(axis);
    const bool tailBin = thetaMax < kPiLong;
    const int cellCount = thetaBins * phiBins + (tailBin ? 1 : 0);
    std::vector<double> observed(cellCount, 0.0), expected(cellCount, 0.0);

    const OrthonormalBasis frame = buildOrthonormalBasis(glm::vec3(axis));
    const glm::dvec3 tangent = glm::normalize(glm::dvec3(frame.tangent));
    const glm::dvec3 bitangent = glm::normalize(glm::cross(axis, tangent));
    std::mt19937 rng(seed);
    for (int s = 0; s < sampleCount; ++s) {
        const glm::dvec3 direction = glm::normalize(glm::dvec3(sampler(rng)));
        const double theta = safeAcos(glm::dot(direction, axis));
        double phi = std::atan2(glm::dot(direction, bitangent), glm::dot(direction, tangent));
        if (phi < 0.0) phi += 2.0 * kPiLong;
        if (theta >= thetaMax) {
            observed[cellCount - 1] += 1.0;
            continue;
        }
        const int thetaIndex = std::min(thetaBins - 1, int(theta / thetaMax * thetaBins));
        const int phiIndex = std::min(phiBins - 1, int(phi / (2.0 * kPiLong) * phiBins));
        observed[thetaIndex * phiBins + phiIndex] += 1.0;
    }

    static const GaussLegendre rule(6);
    double binned = 0.0;
    for (int t = 0; t < thetaBins; ++t) {
        const double theta0 = thetaMax * t / thetaBins, theta1 = thetaMax * (t + 1) / thetaBins;
        for (int p = 0; p < phiBins; ++p) {
            const double phi0 = 2.0 * kPiLong * p / phiBins;
            const double phi1 = 2.0 * kPiLong * (p + 1) / phiBins;
            double integral = 0.0;
            for (size_t i = 0; i < rule.nodes.size(); ++i) {
                const double theta = 0.5 * (theta0 + theta1) + 0.5 * (theta1 - theta0) * rule.nodes[i];
                for (size_t j = 0; j < rule.nodes.size(); ++j) {
                    const double phi = 0.5 * (phi0 + phi1) + 0.5 * (phi1 - phi0) * rule.nodes[j];
                    integral += rule.weights[i] * rule.weights[j] * std::sin(theta) *
                                pdf(directionAroundAxis(axis, theta, phi));
                }
            }
            integral *= 0.25 * (theta1 - theta0) * (phi1 - phi0);
            expected[t * phiBins + p] = integral;
            binned += integral;
        }
    }
    if (tailBin) {
        // The tail cell gets the remaining probability, integrated separately for the check.
        const double tail = polarIntegral(pdf, axis, thetaMax, 128, thetaMax);
        expected[cellCount - 1] = tail;
        binned += tail;
    }

    ChiSquareResult result;
    result.expectedTotal = binned;
    // Pool low-expectation cells.
    std::vector<int> order(cellCount);
    for (int i = 0; i < cellCount; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return expected[a] < expected[b]; });
    double pooledExpected = 0.0, pooledObserved = 0.0;
    int usedCells = 0;
    for (int index : order) {
        const double e = expected[index] * sampleCount;
        if (e < 5.0) {
            pooledExpected += e;
            pooledObserved += observed[index];
            continue;
        }
        result.statistic += (observed[index] - e) * (observed[index] - e) / e;
        ++usedCells;
    }
    if (pooledExpected > 0.0) {
        result.statistic += (pooledObserved - pooledExpected) * (pooledObserved - pooledExpected) /
                            std::max(pooledExpected, 1e-300);
        ++usedCells;
    }
    result.degreesOfFreedom = std::max(1, usedCells - 1);
    result.pValue = chiSquareUpperTail(result.statistic, result.degreesOfFreedom);
    return result;
}

// Uniform float in [0, 1).
inline float uniformFloat(std::mt19937& rng) {
    // libstdc++ can round a float draw up to 1.0: clamp to the largest float below 1.
    return std::min(std::uniform_real_distribution<float>(0.0f, 1.0f)(rng), 0x1.fffffep-1f);
}

inline glm::vec3 randomUnitVector(std::mt19937& rng) {
    std::normal_distribution<float> normal(0.0f, 1.0f);
    glm::vec3 v;
    do {
        v = glm::vec3{normal(rng), normal(rng), normal(rng)};  // braces: evaluated left to right
    } while (glm::dot(v, v) < 1e-6f);
    return glm::normalize(v);
}

}  // namespace guiding::test
