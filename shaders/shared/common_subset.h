// The common subset of C++ and GLSL in which the math both backends evaluate is written once
// (STYLE.md 1-2, ARCHITECTURE.md): a header that includes this one compiles as GLSL 4.60
// (included by compute shaders with GL_GOOGLE_include_directive) and as C++20 with GLM (included
// by the CPU path and the tests), with the same meaning.
//
// Rules for code written in the subset:
//  - Wrap the code in PG_SHARED_BEGIN / PG_SHARED_END (namespace pg_shared in C++).
//  - Functions are `PG_FN T name(...)` (inline in C++). Parameters are passed by value, large
//    read-only structs (BsdfParams) as PG_IN(T) (GLSL a value, C++ const T&); output
//    parameters are PG_OUT(T) (GLSL `out`, C++ T&), in-out ones PG_INOUT(T). No pointers,
//    references, recursion, templates, overloaded operators or classes with methods.
//  - Types: float, int, uint, bool, vec2/3/4, ivec*, uvec*, mat3, structs of them, fixed-size
//    arrays inside structs. Casts in constructor form: float(i), uint(x), vec3(v).
//  - No swizzles beyond single components (.x .y .z .w): GLM without GLM_FORCE_SWIZZLE has no
//    v.xy. Write vec2(v.x, v.y).
//  - Float literals with an f suffix (1.0f; GLSL 4.60 accepts it), unsigned ones with u.
//  - Built-ins used: abs min max clamp mix sqrt inversesqrt exp log pow sin cos atan floor
//    fract dot cross normalize length isnan isinf floatBitsToUint uintBitsToFloat (all exist in
//    GLM under the same names). Names that GLSL reserves are avoided as identifiers: sample,
//    filter, input, output, common, partition, active, distance, texture, ...
//  - expm1 / log1p do not exist in GLSL: use pgExpm1 / pgLog1p below. GLSL acos and normalize
//    are imprecise on some devices (lavapipe: acos off by 1.6e-4): see precise_math.h.
//  - glm::abs(-0.0f) is -0 (GLSL and std::abs give +0): where the sign of zero matters, clear
//    the sign bit explicitly.
#ifndef PG_SHADERS_SHARED_COMMON_SUBSET_H
#define PG_SHADERS_SHARED_COMMON_SUBSET_H

#ifdef __cplusplus
#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>

namespace pg_shared {
using uint = uint32_t;
using glm::bvec3;
using glm::ivec2;
using glm::ivec3;
using glm::mat3;
using glm::uvec2;
using glm::uvec3;
using glm::uvec4;
using glm::vec2;
using glm::vec3;
using glm::vec4;
// Using-declarations (not a using-directive) so that these, and not the C library's int
// overloads in the global namespace, are what unqualified calls find.
using glm::abs;
using glm::acos;
using glm::atan;
using glm::clamp;
using glm::cos;
using glm::cross;
using glm::dot;
using glm::exp;
using glm::floatBitsToUint;
using glm::floor;
using glm::fract;
using glm::inversesqrt;
using glm::isinf;
using glm::isnan;
using glm::length;
using glm::log;
using glm::max;
using glm::min;
using glm::mix;
using glm::normalize;
using glm::pow;
using glm::sin;
using glm::sqrt;
using glm::uintBitsToFloat;
}  // namespace pg_shared

#define PG_SHARED_BEGIN namespace pg_shared {
#define PG_SHARED_END }
#define PG_FN inline
#define PG_OUT(T) T&
#define PG_INOUT(T) T&
// A read-only parameter of a large struct: a const reference in C++ (a by-value copy of the
// BSDF parameters at every call cost the CPU path measurably), a value in GLSL.
#define PG_IN(T) const T&
#else
#define PG_SHARED_BEGIN
#define PG_SHARED_END
#define PG_FN
#define PG_OUT(T) out T
#define PG_INOUT(T) inout T
#define PG_IN(T) T
#endif

PG_SHARED_BEGIN

const float kPgPi = 3.14159265358979323846f;
const float kPgInvPi = 0.31830988618379067154f;
const float kPgInv4Pi = 0.07957747154594766788f;
const float kPgFloatMax = 3.402823466e+38f;
// GLSL wants a constant expression for a global const, which uintBitsToFloat is not (glslang:
// "global const initializers must be constant"); glslang folds 1.0f / 0.0f to +inf (0x1p+128).
#ifdef __cplusplus
const float kPgInfinity = uintBitsToFloat(0x7F800000u);
#else
const float kPgInfinity = 1.0f / 0.0f;
#endif

PG_FN float pgSqr(float x) { return x * x; }

// sqrt that treats tiny negative arguments (rounding) as zero instead of returning NaN.
PG_FN float pgSafeSqrt(float x) { return sqrt(max(x, 0.0f)); }

PG_FN bool pgIsFinite(float x) { return !isnan(x) && !isinf(x); }
PG_FN bool pgIsFiniteVec3(vec3 v) { return pgIsFinite(v.x) && pgIsFinite(v.y) && pgIsFinite(v.z); }

PG_FN float pgMaxComponent(vec3 v) { return max(v.x, max(v.y, v.z)); }

// exp(x) - 1 without cancellation near 0. For |x| < 0.5 a Taylor polynomial (relative error
// below 1e-8 there, from the arithmetic only), beyond it exp(x) - 1, which no longer cancels.
// (Kahan's (u - 1) x / log(u) needs a log accurate relative to its result near 1: the Vulkan
// spec grants only 2^-21 absolute, and lavapipe's gave 0.6 relative error at x = 1e-7.)
PG_FN float pgExpm1(float x) {
    if (!(abs(x) < 0.5f)) return exp(x) - 1.0f;
    // x + x^2/2! + ... + x^9/9!, Horner.
    return x * (1.0f + x * (0.5f + x * (1.0f / 6.0f + x * (1.0f / 24.0f + x * (1.0f / 120.0f +
           x * (1.0f / 720.0f + x * (1.0f / 5040.0f + x * (1.0f / 40320.0f +
           x * (1.0f / 362880.0f)))))))));
}

// log(1 + x) without cancellation near 0: for |x| < 0.5, 2 atanh(s) with s = x / (2 + x)
// (|s| < 0.34) by its odd series to s^15; beyond it log(1 + x).
PG_FN float pgLog1p(float x) {
    if (!(abs(x) < 0.5f)) return log(1.0f + x);
    const float s = x / (2.0f + x);
    const float s2 = s * s;
    return 2.0f * s * (1.0f + s2 * (1.0f / 3.0f + s2 * (1.0f / 5.0f + s2 * (1.0f / 7.0f +
           s2 * (1.0f / 9.0f + s2 * (1.0f / 11.0f + s2 * (1.0f / 13.0f + s2 * (1.0f / 15.0f))))))));
}

// The next float above / below x (x finite or infinite; NaN stays NaN), like std::nextafter
// towards +inf / -inf.
PG_FN float pgNextFloatUp(float x) {
    if (isnan(x) || (isinf(x) && x > 0.0f)) return x;
    if (x == 0.0f) return uintBitsToFloat(1u);  // +0 and -0 -> smallest positive denormal
    const uint bits = floatBitsToUint(x);
    return uintBitsToFloat(x > 0.0f ? bits + 1u : bits - 1u);
}
PG_FN float pgNextFloatDown(float x) {
    if (isnan(x) || (isinf(x) && x < 0.0f)) return x;
    if (x == 0.0f) return -uintBitsToFloat(1u);
    const uint bits = floatBitsToUint(x);
    return uintBitsToFloat(x > 0.0f ? bits - 1u : bits + 1u);
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_COMMON_SUBSET_H
