// The error function and its inverse in float, in the common subset of C++ and GLSL (GLSL has
// neither): the Gaussian pixel filter integrates with erfc, the Beckmann microfacet distribution
// (bsdf/microfacet_beckmann.h) masks with erfc and samples its visible slopes with erf and its
// inverse. Pure functions, finite for every finite argument.
#ifndef PG_SHADERS_SHARED_SPECIAL_FUNCTIONS_H
#define PG_SHADERS_SHARED_SPECIAL_FUNCTIONS_H

#include "shaders/shared/common_subset.h"

PG_SHARED_BEGIN

// erfc(z) for z >= 0, fractional error below 1.2e-7 (Numerical Recipes' Chebyshev fit erfcc).
PG_FN float pgErfc(float z) {
    const float t = 1.0f / (1.0f + 0.5f * z);
    const float poly =
        -1.26551223f +
        t * (1.00002368f +
             t * (0.37409196f +
                  t * (0.09678418f +
                       t * (-0.18628806f +
                            t * (0.27886807f + t * (-1.13520398f +
                                                    t * (1.48851587f + t * (-0.82215223f +
                                                                            t * 0.17087277f))))))));
    return t * exp(-z * z + poly);
}

// erf(x) for any x (odd: erf(-x) = -erf(x)), absolute error below 2e-7 (1 - erfc(|x|)).
PG_FN float pgErf(float x) {
    const float magnitude = 1.0f - pgErfc(abs(x));
    return x < 0.0f ? -magnitude : magnitude;
}

// erf^-1(x) for x in (-1, 1): Giles' single-precision fit ("Approximating the erfinv function",
// GPU Computing Gems, 2011), relative error a few 1e-7 where (1 - x)(1 + x) is exact in float.
// |x| >= 1 gives +-4.5 (erf(4.5) is 1 in float), NaN stays NaN.
PG_FN float pgErfInv(float x) {
    const float clamped = clamp(x, -0.99999994f, 0.99999994f);
    float w = -log((1.0f - clamped) * (1.0f + clamped));
    float p;
    if (w < 5.0f) {
        w = w - 2.5f;
        p = 2.81022636e-08f;
        p = 3.43273939e-07f + p * w;
        p = -3.5233877e-06f + p * w;
        p = -4.39150654e-06f + p * w;
        p = 0.00021858087f + p * w;
        p = -0.00125372503f + p * w;
        p = -0.00417768164f + p * w;
        p = 0.246640727f + p * w;
        p = 1.50140941f + p * w;
    } else {
        w = sqrt(w) - 3.0f;
        p = -0.000200214257f;
        p = 0.000100950558f + p * w;
        p = 0.00134934322f + p * w;
        p = -0.00367342844f + p * w;
        p = 0.00573950773f + p * w;
        p = -0.0076224613f + p * w;
        p = 0.00943887047f + p * w;
        p = 1.00167406f + p * w;
        p = 2.83297682f + p * w;
    }
    const float y = p * clamped;
    if (!(x > -1.0f)) return x < 0.0f ? -4.5f : x;  // -1, below, or NaN
    if (!(x < 1.0f)) return 4.5f;
    return clamp(y, -4.5f, 4.5f);
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_SPECIAL_FUNCTIONS_H
