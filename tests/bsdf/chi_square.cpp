#include "chi_square.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "bsdf_test_support.h"

namespace pg::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

double sqr(double x) { return x * x; }

// Regularized lower incomplete gamma P(a, x) by its power series (x < a + 1).
double lowerGammaSeries(double a, double x) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 100000; ++n) {
        term *= x / (a + n);
        sum += term;
        if (std::abs(term) < std::abs(sum) * 1e-15) break;
    }
    return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Regularized upper incomplete gamma Q(a, x) by Lentz's continued fraction (x >= a + 1).
double upperGammaContinuedFraction(double a, double x) {
    const double tiny = 1e-300;
    double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
    for (int i = 1; i < 100000; ++i) {
        const double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (std::abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1.0 / d;
        const double delta = d * c;
        h *= delta;
        if (std::abs(delta - 1.0) < 1e-15) break;
    }
    return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

// Adaptive Simpson on [a, b] with known end and midpoint values; at least `minDepth` levels.
template <typename F>
double adaptiveSimpson(const F& f, double a, double b, double fa, double fm, double fb,
                       double whole, double tolerance, int depth, int minDepth) {
    const double m = 0.5 * (a + b);
    const double lm = 0.5 * (a + m), rm = 0.5 * (m + b);
    const double flm = f(lm), frm = f(rm);
    const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
    const double right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
    const double delta = left + right - whole;
    if (depth <= 0 || (minDepth <= 0 && std::abs(delta) <= 15.0 * tolerance))
        return left + right + delta / 15.0;
    return adaptiveSimpson(f, a, m, fa, flm, fm, left, 0.5 * tolerance, depth - 1, minDepth - 1) +
           adaptiveSimpson(f, m, b, fm, frm, fb, right, 0.5 * tolerance, depth - 1, minDepth - 1);
}

template <typename F>
double integrate(const F& f, double a, double b, double tolerance) {
    const double fa = f(a), fm = f(0.5 * (a + b)), fb = f(b);
    const double whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
    return adaptiveSimpson(f, a, b, fa, fm, fb, whole, tolerance, 12, 2);
}

}  // namespace

double integrateOverSphericalRectangle(const DirectionPdf& f, double theta0, double theta1,
                                       double phi0, double phi1, double tolerance) {
    const double thetaWidth = theta1 - theta0;
    auto overTheta = [&](double theta) {
        const double sinTheta = std::sin(theta), cosTheta = std::cos(theta);
        auto overPhi = [&](double phi) {
            const glm::vec3 w(float(sinTheta * std::cos(phi)), float(sinTheta * std::sin(phi)),
                              float(cosTheta));
            return f(w);
        };
        return sinTheta * integrate(overPhi, phi0, phi1, tolerance / thetaWidth);
    };
    return integrate(overTheta, theta0, theta1, tolerance);
}

double integrateOverSphere(const DirectionPdf& f, int thetaCells, int phiCells, double tolerance) {
    const double thetaStep = kPi / thetaCells, phiStep = 2.0 * kPi / phiCells;
    double sum = 0.0;
    for (int t = 0; t < thetaCells; ++t)
        for (int p = 0; p < phiCells; ++p)
            sum += integrateOverSphericalRectangle(f, t * thetaStep, (t + 1) * thetaStep,
                                                   p * phiStep, (p + 1) * phiStep, tolerance);
    return sum;
}

double chiSquareUpperTail(double statistic, int degreesOfFreedom) {
    if (degreesOfFreedom <= 0) return 1.0;
    if (statistic <= 0.0) return 1.0;
    const double a = 0.5 * degreesOfFreedom, x = 0.5 * statistic;
    if (x < a + 1.0) return 1.0 - lowerGammaSeries(a, x);
    return upperGammaContinuedFraction(a, x);
}

double sidakSignificance(double overallSignificance, int testCount) {
    return 1.0 - std::pow(1.0 - overallSignificance, 1.0 / double(std::max(testCount, 1)));
}

ChiSquareResult runChiSquareTest(const DirectionSampler& sampler, const DirectionPdf& pdf,
                                 const ChiSquareConfig& config) {
    const int thetaBins = config.thetaBins, phiBins = config.phiBins;
    const double thetaStep = kPi / thetaBins, phiStep = 2.0 * kPi / phiBins;
    ChiSquareResult result;

    // 1. Histogram of the sampled directions.
    std::vector<double> observed(size_t(thetaBins) * phiBins, 0.0);
    TestRandom random(config.seed);
    int produced = 0;
    for (int i = 0; i < config.sampleCount; ++i) {
        const float uComponent = random.uniform();
        const glm::vec2 u = random.uniform2();
        glm::vec3 w;
        if (!sampler(uComponent, u, &w)) continue;
        ++produced;
        const double theta =
            std::acos(std::clamp(double(w.z) / glm::length(glm::dvec3(w)), -1.0, 1.0));
        double phi = std::atan2(double(w.y), double(w.x));
        if (phi < 0.0) phi += 2.0 * kPi;
        const int t = std::clamp(int(theta / thetaStep), 0, thetaBins - 1);
        const int p = std::clamp(int(phi / phiStep), 0, phiBins - 1);
        observed[size_t(t) * phiBins + p] += 1.0;
    }
    result.sampledFraction = double(produced) / config.sampleCount;

    // 2. Expected counts: integral of pdf over each bin (solid angle sin(theta) dtheta dphi).
    std::vector<double> expected(observed.size(), 0.0);
    double pdfIntegral = 0.0;
    for (int t = 0; t < thetaBins; ++t) {
        for (int p = 0; p < phiBins; ++p) {
            const double integral = integrateOverSphericalRectangle(
                pdf, t * thetaStep, (t + 1) * thetaStep, p * phiStep, (p + 1) * phiStep,
                config.integrationTolerance);
            expected[size_t(t) * phiBins + p] = integral * config.sampleCount;
            pdfIntegral += integral;
        }
    }
    result.pdfIntegral = pdfIntegral;

    // 3. Bins the pdf says are (numerically) empty must not receive samples.
    for (size_t i = 0; i < expected.size(); ++i) {
        if (expected[i] < 1e-9 * config.sampleCount && observed[i] > 0.0) {
            result.failure = "bin theta " + std::to_string(i / phiBins) + ", phi " +
                             std::to_string(i % phiBins) + " has " + std::to_string(observed[i]) +
                             " samples but pdf integral " + std::to_string(expected[i]);
            return result;
        }
    }

    // 4. Pool low-expectation bins (in increasing order of expectation) and sum Pearson's terms.
    std::vector<size_t> order(expected.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return expected[a] < expected[b]; });
    double pooledExpected = 0.0, pooledObserved = 0.0, statistic = 0.0;
    int cells = 0;
    for (size_t index : order) {
        if (expected[index] == 0.0) continue;  // empty and unobserved (checked above)
        if (expected[index] < config.minExpectedCount) {
            pooledExpected += expected[index];
            pooledObserved += observed[index];
            continue;
        }
        if (pooledExpected > 0.0 && pooledExpected < config.minExpectedCount) {
            // Keep growing the pool with the smallest regular bins until it is large enough.
            pooledExpected += expected[index];
            pooledObserved += observed[index];
            continue;
        }
        statistic += sqr(observed[index] - expected[index]) / expected[index];
        ++cells;
    }
    if (pooledExpected > 0.0) {
        statistic += sqr(pooledObserved - pooledExpected) / pooledExpected;
        ++cells;
    }
    result.statistic = statistic;
    result.degreesOfFreedom = cells - 1;
    result.pValue = chiSquareUpperTail(statistic, cells - 1);
    return result;
}

