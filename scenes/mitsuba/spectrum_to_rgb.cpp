#include "scenes/mitsuba/spectrum_to_rgb.h"

#include <cmath>

namespace pg::mitsuba {
namespace {

// One lobe of the Wyman-Sloan-Shirley fit: a Gaussian with different widths left and right of
// its peak.
double piecewiseGaussian(double x, double mean, double sigmaLeft, double sigmaRight) {
    double t = (x - mean) / (x < mean ? sigmaLeft : sigmaRight);
    return std::exp(-0.5 * t * t);
}

glm::dvec3 cieColorMatchingDouble(double nm) {
    double x = 1.056 * piecewiseGaussian(nm, 599.8, 37.9, 31.0) +
               0.362 * piecewiseGaussian(nm, 442.0, 16.0, 26.7) -
               0.065 * piecewiseGaussian(nm, 501.1, 20.4, 26.2);
    double y = 0.821 * piecewiseGaussian(nm, 568.8, 46.9, 40.5) +
               0.286 * piecewiseGaussian(nm, 530.9, 16.3, 31.1);
    double z = 1.217 * piecewiseGaussian(nm, 437.0, 11.8, 36.0) +
               0.681 * piecewiseGaussian(nm, 459.0, 26.0, 13.8);
    return glm::dvec3(x, y, z);
}

constexpr int kIntegrationSteps = 4700;  // 0.1 nm over Mitsuba's CIE range

double stepWidth() { return double(kCieMaxWavelength - kCieMinWavelength) / kIntegrationSteps; }
double stepCenter(int i) { return double(kCieMinWavelength) + (i + 0.5) * stepWidth(); }

// Integral of y-bar over the CIE range (midpoint rule), the normalisation of Y.
double yBarIntegral() {
    static const double integral = [] {
        double sum = 0.0;
        for (int i = 0; i < kIntegrationSteps; ++i) sum += cieColorMatchingDouble(stepCenter(i)).y;
        return sum * stepWidth();
    }();
    return integral;
}

}  // namespace

float srgbToLinear(float encoded) {
    if (encoded <= 0.04045f) return encoded / 12.92f;
    return float(std::pow((double(encoded) + 0.055) / 1.055, 2.4));
}

glm::vec3 srgbToLinear(glm::vec3 encoded) {
    return glm::vec3(srgbToLinear(encoded.x), srgbToLinear(encoded.y), srgbToLinear(encoded.z));
}

glm::vec3 cieColorMatching(float wavelengthNm) {
    return glm::vec3(cieColorMatchingDouble(double(wavelengthNm)));
}

glm::vec3 xyzToLinearSrgb(glm::vec3 xyz) {
    return glm::vec3(3.240479f * xyz.x - 1.537150f * xyz.y - 0.498535f * xyz.z,
                     -0.969256f * xyz.x + 1.875991f * xyz.y + 0.041556f * xyz.z,
                     0.055648f * xyz.x - 0.204043f * xyz.y + 1.057311f * xyz.z);
}

glm::vec3 sampledSpectrumToLinearSrgb(const std::vector<float>& wavelengthsNm,
                                      const std::vector<float>& values) {
    if (wavelengthsNm.size() == 1) return glm::vec3(values[0]);
    glm::dvec3 xyz(0.0);
    size_t segment = 0;
    for (int i = 0; i < kIntegrationSteps; ++i) {
        double nm = stepCenter(i);
        if (nm < wavelengthsNm.front() || nm > wavelengthsNm.back()) continue;
        while (segment + 2 < wavelengthsNm.size() && nm > wavelengthsNm[segment + 1]) ++segment;
        double a = wavelengthsNm[segment], b = wavelengthsNm[segment + 1];
        double t = (nm - a) / (b - a);
        double value = (1.0 - t) * values[segment] + t * values[segment + 1];
        xyz += value * cieColorMatchingDouble(nm);
    }
    xyz *= stepWidth() / yBarIntegral();
    return xyzToLinearSrgb(glm::vec3(xyz));
}

double blackBodyRadiance(double wavelengthNm, double temperatureKelvin) {
    constexpr double c = 299792458.0;       // m / s
    constexpr double h = 6.62606957e-34;    // J s
    constexpr double k = 1.3806488e-23;     // J / K
    const double lambda = wavelengthNm * 1e-9;  // m
    const double perMetre = 2.0 * h * c * c / std::pow(lambda, 5.0) /
                            std::expm1(h * c / (lambda * k * temperatureKelvin));
    return perMetre * 1e-9;  // W / (m^2 sr m) -> W / (m^2 sr nm)
}

glm::vec3 blackBodyToLinearSrgb(float temperatureKelvin) {
    std::vector<float> wavelengths, values;
    for (int nm = int(kCieMinWavelength); nm <= int(kCieMaxWavelength); ++nm) {
        wavelengths.push_back(float(nm));
        values.push_back(float(blackBodyRadiance(double(nm), double(temperatureKelvin))));
    }
    return sampledSpectrumToLinearSrgb(wavelengths, values);
}

}  // namespace pg::mitsuba
