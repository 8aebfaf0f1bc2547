// Ray traversal of the scene's BVH in a compute shader (GLSL only; the layout and bindings are in
// shaders/shared/bvh_layout.h, the buffers are bound by host/vulkan/device_bvh_buffers.h):
//
//   #extension GL_GOOGLE_include_directive : require
//   #include "shaders/include/bvh_traversal.glsl"
//   PgHit hit;
//   if (pgTraceClosest(origin, direction, tMin, tMax, hit)) { ... hit.t, hit.u, hit.v, hit.triangle }
//   bool blocked = pgTraceOccluded(origin, direction, tMin, tMax);
//   bool found = pgTrace(origin, direction, tMin, tMax, anyHit, hit);  // either, chosen per lane
//
// (Each call site inlines a whole traversal: a kernel that traces closest hits and shadow rays
// in different places can trace both from one pgTrace call with a per-lane anyHit instead.)
//
// Both take the ray origin + t * direction for t in [tMin, tMax]: direction need not be unit (t is
// in units of |direction|), components may be 0, tMax may be +inf, tMin must be >= 0. They agree
// with Embree 3 in robust mode (RTC_SCENE_FLAG_ROBUST, host/cpu/embree_scene.h):
//  - triangles are intersected with Embree's Pluecker test (kernels/geometry/
//    triangle_intersector_pluecker.h): vertices relative to the origin, edge functions
//    U, V, W = ((start - end) x (start + end)) . d, accepted when all are >= -eps or all <= eps
//    (eps = 2^-23 |U+V+W|), t = T / den with tMin < t <= tMax. Every decision and the reported
//    t, u, v are Embree's bit for bit but for Embree's approximate reciprocal (its fused
//    multiply-adds reproduced by pgBvhFma where a plain-float error bound cannot rule out a
//    different answer: pgBvhIntersectTriangle). A shared edge gives its two triangles exactly
//    negated edge functions, so a ray through the edge hits at least one of them: no ray slips
//    through a closed mesh (watertight, as Woop et al. 2013's test is);
//  - barycentrics u = U / (U+V+W), v = V / (U+V+W), point = (1-u-v) p0 + u p1 + v p2;
//  - boxes are tested with slab distances (plane - origin) / direction, 1 / 0 replaced by 1e18 as
//    Embree's rcp_safe does, and the entry distance rounded down and exit distance up by 2^-17
//    relative: far more than the few ulps the slab arithmetic can be off, so rounding never culls
//    a box the ray touches, and more than Embree's own triangle test can err (~10 ulps of the
//    vertex distance: where the edge functions cancel Embree may report a hit slightly outside
//    the triangle's box, and the same hit must be found here).
// Traversal: stack-based (PG_BVH_STACK_SIZE entries in a local array), both children of a node
// tested at once, the nearer visited first; closest hit shrinks tMax as it goes, occlusion
// returns at the first hit.
//
// Descriptor kinds: uniform texel buffers (usamplerBuffer, RGBA32UI), measured faster than
// storage buffers on lavapipe. Define PG_BVH_STORAGE_BUFFERS before the include to read the same
// texels from readonly std430 storage buffers (uvec4[]) instead.
#ifndef PG_SHADERS_INCLUDE_BVH_TRAVERSAL_GLSL
#define PG_SHADERS_INCLUDE_BVH_TRAVERSAL_GLSL

#include "shaders/shared/bvh_layout.h"

#ifdef PG_BVH_STORAGE_BUFFERS
layout(set = 0, binding = PG_BVH_NODE_BINDING, std430) readonly buffer PgBvhNodeBlock {
    uvec4 pgBvhNodeTexels[];
};
layout(set = 0, binding = PG_BVH_TRIANGLE_BINDING, std430) readonly buffer PgBvhTriangleBlock {
    uvec4 pgBvhTriangleTexels[];
};
uvec4 pgBvhNodeTexel(uint index) { return pgBvhNodeTexels[index]; }
uvec4 pgBvhTriangleTexel(uint index) { return pgBvhTriangleTexels[index]; }
#else
layout(set = 0, binding = PG_BVH_NODE_BINDING) uniform usamplerBuffer pgBvhNodes;
layout(set = 0, binding = PG_BVH_TRIANGLE_BINDING) uniform usamplerBuffer pgBvhTriangles;
uvec4 pgBvhNodeTexel(uint index) { return texelFetch(pgBvhNodes, int(index)); }
uvec4 pgBvhTriangleTexel(uint index) { return texelFetch(pgBvhTriangles, int(index)); }
#endif

