// Buffer layout of the BSDF data the shaders read: the rough-coating tables of the rough
// plastic (host/bsdf/rough_coating_tables.h builds them, shaders/shared/bsdf/rough_coating.h
// interpolates them). Binding in the scene range 0-19 of the path-tracing megakernel's set 0.
//
// The table buffer is one float array of PG_ROUGH_COATING_TABLE_SIZE values (std430 and scalar
// agree for float[]): one block of PG_ROUGH_COATING_DISTRIBUTION_STRIDE values per microfacet
// distribution (PG_MICROFACET_GGX first, then PG_MICROFACET_BECKMANN), each
//   [0, PG_ROUGH_COATING_REFLECTANCE_COUNT)    rho_s[eta][sqrtAlpha][cosine], cosine fastest
//   [PG_ROUGH_COATING_INTERNAL_OFFSET, ...)    R_int[eta][sqrtAlpha]
// on uniform grids: cosine in [0, 1], sqrt(alpha) in [PG_ROUGH_COATING_SQRT_ALPHA_MIN,
// PG_ROUGH_COATING_SQRT_ALPHA_MAX], eta in [PG_ROUGH_COATING_ETA_MIN, PG_ROUGH_COATING_ETA_MAX].
// Upload pg::roughCoatingTableData() as is.
#ifndef PG_SHADERS_SHARED_BSDF_LAYOUT_H
#define PG_SHADERS_SHARED_BSDF_LAYOUT_H

#define PG_BINDING_ROUGH_COATING_TABLE 19  // storage buffer: float[PG_ROUGH_COATING_TABLE_SIZE]

#define PG_ROUGH_COATING_COSINE_NODES 33
#define PG_ROUGH_COATING_SQRT_ALPHA_NODES 16
#define PG_ROUGH_COATING_ETA_NODES 17
#define PG_ROUGH_COATING_SQRT_ALPHA_MIN 0.01f
#define PG_ROUGH_COATING_SQRT_ALPHA_MAX 1.0f
#define PG_ROUGH_COATING_ETA_MIN 1.0f
#define PG_ROUGH_COATING_ETA_MAX 3.0f

#define PG_ROUGH_COATING_REFLECTANCE_COUNT \
    (PG_ROUGH_COATING_ETA_NODES * PG_ROUGH_COATING_SQRT_ALPHA_NODES * PG_ROUGH_COATING_COSINE_NODES)
#define PG_ROUGH_COATING_INTERNAL_OFFSET PG_ROUGH_COATING_REFLECTANCE_COUNT
#define PG_ROUGH_COATING_INTERNAL_COUNT \
    (PG_ROUGH_COATING_ETA_NODES * PG_ROUGH_COATING_SQRT_ALPHA_NODES)
#define PG_ROUGH_COATING_DISTRIBUTION_STRIDE \
    (PG_ROUGH_COATING_REFLECTANCE_COUNT + PG_ROUGH_COATING_INTERNAL_COUNT)
#define PG_ROUGH_COATING_DISTRIBUTION_COUNT 2
#define PG_ROUGH_COATING_TABLE_SIZE \
    (PG_ROUGH_COATING_DISTRIBUTION_COUNT * PG_ROUGH_COATING_DISTRIBUTION_STRIDE)

#ifdef __cplusplus
static_assert(PG_ROUGH_COATING_TABLE_SIZE == 2 * (33 * 16 * 17 + 16 * 17));
#endif

#endif  // PG_SHADERS_SHARED_BSDF_LAYOUT_H
