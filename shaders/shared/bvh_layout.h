// Flat layout of the scene's BVH on the device (built on the CPU by host/vulkan/bvh_builder.h,
// flattened by host/vulkan/device_bvh.h, traversed by shaders/include/bvh_traversal.glsl).
// Written in the common subset of C++ and GLSL.
//
// A binary BVH whose nodes each hold the boxes of their TWO children (a "child pair"), in two
// RGBA32UI texels (32 bytes), the boxes quantized to 8 bits per plane in a per-node frame
// (Ylitie et al. 2017, "Efficient Incoherent Ray Traversal on GPUs Through Compressed Wide
// BVHs", Sec. 3.1, for a branching factor of 2). Node n is texels 2n and 2n+1:
//
//   texel 0  .xyz  the frame's origin o (float bits; o <= the lower corner of both children)
//            .w    bits  0- 7: biased float exponent e_x of the x scale s_x = 2^(e_x - 127)
//                  bits  8-15: e_y,  bits 16-23: e_z
//                  bits 24-26: code of child 0, bits 27-29: code of child 1 (PG_BVH_CODE_*)
//   texel 1  .x    link word (below)
//            .y    x planes, bytes [child0 lower, child0 upper, child1 lower, child1 upper]
//            .z    y planes, same order;  .w  z planes
//
// A plane q in 0..255 stands for o + q * s (the float sum, correctly rounded: q * s is exact, so
// fused or not the shader gets the very value the builder checked); the builder picks q so that
// each box contains the child's true box (lower planes rounded down, upper planes up).
//
// Child codes: 0 = inner node, 1..PG_BVH_MAX_LEAF_SIZE = leaf with that many triangles,
// PG_BVH_CODE_EMPTY = no child (never hit). Nodes are stored depth first with child 0's subtree
// right after its parent, so ONE link word locates both children:
//   child 0: inner -> node n + 1;            leaf -> triangles [link, link + code0)
//   child 1: inner -> node (code0 inner ? link : n + 1)
//            leaf  -> triangles from (code0 inner ? link : link + code0)
// The root is node 0. An empty scene is one node with two empty children; a scene whose BVH is a
// single leaf has it as child 0 of the root and child 1 empty.
//
// Triangles, in BVH order (a leaf's triangles are consecutive; a triangle may be stored more than
// once when the builder splits references), three RGBA32UI texels each (float bits):
//   texel 0: p0.xyz, w: the GLOBAL triangle index
//   texel 1: p1.xyz, w: the largest |component| of p2 - p0, p0 - p1, p1 - p2 (float bits; the
//            traversal's error bounds)
//   texel 2: p2.xyz, w: 0
// with the vertices exactly as the scene has them (shared edges stay bit-identical, which the
// watertight intersection needs). Global triangle numbering: meshes in Scene::meshes order, a mesh
// contributes only when it has triangles and positions, global = prefix sum + local index.
//
// Bindings in the path-tracing megakernel's set 0 (the BVH range 20-24), declared by
// shaders/include/bvh_traversal.glsl and bound by host/vulkan/device_bvh_buffers.h:
//   PG_BVH_NODE_BINDING      uniform texel buffer, RGBA32UI (storage variant: uvec4[] std430)
//   PG_BVH_TRIANGLE_BINDING  uniform texel buffer, RGBA32UI (storage variant: uvec4[] std430)
//   22-24                    free
#ifndef PG_SHADERS_SHARED_BVH_LAYOUT_H
#define PG_SHADERS_SHARED_BVH_LAYOUT_H

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

namespace bvh_layout {
using uint = uint32_t;
using vec3 = glm::vec3;
#endif

#define PG_BVH_NODE_BINDING 20
#define PG_BVH_TRIANGLE_BINDING 21

#define PG_BVH_NODE_TEXELS 2
#define PG_BVH_TRIANGLE_TEXELS 3

// Child codes (3 bits each in node texel 0 .w).
#define PG_BVH_CODE_INNER 0u
#define PG_BVH_MAX_LEAF_SIZE 6u
#define PG_BVH_CODE_EMPTY 7u
#define PG_BVH_CODE_SHIFT0 24u
#define PG_BVH_CODE_SHIFT1 27u

// Traversal stack entries are (code << 29) | index (node or first triangle), so node and
// triangle counts stay below 2^29.
#define PG_BVH_INDEX_BITS 29u
#define PG_BVH_INDEX_MASK 0x1FFFFFFFu
// Entries on the traversal stack; the builder keeps every leaf at depth < PG_BVH_STACK_SIZE
// (the stack holds at most one entry per level below the current node).
#define PG_BVH_STACK_SIZE 64
// Smallest biased exponent of a node scale (s >= 2^-100): every dequantized plane o + q * s
// with q > 0 then stays a normal float, so devices that flush denormals see the same planes.
#define PG_BVH_MIN_SCALE_EXPONENT 27u

// No triangle (a miss).
#define PG_BVH_NO_TRIANGLE 0xFFFFFFFFu

// A closest hit: t in units of |direction|, Embree's barycentrics (point = (1-u-v) p0 + u p1
// + v p2) and the global triangle index (PG_BVH_NO_TRIANGLE on a miss, t then = tMax).
struct PgHit {
    float t;
    float u;
    float v;
    uint triangle;
};

// shaders/tests/bvh_trace.comp: one ray per invocation, results in the same order.
#define PG_BVH_TRACE_RAYS_BINDING 0  // storage buffer: BvhTraceRay[]
#define PG_BVH_TRACE_HITS_BINDING 1  // storage buffer: PgHit[]
#define PG_BVH_TRACE_WORKGROUP_SIZE_ID 0
#define PG_BVH_TRACE_DEFAULT_WORKGROUP_SIZE 128
// BvhTraceRay.flags
#define PG_BVH_TRACE_OCCLUSION 1u  // occlusion query: hit.triangle = 0 when occluded, else
                                   // PG_BVH_NO_TRIANGLE (t, u, v = 0)
struct BvhTraceRay {
    vec3 origin;
    float tMin;
    vec3 direction;  // need not be unit
    float tMax;      // may be +inf
    uint flags;
};
struct BvhTracePush {
    uint rayCount;
    uint firstRay;  // rays [firstRay, firstRay + rayCount) of the buffers
};

#ifdef __cplusplus
static_assert(sizeof(PgHit) == 16);
static_assert(offsetof(PgHit, t) == 0);
static_assert(offsetof(PgHit, u) == 4);
static_assert(offsetof(PgHit, v) == 8);
static_assert(offsetof(PgHit, triangle) == 12);
static_assert(sizeof(BvhTraceRay) == 36);
static_assert(offsetof(BvhTraceRay, origin) == 0);
static_assert(offsetof(BvhTraceRay, tMin) == 12);
static_assert(offsetof(BvhTraceRay, direction) == 16);
static_assert(offsetof(BvhTraceRay, tMax) == 28);
static_assert(offsetof(BvhTraceRay, flags) == 32);
static_assert(sizeof(BvhTracePush) == 8);
static_assert(offsetof(BvhTracePush, firstRay) == 4);
}  // namespace bvh_layout
#endif

#endif  // PG_SHADERS_SHARED_BVH_LAYOUT_H