const float kPgBvhRoundDown = 1.0f - 7.62939453125e-6f;  // 1 - 2^-17
const float kPgBvhRoundUp = 1.0f + 7.62939453125e-6f;    // 1 + 2^-17
const float kPgBvhMinRcpInput = 1e-18f;  // Embree's min_rcp_input

// 1 / d per component, with |d| < 1e-18 (zero included) replaced by 1e-18 (Embree's rcp_safe).
vec3 pgBvhSafeInverse(vec3 d) {
    return vec3(1.0f) / mix(d, vec3(kPgBvhMinRcpInput), lessThan(abs(d), vec3(kPgBvhMinRcpInput)));
}

// Tests both child boxes of inner node `node` against the ray for t in [tMin, tMax]. Returns the
// children's stack entries ((code << PG_BVH_INDEX_BITS) | first), which of them the ray enters,
// and their entry distances.
void pgBvhTestChildren(uint node, vec3 origin, vec3 inverseDirection, float tMin, float tMax,
                       out uint entry0, out uint entry1, out bvec2 entered, out vec2 entryT) {
    const uvec4 frame = pgBvhNodeTexel(PG_BVH_NODE_TEXELS * node);
    const uvec4 planes = pgBvhNodeTexel(PG_BVH_NODE_TEXELS * node + 1u);
    const vec3 frameOrigin = uintBitsToFloat(frame.xyz);
    const vec3 scale = uintBitsToFloat(
        (uvec3(frame.w) << uvec3(23u, 15u, 7u)) & uvec3(0x7F800000u));
    const uvec4 byteShift = uvec4(0u, 8u, 16u, 24u);
    // Planes [child0 lower, child0 upper, child1 lower, child1 upper] per axis, as distances.
    const vec4 tx = (frameOrigin.x + vec4((uvec4(planes.y) >> byteShift) & 0xFFu) * scale.x -
                     origin.x) * inverseDirection.x;
    const vec4 ty = (frameOrigin.y + vec4((uvec4(planes.z) >> byteShift) & 0xFFu) * scale.y -
                     origin.y) * inverseDirection.y;
    const vec4 tz = (frameOrigin.z + vec4((uvec4(planes.w) >> byteShift) & 0xFFu) * scale.z -
                     origin.z) * inverseDirection.z;
    const vec2 nearT = max(max(min(tx.xz, tx.yw), min(ty.xz, ty.yw)),
                           max(min(tz.xz, tz.yw), vec2(tMin)));
    const vec2 farT = min(min(max(tx.xz, tx.yw), max(ty.xz, ty.yw)),
                          min(max(tz.xz, tz.yw), vec2(tMax)));
    const uint code0 = (frame.w >> PG_BVH_CODE_SHIFT0) & 7u;
    const uint code1 = (frame.w >> PG_BVH_CODE_SHIFT1) & 7u;
    entered = bvec2(nearT.x * kPgBvhRoundDown <= farT.x * kPgBvhRoundUp && code0 != PG_BVH_CODE_EMPTY,
                    nearT.y * kPgBvhRoundDown <= farT.y * kPgBvhRoundUp && code1 != PG_BVH_CODE_EMPTY);
    entryT = nearT;
    const uint link = planes.x;
    const bool inner0 = code0 == PG_BVH_CODE_INNER;
    const uint first0 = inner0 ? node + 1u : link;
    const uint first1 = code1 == PG_BVH_CODE_INNER ? (inner0 ? link : node + 1u)
                                                  : (inner0 ? link : link + code0);
    entry0 = (code0 << PG_BVH_INDEX_BITS) | first0;
    entry1 = (code1 << PG_BVH_INDEX_BITS) | first1;
}

