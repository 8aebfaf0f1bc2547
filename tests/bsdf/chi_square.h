// A reusable chi-square goodness-of-fit test of a sampler of directions on the sphere against
// the solid-angle pdf it claims (after pbrt-v4's and Mitsuba's BSDF sampling tests):
//  1. draw `sampleCount` directions and histogram them over (theta, phi) bins (theta rather
//     than cos(theta) so that lobes near the poles are resolved),
//  2. expected count of each bin = sampleCount * integral of pdf over the bin, computed by
//     nested adaptive Simpson quadrature of pdf(theta, phi) sin(theta),
//  3. pool bins with an expected count below `minExpectedCount` into one cell,
//  4. Pearson's statistic and its p-value (upper tail of chi^2 with cells - 1 degrees of
//     freedom). A bin with essentially zero expectation but observed samples fails outright.
// Callers compare the p-value against sidakSignificance(overall, numberOfTests).
#pragma once

#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <string>

#include "host/bsdf/bsdf.h"

namespace pg::test {

struct ChiSquareConfig {
    int thetaBins = 36;  // over [0, pi]
    int phiBins = 72;    // over [0, 2 pi)
    int sampleCount = 1000000;
    double minExpectedCount = 5.0;       // pooling threshold
    double integrationTolerance = 1e-8;  // absolute, per bin, of the pdf integral
    uint64_t seed = 1;
};

struct ChiSquareResult {
    double pValue = 0.0;
    double statistic = 0.0;
    int degreesOfFreedom = 0;
    double pdfIntegral = 0.0;      // integral of the pdf over the sphere
    double sampledFraction = 0.0;  // produced samples / sampleCount
    std::string failure;           // non-empty: failed before the statistic (zero-expectation bin)
};

// Draws one direction. Returns false for no sample (counted nowhere: the pdf must integrate
// to the probability of producing a sample). `u` gives three uniform numbers in [0,1).
using DirectionSampler = std::function<bool(float uComponent, glm::vec2 u, glm::vec3* direction)>;
using DirectionPdf = std::function<double(glm::vec3 direction)>;

ChiSquareResult runChiSquareTest(const DirectionSampler& sampler, const DirectionPdf& pdf,
                                 const ChiSquareConfig& config);

// Integral of f over the directions with theta in [theta0, theta1], phi in [phi0, phi1]
// (solid angle measure), by nested adaptive Simpson quadrature; `tolerance` is absolute.
double integrateOverSphericalRectangle(const DirectionPdf& f, double theta0, double theta1,
                                       double phi0, double phi1, double tolerance);

// Integral of f over the whole sphere, as a sum over thetaCells x phiCells rectangles.
double integrateOverSphere(const DirectionPdf& f, int thetaCells, int phiCells, double tolerance);

// Upper tail probability P(X >= statistic) for X ~ chi^2 with `degreesOfFreedom`.
double chiSquareUpperTail(double statistic, int degreesOfFreedom);

// Per-test significance level such that `testCount` independent tests jointly reject a correct
// sampler with probability `overallSignificance` (Sidak correction).
double sidakSignificance(double overallSignificance, int testCount);

// The chi-square test of bsdfSample against bsdfPdf at wo, printed as "[chi2] <label> theta_o
// ... p = ..." and checked with GoogleTest: no failure, a p-value above `significance`, and the
// pdf's integral equal to the fraction of samples produced (within 3e-3).
void expectBsdfSamplingMatchesItsPdf(const BsdfParams& params, glm::vec3 wo, const std::string& label,
                                     int sampleCount, uint64_t seed, double significance);

}  // namespace pg::test
