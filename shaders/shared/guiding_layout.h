// Flat layout of an exported guiding field (guiding/field_export.h): the buffers the shaders read
// to find the region of a point and evaluate / sample its parallax-aware mixture (Sec. 4.3).
// Written in the common subset of C++ and GLSL; include it from GLSL with
// GL_GOOGLE_include_directive and declare the buffers with `layout(scalar)` (every struct is
// also std430-compatible: vec4 members first and 16-byte multiples, no vec3).
//
// Buffers (one array each):
//   GuidingFieldHeader  header                  (one)
//   GuidingKdNode       nodes[header.nodeCount]    root at 0
//   GuidingRegion       regions[header.regionCount]
//   GuidingLobe         lobes[header.lobeCount]    region r owns lobes[firstLobe, firstLobe+lobeCount)
//
// Descriptor bindings in the path-tracing megakernel's set 0 (the guiding range 25-29), declared
// by shaders/include/guiding_field.glsl and bound by host/vulkan/guiding_field_buffers.h. Each
// array is read through a uniform texel buffer over the very bytes of the structs below (on
// lavapipe a lookup = walk + load + warp + pdf ran ~4x faster through texelFetch than through
// storage buffers, tests/vulkan/guiding_consistency_test.cpp prints both; guiding_field.glsl
// declares storage buffers instead with GUIDING_FIELD_STORAGE_BUFFERS):
//   HEADER   uniform buffer (std140 = this layout): GuidingFieldHeader
//   NODES    RGBA32UI texels, GUIDING_NODE_TEXELS per GuidingKdNode (split position as bits)
//   REGIONS  RGBA32UI texels, GUIDING_REGION_TEXELS per GuidingRegion (reference point as bits)
//   LOBES    RGBA32F texels, GUIDING_LOBE_TEXELS per GuidingLobe
//   29       free
//
// Tree walk: node = 0; while (nodes[node].axis != GUIDING_NODE_LEAF) node = nodes[node].payload +
// (point[axis] < splitPosition ? 0 : 1); the leaf's payload is its region index.
// Warping (Eq. 32): the lobe mean at point x is normalize(p + mu * d - x) for a finite distance d,
// and mu itself for d = +inf (no parallax); p is the region's reference point.
#ifndef PG_SHADERS_SHARED_GUIDING_LAYOUT_H
#define PG_SHADERS_SHARED_GUIDING_LAYOUT_H

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

namespace guiding_layout {
using uint = uint32_t;
using vec4 = glm::vec4;
#endif

#define GUIDING_LAYOUT_VERSION 1
#define GUIDING_FIELD_HEADER_BINDING 25
#define GUIDING_FIELD_NODES_BINDING 26
#define GUIDING_FIELD_REGIONS_BINDING 27
#define GUIDING_FIELD_LOBES_BINDING 28
#define GUIDING_NODE_TEXELS 1
#define GUIDING_REGION_TEXELS 2
#define GUIDING_LOBE_TEXELS 2
#define GUIDING_MAX_LOBES 32
#define GUIDING_NODE_LEAF 3u
// GuidingRegion.flags
#define GUIDING_REGION_VALID 1u     // the region has a fitted mixture; otherwise do not guide
#define GUIDING_REGION_PARALLAX 2u  // lobes carry finite distances: warp them (Eq. 32)

struct GuidingFieldHeader {
    vec4 sceneLower;  // xyz: lower corner of the scene bounds, w: 0
    vec4 sceneUpper;  // xyz: upper corner, w: 0
    uint nodeCount;
    uint regionCount;
    uint lobeCount;
    uint layoutVersion;  // GUIDING_LAYOUT_VERSION
};

struct GuidingKdNode {
    uint axis;            // 0, 1, 2: split axis; GUIDING_NODE_LEAF: leaf
    float splitPosition;  // inner nodes: points with coordinate < splitPosition go left
    uint payload;         // inner: index of the left child (right = left + 1); leaf: region index
    uint padding;
};

struct GuidingRegion {
    vec4 referencePoint;  // xyz: reference point p of the parallax-aware mixture (Eq. 31-33)
    uint firstLobe;       // index into lobes[]
    uint lobeCount;       // 0 .. GUIDING_MAX_LOBES
    uint flags;           // GUIDING_REGION_*
    uint padding;
};

struct GuidingLobe {
    vec4 meanAndKappa;      // xyz: unit mean direction mu_k at the reference point, w: kappa_k
    vec4 weightAndDistance;  // x: weight pi_k, y: distance d_k (Eq. 34, +inf: none), zw: 0
};

#ifdef __cplusplus
static_assert(sizeof(GuidingFieldHeader) == 48);
static_assert(offsetof(GuidingFieldHeader, sceneLower) == 0);
static_assert(offsetof(GuidingFieldHeader, sceneUpper) == 16);
static_assert(offsetof(GuidingFieldHeader, nodeCount) == 32);
static_assert(offsetof(GuidingFieldHeader, regionCount) == 36);
static_assert(offsetof(GuidingFieldHeader, lobeCount) == 40);
static_assert(offsetof(GuidingFieldHeader, layoutVersion) == 44);
static_assert(sizeof(GuidingKdNode) == 16);
static_assert(offsetof(GuidingKdNode, axis) == 0);
static_assert(offsetof(GuidingKdNode, splitPosition) == 4);
static_assert(offsetof(GuidingKdNode, payload) == 8);
static_assert(sizeof(GuidingRegion) == 32);
static_assert(offsetof(GuidingRegion, referencePoint) == 0);
static_assert(offsetof(GuidingRegion, firstLobe) == 16);
static_assert(offsetof(GuidingRegion, lobeCount) == 20);
static_assert(offsetof(GuidingRegion, flags) == 24);
static_assert(sizeof(GuidingLobe) == 32);
static_assert(offsetof(GuidingLobe, meanAndKappa) == 0);
static_assert(offsetof(GuidingLobe, weightAndDistance) == 16);
}  // namespace guiding_layout
#endif

#endif  // PG_SHADERS_SHARED_GUIDING_LAYOUT_H