// a * b + c rounded once, as Embree's madd/msub on FMA hardware, from plain float operations
// (lavapipe does not fuse GLSL's fma(), and a GPU's fused fma() would need a second variant):
// the product exactly as p + e (Dekker's TwoProduct with Veltkamp's split; exact for
// |a|, |b| < 2^100 unless the low product underflows), then p + c with its rounding error
// (Knuth's TwoSum) and the two error terms added last. Correctly rounded but where the error
// terms' own rounding crosses a tie (a few in 2^24). Used only where a decision is close and for
// a closest hit's t, u, v: measured under 5% of the traversal's time on lavapipe.
float pgBvhFma(float a, float b, float c) {
    precise float p = a * b;
    precise float aSplit = 4097.0f * a;
    precise float aHigh = aSplit - (aSplit - a);
    precise float aLow = a - aHigh;
    precise float bSplit = 4097.0f * b;
    precise float bHigh = bSplit - (bSplit - b);
    precise float bLow = b - bHigh;
    precise float productError = ((aHigh * bHigh - p) + aHigh * bLow + aLow * bHigh) + aLow * bLow;
    precise float sum = p + c;
    precise float sumPart = sum - p;
    precise float sumError = (p - (sum - sumPart)) + (c - sumPart);
    precise float result = sum + (sumError + productError);
    return result;
}

// Embree's cross(a, b) and dot(a, b) (common/math/vec3.h) with its fused operations: msub(x, y, z)
// = fma(x, y, -z), madd(x, y, z) = fma(x, y, z). Embree's AVX2 kernels (any x86-64 CPU with FMA)
// round exactly like this, so t and the barycentrics agree to the last bits but for Embree's
// approximate reciprocal (on a CPU without FMA Embree rounds the products: then t differs where
// it is ill-conditioned, see pgBvhIntersectTriangle).
vec3 pgBvhCross(vec3 a, vec3 b) {
    precise vec3 c = vec3(pgBvhFma(a.y, b.z, -(a.z * b.y)), pgBvhFma(a.z, b.x, -(a.x * b.z)),
                          pgBvhFma(a.x, b.y, -(a.y * b.x)));
    return c;
}
float pgBvhDot(vec3 a, vec3 b) {
    precise float d = pgBvhFma(a.x, b.x, pgBvhFma(a.y, b.y, a.z * b.z));
    return d;
}

// dot(cross(e, s), d) in plain float operations (no fusion: `precise`), for the edge tests.
float pgBvhEdgeFunction(vec3 e, vec3 s, vec3 d) {
    precise float value = (e.y * s.z - e.z * s.y) * d.x + (e.z * s.x - e.x * s.z) * d.y +
                          (e.x * s.y - e.y * s.x) * d.z;
    return value;
}

// Embree's stable_triangle_normal(e0, e1, e2) (common/math/vec3.h): per component, of the two
// cross products the one whose cancelling product is smaller; `exact`: with Embree's fused
// operations (pgBvhFma), else in plain float.
vec3 pgBvhStableNormal(vec3 e0, vec3 e1, vec3 e2, bool exact) {
    precise vec3 ab = vec3(e0.z * e1.y, e0.x * e1.z, e0.y * e1.x);
    precise vec3 bc = vec3(e1.z * e2.y, e1.x * e2.z, e1.y * e2.x);
    precise vec3 crossAb, crossBc;
    if (exact) {
        crossAb = vec3(pgBvhFma(e0.y, e1.z, -ab.x), pgBvhFma(e0.z, e1.x, -ab.y),
                       pgBvhFma(e0.x, e1.y, -ab.z));
        crossBc = vec3(pgBvhFma(e1.y, e2.z, -bc.x), pgBvhFma(e1.z, e2.x, -bc.y),
                       pgBvhFma(e1.x, e2.y, -bc.z));
    } else {
        crossAb = vec3(e0.y * e1.z, e0.z * e1.x, e0.x * e1.y) - ab;
        crossBc = vec3(e1.y * e2.z, e1.z * e2.x, e1.x * e2.y) - bc;
    }
    return mix(crossBc, crossAb, lessThan(abs(ab), abs(bc)));
}

