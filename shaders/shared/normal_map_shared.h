// Normal and bump mapping (Mitsuba's `normalmap` and `bumpmap` bsdfs), written once for both
// backends: the shading frame of such a material is rebuilt as Mitsuba 3 does. normalmap.cpp:
// n = 2 rgb - 1 in the frame whose s axis is dp/du, then s made orthogonal to the new n again;
// bumpmap.cpp: dp/du and dp/dv displaced along the shading normal by the height texture's
// gradient (times its scale), n = their cross product turned to the geometric normal's side, s
// from the displaced dp/du. Materials without either keep the frame of pgShadingFrameFromNormal.
#ifndef PG_SHADERS_SHARED_NORMAL_MAP_SHARED_H
#define PG_SHADERS_SHARED_NORMAL_MAP_SHARED_H

#include "shaders/shared/common_subset.h"
#include "shaders/shared/precise_math.h"
#include "shaders/shared/shading_frame.h"

PG_SHARED_BEGIN

// dp/du and dp/dv of the triangle p0 p1 p2 with vertex uvs. Without uvs, Mitsuba's
// parameterisation uv = (b1, b2) gives p1 - p0 and p2 - p0; so does a triangle whose uvs are
// degenerate.
PG_FN void pgTriangleUvDerivatives(vec3 p0, vec3 p1, vec3 p2, bool hasUvs, vec2 uv0, vec2 uv1,
                                   vec2 uv2, PG_OUT(vec3) dpdu, PG_OUT(vec3) dpdv) {
    const vec3 e1 = p1 - p0;
    const vec3 e2 = p2 - p0;
    dpdu = e1;
    dpdv = e2;
    if (!hasUvs) return;
    const vec2 duv1 = uv1 - uv0;
    const vec2 duv2 = uv2 - uv0;
    const float determinant = duv1.x * duv2.y - duv1.y * duv2.x;
    if (!(abs(determinant) > 1e-20f)) return;
    dpdu = (e1 * duv2.y - e2 * duv1.y) / determinant;
    dpdv = (e2 * duv1.x - e1 * duv2.x) / determinant;
}

// The frame around unit n whose s axis is dp/du made orthogonal to n (Mitsuba's tangent frame);
// the frame of pgShadingFrameFromNormal when dp/du is (within 1e-5 rad) parallel to n, zero or
// not finite.
PG_FN ShadingFrame pgTangentFrame(vec3 n, vec3 dpdu) {
    const vec3 s = dpdu - n * dot(n, dpdu);
    const float lengthSquared = dot(s, s);
    // (Relative to dp/du: what remains of a dp/du along n is rounding, not a direction.)
    if (!(lengthSquared > 1e-10f * dot(dpdu, dpdu)) || !pgIsFinite(lengthSquared))
        return pgShadingFrameFromNormal(n);
    ShadingFrame frame;
    frame.n = n;
    frame.s = s / sqrt(lengthSquared);
    frame.t = cross(n, frame.s);
    return frame;
}

// The shading frame of a normal-mapped surface: `encoded` is the texture's value, 2 encoded - 1
// the normal in the tangent frame of (shadingNormal, dpdu). An encoding of zero length (or not
// finite) leaves the tangent frame unperturbed.
PG_FN ShadingFrame pgNormalMappedFrame(vec3 shadingNormal, vec3 dpdu, vec3 encoded) {
    const ShadingFrame tangent = pgTangentFrame(shadingNormal, dpdu);
    const vec3 local = 2.0f * encoded - vec3(1.0f);
    const float lengthSquared = dot(local, local);
    if (!(lengthSquared > 0.0f) || !pgIsFinite(lengthSquared)) return tangent;
    const vec3 mapped = pgShadingFrameToWorld(tangent, local / sqrt(lengthSquared));
    return pgTangentFrame(mapped / sqrt(dot(mapped, mapped)), dpdu);
}

// Luminance (Rec. 709) of a height texture's per-channel gradient: the scalar bump height's
// d/du or d/dv (Mitsuba's eval_1 of an RGB texture is its luminance).
PG_FN float pgHeightLuminance(vec3 rgb) {
    return 0.212671f * rgb.x + 0.715160f * rgb.y + 0.072169f * rgb.z;
}

// The shading frame of a bump-mapped surface: `gradient` = scale * (dh/du, dh/dv) of the height
// texture. Degenerate displaced derivatives (or non-finite input) leave the tangent frame of the
// shading normal.
PG_FN ShadingFrame pgBumpMappedFrame(vec3 shadingNormal, vec3 geometricNormal, vec3 dpdu, vec3 dpdv,
                                     vec2 gradient) {
    const vec3 n = shadingNormal;
    const vec3 du = dpdu + n * (gradient.x - dot(n, dpdu));
    const vec3 dv = dpdv + n * (gradient.y - dot(n, dpdv));
    vec3 bumped = cross(du, dv);
    const float lengthSquared = dot(bumped, bumped);
    if (!(lengthSquared > 0.0f) || !pgIsFinite(lengthSquared)) return pgTangentFrame(n, dpdu);
    bumped = bumped / sqrt(lengthSquared);
    if (dot(geometricNormal, bumped) < 0.0f) bumped = -bumped;
    return pgTangentFrame(bumped, du);
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_NORMAL_MAP_SHARED_H
