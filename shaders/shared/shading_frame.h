// The local shading frame of the BSDFs, written once for both backends (host/
// surface_interaction.h ShadingFrame is the C++ face of it): an orthonormal basis with the shading
// normal as z axis, built as Duff et al. 2017, "Building an Orthonormal Basis, Revisited" (branch
// on the sign of n.z only, continuous elsewhere). Directions in the frame are what the BSDF code
// (shaders/shared/bsdf_params.h) takes.
#ifndef PG_SHADERS_SHARED_SHADING_FRAME_H
#define PG_SHADERS_SHARED_SHADING_FRAME_H

#include "shaders/shared/common_subset.h"
#include "shaders/shared/precise_math.h"

PG_SHARED_BEGIN

struct ShadingFrame {
    vec3 s;
    vec3 t;
    vec3 n;
};

// The frame with z axis `n` (unit).
PG_FN ShadingFrame pgShadingFrameFromNormal(vec3 n) {
    const float sign = pgSignOne(n.z);
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    ShadingFrame frame;
    frame.s = vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
    frame.t = vec3(b, sign + n.y * n.y * a, -n.y);
    frame.n = n;
    return frame;
}

// World direction -> frame coordinates.
PG_FN vec3 pgShadingFrameToLocal(ShadingFrame frame, vec3 w) {
    return vec3(dot(w, frame.s), dot(w, frame.t), dot(w, frame.n));
}

// Frame coordinates -> world direction.
PG_FN vec3 pgShadingFrameToWorld(ShadingFrame frame, vec3 w) {
    return w.x * frame.s + w.y * frame.t + w.z * frame.n;
}

// `w` mirrored across the plane of unit normal `n` (the tangential part kept, the normal part
// negated): where a delta lobe's direction about the shading normal lands on the other side of
// the triangle than the shading frame says, the path tracers continue along this instead
// (host/cpu/path_tracer.cpp, shaders/path_trace.comp). Spelled out and `precise` so that both
// backends produce the same bits.
PG_FN vec3 pgMirrorAcrossPlane(vec3 w, vec3 n) {
    PG_PRECISE float cosine = pgDot3(w, n);
    PG_PRECISE vec3 mirrored = w - (2.0f * cosine) * n;
    return mirrored;
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_SHADING_FRAME_H
