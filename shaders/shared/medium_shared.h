// Homogeneous participating media, written once for both backends (host/media/ is their C++
// face; shaders/path_trace.comp's media variant calls them): transmittance, free-flight sampling
// and the phase functions, as pure functions.
//
// Transmittance over a distance t: Tr(t) = exp(-sigma_t t) per channel (Beer-Lambert).
// Free-flight sampling (the volumetric path tracer's distance sampling) with RGB coefficients
// uses the spectral MIS of pbrt-v3's HomogeneousMedium::Sample: one channel c is chosen
// uniformly and t = -ln(1 - u) / sigma_t[c] drawn from it; the density of t is the average over
// the channels, p(t) = mean_c sigma_t[c] Tr_c(t), and the probability of passing the surface at
// tMax is P = mean_c Tr_c(tMax). The weight of a sample is then
//   scattered at t < tMax:  sigma_s Tr(t) / p(t),
//   reached tMax:           Tr(tMax) / P,
// unbiased for every channel; for grey media the weights are the albedo and 1.
// A medium that only absorbs (sigma_s = 0) is never scattered in: its weight is Tr(tMax).
//
// Phase functions (Mitsuba's `isotropic` and `hg`) of the cosine between the direction the light
// travelled before scattering and after it:
//   p(cos) = (1 - g^2) / (4 pi (1 + g^2 - 2 g cos)^(3/2))      (Henyey & Greenstein 1941)
// so g > 0 scatters forwards (cos = 1 is the unscattered direction), as in Mitsuba 0.6 and 3
// (which write it with the reversed incident direction and + 2 g cos). g = 0 is isotropic,
// 1 / (4 pi). Sampling inverts the CDF exactly: the sample's value over its pdf is 1.
#ifndef PG_SHADERS_SHARED_MEDIUM_SHARED_H
#define PG_SHADERS_SHARED_MEDIUM_SHARED_H

#include "shaders/shared/common_subset.h"
#include "shaders/shared/shading_frame.h"

// Phase function types (scenes/scene.h PhaseFunctionType, same integers).
#define PG_PHASE_ISOTROPIC 0u
#define PG_PHASE_HENYEY_GREENSTEIN 1u

PG_SHARED_BEGIN

// exp(-sigmaT * distance) per channel; distance may be +inf (0 where sigmaT > 0, 1 where 0).
PG_FN vec3 pgMediumTransmittance(vec3 sigmaT, float distance) {
    vec3 result = vec3(1.0f);
    for (int c = 0; c < 3; ++c) {
        if (sigmaT[c] > 0.0f) result[c] = isinf(distance) ? 0.0f : exp(-sigmaT[c] * distance);
    }
    return result;
}

struct PgMediumDistanceSample {
    bool scattered;  // true: a scattering event at `distance` < tMax
    float distance;  // where it scattered (tMax when it did not)
    vec3 weight;     // what the path throughput is multiplied by (see above)
};

// Free-flight sample along a ray segment [0, tMax) (tMax may be +inf) in a medium with
// scattering coefficient sigmaS and extinction sigmaT, from two uniform numbers (channel
// choice, distance).
PG_FN PgMediumDistanceSample pgSampleMediumDistance(vec3 sigmaS, vec3 sigmaT, float tMax,
                                                    float uChannel, float uDistance) {
    PgMediumDistanceSample result;
    result.scattered = false;
    result.distance = tMax;
    if (!(max(sigmaS.x, max(sigmaS.y, sigmaS.z)) > 0.0f)) {
        // A pure absorber: the analytic transmittance, no event to sample.
        result.weight = pgMediumTransmittance(sigmaT, tMax);
        return result;
    }
    const int channel = min(int(uChannel * 3.0f), 2);
    const float distance =
        sigmaT[channel] > 0.0f ? -pgLog1p(-uDistance) / sigmaT[channel] : kPgInfinity;
    if (distance < tMax) {
        const vec3 transmittance = pgMediumTransmittance(sigmaT, distance);
        const float density = (sigmaT.x * transmittance.x + sigmaT.y * transmittance.y +
                               sigmaT.z * transmittance.z) / 3.0f;
        result.scattered = true;
        result.distance = distance;
        result.weight = density > 0.0f ? sigmaS * transmittance / density : vec3(0.0f);
        return result;
    }
    const vec3 transmittance = pgMediumTransmittance(sigmaT, tMax);
    const float probability = (transmittance.x + transmittance.y + transmittance.z) / 3.0f;
    result.weight = probability > 0.0f ? transmittance / probability : vec3(0.0f);
    return result;
}

// Below this |g| the Henyey-Greenstein inversion loses its digits to cancellation; the phase
// function differs from isotropic by O(g) there, and the isotropic inversion is used for both
// sampling and evaluation so that value == pdf holds exactly.
PG_FN bool pgPhaseIsIsotropic(uint type, float g) {
    return type == PG_PHASE_ISOTROPIC || abs(g) < 1e-4f;
}

// Density per steradian of scattering by the angle whose cosine is cosTheta = dot(wIn, wOut),
// wIn the direction of travel before the scattering event and wOut after it.
PG_FN float pgPhaseValue(uint type, float g, float cosTheta) {
    if (pgPhaseIsIsotropic(type, g)) return kPgInv4Pi;
    const float denominator = max(1.0f + g * g - 2.0f * g * clamp(cosTheta, -1.0f, 1.0f), 1e-12f);
    return kPgInv4Pi * (1.0f - g * g) / (denominator * sqrt(denominator));
}

// The cosine of the scattering angle that pgSamplePhase draws for u.
PG_FN float pgSamplePhaseCosine(uint type, float g, float u) {
    if (pgPhaseIsIsotropic(type, g)) return 2.0f * u - 1.0f;  // increasing in u, as below
    // Inverse CDF of Henyey-Greenstein in the cosine (pbrt-v3 SampleHG, written for travel
    // directions): cos = (1 + g^2 - ((1 - g^2) / (1 - g + 2 g u))^2) / (2 g).
    const float ratio = (1.0f - g * g) / (1.0f - g + 2.0f * g * u);
    return clamp((1.0f + g * g - ratio * ratio) / (2.0f * g), -1.0f, 1.0f);
}

// A scattered direction for travel direction wIn (unit) from u in [0, 1)^2; pdf receives its
// density (equal to its phase value).
PG_FN vec3 pgSamplePhase(uint type, float g, vec3 wIn, vec2 u, PG_OUT(float) pdf) {
    const float cosTheta = pgSamplePhaseCosine(type, g, u.x);
    const float sinTheta = sqrt(max(0.0f, 1.0f - cosTheta * cosTheta));
    const float phi = 2.0f * kPgPi * u.y;
    const ShadingFrame frame = pgShadingFrameFromNormal(wIn);
    pdf = pgPhaseValue(type, g, cosTheta);
    return normalize(pgShadingFrameToWorld(
        frame, vec3(sinTheta * cos(phi), sinTheta * sin(phi), cosTheta)));
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_MEDIUM_SHARED_H
