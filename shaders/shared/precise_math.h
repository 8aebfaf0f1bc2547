// Float functions of the common subset whose GLSL built-ins are either missing or not accurate
// enough on every device, and the `precise` qualifier for expressions that must round the same
// way on both sides.
//
// Measured on lavapipe (Mesa 22.3, 2 x 10^5 random arguments): acos is off by up to 1.6e-4
// absolute and atan(y, x) by up to 3.4e-6 (polynomial approximations of NIR), while sin/cos are
// within 3 ulp, sqrt and division are correctly rounded and exp is within 30 ulp. Envmap
// coordinates (v = acos(y) / pi) and the spot falloff would be off by far more than a texel, so
// GLSL uses Cephes' single-precision acos / atan (S. L. Moshier, relative error ~2e-7) instead.
// C++ keeps the C library's functions, so the CPU path computes exactly what it did before.
//
// PG_PRECISE marks a local variable GLSL-`precise`: no operation that contributes to its value is
// fused into an fma (C++ is built with -ffp-contract=off, so it never fuses). The ray offsets use
// it, so a spawned origin is the same float on both sides.
#ifndef PG_SHADERS_SHARED_PRECISE_MATH_H
#define PG_SHADERS_SHARED_PRECISE_MATH_H

#include "shaders/shared/common_subset.h"

#ifdef __cplusplus
#define PG_PRECISE
#else
#define PG_PRECISE precise
#endif

PG_SHARED_BEGIN

const float kPgHalfPi = 1.57079632679489661923f;
const float kPgQuarterPi = 0.78539816339744830962f;
// The largest float below 1 (0x1.fffffep-1).
const float kPgOneMinusEpsilon = 0.99999994039535522461f;

#ifdef __cplusplus

PG_FN float pgAcos(float x) { return std::acos(x); }
PG_FN float pgAtan2(float y, float x) { return std::atan2(y, x); }
// x - trunc(x / y) * y computed exactly (C's fmod).
PG_FN float pgFmod(float x, float y) { return std::fmod(x, y); }

#else

// Cephes asinf for |x| <= 0.5: x + x^3 P(x^2).
float pgAsinSmall(float x) {
    const float z = x * x;
    return ((((4.2163199048e-2f * z + 2.4181311049e-2f) * z + 4.5470025998e-2f) * z +
             7.4953002686e-2f) * z + 1.6666752422e-1f) * z * x + x;
}

// Cephes acosf: acos(x) = 2 asin(sqrt((1 - x) / 2)) away from 0, pi/2 - asin(x) near it.
float pgAcos(float x) {
    if (x < -0.5f) return kPgPi - 2.0f * pgAsinSmall(sqrt(0.5f * (1.0f + x)));
    if (x > 0.5f) return 2.0f * pgAsinSmall(sqrt(0.5f * (1.0f - x)));
    return kPgHalfPi - pgAsinSmall(x);
}

// Cephes atanf for t in [0, 1]: reduced to |t| <= tan(pi / 8) by atan(t) = pi/4 + atan((t-1)/(t+1)).
float pgAtanUnit(float t) {
    float base = 0.0f;
    if (t > 0.41421356237309504880f) {
        base = kPgQuarterPi;
        t = (t - 1.0f) / (t + 1.0f);
    }
    const float z = t * t;
    return base + (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z -
                     3.33329491539e-1f) * z * t + t;
}

// atan2 with C's quadrants (and the sign of y, so atan2(-0, -1) = -pi).
float pgAtan2(float y, float x) {
    const float ax = abs(x), ay = abs(y);
    const float larger = max(ax, ay);
    if (larger == 0.0f) return (floatBitsToUint(x) >> 31u) != 0u ? ((floatBitsToUint(y) >> 31u) != 0u ? -kPgPi : kPgPi) : y;
    if (isnan(x) || isnan(y)) return x + y;
    float angle;
    if (isinf(larger)) {
        angle = isinf(ax) && isinf(ay) ? kPgQuarterPi : (isinf(ay) ? kPgHalfPi : 0.0f);
    } else {
        angle = pgAtanUnit(min(ax, ay) / larger);
        if (ay > ax) angle = kPgHalfPi - angle;
    }
    if ((floatBitsToUint(x) >> 31u) != 0u) angle = kPgPi - angle;
    return (floatBitsToUint(y) >> 31u) != 0u ? -angle : angle;
}

// Exact fmod for |x / y| < 2^24 (texture coordinates: y is twice the image size): the quotient's
// truncation can only be one too large, and fma(-q, y, x) is then exact.
float pgFmod(float x, float y) {
    if (isinf(x) || isnan(x) || isnan(y) || y == 0.0f) return (x - x) / (y - y);
    const float ax = abs(x), ay = abs(y);
    if (ax < ay) return x;
    const float q = trunc(ax / ay);
    float r = fma(-q, ay, ax);
    for (int i = 0; i < 4 && r < 0.0f; ++i) r += ay;
    for (int i = 0; i < 4 && r >= ay; ++i) r -= ay;
    return (floatBitsToUint(x) >> 31u) != 0u ? -r : r;
}

#endif

// dot, length and normalize in the operation order glm uses ((x x + y y) + z z, then sqrt, and
// v * (1 / length)), `precise`: the C++ results are glm's bit for bit, and a device with correctly
// rounded sqrt and division (lavapipe) gets the same bits, which GLSL's inversesqrt-based
// normalize does not give (2-3 ulp on lavapipe). Where it matters: envmap directions near the
// poles, whose density ~ 1 / sqrt(1 - y^2) amplifies an ulp of y.
PG_FN float pgDot3(vec3 a, vec3 b) {
    PG_PRECISE float result = a.x * b.x + a.y * b.y + a.z * b.z;
    return result;
}
PG_FN float pgLength3(vec3 v) { return sqrt(pgDot3(v, v)); }
PG_FN vec3 pgNormalize3(vec3 v) {
    PG_PRECISE vec3 result = v * (1.0f / sqrt(pgDot3(v, v)));
    return result;
}

// +1 or -1 with the sign bit of x (C's copysign(1, x), also for -0 and NaN).
PG_FN float pgSignOne(float x) { return (floatBitsToUint(x) >> 31u) != 0u ? -1.0f : 1.0f; }

// i mod period in [0, period) for any i and period > 0, as ((i % p) + p) % p in C++ (GLSL leaves
// % of negative operands undefined, so only non-negative ones are used).
PG_FN int pgPositiveModulo(int i, int period) {
    if (i >= 0) return i % period;
    const int r = (-(i + 1)) % period;  // i + 1 avoids negating INT_MIN
    return period - 1 - r;
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_PRECISE_MATH_H
