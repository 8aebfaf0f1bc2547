// Colour conversions the loader needs to turn Mitsuba's colour parameters into the renderer's
// linear RGB (Rec. 709 primaries): the sRGB transfer curve, and sampled spectra (wavelength:value
// lists, spectrum files, black bodies) -> CIE XYZ -> linear sRGB exactly the way each Mitsuba
// dialect does it at load time in its RGB builds. The two dialects differ:
//
// Mitsuba 3 (scalar_rgb; spectrum_list_to_srgb in src/core/spectrum.cpp and
// create_texture_from_spectrum in src/core/xml.cpp of mitsuba-renderer/mitsuba3):
//  - the values are first multiplied by MI_CIE_Y_NORMALIZATION = 1 / 106.7502593994140625;
//  - the spectrum (linear between samples, zero outside them) is sampled at 1000 wavelengths
//    360 + 470 i / 999 nm (i = 0..999, both ends included), each weighted 470 / 1000 nm;
//  - the CIE 1931 curves there are the 5 nm table, linearly interpolated;
//  - reflectances and the unbounded coefficients (eta, k, int_ior, ext_ior, sigma_t) are also
//    weighted by the CIE D65 spectrum (5 nm table, linearly interpolated, times
//    1 / 98.99741751876255), so that a reflectance of 1 is white; emitter parameters are not;
//  - XYZ -> sRGB with the matrix below; a reflectance is then clamped to [0, 1], anything else
//    to >= 0 (both done by the caller, who warns);
//  - a uniform <spectrum value="v"/> is grey v, except directly inside an emitter, where it is
//    v * xyz_to_srgb(1, 1, 1) (equal-energy white, slightly purple in sRGB).
//
// Mitsuba 0.6 (Spectrum::fromContinuousSpectrum with SPECTRUM_SAMPLES == 3, InterpolatedSpectrum
// in src/libcore/spectrum.cpp, and the <spectrum> case of src/librender/scenehandler.cpp of
// mitsuba-renderer/mitsuba):
//  - the sampled spectrum is zero-extended: a 0 sample is added one average spacing before the
//    first and after the last sample where those are not already 0;
//  - X, Y, Z are the integrals over 360-830 nm of the spectrum times the 1 nm CIE 1931 table
//    (linear between its samples), divided by the integral of that y-bar; no illuminant weighting
//    for any parameter. Mitsuba integrates the product with adaptive Gauss-Lobatto quadrature;
//    the product of two piecewise-linear functions is piecewise quadratic, so it is integrated
//    here exactly, piece by piece (Simpson's rule), which that quadrature converges to;
//  - XYZ -> sRGB with the same matrix, then negative components clamped to 0 (the caller).
#pragma once

#include <vector>

#include <glm/glm.hpp>

namespace pg::mitsuba {

// Shortest and longest wavelength (nm) of the integration, Mitsuba's CIE range.
constexpr float kCieMinWavelength = 360.0f;
constexpr float kCieMaxWavelength = 830.0f;

// Which Mitsuba's conversion to reproduce (the scene's version: 0.x or 2+/3).
enum class SpectrumDialect { Mitsuba3, Mitsuba06 };

// What the spectrum is, as far as the conversion cares (Mitsuba 3's xml.cpp distinguishes these):
// a reflectance-like bounded colour, an emitter's emission, or an unbounded coefficient that is
// not an emission (eta, k, int_ior, ext_ior, sigma_t).
enum class SpectrumRole { Reflectance, Emission, UnboundedCoefficient };

namespace cie {
// The tabulated data, cie1931_tables.cpp: CIE 1931 2-degree x-bar, y-bar, z-bar at 1 nm over
// 360-830 nm, and the CIE D65 illuminant at 5 nm over 360-830 nm.
constexpr int kCie1nmSamples = 471;
constexpr int kCie5nmSamples = 95;
extern const float kXBar1nm[kCie1nmSamples];
extern const float kYBar1nm[kCie1nmSamples];
extern const float kZBar1nm[kCie1nmSamples];
extern const float kD65At5nm[kCie5nmSamples];
}  // namespace cie

// sRGB-encoded component in [0, 1] -> linear (IEC 61966-2-1 piecewise curve).
float srgbToLinear(float encoded);
glm::vec3 srgbToLinear(glm::vec3 encoded);

// CIE 1931 2-degree colour-matching functions (x-bar, y-bar, z-bar) at `wavelengthNm`, as Mitsuba 3
// evaluates them: the 5 nm table interpolated linearly, zero outside 360-830 nm.
glm::vec3 cieColorMatching(float wavelengthNm);

// CIE XYZ -> linear sRGB (Rec. 709 primaries, D65 white), the matrix both Mitsubas use.
glm::vec3 xyzToLinearSrgb(glm::vec3 xyz);

// Converts a spectrum sampled at increasing `wavelengthsNm` (piecewise linear between samples,
// zero outside them) to linear sRGB as `dialect` does for a parameter of the given `role`,
// before any clamping (the caller clamps: see above). Preconditions (checked by the caller):
// same sizes, at least one sample, strictly increasing wavelengths. A single sample is taken as
// a uniform spectrum of that value (neither Mitsuba gives it a meaning of its own).
glm::vec3 sampledSpectrumToLinearSrgb(const std::vector<float>& wavelengthsNm,
                                      const std::vector<float>& values, SpectrumRole role,
                                      SpectrumDialect dialect);

// A uniform spectrum <spectrum value="v"/> as `dialect` reads it for `role`: grey v, except a
// Mitsuba 3 emission, which is v * xyzToLinearSrgb(1, 1, 1). (Mitsuba 0.6 makes an emitter's
// uniform spectrum v times its D65 spectrum; in RGB builds that is taken here as grey v.)
glm::vec3 uniformSpectrumToLinearSrgb(float value, SpectrumRole role, SpectrumDialect dialect);

// Planck's black-body spectral radiance at `temperatureKelvin`, in W / (m^2 sr nm) (Mitsuba 0.6's
// BlackBodySpectrum units).
double blackBodyRadiance(double wavelengthNm, double temperatureKelvin);

// A black body at `temperatureKelvin` (> 0) in linear sRGB, the way Mitsuba 0.6 reads
// <blackbody temperature="T" scale="s"/> in its RGB builds (its only dialect with the element):
// Planck's spectrum integrated against the 1 nm CIE curves as above (no zero extension), before
// the scale and before clamping negatives.
glm::vec3 blackBodyToLinearSrgb(float temperatureKelvin);

}  // namespace pg::mitsuba
