#include "scenes/mitsuba/spectrum_to_rgb.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace pg::mitsuba {
namespace {

using cie::kCie1nmSamples;
using cie::kCie5nmSamples;

// Mitsuba 3's constants (include/mitsuba/core/spectrum.h of mitsuba-renderer/mitsuba3): the
// integral of its y-bar as its own 1000-sample rule computes it, and the Y of its D65 table.
constexpr double kMitsuba3YNormalization = 1.0 / 106.7502593994140625;
constexpr double kMitsuba3D65Normalization = 1.0 / 98.99741751876255;
constexpr int kMitsuba3Steps = 1000;

// Entry i of a table sampled every `spacing` nm from 360 nm, linearly interpolated the way
// Mitsuba 3's cie1931_xyz / cie_d65 do it (index clamped to the last interval, zero outside the
// CIE range). `at(i)` returns sample i.
template <typename At>
double interpolateTable(double nm, int samples, At at) {
    if (nm < kCieMinWavelength || nm > kCieMaxWavelength) return 0.0;
    const double t = (nm - kCieMinWavelength) * ((samples - 1) / double(kCieMaxWavelength - kCieMinWavelength));
    const int i0 = std::clamp(int(t), 0, samples - 2);
    const double w1 = t - i0;
    return (1.0 - w1) * at(i0) + w1 * at(i0 + 1);
}

// The 5 nm CMF samples are every fifth 1 nm sample.
glm::dvec3 cie5nm(double nm) {
    return glm::dvec3(
        interpolateTable(nm, kCie5nmSamples, [](int i) { return double(cie::kXBar1nm[5 * i]); }),
        interpolateTable(nm, kCie5nmSamples, [](int i) { return double(cie::kYBar1nm[5 * i]); }),
        interpolateTable(nm, kCie5nmSamples, [](int i) { return double(cie::kZBar1nm[5 * i]); }));
}

double d65(double nm) {
    return interpolateTable(nm, kCie5nmSamples, [](int i) { return double(cie::kD65At5nm[i]); }) *
           kMitsuba3D65Normalization;
}

glm::dvec3 xyzToSrgbDouble(glm::dvec3 c) {
    return glm::dvec3(3.240479 * c.x - 1.537150 * c.y - 0.498535 * c.z,
                      -0.969256 * c.x + 1.875991 * c.y + 0.041556 * c.z,
                      0.055648 * c.x - 0.204043 * c.y + 1.057311 * c.z);
}

// Mitsuba 3's spectrum_list_to_srgb (see the header), on values already scaled by
// MI_CIE_Y_NORMALIZATION.
glm::dvec3 mitsuba3Xyz(const std::vector<float>& wavelengths, const std::vector<float>& values,
                       bool weightByD65) {
    glm::dvec3 xyz(0.0);
    const double range = double(kCieMaxWavelength) - double(kCieMinWavelength);
    for (int i = 0; i < kMitsuba3Steps; ++i) {
        const double w = kCieMinWavelength + (i / double(kMitsuba3Steps - 1)) * range;
        if (w < wavelengths.front() || w > wavelengths.back()) continue;
        // The interval [index, index + 1] containing w: the last sample <= w, at most size - 2
        // (Mitsuba's math::find_interval).
        const auto after = std::upper_bound(wavelengths.begin(), wavelengths.end(), w,
                                            [](double x, float sample) { return x < double(sample); });
        const size_t index = std::min(size_t(std::max<std::ptrdiff_t>(after - wavelengths.begin() - 1, 0)),
                                      wavelengths.size() - 2);
        const double w0 = wavelengths[index], w1 = wavelengths[index + 1];
        const double v0 = values[index] * kMitsuba3YNormalization;
        const double v1 = values[index + 1] * kMitsuba3YNormalization;
        const double v = ((w - w1) * v0 + (w0 - w) * v1) / (w0 - w1);
        xyz += cie5nm(w) * v * (weightByD65 ? d65(w) : 1.0);
    }
    return xyz * (range / kMitsuba3Steps);
}

// A piecewise-linear function given by samples, zero outside them (Mitsuba 0.6's
// InterpolatedSpectrum::eval).
double evalPiecewiseLinear(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
    if (x < xs.front() || x > xs.back()) return 0.0;
    size_t hi = size_t(std::lower_bound(xs.begin(), xs.end(), x) - xs.begin());
    if (hi == 0) return ys.front();
    if (xs[hi] == x) return ys[hi];
    const double t = (x - xs[hi - 1]) / (xs[hi] - xs[hi - 1]);
    return ys[hi - 1] + t * (ys[hi] - ys[hi - 1]);
}

// The 1 nm CMFs (linear between samples) at nm in [360, 830].
glm::dvec3 cie1nm(double nm) {
    const double t = nm - kCieMinWavelength;
    const int i0 = std::clamp(int(std::floor(t)), 0, kCie1nmSamples - 2);
    const double w1 = t - i0;
    auto lerp = [&](const float* table) { return (1.0 - w1) * table[i0] + w1 * table[i0 + 1]; };
    return glm::dvec3(lerp(cie::kXBar1nm), lerp(cie::kYBar1nm), lerp(cie::kZBar1nm));
}

// Mitsuba 0.6's fromContinuousSpectrum in RGB builds: integral over the CIE range of the
// piecewise-linear spectrum (xs, ys) times the 1 nm CMFs, divided by the integral of y-bar.
// Between consecutive breakpoints of either function the product is a quadratic, which
// Simpson's rule integrates exactly.
glm::dvec3 mitsuba06Xyz(const std::vector<double>& xs, const std::vector<double>& ys) {
    std::vector<double> breaks;
    for (int nm = int(kCieMinWavelength); nm <= int(kCieMaxWavelength); ++nm) breaks.push_back(nm);
    for (double x : xs)
        if (x > kCieMinWavelength && x < kCieMaxWavelength) breaks.push_back(x);
    std::sort(breaks.begin(), breaks.end());
    breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
    // The spectrum is discontinuous at its ends (zero outside); evaluate each piece's ends from
    // inside the piece.
    auto spectrumIn = [&](double x, double a, double b) {
        if (b <= xs.front() || a >= xs.back()) return 0.0;
        return evalPiecewiseLinear(xs, ys, std::clamp(x, xs.front(), xs.back()));
    };
    glm::dvec3 xyz(0.0);
    for (size_t i = 0; i + 1 < breaks.size(); ++i) {
        const double a = breaks[i], b = breaks[i + 1], m = 0.5 * (a + b);
        xyz += (b - a) / 6.0 *
               (spectrumIn(a, a, b) * cie1nm(a) + 4.0 * spectrumIn(m, a, b) * cie1nm(m) +
                spectrumIn(b, a, b) * cie1nm(b));
    }
    double yBarIntegral = 0.0;  // trapezoids over the 1 nm table (InterpolatedSpectrum::average)
    for (int i = 0; i + 1 < kCie1nmSamples; ++i)
        yBarIntegral += 0.5 * (double(cie::kYBar1nm[i]) + double(cie::kYBar1nm[i + 1]));
    return xyz / yBarIntegral;
}

}  // namespace

