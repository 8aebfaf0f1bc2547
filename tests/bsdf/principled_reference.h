// Mitsuba 3's principled helpers (principledhelpers.h, microfacet.h, fresnel.h) evaluated
// independently in double precision, for the tests that pin the principled BSDFs
// (principled_test.cpp, principled_thin_test.cpp) against Mitsuba's formulas. Mitsuba's names:
// wi towards the viewer, wo sampled.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

namespace pg::test::principled_reference {

using glm::dvec3;

inline constexpr double kPi = 3.14159265358979323846;

inline double schlickWeight(double c) {
    const double m = std::clamp(1.0 - c, 0.0, 1.0);
    return m * m * m * m * m;
}
inline double luminance(dvec3 c) { return 0.212671 * c.x + 0.715160 * c.y + 0.072169 * c.z; }

// mitsuba::fresnel (exact unpolarized dielectric reflectance).
inline double fresnel(double cosThetaI, double eta) {
    if (cosThetaI < 0.0) {
        eta = 1.0 / eta;
        cosThetaI = -cosThetaI;
    }
    const double sin2T = (1.0 - cosThetaI * cosThetaI) / (eta * eta);
    if (sin2T >= 1.0) return 1.0;
    const double cosT = std::sqrt(1.0 - sin2T);
    const double rs = (cosThetaI - eta * cosT) / (cosThetaI + eta * cosT);
    const double rp = (eta * cosThetaI - cosT) / (eta * cosThetaI + cosT);
    return 0.5 * (rs * rs + rp * rp);
}

// calc_schlick(R0, cos_theta_i, eta)
inline double calcSchlick(double r0, double cosThetaI, double eta) {
    const double etaIt = cosThetaI >= 0.0 ? eta : 1.0 / eta;
    const double etaTi = 1.0 / etaIt;
    const double cosT = std::sqrt(std::max(0.0, 1.0 - (1.0 - cosThetaI * cosThetaI) * etaTi * etaTi));
    const double w = etaIt > 1.0 ? schlickWeight(std::abs(cosThetaI)) : schlickWeight(cosT);
    return w * (1.0 - r0) + r0;  // lerp(w, 1, R0)
}

inline double ggxD(dvec3 m, double ax, double ay) {
    if (m.z <= 0.0) return 0.0;
    const double s = m.x * m.x / (ax * ax) + m.y * m.y / (ay * ay) + m.z * m.z;
    return 1.0 / (kPi * ax * ay * s * s);
}

// smith_g1 of GGX with the projected roughness, and Mitsuba's orientation rule.
inline double smithG1(dvec3 v, dvec3 m, double ax, double ay) {
    if (glm::dot(v, m) * v.z <= 0.0) return 0.0;
    const double xy2 = v.x * v.x + v.y * v.y;
    if (xy2 == 0.0) return 1.0;
    const double alpha2 = (ax * ax * v.x * v.x + ay * ay * v.y * v.y) / xy2;
    const double tan2 = xy2 / (v.z * v.z);
    return 2.0 / (1.0 + std::sqrt(1.0 + alpha2 * tan2));
}

inline double gtr1D(dvec3 m, double alpha) {
    const double a2 = alpha * alpha;
    const double d = (a2 - 1.0) / (kPi * std::log(a2) * (1.0 + (a2 - 1.0) * m.z * m.z));
    return d * m.z > 1e-20 ? d : 0.0;
}

inline bool macMic(dvec3 m, dvec3 wi, dvec3 wo, double cosThetaI, bool reflection) {
    const dvec3 ms = cosThetaI < 0.0 ? -m : m;
    return reflection ? glm::dot(wi, ms) > 0.0 && glm::dot(wo, ms) > 0.0
                      : glm::dot(wi, ms) > 0.0 && glm::dot(wo, -ms) > 0.0;
}


}  // namespace pg::test::principled_reference
