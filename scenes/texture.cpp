#include <algorithm>
#include <cmath>

#include "scenes/scene.h"

namespace pg {
namespace {

int wrapCoordinate(int i, int size, TextureWrap wrap) {
    switch (wrap) {
        case TextureWrap::Clamp:
            return std::clamp(i, 0, size - 1);
        case TextureWrap::Mirror: {
            int period = 2 * size;
            int m = ((i % period) + period) % period;
            return m < size ? m : period - 1 - m;
        }
        case TextureWrap::Repeat:
        default:
            return ((i % size) + size) % size;
    }
}

Rgb lookupBitmap(const Image& image, const Texture& texture, glm::vec2 uv) {
    if (image.width <= 0 || image.height <= 0) return Rgb(0.0f);
    // Mitsuba: v = 0 is the bottom row of the image.
    float x = uv.x * float(image.width);
    float y = (1.0f - uv.y) * float(image.height);
    if (!std::isfinite(x) || !std::isfinite(y)) return Rgb(0.0f);
    // Keep the integer part in range before converting (uv far outside [0,1] with Repeat).
    x = std::fmod(x, float(image.width) * 2.0f);
    y = std::fmod(y, float(image.height) * 2.0f);
    if (texture.filter == TextureFilter::Nearest) {
        int ix = wrapCoordinate(int(std::floor(x)), image.width, texture.wrap);
        int iy = wrapCoordinate(int(std::floor(y)), image.height, texture.wrap);
        return image.at(ix, iy);
    }
    float fx = x - 0.5f, fy = y - 0.5f;
    int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
    float tx = fx - float(x0), ty = fy - float(y0);
    int xa = wrapCoordinate(x0, image.width, texture.wrap);
    int xb = wrapCoordinate(x0 + 1, image.width, texture.wrap);
    int ya = wrapCoordinate(y0, image.height, texture.wrap);
    int yb = wrapCoordinate(y0 + 1, image.height, texture.wrap);
    Rgb top = (1.0f - tx) * image.at(xa, ya) + tx * image.at(xb, ya);
    Rgb bottom = (1.0f - tx) * image.at(xa, yb) + tx * image.at(xb, yb);
    return (1.0f - ty) * top + ty * bottom;
}

}  // namespace

Rgb evalTexture(const Scene& scene, TextureId id, glm::vec2 uv) {
    if (id < 0 || size_t(id) >= scene.textures.size()) return Rgb(0.0f);
    const Texture& texture = scene.textures[size_t(id)];
    if (texture.type == TextureType::Constant) return texture.value;
    glm::vec3 st = texture.uvTransform * glm::vec3(uv, 1.0f);
    glm::vec2 transformed(st.x, st.y);
    if (texture.type == TextureType::Checkerboard) {
        // Mitsuba's checkerboard: color0 where floor(2u) + floor(2v) is even.
        float fu = transformed.x - std::floor(transformed.x);
        float fv = transformed.y - std::floor(transformed.y);
        bool even = (fu > 0.5f) == (fv > 0.5f);
        return even ? texture.color0 : texture.color1;
    }
    if (texture.image < 0 || size_t(texture.image) >= scene.images.size()) return Rgb(0.0f);
    return lookupBitmap(scene.images[size_t(texture.image)], texture, transformed);
}

void Camera::fieldOfView(int width, int height, float* fovX, float* fovY) const {
    const float aspect = float(width) / float(height);
    const float tanHalf = std::tan(glm::radians(fovDegrees) * 0.5f);
    float tanX = tanHalf, tanY = tanHalf;
    FovAxis axis = fovAxis;
    if (axis == FovAxis::Smaller) axis = aspect > 1.0f ? FovAxis::Y : FovAxis::X;
    if (axis == FovAxis::Larger) axis = aspect > 1.0f ? FovAxis::X : FovAxis::Y;
    switch (axis) {
        case FovAxis::X:
            tanY = tanHalf / aspect;
            break;
        case FovAxis::Y:
            tanX = tanHalf * aspect;
            break;
        case FovAxis::Diagonal: {
            float diagonal = std::sqrt(1.0f + aspect * aspect);
            tanX = tanHalf * aspect / diagonal;
            tanY = tanHalf / diagonal;
            break;
        }
        default:
            break;
    }
    *fovX = 2.0f * std::atan(tanX);
    *fovY = 2.0f * std::atan(tanY);
}

}  // namespace pg
