// The GLSL side of the rough-coating table accessor that shaders/shared/bsdf/rough_coating.h
// declares: the table (pg::roughCoatingTableData(), PG_ROUGH_COATING_TABLE_SIZE floats) in a
// storage buffer at set 0, binding PG_BINDING_ROUGH_COATING_TABLE (shaders/shared/bsdf_layout.h).
// Include it once per shader that uses the BSDFs (before or after shaders/shared/bsdf/*.h).
#ifndef PG_SHADERS_INCLUDE_BSDF_ROUGH_COATING_TABLE_GLSL
#define PG_SHADERS_INCLUDE_BSDF_ROUGH_COATING_TABLE_GLSL

#include "shaders/shared/bsdf_layout.h"

layout(set = 0, binding = PG_BINDING_ROUGH_COATING_TABLE, std430) readonly buffer PgRoughCoatingTable {
    float pgRoughCoatingTableValues[];
};

float pgRoughCoatingTable(uint index) { return pgRoughCoatingTableValues[index]; }

#endif  // PG_SHADERS_INCLUDE_BSDF_ROUGH_COATING_TABLE_GLSL
