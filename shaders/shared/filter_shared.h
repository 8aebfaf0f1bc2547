// Filter importance sampling of pixel offsets (host/film.h FilterSampler), written once for both
// backends where the arithmetic allows: box and tent are closed forms that the CPU calls too.
// The truncated Gaussian is inverted numerically. The CPU does it in double precision (film.cpp);
// the shaders have no double-precision exp, so pgSampleGaussianFilter1D solves the same equation
// in float, formulated so that float suffices:
//  - by symmetry only one half is solved, for the distance z = |x| in [0, r]; 1 - u is exact for
//    u >= 1/2, so the far half loses nothing;
//  - the residual is the mass beyond z, L(z) = integral_z^r (g(x) - g(r)) dx with
//    g(x) = exp(-x^2 / (2 s^2)): from erfc where L is large, and near the radius (t = r - z < s),
//    where g - g(r) cancels, as g(r) * integral_0^t expm1((2 r tau - tau^2) / (2 s^2)) dtau by
//    5-point Gauss-Legendre quadrature, which has no cancellation;
//  - the start and bracket come from FilterSampler's own inverse-CDF table (the CPU's), and the
//    Newton steps (bisection when they leave the bracket) converge in 1-2 iterations on average.
// Against the CPU's double solver (u = k / 2^18 and the extremes k 2^-24), compiled as C++:
// within 6.4e-7 pixels for stddev 0.25-1 and radius 2-6 stddev (tests/vulkan/device_scene_test.cpp
// holds it to 1e-6 of the radius); on lavapipe, whose exp is off by up to 30 ulp, the worst is
// 1.5e-7 of the radius (scene_consistency_test.cpp prints it).
//
// Table access (the accessor pattern): the Gaussian reads FilterSampler's table of
// tableSize + 1 values through pgFilterTable(index).
//   GLSL: the including shader defines `float pgFilterTable(uint index)` before including this.
//   C++:  pgSampleGaussianFilter1D takes the table as its first argument (`const float*`).
#ifndef PG_SHADERS_SHARED_FILTER_SHARED_H
#define PG_SHADERS_SHARED_FILTER_SHARED_H

#include "shaders/shared/common_subset.h"
#include "shaders/shared/precise_math.h"
#include "shaders/shared/scene_layout.h"
#include "shaders/shared/special_functions.h"

#ifdef __cplusplus
#define PG_FILTER_TABLE_PARAM const float *filterTable,
#define PG_FILTER_TABLE_ARG filterTable,
#else
#define PG_FILTER_TABLE_PARAM
#define PG_FILTER_TABLE_ARG
#endif

PG_SHARED_BEGIN

#ifdef __cplusplus
PG_FN float pgFilterTable(const float* table, uint index) { return table[index]; }
#endif

// Box: uniform on (-r, r).
PG_FN float pgSampleBoxFilter1D(float radius, float u) { return radius * (2.0f * u - 1.0f); }

// Tent: 1 - |x| / r on (-r, r), by its closed-form inverse CDF.
PG_FN float pgSampleTentFilter1D(float radius, float u) {
    if (u < 0.5f) return radius * (sqrt(2.0f * u) - 1.0f);
    return radius * (1.0f - sqrt(2.0f - 2.0f * u));
}

// expm1 accurate to a few ulps without relying on exp and log agreeing near 1 (GLSL's do not
// on every device): Taylor series below 0.5 in magnitude, exp(x) - 1 above.
PG_FN float pgFilterExpm1(float x) {
    if (abs(x) < 0.5f) {
        float term = x * (1.0f / 9.0f);
        for (int n = 8; n >= 1; --n) term = x * (1.0f / float(n)) * (1.0f + term);
        return term;
    }
    return exp(x) - 1.0f;
}

// L(z): the truncated Gaussian weight's mass beyond distance z in [0, r] on one side.
PG_FN float pgGaussianFilterTailMass(SceneFilter f, float z) {
    const float t = f.radius - z;
    if (t < f.stddev) {
        // g(r - tau) - g(r) = g(r) expm1((2 r tau - tau^2) / (2 s^2)), 5-point Gauss-Legendre.
        const float nodes[5] = {0.046910077f, 0.230765345f, 0.5f, 0.769234655f, 0.953089923f};
        const float weights[5] = {0.118463443f, 0.239314335f, 0.284444444f, 0.239314335f,
                                  0.118463443f};
        float sum = 0.0f;
        for (int i = 0; i < 5; ++i) {
            const float tau = t * nodes[i];
            sum += weights[i] *
                   pgFilterExpm1((2.0f * f.radius - tau) * tau * -f.negativeHalfInverseVariance);
        }
        return f.weightAtRadius * t * sum;
    }
    return f.erfcScale * (pgErfc(f.erfcArgumentScale * z) - f.erfcAtRadius) -
           f.weightAtRadius * t;
}

// The truncated Gaussian's offset for u in [0, 1): the x with mass u to its left.
PG_FN float pgSampleGaussianFilter1D(PG_FILTER_TABLE_PARAM SceneFilter f, float u) {
    // The CPU's table cell: its ends bracket x, its linear interpolation starts Newton.
    const float position = u * float(f.tableSize);
    const int cell = min(int(position), int(f.tableSize) - 1);
    const float tableLow = pgFilterTable(PG_FILTER_TABLE_ARG uint(cell));
    const float tableHigh = pgFilterTable(PG_FILTER_TABLE_ARG uint(cell) + 1u);
    const float start = tableLow + (tableHigh - tableLow) * (position - float(cell));
    // Solve in z = |x| on the half u lies in: L(z) = min(u, 1 - u) * 2 L(0).
    const bool leftHalf = u < 0.5f;
    const float target = (leftHalf ? u : 1.0f - u) * (2.0f * f.halfMass);
    float low = clamp(leftHalf ? -tableHigh : tableLow, 0.0f, f.radius);
    float high = clamp(leftHalf ? -tableLow : tableHigh, 0.0f, f.radius);
    float z = clamp(leftHalf ? -start : start, low, high);
    for (int iteration = 0; iteration < 16; ++iteration) {
        const float residual = pgGaussianFilterTailMass(f, z) - target;  // decreasing in z
        if (residual == 0.0f) break;
        if (residual > 0.0f) low = z; else high = z;
        const float density = exp(f.negativeHalfInverseVariance * z * z) - f.weightAtRadius;
        const float newtonStep = density > 0.0f ? residual / density : 2.0f * f.radius;
        const float next = z + newtonStep;
        if (abs(newtonStep) <= 1e-7f * f.radius) {  // below an ulp of the radius: converged
            z = clamp(next, low, high);
            break;
        }
        z = next > low && next < high ? next : 0.5f * (low + high);  // bisect if Newton left
    }
    return leftHalf ? -z : z;
}

// One axis offset in (-radius, radius) distributed proportionally to the film's filter.
PG_FN float pgSampleFilter1D(PG_FILTER_TABLE_PARAM SceneFilter f, float u) {
    if (f.type == PG_FILTER_BOX) return pgSampleBoxFilter1D(f.radius, u);
    if (f.type == PG_FILTER_TENT) return pgSampleTentFilter1D(f.radius, u);
    return pgSampleGaussianFilter1D(PG_FILTER_TABLE_ARG f, u);
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_FILTER_SHARED_H
