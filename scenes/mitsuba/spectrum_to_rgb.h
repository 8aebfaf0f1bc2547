// Colour conversions the loader needs to turn Mitsuba's colour parameters into the renderer's
// linear RGB (Rec. 709 primaries): the sRGB transfer curve, and sampled spectra -> CIE XYZ ->
// linear sRGB the way Mitsuba 3's RGB variants do it at load time (integrate the piecewise-linear
// spectrum against the CIE 1931 colour-matching functions, normalise by the integral of y-bar so
// that a constant spectrum of 1 has Y = 1, convert XYZ to linear sRGB; no illuminant weighting).
// The colour-matching functions are the multi-lobe piecewise-Gaussian fit of Wyman, Sloan and
// Shirley 2013 ("Simple Analytic Approximations to the CIE XYZ Color Matching Functions"), whose
// error against the tabulated CIE 1931 2-degree observer is below the precision of the spectra
// that scenes contain.
#pragma once

#include <vector>

#include <glm/glm.hpp>

namespace pg::mitsuba {

// Shortest and longest wavelength (nm) of the integration, Mitsuba's CIE range.
constexpr float kCieMinWavelength = 360.0f;
constexpr float kCieMaxWavelength = 830.0f;

// sRGB-encoded component in [0, 1] -> linear (IEC 61966-2-1 piecewise curve).
float srgbToLinear(float encoded);
glm::vec3 srgbToLinear(glm::vec3 encoded);

// CIE 1931 2-degree colour-matching functions (x-bar, y-bar, z-bar) at `wavelengthNm`.
glm::vec3 cieColorMatching(float wavelengthNm);

// CIE XYZ -> linear sRGB (Rec. 709 primaries, D65 white).
glm::vec3 xyzToLinearSrgb(glm::vec3 xyz);

// Converts a spectrum sampled at increasing `wavelengthsNm` (piecewise linear between samples,
// zero outside them) to linear sRGB. Preconditions (checked by the caller): same sizes, at least
// one sample, strictly increasing wavelengths. A single sample is a constant spectrum.
glm::vec3 sampledSpectrumToLinearSrgb(const std::vector<float>& wavelengthsNm,
                                      const std::vector<float>& values);

// Planck's black-body spectral radiance at `temperatureKelvin`, in W / (m^2 sr nm) (Mitsuba 0.6's
// BlackBodySpectrum units).
double blackBodyRadiance(double wavelengthNm, double temperatureKelvin);

// A black body at `temperatureKelvin` (> 0) in linear sRGB, the way Mitsuba 0.6 reads
// <blackbody temperature="T" scale="s"/> in its RGB builds (Planck's spectrum converted as the
// sampled spectra above, 1 nm steps over the CIE range), before the scale.
glm::vec3 blackBodyToLinearSrgb(float temperatureKelvin);

}  // namespace pg::mitsuba
