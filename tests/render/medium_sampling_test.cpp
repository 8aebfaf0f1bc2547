// The pure functions of the homogeneous media (host/media/): the Henyey-Greenstein phase
// function against numerical integration (normalisation, mean cosine g, its inverse CDF), the
// sampled directions, and the free-flight sampler's expectations (surface weight Tr(tMax),
// scattering weight integrating to the single-scattering integral) per channel, at the extremes
// (g near +-1, huge and zero extinction, infinite segments).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "host/media/homogeneous_medium.h"
#include "host/media/phase_function.h"

namespace pg {
namespace {

constexpr double kPiD = 3.14159265358979323846;

// 2 pi * integral over cos in [lo, hi] of f(cos) p(cos), midpoint rule.
template <typename F>
double integrateOverCosine(const PhaseFunction& phase, double lo, double hi, F f, int steps = 200000) {
    double sum = 0.0;
    const double h = (hi - lo) / steps;
    for (int i = 0; i < steps; ++i) {
        const double mu = lo + (i + 0.5) * h;
        sum += f(mu) * double(phaseValue(phase, float(mu)));
    }
    return 2.0 * kPiD * sum * h;
}

const float kGs[] = {-0.95f, -0.5f, -1e-5f, 0.0f, 0.3f, 0.8f, 0.95f};

TEST(PhaseFunction, NormalisedWithMeanCosineG) {
    for (const float g : kGs) {
        const PhaseFunction phase{PhaseFunctionType::HenyeyGreenstein, g};
        EXPECT_NEAR(integrateOverCosine(phase, -1.0, 1.0, [](double) { return 1.0; }), 1.0, 2e-4)
            << "g " << g;
        EXPECT_NEAR(integrateOverCosine(phase, -1.0, 1.0, [](double mu) { return mu; }), g, 2e-4)
            << "g " << g;
    }
    const PhaseFunction isotropic{PhaseFunctionType::Isotropic, 0.7f};  // g is not used
    EXPECT_FLOAT_EQ(phaseValue(isotropic, 1.0f), 1.0f / (4.0f * float(kPiD)));
    EXPECT_FLOAT_EQ(phaseValue(isotropic, -1.0f), 1.0f / (4.0f * float(kPiD)));
    // Forward scattering for g > 0: the unscattered direction (cos 1) is the most likely.
    const PhaseFunction forward{PhaseFunctionType::HenyeyGreenstein, 0.8f};
    EXPECT_GT(phaseValue(forward, 1.0f), 100.0f * phaseValue(forward, -1.0f));
}

TEST(PhaseFunction, SampledCosineInvertsTheCdf) {
    for (const float g : kGs) {
        const PhaseFunction phase{PhaseFunctionType::HenyeyGreenstein, g};
        float previous = -2.0f;
        for (int i = 0; i <= 20; ++i) {
            const float u = std::min(i / 20.0f, 0.99999994f);
            const float cosine = samplePhaseCosine(phase, u);
            ASSERT_GE(cosine, -1.0f);
            ASSERT_LE(cosine, 1.0f);
            EXPECT_GE(cosine, previous) << "monotone in u, g " << g;
            previous = cosine;
            // P(cos <= sampled) == u
            const double cdf = integrateOverCosine(phase, -1.0, cosine, [](double) { return 1.0; }, 20000);
            EXPECT_NEAR(cdf, u, 3e-3) << "g " << g << " u " << u;
        }
    }
}

TEST(PhaseFunction, SampledDirectionsAgreeWithTheirDensity) {
    const glm::vec3 wIn = glm::normalize(glm::vec3(0.3f, -0.8f, 0.52f));
    for (const float g : kGs) {
        const PhaseFunction phase{PhaseFunctionType::HenyeyGreenstein, g};
        for (int i = 0; i < 64; ++i) {
            const glm::vec2 u((i % 8 + 0.5f) / 8.0f, (i / 8 + 0.5f) / 8.0f);
            float pdf = 0.0f;
            const glm::vec3 wOut = samplePhase(phase, wIn, u, &pdf);
            EXPECT_NEAR(glm::length(wOut), 1.0f, 1e-5f);
            EXPECT_NEAR(glm::dot(wIn, wOut), samplePhaseCosine(phase, u.x), 2e-5f);
            EXPECT_NEAR(pdf, phaseValue(phase, glm::dot(wIn, wOut)), 1e-3f * pdf) << "g " << g;
            EXPECT_GT(pdf, 0.0f);
        }
    }
}

Medium makeMedium(Rgb sigmaA, Rgb sigmaS) {
    Medium medium;
    medium.sigmaA = sigmaA;
    medium.sigmaS = sigmaS;
    return medium;
}

TEST(HomogeneousMedium, TransmittanceAtTheExtremes) {
    const Rgb t = mediumTransmittance(Rgb(0.0f, 1.0f, 1e6f), 2.0f);
    EXPECT_EQ(t.x, 1.0f);
    EXPECT_FLOAT_EQ(t.y, std::exp(-2.0f));
    EXPECT_EQ(t.z, 0.0f);
    const Rgb infinite = mediumTransmittance(Rgb(0.0f, 1e-30f, 5.0f), INFINITY);
    EXPECT_EQ(infinite.x, 1.0f);
    EXPECT_EQ(infinite.y, 0.0f);
    EXPECT_EQ(infinite.z, 0.0f);
}

// Stratified expectations of the free-flight sampler over (uChannel, uDistance): passing the
// surface must weigh Tr(tMax) on average, scattering sigma_s (1 - Tr(tMax)) / sigma_t, and
// scattering times t the first moment integral sigma_s * int_0^tMax t exp(-sigma_t t) dt.
TEST(HomogeneousMedium, FreeFlightIsUnbiasedPerChannel) {
    struct Case {
        Rgb sigmaA, sigmaS;
        float tMax;
    };
    const Case cases[] = {
        {Rgb(0.0f), Rgb(1.0f), 1.0f},                          // grey, albedo 1
        {Rgb(0.1f, 0.5f, 2.0f), Rgb(0.9f, 0.5f, 0.2f), 2.0f},  // chromatic
        {Rgb(0.0f, 0.2f, 0.0f), Rgb(3.0f, 0.0f, 0.0f), 0.7f},  // a channel with sigma_t = 0
        {Rgb(0.0f), Rgb(1e5f, 1.0f, 1e-3f), 5.0f},             // huge and tiny extinction
        {Rgb(0.2f), Rgb(0.3f, 0.6f, 1.2f), INFINITY},          // an infinite segment
    };
    const int n = 1024;
    for (const Case& c : cases) {
        const Medium medium = makeMedium(c.sigmaA, c.sigmaS);
        const Rgb sigmaT = medium.sigmaT();
        Rgb passing(0.0f), scattering(0.0f), moment(0.0f);
        for (int channel = 0; channel < 3; ++channel) {
            for (int i = 0; i < n; ++i) {
                const float uChannel = (channel + 0.5f) / 3.0f;
                const MediumDistanceSample s =
                    sampleMediumDistance(medium, c.tMax, uChannel, (i + 0.5f) / n);
                ASSERT_TRUE(std::isfinite(s.weight.x) && std::isfinite(s.weight.y) &&
                            std::isfinite(s.weight.z));
                if (s.scattered) {
                    EXPECT_LT(s.distance, c.tMax);
                    scattering += s.weight / float(3 * n);
                    moment += s.weight * s.distance / float(3 * n);
                } else {
                    passing += s.weight / float(3 * n);
                }
            }
        }
        const Rgb tr = mediumTransmittance(sigmaT, c.tMax);
        for (int k = 0; k < 3; ++k) {
            const double st = sigmaT[k], ss = c.sigmaS[k];
            const double expectedScattering = st > 0.0 ? ss * (1.0 - tr[k]) / st : 0.0;
            // int_0^T t e^{-st t} dt = (1 - e^{-st T} (1 + st T)) / st^2
            const double T = c.tMax;
            const double expectedMoment =
                st > 0.0 ? ss * (std::isinf(T) ? 1.0 : 1.0 - std::exp(-st * T) * (1.0 + st * T)) / (st * st)
                         : 0.0;
            EXPECT_NEAR(passing[k], tr[k], 0.02 * tr[k] + 1e-4) << "channel " << k;
            EXPECT_NEAR(scattering[k], expectedScattering, 0.02 * expectedScattering + 1e-4)
                << "channel " << k;
            EXPECT_NEAR(moment[k], expectedMoment, 0.03 * expectedMoment + 1e-4) << "channel " << k;
        }
    }
}

TEST(HomogeneousMedium, PureAbsorberIsNeverScatteredIn) {
    const Medium medium = makeMedium(Rgb(0.5f, 1.0f, 2.0f), Rgb(0.0f));
    for (float u : {0.0f, 0.3f, 0.999f}) {
        const MediumDistanceSample s = sampleMediumDistance(medium, 1.5f, u, u);
        EXPECT_FALSE(s.scattered);
        EXPECT_FLOAT_EQ(s.weight.x, std::exp(-0.75f));
        EXPECT_FLOAT_EQ(s.weight.y, std::exp(-1.5f));
        EXPECT_FLOAT_EQ(s.weight.z, std::exp(-3.0f));
    }
}

}  // namespace
}  // namespace pg
