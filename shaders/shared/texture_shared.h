// RGB texture lookups, written once for both backends: scenes/texture.cpp (evalTexture) and the
// environment map (host/lights/environment_map.cpp) call these on a Scene's images, the shaders on
// the scene's pixel buffer (shaders/include/scene_access.glsl). Images are linear RGB floats, rows
// top to bottom, 3 floats per pixel.
//
// Pixel access (the accessor pattern): the functions read pixels only through
// pgImagePixel(firstFloat, width, x, y), which returns the RGB of pixel (x, y) of the image whose
// pixels start at float `firstFloat` of the pixel table.
//   GLSL: the including shader defines `vec3 pgImagePixel(uint firstFloat, int width, int x,
//         int y)` before including this header; PG_IMAGE_TABLE_PARAM/ARG are empty.
//   C++:  every function takes the table as its first argument (`const float* pixels`).
#ifndef PG_SHADERS_SHARED_TEXTURE_SHARED_H
#define PG_SHADERS_SHARED_TEXTURE_SHARED_H

#include "shaders/shared/common_subset.h"
#include "shaders/shared/precise_math.h"
#include "shaders/shared/scene_layout.h"

#ifdef __cplusplus
#define PG_IMAGE_TABLE_PARAM const float *imagePixels,
#define PG_IMAGE_TABLE_ARG imagePixels,
#else
#define PG_IMAGE_TABLE_PARAM
#define PG_IMAGE_TABLE_ARG
#endif

PG_SHARED_BEGIN

#ifdef __cplusplus
PG_FN vec3 pgImagePixel(const float* pixels, uint firstFloat, int width, int x, int y) {
    const uint index = firstFloat + 3u * (uint(y) * uint(width) + uint(x));
    return vec3(pixels[index], pixels[index + 1u], pixels[index + 2u]);
}
#endif

// Integer texel coordinate i of an axis of `size` texels under wrapMode (PG_TEXTURE_WRAP_*).
PG_FN int pgWrapTexelCoordinate(int i, int size, uint wrapMode) {
    if (wrapMode == PG_TEXTURE_WRAP_CLAMP) return clamp(i, 0, size - 1);
    if (wrapMode == PG_TEXTURE_WRAP_MIRROR) {
        const int period = 2 * size;
        const int m = pgPositiveModulo(i, period);
        return m < size ? m : period - 1 - m;
    }
    return pgPositiveModulo(i, size);
}

// Mitsuba's checkerboard at transformed coordinates st: true (color0) where floor(2u) + floor(2v)
// is even.
PG_FN bool pgCheckerboardIsColor0(vec2 st) {
    const float fu = st.x - floor(st.x);
    const float fv = st.y - floor(st.y);
    return (fu > 0.5f) == (fv > 0.5f);
}

// Position in texels of transformed coordinates uv on a width x height bitmap: x = u width,
// y = v height, so v = 0 is the image's top row (Mitsuba 0.6 and 3 index their bitmaps so; OBJ
// files, whose v = 0 is the bottom, are flipped when read: flip_tex_coords), its integer part
// kept in range (uv far outside [0, 1] with Repeat). False for an empty image or non-finite
// coordinates.
PG_FN bool pgBitmapTexelPosition(int width, int height, vec2 uv, PG_OUT(vec2) texel) {
    texel = vec2(0.0f);
    if (width <= 0 || height <= 0) return false;
    PG_PRECISE float x = uv.x * float(width);
    PG_PRECISE float y = uv.y * float(height);
    if (!pgIsFinite(x) || !pgIsFinite(y)) return false;
    texel = vec2(pgFmod(x, float(width) * 2.0f), pgFmod(y, float(height) * 2.0f));
    return true;
}

// The four texels around a texel position that bilinear filtering blends (wrapped) and the
// blend weights along x and y.
struct BilinearTexels {
    int xa;
    int xb;
    int ya;
    int yb;
    float tx;
    float ty;
};

PG_FN BilinearTexels pgBilinearTexels(int width, int height, uint wrapMode, vec2 texel) {
    PG_PRECISE float fx = texel.x - 0.5f;
    PG_PRECISE float fy = texel.y - 0.5f;
    const int x0 = int(floor(fx));
    const int y0 = int(floor(fy));
    PG_PRECISE float tx = fx - float(x0);
    PG_PRECISE float ty = fy - float(y0);
    BilinearTexels b;
    b.xa = pgWrapTexelCoordinate(x0, width, wrapMode);
    b.xb = pgWrapTexelCoordinate(x0 + 1, width, wrapMode);
    b.ya = pgWrapTexelCoordinate(y0, height, wrapMode);
    b.yb = pgWrapTexelCoordinate(y0 + 1, height, wrapMode);
    b.tx = tx;
    b.ty = ty;
    return b;
}