float pgBvhMaxAbs(vec3 v) { return max(abs(v.x), max(abs(v.y), abs(v.z))); }

// Stored triangle `slot` (PG_BVH_TRIANGLE_TEXELS texels): its vertices relative to the ray
// origin, as both triangle tests start from them, its global index and its stored edge extent.
struct PgBvhStoredTriangle {
    vec3 v0, v1, v2;
    float edgeExtent;
    uint triangle;
};
PgBvhStoredTriangle pgBvhLoadTriangle(uint slot, vec3 origin) {
    const uvec4 texel0 = pgBvhTriangleTexel(PG_BVH_TRIANGLE_TEXELS * slot);
    const uvec4 texel1 = pgBvhTriangleTexel(PG_BVH_TRIANGLE_TEXELS * slot + 1u);
    const uvec4 texel2 = pgBvhTriangleTexel(PG_BVH_TRIANGLE_TEXELS * slot + 2u);
    PgBvhStoredTriangle stored;
    precise vec3 v0 = uintBitsToFloat(texel0.xyz) - origin;
    precise vec3 v1 = uintBitsToFloat(texel1.xyz) - origin;
    precise vec3 v2 = uintBitsToFloat(texel2.xyz) - origin;
    stored.v0 = v0;
    stored.v1 = v1;
    stored.v2 = v2;
    stored.edgeExtent = uintBitsToFloat(texel1.w);
    stored.triangle = texel0.w;
    return stored;
}

// Outcomes of the plain-arithmetic triangle test.
#define PG_BVH_TEST_MISS 0u       // Embree's test certainly rejects the triangle
#define PG_BVH_TEST_HIT 1u        // certainly accepts it, at a t within [low, high]
#define PG_BVH_TEST_UNCERTAIN 2u  // Embree's arithmetic must decide (pgBvhExactTest)

