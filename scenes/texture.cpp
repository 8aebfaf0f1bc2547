#include <algorithm>
#include <cmath>

#include "scenes/scene.h"
#include "shaders/shared/normal_map_shared.h"
#include "shaders/shared/texture_shared.h"

namespace pg {

// The texture arithmetic (wrap modes, checkerboard, bitmap filtering) is shaders/shared/
// texture_shared.h's, which the shaders run on the same images.
static_assert(uint32_t(TextureType::Bitmap) == PG_TEXTURE_BITMAP);
static_assert(uint32_t(TextureType::Checkerboard) == PG_TEXTURE_CHECKERBOARD);
static_assert(uint32_t(TextureFilter::Nearest) == PG_TEXTURE_FILTER_NEAREST);
static_assert(uint32_t(TextureFilter::Bilinear) == PG_TEXTURE_FILTER_BILINEAR);
static_assert(uint32_t(TextureWrap::Repeat) == PG_TEXTURE_WRAP_REPEAT);
static_assert(uint32_t(TextureWrap::Mirror) == PG_TEXTURE_WRAP_MIRROR);
static_assert(uint32_t(TextureWrap::Clamp) == PG_TEXTURE_WRAP_CLAMP);

Rgb evalTexture(const Scene& scene, TextureId id, glm::vec2 uv) {
    if (id < 0 || size_t(id) >= scene.textures.size()) return Rgb(0.0f);
    const Texture& texture = scene.textures[size_t(id)];
    if (texture.type == TextureType::Constant) return texture.value;
    glm::vec3 st = texture.uvTransform * glm::vec3(uv, 1.0f);
    glm::vec2 transformed(st.x, st.y);
    if (texture.type == TextureType::Checkerboard) {
        return pg_shared::pgCheckerboardIsColor0(transformed) ? texture.color0 : texture.color1;
    }
    if (texture.image < 0 || size_t(texture.image) >= scene.images.size()) return Rgb(0.0f);
    const Image& image = scene.images[size_t(texture.image)];
    return pg_shared::pgBitmapLookup(image.rgb.data(), 0, image.width, image.height,
                                     uint32_t(texture.filter), uint32_t(texture.wrap), transformed);
}

glm::vec2 evalTextureLuminanceGradient(const Scene& scene, TextureId id, glm::vec2 uv) {
    if (id < 0 || size_t(id) >= scene.textures.size()) return glm::vec2(0.0f);
    const Texture& texture = scene.textures[size_t(id)];
    if (texture.type != TextureType::Bitmap) return glm::vec2(0.0f);
    if (texture.image < 0 || size_t(texture.image) >= scene.images.size()) return glm::vec2(0.0f);
    const glm::vec3 st = texture.uvTransform * glm::vec3(uv, 1.0f);
    const Image& image = scene.images[size_t(texture.image)];
    glm::vec3 dds(0.0f), ddt(0.0f);
    pg_shared::pgBitmapGradient(image.rgb.data(), 0, image.width, image.height,
                                uint32_t(texture.filter), uint32_t(texture.wrap),
                                glm::vec2(st.x, st.y), dds, ddt);
    const float hs = pg_shared::pgHeightLuminance(dds), ht = pg_shared::pgHeightLuminance(ddt);
    // st = M (u, v, 1): d/du = d/ds M[0][0] + d/dt M[0][1], d/dv = d/ds M[1][0] + d/dt M[1][1].
    const glm::mat3& m = texture.uvTransform;
    return glm::vec2(hs * m[0][0] + ht * m[0][1], hs * m[1][0] + ht * m[1][1]);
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
