// Small pure sampling routines of the lights and the integrator, written once for both backends
// (host/sampling.h is their C++ face): each maps uniform numbers in [0, 1) to a point and has a
// matching density.
#ifndef PG_SHADERS_SHARED_SAMPLING_SHARED_H
#define PG_SHADERS_SHARED_SAMPLING_SHARED_H

#include "shaders/shared/common_subset.h"

PG_SHARED_BEGIN

// Linear-RGB luminance (Rec. 709 weights): the scalar "power" of an RGB value.
PG_FN float pgLuminance(vec3 rgb) { return 0.2126f * rgb.x + 0.7152f * rgb.y + 0.0722f * rgb.z; }

// Uniform direction on the unit sphere; density kPgInv4Pi.
PG_FN vec3 pgSampleUniformSphere(vec2 u) {
    const float z = 1.0f - 2.0f * u.x;
    const float r = pgSafeSqrt(1.0f - z * z);
    const float phi = 2.0f * kPgPi * u.y;
    return vec3(r * cos(phi), r * sin(phi), z);
}

// Uniform barycentrics (b1, b2) on a triangle (density 1 / area on the triangle).
PG_FN vec2 pgSampleUniformTriangle(vec2 u) {
    const float su0 = sqrt(u.x);
    return vec2(1.0f - su0, u.y * su0);
}

// Power heuristic with beta = 2 (Veach 1997) for the strategy with density pdfA. Finite densities
// whose squares overflow (above ~1.8e19: an area light's d^2 / cos at grazing angles on a small
// emitter) are weighted by the ratio of the two, 1 / (1 + (pdfB / pdfA)^2), instead of inf / inf
// = NaN (pbrt-v4 tests the squares too); an infinite pdfA weighs 1, an infinite pdfB 0.
PG_FN float pgPowerHeuristic(float pdfA, float pdfB) {
    if (isinf(pdfA)) return 1.0f;
    const float a = pdfA * pdfA;
    const float b = pdfB * pdfB;
    if (!isinf(a + b)) return a + b > 0.0f ? a / (a + b) : 0.0f;
    if (pdfA >= pdfB) {
        const float r = pdfB / pdfA;
        return 1.0f / (1.0f + r * r);
    }
    const float r = pdfA / pdfB;  // 0 when pdfB is infinite
    return r * r / (1.0f + r * r);
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_SAMPLING_SHARED_H