float srgbToLinear(float encoded) {
    if (encoded <= 0.04045f) return encoded / 12.92f;
    return float(std::pow((double(encoded) + 0.055) / 1.055, 2.4));
}

glm::vec3 srgbToLinear(glm::vec3 encoded) {
    return glm::vec3(srgbToLinear(encoded.x), srgbToLinear(encoded.y), srgbToLinear(encoded.z));
}

glm::vec3 cieColorMatching(float wavelengthNm) { return glm::vec3(cie5nm(double(wavelengthNm))); }

glm::vec3 xyzToLinearSrgb(glm::vec3 xyz) { return glm::vec3(xyzToSrgbDouble(glm::dvec3(xyz))); }

glm::vec3 uniformSpectrumToLinearSrgb(float value, SpectrumRole role, SpectrumDialect dialect) {
    if (dialect == SpectrumDialect::Mitsuba3 && role == SpectrumRole::Emission)
        return glm::vec3(double(value) * xyzToSrgbDouble(glm::dvec3(1.0)));
    return glm::vec3(value);
}

glm::vec3 sampledSpectrumToLinearSrgb(const std::vector<float>& wavelengthsNm,
                                      const std::vector<float>& values, SpectrumRole role,
                                      SpectrumDialect dialect) {
    if (wavelengthsNm.size() == 1) return uniformSpectrumToLinearSrgb(values[0], role, dialect);
    if (dialect == SpectrumDialect::Mitsuba3)
        return glm::vec3(xyzToSrgbDouble(
            mitsuba3Xyz(wavelengthsNm, values, role != SpectrumRole::Emission)));
    // Mitsuba 0.6: InterpolatedSpectrum::zeroExtend, then the integral.
    std::vector<double> xs(wavelengthsNm.begin(), wavelengthsNm.end());
    std::vector<double> ys(values.begin(), values.end());
    const double spacing = (xs.back() - xs.front()) / double(xs.size() - 1);
    if (ys.front() != 0.0) {
        xs.insert(xs.begin(), xs.front() - spacing);
        ys.insert(ys.begin(), 0.0);
    }
    if (ys.back() != 0.0) {
        xs.push_back(xs.back() + spacing);
        ys.push_back(0.0);
    }
    return glm::vec3(xyzToSrgbDouble(mitsuba06Xyz(xs, ys)));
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
    // Planck's law is smooth: at 0.1 nm its linear interpolant is within ~1e-7 of it, far below
    // the tolerance of Mitsuba 0.6's quadrature.
    std::vector<double> xs, ys;
    for (int i = 0; i <= 4700; ++i) {
        const double nm = kCieMinWavelength + 0.1 * i;
        xs.push_back(nm);
        ys.push_back(blackBodyRadiance(nm, double(temperatureKelvin)));
    }
    return glm::vec3(xyzToSrgbDouble(mitsuba06Xyz(xs, ys)));
}

}  // namespace pg::mitsuba
