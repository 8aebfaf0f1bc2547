#include "host/bsdf/fresnel.h"

#include <algorithm>
#include <cmath>

#include "host/bsdf/bsdf_math.h"

namespace pg {
namespace {

// Minimal complex arithmetic (a GLSL port uses vec2 with the same functions).
struct Complex {
    float re, im;
};

Complex complexAdd(Complex a, Complex b) { return {a.re + b.re, a.im + b.im}; }
Complex complexSub(Complex a, Complex b) { return {a.re - b.re, a.im - b.im}; }
Complex complexMul(Complex a, Complex b) {
    return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}
Complex complexScale(Complex a, float s) { return {a.re * s, a.im * s}; }
float complexNorm(Complex a) { return a.re * a.re + a.im * a.im; }  // |a|^2
Complex complexDiv(Complex a, Complex b) {
    const float scale = 1.0f / complexNorm(b);
    return {(a.re * b.re + a.im * b.im) * scale, (a.im * b.re - a.re * b.im) * scale};
}
// Principal square root, computed without cancellation (pbrt-v4's formulation).
Complex complexSqrt(Complex z) {
    const float n = std::sqrt(complexNorm(z));
    if (n == 0.0f) return {0.0f, 0.0f};
    const float t1 = std::sqrt(0.5f * (n + std::abs(z.re)));
    const float t2 = 0.5f * z.im / t1;
    if (z.re >= 0.0f) return {t1, t2};
    return {std::abs(t2), std::copysign(t1, z.im)};
}

}  // namespace

float fresnelDielectric(float cosThetaI, float eta) {
    cosThetaI = std::clamp(cosThetaI, -1.0f, 1.0f);
    if (cosThetaI < 0.0f) {
        eta = 1.0f / eta;
        cosThetaI = -cosThetaI;
    }
    // Snell: sin^2(theta_t) = sin^2(theta_i) / eta^2.
    const float sin2ThetaI = 1.0f - cosThetaI * cosThetaI;
    const float sin2ThetaT = sin2ThetaI / (eta * eta);
    if (sin2ThetaT >= 1.0f) return 1.0f;  // total internal reflection
    const float cosThetaT = safeSqrt(1.0f - sin2ThetaT);
    const float rParallel = (eta * cosThetaI - cosThetaT) / (eta * cosThetaI + cosThetaT);
    const float rPerpendicular = (cosThetaI - eta * cosThetaT) / (cosThetaI + eta * cosThetaT);
    return 0.5f * (rParallel * rParallel + rPerpendicular * rPerpendicular);
}

float fresnelConductor(float cosThetaI, float eta, float k) {
    cosThetaI = std::clamp(cosThetaI, 0.0f, 1.0f);
    // Grazing incidence reflects everything (the limit of every interface; the formulas below
    // are 0/0 there for eta = 1, k = 0).
    if (!(cosThetaI > 0.0f)) return 1.0f;
    const Complex etaComplex{eta, k};
    const float etaNorm = complexNorm(etaComplex);
    // |eta| -> 0 is the limit of a perfect reflector; avoid dividing by zero.
    if (!(etaNorm > 1e-20f)) return 1.0f;
    const float sin2ThetaI = 1.0f - cosThetaI * cosThetaI;
    // Complex Snell's law: sin^2(theta_t) = sin^2(theta_i) / eta^2, cos = sqrt(1 - sin^2).
    const Complex sin2ThetaT =
        complexDiv(Complex{sin2ThetaI, 0.0f}, complexMul(etaComplex, etaComplex));
    const Complex cosThetaT = complexSqrt(complexSub(Complex{1.0f, 0.0f}, sin2ThetaT));
    const Complex etaCosI = complexScale(etaComplex, cosThetaI);
    const Complex cosI{cosThetaI, 0.0f};
    const Complex etaCosT = complexMul(etaComplex, cosThetaT);
    const Complex rParallel =
        complexDiv(complexSub(etaCosI, cosThetaT), complexAdd(etaCosI, cosThetaT));
    const Complex rPerpendicular = complexDiv(complexSub(cosI, etaCosT), complexAdd(cosI, etaCosT));
    const float reflectance = 0.5f * (complexNorm(rParallel) + complexNorm(rPerpendicular));
    return std::clamp(reflectance, 0.0f, 1.0f);
}

Rgb fresnelConductorRgb(float cosThetaI, Rgb eta, Rgb k) {
    return Rgb(fresnelConductor(cosThetaI, eta.x, k.x), fresnelConductor(cosThetaI, eta.y, k.y),
               fresnelConductor(cosThetaI, eta.z, k.z));
}

float fresnelDiffuseReflectance(float eta) {
    if (!(eta > 0.0f)) return 1.0f;
    // Light from the denser side: exact reciprocity with the eta > 1 fit below.
    if (eta < 1.0f) return 1.0f - eta * eta * (1.0f - fresnelDiffuseReflectance(1.0f / eta));
    // d'Eon and Irving 2011, polynomial in 1/eta.
    const float inv = 1.0f / eta;
    const float inv2 = inv * inv, inv3 = inv2 * inv, inv4 = inv3 * inv, inv5 = inv4 * inv;
    return 0.919317f - 3.4793f * inv + 6.75335f * inv2 - 7.80989f * inv3 + 4.98554f * inv4 -
           1.36881f * inv5;
}

float thinSlabReflectance(float singleInterfaceReflectance) {
    const float r = std::clamp(singleInterfaceReflectance, 0.0f, 1.0f);
    // R + (1-R)^2 R / (1 - R^2) simplifies to 2R / (1 + R), which is finite at R = 1.
    return 2.0f * r / (1.0f + r);
}

}  // namespace pg