// Embree's Pluecker test of stored triangle `slot` for t in (tMin, tMax], in plain float
// arithmetic with forward error bounds: where the bounds show that Embree's fused arithmetic
// cannot decide otherwise the answer is certain (a miss, or a hit with Embree's t bracketed by
// [low, high]); else it is PG_BVH_TEST_UNCERTAIN, which happens only for rays within ~2^-16
// relative of an edge or of tMin / tMax (and for rays whose origin is far from the triangle
// against its size). `directionL1` = |d.x| + |d.y| + |d.z|.
// Error bounds (u = 2^-24; e, s, v: edge, vertex-sum and vertex vectors relative to the origin,
// |.| the max norm, m = |v0| + |e| >= every |v|): in plain or in fused arithmetic an edge function
// dot(cross(e, s), d) is within 10 u |e| |s| |d|_1 of its real value, den = dot(n, d) within
// 24 u |e|^2 |d|_1 and T = dot(v0, n) within 72 u m |e|^2 (n: the stable normal, |n| <= 2 |e|^2);
// the tests allow 2^-16 |e| |s| |d|_1, 2^-16 |e|^2 |d|_1 and 2^-15 m |e|^2 (den and T doubled as
// Embree's are) for the difference of the two, a margin of 3 or more.
uint pgBvhPlainTest(uint slot, vec3 origin, vec3 direction, float directionL1, float tMin,
                    float tMax, out float low, out float high, out uint triangle) {
    const PgBvhStoredTriangle stored = pgBvhLoadTriangle(slot, origin);
    triangle = stored.triangle;
    low = 0.0f;
    high = 0.0f;
    precise vec3 v0 = stored.v0;
    precise vec3 v1 = stored.v1;
    precise vec3 v2 = stored.v2;
    precise vec3 e0 = v2 - v0;
    precise vec3 e1 = v0 - v1;
    precise vec3 e2 = v1 - v2;
    // |e| from the stored edge extent, plus the rounding of the origin-relative vertices.
    const float vertexExtent = pgBvhMaxAbs(v0);
    const float edgeExtent = stored.edgeExtent * 1.0001f + 4.76837158203125e-7f * vertexExtent;
    const float sumExtent = 2.0f * (vertexExtent + edgeExtent);
    // Edge tests.
    const float U = pgBvhEdgeFunction(e0, v2 + v0, direction);
    const float V = pgBvhEdgeFunction(e1, v0 + v1, direction);
    const float W = pgBvhEdgeFunction(e2, v1 + v2, direction);
    const float eps = 1.1920928955078125e-7f * abs(U + V + W);  // Embree: ulp (2^-23) |U+V+W|
    const float edgeBound = 1.52587890625e-5f * edgeExtent * sumExtent * directionL1;  // 2^-16
    const bool edgesUncertain = min(abs(U), min(abs(V), abs(W))) <= edgeBound + 2.0f * eps;
    if (!edgesUncertain && !(min(U, min(V, W)) >= -eps || max(U, max(V, W)) <= eps))
        return PG_BVH_TEST_MISS;
    // Depth test: Embree's tMin < T / den <= tMax without dividing.
    const vec3 normal = pgBvhStableNormal(e0, e1, e2, false);
    const float den = 2.0f * dot(normal, direction);
    const float T = 2.0f * dot(v0, normal);
    const float edgeSquared = edgeExtent * edgeExtent;
    const float denBound = 1.52587890625e-5f * edgeSquared * directionL1;             // 2 x 2^-17
    const float tBound = 3.0517578125e-5f * (vertexExtent + edgeExtent) * edgeSquared;  // 2 x 2^-16
    const float signedT = den < 0.0f ? -T : T;
    const float absDen = abs(den);
    const bool certain = absDen > denBound &&
                         abs(signedT - absDen * tMin) > tBound + denBound * tMin &&
                         (isinf(tMax) || abs(signedT - absDen * tMax) > tBound + denBound * tMax);
    const bool plainAccept = absDen * tMin < signedT && signedT <= absDen * tMax && den != 0.0f;
    if (certain && !plainAccept) return PG_BVH_TEST_MISS;
    if (edgesUncertain || !certain) return PG_BVH_TEST_UNCERTAIN;
    // Embree's T and den lie within tBound and denBound of these (signedT > 0 here); the two
    // divisions rounded outwards.
    low = max(signedT - tBound, 0.0f) / (absDen + denBound) * (1.0f - 2.384185791015625e-7f);
    high = (signedT + tBound) / (absDen - denBound) * (1.0f + 2.384185791015625e-7f);
    return PG_BVH_TEST_HIT;
}

// Embree's Pluecker test of stored triangle `slot` for t in (tMin, tMax] in Embree's own
// arithmetic (its fused multiply-adds reproduced by pgBvhFma): every decision and the reported
// t and barycentrics are Embree's bit for bit but for Embree's approximate reciprocal. A shared
// edge gives its two triangles exactly negated edge functions, so a ray through the edge hits
// at least one of them: watertight. About 25 operations per fused one: run once or a few times
// per ray, after the traversal (pgTrace), never inside it.
bool pgBvhExactTest(uint slot, vec3 origin, vec3 direction, float tMin, float tMax, out float t,
                    out vec2 barycentrics, out uint triangle) {
    const PgBvhStoredTriangle stored = pgBvhLoadTriangle(slot, origin);
    triangle = stored.triangle;
    t = 0.0f;
    barycentrics = vec2(0.0f);
    precise vec3 v0 = stored.v0;
    precise vec3 v1 = stored.v1;
    precise vec3 v2 = stored.v2;
    precise vec3 e0 = v2 - v0;
    precise vec3 e1 = v0 - v1;
    precise vec3 e2 = v1 - v2;
    precise float U = pgBvhDot(pgBvhCross(e0, v2 + v0), direction);
    precise float V = pgBvhDot(pgBvhCross(e1, v0 + v1), direction);
    precise float W = pgBvhDot(pgBvhCross(e2, v1 + v2), direction);
    precise float sum = U + V + W;
    const float eps = 1.1920928955078125e-7f * abs(sum);
    if (!(min(U, min(V, W)) >= -eps || max(U, max(V, W)) <= eps)) return false;
    const vec3 normal = pgBvhStableNormal(e0, e1, e2, true);
    const float den = 2.0f * pgBvhDot(normal, direction);
    const float T = 2.0f * pgBvhDot(v0, normal);
    const float signedT = den < 0.0f ? -T : T;
    const float absDen = abs(den);
    if (!(absDen * tMin < signedT && signedT <= absDen * tMax) || den == 0.0f) return false;
    t = T / den;
    // Embree's barycentrics u = U / (U+V+W), v = V / (U+V+W), or 0, 0 when |U+V+W| < 1e-18.
    barycentrics = abs(sum) >= kPgBvhMinRcpInput ? vec2(U, V) / sum : vec2(0.0f);
    return true;
}

