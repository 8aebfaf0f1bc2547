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
static_assert(uint32_t(TextureType::MeshAttribute) == PG_TEXTURE_MESH_ATTRIBUTE);
static_assert(uint32_t(TextureFilter::Nearest) == PG_TEXTURE_FILTER_NEAREST);
static_assert(uint32_t(TextureFilter::Bilinear) == PG_TEXTURE_FILTER_BILINEAR);
static_assert(uint32_t(TextureWrap::Repeat) == PG_TEXTURE_WRAP_REPEAT);
static_assert(uint32_t(TextureWrap::Mirror) == PG_TEXTURE_WRAP_MIRROR);
static_assert(uint32_t(TextureWrap::Clamp) == PG_TEXTURE_WRAP_CLAMP);

namespace {

// Element `index` of a one- or three-float attribute as RGB (one float reads as grey).
Rgb attributeElement(const MeshAttribute& attribute, size_t index) {
    const float* v = attribute.values.data() + size_t(attribute.dimension) * index;
    return attribute.dimension == 3 ? Rgb(v[0], v[1], v[2]) : Rgb(v[0]);
}

// A mesh_attribute texture at `at` (Mitsuba 3's Mesh::eval_attribute): the vertex values
// interpolated by the barycentrics, or the triangle's value; times the texture's scale.
Rgb evalMeshAttribute(const Scene& scene, const Texture& texture, const TextureLookup& at) {
    if (at.mesh < 0 || size_t(at.mesh) >= scene.meshes.size() || texture.attributeSlot < 0)
        return Rgb(0.0f);
    const Mesh& mesh = scene.meshes[size_t(at.mesh)];
    if (size_t(texture.attributeSlot) >= mesh.attributeOfSlot.size()) return Rgb(0.0f);
    const int32_t index = mesh.attributeOfSlot[size_t(texture.attributeSlot)];
    if (index < 0 || at.triangle >= mesh.triangles.size()) return Rgb(0.0f);
    const MeshAttribute& attribute = mesh.attributes[size_t(index)];
    if (attribute.dimension != 1 && attribute.dimension != 3) return Rgb(0.0f);
    if (attribute.perFace) return attributeElement(attribute, at.triangle) * texture.attributeScale;
    const glm::uvec3 corners = mesh.triangles[at.triangle];
    return pg_shared::pgInterpolateMeshAttribute(attributeElement(attribute, corners.x),
                                                 attributeElement(attribute, corners.y),
                                                 attributeElement(attribute, corners.z),
                                                 at.barycentric) *
           texture.attributeScale;
}

}  // namespace

Rgb evalTexture(const Scene& scene, TextureId id, const TextureLookup& at) {
    if (id < 0 || size_t(id) >= scene.textures.size()) return Rgb(0.0f);
    const Texture& texture = scene.textures[size_t(id)];
    if (texture.type == TextureType::Constant) return texture.value;
    if (texture.type == TextureType::MeshAttribute) return evalMeshAttribute(scene, texture, at);
    const glm::vec2 uv = at.uv;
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
