// The exported guiding field in a compute shader (GLSL only; the layout and the bindings are in
// shaders/shared/guiding_layout.h, the mixture math in shaders/shared/vmm_shared.h and
// vmm_product_shared.h): buffer declarations at set 0, bindings 25-28, the kd-tree walk, and
// loading a region's lobes into the invocation's mixture pgMixture (vmm_shared.h) warped to
// the query point, as guiding::Field::findDistribution does.
//
//   #extension GL_GOOGLE_include_directive : require
//   #include "shaders/include/guiding_field.glsl"
//   if (pgFindGuidingDistribution(position)) {      // fills pgMixture
//       pgApplyCosineProduct(normal);                // optional (Eq. 4 right) / pgApplyBsdfProduct
//       vec3 wi = pgSampleMixture(u);  float pdf = pgMixturePdf(wi);
//   }
//
// Descriptor kinds (host/vulkan/guiding_field_buffers.h binds them): header = uniform buffer;
// nodes, regions = uniform texel buffers RGBA32UI; lobes = uniform texel buffer RGBA32F.
// Define GUIDING_FIELD_STORAGE_BUFFERS before the include to read nodes, regions and lobes
// from readonly std430 storage buffers instead (same bytes; measured slower on lavapipe, kept
// for devices where it is not: tests/vulkan/guiding_consistency_test.cpp runs both).
#ifndef PG_SHADERS_INCLUDE_GUIDING_FIELD_GLSL
#define PG_SHADERS_INCLUDE_GUIDING_FIELD_GLSL

#include "shaders/shared/guiding_layout.h"
#include "shaders/shared/vmm_product_shared.h"
#include "shaders/shared/vmm_shared.h"

// Longest root-to-leaf walk accepted (FieldConfig::maxTreeDepth is at most 128); a longer one
// means corrupted nodes, and the point gets no guiding.
#define GUIDING_MAX_WALK_STEPS 256u
#define GUIDING_NO_NODE 0xFFFFFFFFu

layout(set = 0, binding = GUIDING_FIELD_HEADER_BINDING, std140) uniform GuidingFieldHeaderBlock {
    GuidingFieldHeader guidingFieldHeader;
};

#ifdef GUIDING_FIELD_STORAGE_BUFFERS
layout(set = 0, binding = GUIDING_FIELD_NODES_BINDING, std430) readonly buffer GuidingNodesBlock {
    GuidingKdNode guidingNodes[];
};
layout(set = 0, binding = GUIDING_FIELD_REGIONS_BINDING, std430) readonly buffer GuidingRegionsBlock {
    GuidingRegion guidingRegions[];
};
layout(set = 0, binding = GUIDING_FIELD_LOBES_BINDING, std430) readonly buffer GuidingLobesBlock {
    GuidingLobe guidingLobes[];
};

GuidingKdNode pgGuidingNode(uint index) { return guidingNodes[index]; }
GuidingRegion pgGuidingRegion(uint index) { return guidingRegions[index]; }
PgVmfLobe pgGuidingLobe(uint index) {
    return pgUnpackGuidingLobe(guidingLobes[index].meanAndKappa,
                               guidingLobes[index].weightAndDistance);
}
#else
layout(set = 0, binding = GUIDING_FIELD_NODES_BINDING) uniform usamplerBuffer guidingNodeTexels;
layout(set = 0, binding = GUIDING_FIELD_REGIONS_BINDING) uniform usamplerBuffer guidingRegionTexels;
layout(set = 0, binding = GUIDING_FIELD_LOBES_BINDING) uniform samplerBuffer guidingLobeTexels;