// An entry no node or leaf has (code PG_BVH_CODE_EMPTY): nothing left to visit.
const uint kPgBvhTraversalDone = 0xFFFFFFFFu;

// Triangles the exact test decides after a traversal pass (pgTrace); more in a further pass.
#define PG_BVH_DEFERRED 4

// The traversal both queries share: the closest hit (anyHit false) or the first hit found
// (anyHit true: an occlusion query) along origin + t * direction, t in [tMin, tMax]. Returns
// whether anything was hit; `hit` as pgTraceClosest describes (anyHit: t and triangle of the hit
// found, u = v = 0). One loop for both kinds, so that a workgroup mixing them runs one
// traversal instead of two after each other.
//
// The traversal tests triangles in plain arithmetic only (pgBvhPlainTest) and defers what it
// cannot decide to Embree's arithmetic (pgBvhExactTest) after the loop: the closest certain hit,
// the uncertain triangles, and certain hits whose t brackets overlap the closest one's. This is
// about SIMD code, not about how often rays are uncertain: lavapipe runs every instruction of
// an `if` under an execution mask whatever the lanes decide, so an exact fallback inside the
// loop cost its ~600 operations at every triangle test (half of the traversal's time); after the
// loop it runs once per ray. Deferred triangles are kept as the PG_BVH_DEFERRED smallest
// stored-triangle slots (a sorting network of min/max): when more are deferred, a further pass
// traverses again (against the closest exact hit so far) and defers only larger slots, so every
// deferred triangle is decided exactly, in as many passes as needed (normally one).
bool pgTrace(vec3 origin, vec3 direction, float tMin, float tMax, bool anyHit, out PgHit hit) {
    hit.t = tMax;
    hit.u = 0.0f;
    hit.v = 0.0f;
    hit.triangle = PG_BVH_NO_TRIANGLE;
    const vec3 inverseDirection = pgBvhSafeInverse(direction);
    const float directionL1 = abs(direction.x) + abs(direction.y) + abs(direction.z);
    uint firstDeferrableSlot = 0u;
    bool anotherPass = true;
    while (anotherPass) {
        anotherPass = false;
        uint deferred[PG_BVH_DEFERRED];
        for (int i = 0; i < PG_BVH_DEFERRED; ++i) deferred[i] = PG_BVH_NO_TRIANGLE;
        uint deferredCount = 0u;
        // The closest certain hit: its slot and the bracket of its t (bestHigh bounds the search).
        uint bestSlot = PG_BVH_NO_TRIANGLE;
        float bestLow = 0.0f;
        float bestHigh = hit.t;
        // Entries to visit later. (Also keeping their entry distances, to drop those beyond a
        // closer hit without reading them, measured no faster on lavapipe.)
        uint stack[PG_BVH_STACK_SIZE];
        uint stackSize = 0u;
        uint entry = 0u;  // the root: inner node 0
        while (true) {
            // Down through inner nodes until this lane holds a leaf or has nothing left to visit
            // (lanes that reach a leaf wait for the others: each step of this loop is a node test
            // only, not also a masked triangle test).
            while ((entry >> PG_BVH_INDEX_BITS) == PG_BVH_CODE_INNER) {
                uint entry0, entry1;
                bvec2 entered;
                vec2 entryT;
                pgBvhTestChildren(entry & PG_BVH_INDEX_MASK, origin, inverseDirection, tMin,
                                  bestHigh, entry0, entry1, entered, entryT);
                if (entered.x && entered.y) {
                    const bool secondNearer = entryT.y < entryT.x;
                    entry = secondNearer ? entry1 : entry0;
                    stack[stackSize++] = secondNearer ? entry0 : entry1;
                } else if (entered.x || entered.y) {
                    entry = entered.x ? entry0 : entry1;
                } else if (stackSize > 0u) {
                    entry = stack[--stackSize];
                } else {
                    entry = kPgBvhTraversalDone;
                }
            }
            if (entry == kPgBvhTraversalDone) break;
            const uint code = entry >> PG_BVH_INDEX_BITS;
            const uint index = entry & PG_BVH_INDEX_MASK;
            for (uint k = 0u; k < code; ++k) {
                const uint slot = index + k;
                float low, high;
                uint triangle;
                const uint outcome = pgBvhPlainTest(slot, origin, direction, directionL1, tMin,
                                                    bestHigh, low, high, triangle);
                uint toDefer = PG_BVH_NO_TRIANGLE;
                if (outcome == PG_BVH_TEST_HIT) {
                    if (anyHit) {
                        hit.t = 0.5f * (low + high);
                        hit.triangle = triangle;
                        return true;
                    }
                    // Brackets that overlap: Embree's arithmetic orders the two later.
                    if (bestSlot != PG_BVH_NO_TRIANGLE && !(high < bestLow))
                        toDefer = high < bestHigh ? bestSlot : slot;
                    if (high < bestHigh) {
                        bestSlot = slot;
                        bestLow = low;
                        bestHigh = high;
                    }
                } else if (outcome == PG_BVH_TEST_UNCERTAIN) {
                    toDefer = slot;
                }
                if (toDefer != PG_BVH_NO_TRIANGLE && toDefer >= firstDeferrableSlot) {
                    // Keep the smallest slots, sorted: the largest falls out to a later pass.
                    uint carry = toDefer;
                    for (int i = 0; i < PG_BVH_DEFERRED; ++i) {
                        const uint smaller = min(deferred[i], carry);
                        carry = max(deferred[i], carry);
                        deferred[i] = smaller;
                    }
                    deferredCount = min(deferredCount + 1u, uint(PG_BVH_DEFERRED));
                    if (carry != PG_BVH_NO_TRIANGLE) anotherPass = true;
                }
            }
            if (stackSize == 0u) break;
            entry = stack[--stackSize];
        }
        // Embree's decisions: the closest certain hit first, then the deferred triangles.
        for (uint c = 0u; c <= deferredCount; ++c) {
            const uint slot = c == 0u ? bestSlot : deferred[c - 1u];
            if (slot == PG_BVH_NO_TRIANGLE) continue;
            float t;
            vec2 barycentrics;
            uint triangle;
            if (pgBvhExactTest(slot, origin, direction, tMin, hit.t, t, barycentrics, triangle)) {
                hit.t = t;
                hit.triangle = triangle;
                if (anyHit) return true;
                hit.u = barycentrics.x;
                hit.v = barycentrics.y;
            }
        }
        if (anotherPass) firstDeferrableSlot = deferred[PG_BVH_DEFERRED - 1] + 1u;
    }
    return hit.triangle != PG_BVH_NO_TRIANGLE;
}

// Closest hit along origin + t * direction, t in [tMin, tMax]. On a miss returns false with
// hit.triangle = PG_BVH_NO_TRIANGLE and hit.t = tMax.
bool pgTraceClosest(vec3 origin, vec3 direction, float tMin, float tMax, out PgHit hit) {
    return pgTrace(origin, direction, tMin, tMax, false, hit);
}

// True when anything lies on origin + t * direction, t in [tMin, tMax].
bool pgTraceOccluded(vec3 origin, vec3 direction, float tMin, float tMax) {
    PgHit hit;
    return pgTrace(origin, direction, tMin, tMax, true, hit);
}

#endif  // PG_SHADERS_INCLUDE_BVH_TRAVERSAL_GLSL
