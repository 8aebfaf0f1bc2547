// Lookups of the tabulated energy terms of a rough dielectric coating, one table per microfacet
// distribution (the rough plastic's rho_s and R_int, host/bsdf/rough_coating_tables.h defines
// them; `distribution` is PG_MICROFACET_GGX or PG_MICROFACET_BECKMANN), in the common subset of C++
// and GLSL: (tri)linear interpolation on the grids of shaders/shared/bsdf_layout.h, arguments
// outside the domain clamped to the nearest edge (NaN to the lower edge).
//
// The table values come through an accessor that each side provides, declared here:
//     float pgRoughCoatingTable(uint index);   // index < PG_ROUGH_COATING_TABLE_SIZE
//  - C++: defined in host/bsdf/rough_coating_tables.cpp (the host table, built on first use);
//    link pg_host.
//  - GLSL: include "shaders/include/bsdf_rough_coating_table.glsl" (a storage buffer at set 0,
//    binding PG_BINDING_ROUGH_COATING_TABLE, filled with pg::roughCoatingTableData()), or define
//    the function yourself; before or after including the BSDF headers (this prototype makes
//    either order valid).
#ifndef PG_SHADERS_SHARED_BSDF_ROUGH_COATING_H
#define PG_SHADERS_SHARED_BSDF_ROUGH_COATING_H

#include "shaders/shared/bsdf_layout.h"
#include "shaders/shared/bsdf_params.h"
#include "shaders/shared/common_subset.h"

PG_SHARED_BEGIN

float pgRoughCoatingTable(uint index);

// Position of x on a uniform grid of `count` nodes over [lo, hi]: lower node (in [0, count-2])
// and fraction (in [0, 1]).
PG_FN void pgRoughCoatingGridCoordinate(float x, float lo, float hi, int count, PG_OUT(int) index,
                                        PG_OUT(float) fraction) {
    float t = (x - lo) / (hi - lo) * float(count - 1);
    if (!(t > 0.0f)) t = 0.0f;  // also catches NaN
    t = min(t, float(count - 1));
    const int i = min(int(t), count - 2);
    index = i;
    fraction = t - float(i);
}

PG_FN float pgRoughCoatingLerp(float a, float b, float t) { return a + (b - a) * t; }

// First value of a distribution's block of the table.
PG_FN uint pgRoughCoatingBlock(uint distribution) {
    return distribution == PG_MICROFACET_BECKMANN ? uint(PG_ROUGH_COATING_DISTRIBUTION_STRIDE) : 0u;
}

PG_FN float pgRoughCoatingReflectanceNode(uint block, int eta, int sqrtAlpha, int cosine) {
    return pgRoughCoatingTable(block + uint((eta * PG_ROUGH_COATING_SQRT_ALPHA_NODES + sqrtAlpha) *
                                                PG_ROUGH_COATING_COSINE_NODES +
                                            cosine));
}

PG_FN float pgRoughCoatingInternalNode(uint block, int eta, int sqrtAlpha) {
    return pgRoughCoatingTable(block + uint(PG_ROUGH_COATING_INTERNAL_OFFSET +
                                            eta * PG_ROUGH_COATING_SQRT_ALPHA_NODES + sqrtAlpha));
}

// Interpolated coating reflectance rho_s(cosTheta, alpha, eta) in [0, 1] (isotropic alpha).
PG_FN float pgRoughCoatingReflectance(float cosTheta, float alpha, float eta, uint distribution) {
    const uint block = pgRoughCoatingBlock(distribution);
    int e;
    int a;
    int c;
    float fe;
    float fa;
    float fc;
    pgRoughCoatingGridCoordinate(eta, PG_ROUGH_COATING_ETA_MIN, PG_ROUGH_COATING_ETA_MAX,
                                 PG_ROUGH_COATING_ETA_NODES, e, fe);
    pgRoughCoatingGridCoordinate(sqrt(max(alpha, 0.0f)), PG_ROUGH_COATING_SQRT_ALPHA_MIN,
                                 PG_ROUGH_COATING_SQRT_ALPHA_MAX, PG_ROUGH_COATING_SQRT_ALPHA_NODES,
                                 a, fa);
    pgRoughCoatingGridCoordinate(cosTheta, 0.0f, 1.0f, PG_ROUGH_COATING_COSINE_NODES, c, fc);
    const float v00 = pgRoughCoatingLerp(pgRoughCoatingReflectanceNode(block, e, a, c),
                                         pgRoughCoatingReflectanceNode(block, e, a, c + 1), fc);
    const float v01 = pgRoughCoatingLerp(pgRoughCoatingReflectanceNode(block, e, a + 1, c),
                                         pgRoughCoatingReflectanceNode(block, e, a + 1, c + 1), fc);
    const float v10 = pgRoughCoatingLerp(pgRoughCoatingReflectanceNode(block, e + 1, a, c),
                                         pgRoughCoatingReflectanceNode(block, e + 1, a, c + 1), fc);
    const float v11 = pgRoughCoatingLerp(pgRoughCoatingReflectanceNode(block, e + 1, a + 1, c),
                                         pgRoughCoatingReflectanceNode(block, e + 1, a + 1, c + 1), fc);
    const float value = pgRoughCoatingLerp(pgRoughCoatingLerp(v00, v01, fa),
                                           pgRoughCoatingLerp(v10, v11, fa), fe);
    return clamp(value, 0.0f, 1.0f);
}

// Interpolated internal reflectance R_int(alpha, eta) in [0, 1].
PG_FN float pgRoughCoatingInternalReflectance(float alpha, float eta, uint distribution) {
    const uint block = pgRoughCoatingBlock(distribution);
    int e;
    int a;
    float fe;
    float fa;
    pgRoughCoatingGridCoordinate(eta, PG_ROUGH_COATING_ETA_MIN, PG_ROUGH_COATING_ETA_MAX,
                                 PG_ROUGH_COATING_ETA_NODES, e, fe);
    pgRoughCoatingGridCoordinate(sqrt(max(alpha, 0.0f)), PG_ROUGH_COATING_SQRT_ALPHA_MIN,
                                 PG_ROUGH_COATING_SQRT_ALPHA_MAX, PG_ROUGH_COATING_SQRT_ALPHA_NODES,
                                 a, fa);
    const float low = pgRoughCoatingLerp(pgRoughCoatingInternalNode(block, e, a),
                                         pgRoughCoatingInternalNode(block, e, a + 1), fa);
    const float high = pgRoughCoatingLerp(pgRoughCoatingInternalNode(block, e + 1, a),
                                          pgRoughCoatingInternalNode(block, e + 1, a + 1), fa);
    return clamp(pgRoughCoatingLerp(low, high, fe), 0.0f, 1.0f);
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_BSDF_ROUGH_COATING_H