void expectBsdfSamplingMatchesItsPdf(const BsdfParams& params, glm::vec3 wo, const std::string& label,
                                     int sampleCount, uint64_t seed, double significance) {
    DirectionSampler sampler = [&](float uc, glm::vec2 u, glm::vec3* direction) {
        BsdfSample s;
        if (!bsdfSample(params, wo, uc, u, &s)) return false;
        *direction = s.wi;
        return true;
    };
    DirectionPdf pdf = [&](glm::vec3 wi) { return double(bsdfPdf(params, wo, wi)); };
    ChiSquareConfig config;
    config.sampleCount = sampleCount;
    config.seed = seed;
    const ChiSquareResult result = runChiSquareTest(sampler, pdf, config);
    const double thetaO = std::acos(std::clamp(double(wo.z), -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
    std::printf("[chi2] %-36s theta_o %5.1f p = %.4f dof %d integral %.5f produced %.5f\n",
                label.c_str(), thetaO, result.pValue, result.degreesOfFreedom, result.pdfIntegral,
                result.sampledFraction);
    EXPECT_TRUE(result.failure.empty()) << label << ": " << result.failure;
    EXPECT_GT(result.pValue, significance) << label << " theta_o " << thetaO;
    EXPECT_NEAR(result.pdfIntegral, result.sampledFraction, 3e-3) << label;
}

}  // namespace pg::test