// The bitmap of width x height pixels starting at `firstFloat`, at transformed coordinates uv
// (v = 0 is the top row, as in Mitsuba), nearest or bilinear (filterMode: PG_TEXTURE_FILTER_*) with
// wrapMode (PG_TEXTURE_WRAP_*).
// Black for an empty image or non-finite coordinates.
PG_FN vec3 pgBitmapLookup(PG_IMAGE_TABLE_PARAM uint firstFloat, int width, int height,
                          uint filterMode, uint wrapMode, vec2 uv) {
    vec2 texel;
    if (!pgBitmapTexelPosition(width, height, uv, texel)) return vec3(0.0f);
    if (filterMode == PG_TEXTURE_FILTER_NEAREST) {
        const int ix = pgWrapTexelCoordinate(int(floor(texel.x)), width, wrapMode);
        const int iy = pgWrapTexelCoordinate(int(floor(texel.y)), height, wrapMode);
        return pgImagePixel(PG_IMAGE_TABLE_ARG firstFloat, width, ix, iy);
    }
    const BilinearTexels b = pgBilinearTexels(width, height, wrapMode, texel);
    const vec3 top = (1.0f - b.tx) * pgImagePixel(PG_IMAGE_TABLE_ARG firstFloat, width, b.xa, b.ya) +
                     b.tx * pgImagePixel(PG_IMAGE_TABLE_ARG firstFloat, width, b.xb, b.ya);
    const vec3 bottom = (1.0f - b.tx) * pgImagePixel(PG_IMAGE_TABLE_ARG firstFloat, width, b.xa, b.yb) +
                        b.tx * pgImagePixel(PG_IMAGE_TABLE_ARG firstFloat, width, b.xb, b.yb);
    return (1.0f - b.ty) * top + b.ty * bottom;
}

// d/ds and d/dt (the columns) of pgBitmapLookup at transformed coordinates uv: the derivative
// of the bilinear interpolation (per channel), zero for nearest filtering (piecewise constant),
// an empty image or non-finite coordinates. For bump maps (shaders/shared/normal_map_shared.h).
PG_FN void pgBitmapGradient(PG_IMAGE_TABLE_PARAM uint firstFloat, int width, int height,
                            uint filterMode, uint wrapMode, vec2 uv, PG_OUT(vec3) dds,
                            PG_OUT(vec3) ddt) {
    dds = vec3(0.0f);
    ddt = vec3(0.0f);
    vec2 texel;
    if (filterMode == PG_TEXTURE_FILTER_NEAREST || !pgBitmapTexelPosition(width, height, uv, texel))
        return;
    const BilinearTexels t = pgBilinearTexels(width, height, wrapMode, texel);
    const vec3 a = pgImagePixel(PG_IMAGE_TABLE_ARG firstFloat, width, t.xa, t.ya);
    const vec3 b = pgImagePixel(PG_IMAGE_TABLE_ARG firstFloat, width, t.xb, t.ya);
    const vec3 c = pgImagePixel(PG_IMAGE_TABLE_ARG firstFloat, width, t.xa, t.yb);
    const vec3 d = pgImagePixel(PG_IMAGE_TABLE_ARG firstFloat, width, t.xb, t.yb);
    // x = s width, y = t height.
    dds = ((1.0f - t.ty) * (b - a) + t.ty * (d - c)) * float(width);
    ddt = ((1.0f - t.tx) * (c - a) + t.tx * (d - b)) * float(height);
}

// A lat-long environment image at uv in [0, 1)^2: bilinear between pixel centres, u wrapping
// around, v clamped at the poles (host/lights/environment_map.h), times `scale`.
PG_FN vec3 pgEnvironmentImageLookup(PG_IMAGE_TABLE_PARAM uint firstFloat, int width, int height,
                                    float scale, vec2 uv) {
    PG_PRECISE float fx = uv.x * float(width) - 0.5f;
    PG_PRECISE float fy = uv.y * float(height) - 0.5f;
    const float x0f = floor(fx);
    const float y0f = floor(fy);
    PG_PRECISE float tx = fx - x0f;
    PG_PRECISE float ty = fy - y0f;
    const int x0 = int(x0f);
    const int y0 = int(y0f);
    const int xa = pgPositiveModulo(x0, width);
    const int xb = pgPositiveModulo(x0 + 1, width);
    const int ya = clamp(y0, 0, height - 1);
    const int yb = clamp(y0 + 1, 0, height - 1);
    const vec3 top = (1.0f - tx) * pgImagePixel(PG_IMAGE_TABLE_ARG firstFloat, width, xa, ya) +
                     tx * pgImagePixel(PG_IMAGE_TABLE_ARG firstFloat, width, xb, ya);
    const vec3 bottom = (1.0f - tx) * pgImagePixel(PG_IMAGE_TABLE_ARG firstFloat, width, xa, yb) +
                        tx * pgImagePixel(PG_IMAGE_TABLE_ARG firstFloat, width, xb, yb);
    return ((1.0f - ty) * top + ty * bottom) * scale;
}

// A mesh attribute (Mitsuba 3's mesh_attribute texture) at barycentrics (b1, b2) of a triangle
// whose vertices carry a0, a1, a2: (1 - b1 - b2) a0 + b1 a1 + b2 a2, as the surface's uv is
// interpolated (surface_shared.h). Face attributes are the triangle's value as stored.
PG_FN vec3 pgInterpolateMeshAttribute(vec3 a0, vec3 a1, vec3 a2, vec2 barycentric) {
    PG_PRECISE float b0 = 1.0f - barycentric.x - barycentric.y;
    PG_PRECISE vec3 value = b0 * a0 + barycentric.x * a1 + barycentric.y * a2;
    return value;
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_TEXTURE_SHARED_H