GuidingKdNode pgGuidingNode(uint index) {
    const uvec4 texel = texelFetch(guidingNodeTexels, int(index * GUIDING_NODE_TEXELS));
    GuidingKdNode node;
    node.axis = texel.x;
    node.splitPosition = uintBitsToFloat(texel.y);
    node.payload = texel.z;
    node.padding = texel.w;
    return node;
}
GuidingRegion pgGuidingRegion(uint index) {
    const int first = int(index * GUIDING_REGION_TEXELS);
    GuidingRegion region;
    region.referencePoint = uintBitsToFloat(texelFetch(guidingRegionTexels, first));
    const uvec4 range = texelFetch(guidingRegionTexels, first + 1);
    region.firstLobe = range.x;
    region.lobeCount = range.y;
    region.flags = range.z;
    region.padding = range.w;
    return region;
}
PgVmfLobe pgGuidingLobe(uint index) {
    const int first = int(index * GUIDING_LOBE_TEXELS);
    return pgUnpackGuidingLobe(texelFetch(guidingLobeTexels, first),
                               texelFetch(guidingLobeTexels, first + 1));
}
#endif

// Index of the kd-tree leaf node containing `position` (any point: outside the scene bounds
// it is the nearest cell's leaf, exactly as guiding::KdTree::findLeafNode); GUIDING_NO_NODE if
// the walk leaves the node array or exceeds GUIDING_MAX_WALK_STEPS (corrupted buffers).
uint pgGuidingFindLeafNode(vec3 position) {
    uint index = 0u;
    PG_NO_UNROLL for (uint step = 0u; step < GUIDING_MAX_WALK_STEPS; ++step) {
        if (index >= guidingFieldHeader.nodeCount) return GUIDING_NO_NODE;
        const GuidingKdNode node = pgGuidingNode(index);
        if (node.axis == GUIDING_NODE_LEAF) return index;
        const float coordinate = node.axis == 0u ? position.x
                                                 : (node.axis == 1u ? position.y : position.z);
        index = node.payload + (coordinate < node.splitPosition ? 0u : 1u);
    }
    return GUIDING_NO_NODE;
}

// Region index of the leaf containing `position`; GUIDING_NO_NODE as above.
uint pgGuidingFindRegion(vec3 position) {
    const uint leaf = pgGuidingFindLeafNode(position);
    return leaf == GUIDING_NO_NODE ? GUIDING_NO_NODE : pgGuidingNode(leaf).payload;
}

// Loads region `regionIndex` into pgMixture, warped to `position` when the region carries
// parallax (Eq. 31-32). Returns false (pgMixture.lobeCount 0) when the region has no fitted
// mixture or the index or lobe range lies outside the buffers.
bool pgLoadGuidingRegion(uint regionIndex, vec3 position) {
    pgMixture.lobeCount = 0u;
    if (regionIndex >= guidingFieldHeader.regionCount) return false;
    const GuidingRegion region = pgGuidingRegion(regionIndex);
    if ((region.flags & GUIDING_REGION_VALID) == 0u) return false;
    if (region.lobeCount > uint(PG_MIXTURE_CAPACITY) ||
        region.firstLobe > guidingFieldHeader.lobeCount ||
        region.lobeCount > guidingFieldHeader.lobeCount - region.firstLobe) return false;
    // pgWarpMixture fused with the loads: one store per lobe.
    const bool parallax = (region.flags & GUIDING_REGION_PARALLAX) != 0u;
    const vec4 offset = pgMakeWarpOffset(region.referencePoint.xyz, position);
    pgMixture.lobeCount = region.lobeCount;
    PG_NO_UNROLL for (uint k = 0u; k < region.lobeCount; ++k) {
        const PgVmfLobe lobe = pgGuidingLobe(region.firstLobe + k);
        pgMixture.lobes[k] = parallax ? pgWarpLobe(lobe, offset) : lobe;
    }
    return true;
}

// The guiding distribution at `position` into pgMixture: kd-tree walk, the leaf region's
// lobes, warp (guiding::Field::findDistribution). Returns false where the region has no fitted
// mixture (sample the BSDF only there).
bool pgFindGuidingDistribution(vec3 position) {
    const uint regionIndex = pgGuidingFindRegion(position);
    if (regionIndex == GUIDING_NO_NODE) {
        pgMixture.lobeCount = 0u;
        return false;
    }
    return pgLoadGuidingRegion(regionIndex, position);
}

#endif  // PG_SHADERS_INCLUDE_GUIDING_FIELD_GLSL
