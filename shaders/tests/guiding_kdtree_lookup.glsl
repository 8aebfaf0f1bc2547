// Body of guiding_kdtree_lookup.comp and guiding_kdtree_lookup_storage.comp (they differ only in
// GUIDING_FIELD_STORAGE_BUFFERS).
#include "shaders/include/guiding_field.glsl"
#include "shaders/shared/guiding_test_layout.h"

layout(local_size_x = GUIDING_TEST_WORKGROUP_SIZE) in;

layout(set = 0, binding = GUIDING_TEST_POINTS_BINDING, std430) readonly buffer PointsBlock {
    GuidingTestPoint points[];
};
layout(set = 0, binding = GUIDING_TEST_LOOKUPS_BINDING, std430) writeonly buffer LookupsBlock {
    GuidingTestLookup lookups[];
};
layout(push_constant) uniform PushBlock { GuidingTestPush push; };

void main() {
    const uint index = gl_GlobalInvocationID.x;
    if (index >= push.caseCount) return;
    const vec3 position = points[index].position.xyz;
    GuidingTestLookup lookup;
    lookup.leafNode = pgGuidingFindLeafNode(position);
    lookup.region = pgGuidingFindRegion(position);
    const bool guided = pgFindGuidingDistribution(position);
    lookup.pdf = guided ? pgMixturePdf(points[index].direction.xyz) : 0.0;
    lookup.guided = guided ? 1u : 0u;
    lookups[index] = lookup;
}
