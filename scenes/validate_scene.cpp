// validateScene (scene.h): the invariants every consumer of a Scene may rely on. Whatever a
// loader produced, a violation is reported as a SceneError naming the object and its source.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "scenes/scene.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string where(const SourceLocation& source) {
    return source.file.empty() ? std::string("<unknown>") : source.str();
}

[[noreturn]] void fail(const std::string& what, const SourceLocation& source,
                       const std::string& message) {
    throw SceneError(where(source) + ": " + what + ": " + message);
}

void checkTextureId(const Scene& scene, TextureId id, bool optional, const std::string& what,
                    const SourceLocation& source) {
    if (id == kNone && optional) return;
    if (id < 0 || size_t(id) >= scene.textures.size())
        fail(what, source, "texture index " + std::to_string(id) + " out of range (" +
                               std::to_string(scene.textures.size()) + " textures)");
}

void validateMesh(const Scene& scene, size_t index) {
    const Mesh& mesh = scene.meshes[index];
    const std::string what = "mesh " + std::to_string(index) + " '" + mesh.name + "'";
    if (mesh.triangles.empty()) fail(what, mesh.source, "has no triangles");
    if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size())
        fail(what, mesh.source, std::to_string(mesh.normals.size()) + " normals for " +
                                    std::to_string(mesh.positions.size()) + " positions");
    if (!mesh.uvs.empty() && mesh.uvs.size() != mesh.positions.size())
        fail(what, mesh.source, std::to_string(mesh.uvs.size()) + " uvs for " +
                                    std::to_string(mesh.positions.size()) + " positions");
    for (size_t i = 0; i < mesh.positions.size(); ++i)
        if (!finite(mesh.positions[i]))
            fail(what, mesh.source, "position " + std::to_string(i) + " is not finite");
    for (size_t i = 0; i < mesh.normals.size(); ++i)
        if (!finite(mesh.normals[i]))
            fail(what, mesh.source, "normal " + std::to_string(i) + " is not finite");
    for (size_t i = 0; i < mesh.uvs.size(); ++i)
        if (!std::isfinite(mesh.uvs[i].x) || !std::isfinite(mesh.uvs[i].y))
            fail(what, mesh.source, "uv " + std::to_string(i) + " is not finite");
    for (size_t t = 0; t < mesh.triangles.size(); ++t)
        for (int corner = 0; corner < 3; ++corner)
            if (mesh.triangles[t][corner] >= mesh.positions.size())
                fail(what, mesh.source, "triangle " + std::to_string(t) + " uses vertex " +
                                            std::to_string(mesh.triangles[t][corner]) + " of " +
                                            std::to_string(mesh.positions.size()));
    for (const MeshAttribute& attribute : mesh.attributes) {
        const size_t elements = attribute.perFace ? mesh.triangles.size() : mesh.positions.size();
        if (attribute.dimension < 1 || attribute.dimension > 4 ||
            attribute.values.size() != size_t(attribute.dimension) * elements)
            fail(what, mesh.source, "attribute '" + attribute.name + "' has " +
                                        std::to_string(attribute.values.size()) + " values for " +
                                        std::to_string(elements) + " elements of " +
                                        std::to_string(attribute.dimension) + " floats");
        for (size_t i = 0; i < attribute.values.size(); ++i)
            if (!std::isfinite(attribute.values[i]))
                fail(what, mesh.source, "attribute '" + attribute.name + "' value " +
                                            std::to_string(i) + " is not finite");
    }
    if (!mesh.attributeOfSlot.empty() && mesh.attributeOfSlot.size() != scene.meshAttributeNames.size())
        fail(what, mesh.source, "attribute slots do not match the scene's (bindMeshAttributes)");
    for (const int32_t attribute : mesh.attributeOfSlot)
        if (attribute != kNone && (attribute < 0 || size_t(attribute) >= mesh.attributes.size()))
            fail(what, mesh.source, "attribute slot index " + std::to_string(attribute) + " out of range");
    if (mesh.material != kNone &&
        (mesh.material < 0 || size_t(mesh.material) >= scene.materials.size()))
        fail(what, mesh.source, "material index " + std::to_string(mesh.material) + " out of range");
    for (const int32_t medium : {mesh.interiorMedium, mesh.exteriorMedium})
        if (medium != kNone && (medium < 0 || size_t(medium) >= scene.media.size()))
            fail(what, mesh.source, "medium index " + std::to_string(medium) + " out of range");
    if (mesh.emitter != kNone && mesh.material == kNone)
        fail(what, mesh.source, "a null interface (no bsdf) cannot be an area emitter");
    if (mesh.emitter != kNone && mesh.material != kNone &&
        size_t(mesh.material) < scene.materials.size() &&
        scene.materials[size_t(mesh.material)].opacity != kNone)
        fail(what, mesh.source, "an area emitter cannot have an opacity mask (its light would "
                                "be sampled where the surface is not)");
    if (mesh.emitter != kNone) {
        if (mesh.emitter < 0 || size_t(mesh.emitter) >= scene.emitters.size())
            fail(what, mesh.source, "emitter index " + std::to_string(mesh.emitter) + " out of range");
        const Emitter& emitter = scene.emitters[size_t(mesh.emitter)];
        if (emitter.type != EmitterType::Area || emitter.mesh != int32_t(index))
            fail(what, mesh.source, "emitter " + std::to_string(mesh.emitter) +
                                        " is not an area emitter pointing back at this mesh");
    }
}

// Blends along the deepest chain from material `index` (0: not a blend). Children have lower
// indices (checked before this is asked), so the recursion ends.
int blendDepth(const Scene& scene, size_t index) {
    const Material& material = scene.materials[index];
    if (material.type != MaterialType::Blend) return 0;
    return 1 + std::max(blendDepth(scene, size_t(material.blendMaterials[0])),
                        blendDepth(scene, size_t(material.blendMaterials[1])));
}

// A blend picks between two materials listed before it (so blends form trees, no cycles), at
// most kMaxBlendDepth deep, none of them masked (a mask is a property of the surface hit).
void validateBlend(const Scene& scene, size_t index, const std::string& what) {
    const Material& blend = scene.materials[index];
    checkTextureId(scene, blend.blendWeight, false, what + " blend weight", blend.source);
    if (blend.normalMap != kNone || blend.bumpMap != kNone || blend.twoSided)
        fail(what, blend.source, "a blend has no normal map, bump map or two-sidedness of its own "
                                 "(they belong to the materials it blends)");
    for (const int32_t child : blend.blendMaterials) {
        if (child < 0 || size_t(child) >= index)
            fail(what, blend.source, "blended material index " + std::to_string(child) +
                                         " is not a material listed before the blend");
        if (scene.materials[size_t(child)].opacity != kNone)
            fail(what, blend.source, "blended material '" + scene.materials[size_t(child)].name +
                                         "' has an opacity mask (masks are only supported around "
                                         "the whole material of a surface)");
    }
    const int depth = blendDepth(scene, index);
    if (depth > kMaxBlendDepth)
        fail(what, blend.source, "blends are nested " + std::to_string(depth) + " deep (at most " +
                                     std::to_string(kMaxBlendDepth) + ")");
}

// A coating is a dielectric layer of finite, positive IORs, thickness and roughness over a
// material that reflects (not a dielectric, a diffuse transmitter or a blend).
void validateCoating(const Scene& scene, const Material& material, const std::string& what) {
    const Coating& coating = material.coating;
    if (uint32_t(coating.type) > uint32_t(CoatingType::Rough))
        fail(what, material.source, "unknown coating type");
    if (!(coating.intIor > 0.0f) || !(coating.extIor > 0.0f) || !std::isfinite(coating.intIor) ||
        !std::isfinite(coating.extIor))
        fail(what, material.source, "coating IORs must be positive and finite");
    if (!(coating.thickness >= 0.0f) || !std::isfinite(coating.thickness))
        fail(what, material.source, "coating thickness must be finite and >= 0");
    if (!(coating.alpha > 0.0f) || !std::isfinite(coating.alpha))
        fail(what, material.source, "coating roughness must be positive and finite");
    checkTextureId(scene, coating.sigmaA, true, what + " coating sigma_a", material.source);
    checkTextureId(scene, coating.specularReflectance, true,
                   what + " coating specular reflectance", material.source);
    const MaterialType t = material.type;
    if (t == MaterialType::Dielectric || t == MaterialType::ThinDielectric ||
        t == MaterialType::RoughDielectric || t == MaterialType::DiffuseTransmitter ||
        t == MaterialType::Blend || t == MaterialType::Principled || t == MaterialType::PrincipledThin)
        fail(what, material.source, "a coating needs a reflecting material below it");
}

// Principled: its textures, a positive finite eta, finite sampling rates >= 0 of which one is > 0
// (a reflection from the front side is always a candidate through the specular rate or another).
void validatePrincipled(const Scene& scene, const Material& material, const std::string& what) {
    const Principled& p = material.principled;
    const std::pair<TextureId, const char*> textures[] = {
        {p.roughness, "roughness"},   {p.anisotropic, "anisotropic"}, {p.metallic, "metallic"},
        {p.specTrans, "spec_trans"},  {p.specTint, "spec_tint"},      {p.sheen, "sheen"},
        {p.sheenTint, "sheen_tint"},  {p.flatness, "flatness"},       {p.clearcoat, "clearcoat"},
        {p.clearcoatGloss, "clearcoat_gloss"}};
    for (const auto& [id, name] : textures)
        checkTextureId(scene, id, true, what + " principled " + name, material.source);
    if (!(p.eta > 0.0f) || !std::isfinite(p.eta))
        fail(what, material.source, "principled eta must be positive and finite");
    for (const float rate : {p.diffuseRate, p.specularRate, p.clearcoatRate,
                             p.specularTransmittanceRate, p.diffuseTransmittanceRate}) {
        if (!(rate >= 0.0f) || !std::isfinite(rate))
            fail(what, material.source, "principled sampling rates must be finite and >= 0");
    }
    if (material.type == MaterialType::PrincipledThin) {
        checkTextureId(scene, p.diffTrans, true, what + " principledthin diff_trans", material.source);
        checkTextureId(scene, p.thinEta, true, what + " principledthin eta", material.source);
        if (!(p.diffuseRate + p.specularRate > 0.0f) ||
            !(p.specularTransmittanceRate + p.diffuseTransmittanceRate > 0.0f))
            fail(what, material.source, "principledthin needs a reflection and a transmission "
                                        "sampling rate > 0");
    } else if (!(p.specularRate > 0.0f)) {
        fail(what, material.source, "principled main_specular_sampling_rate must be > 0");
    }
}

void validateMaterial(const Scene& scene, size_t index) {
    const Material& material = scene.materials[index];
    const std::string what = "material " + std::to_string(index) + " '" + material.name + "'";
    if (uint32_t(material.type) >= uint32_t(kMaterialTypeCount)) fail(what, material.source, "unknown type");
    const bool usesReflectance =
        material.type == MaterialType::Diffuse || material.type == MaterialType::Plastic ||
        material.type == MaterialType::RoughPlastic || material.type == MaterialType::Phong ||
        material.type == MaterialType::Ward || material.type == MaterialType::Principled ||
        material.type == MaterialType::PrincipledThin;
    checkTextureId(scene, material.reflectance, !usesReflectance, what + " reflectance", material.source);
    checkTextureId(scene, material.specularReflectance, true, what + " specular reflectance",
                   material.source);
    checkTextureId(scene, material.specularTransmittance, true, what + " specular transmittance",
                   material.source);
    checkTextureId(scene, material.normalMap, true, what + " normal map", material.source);
    checkTextureId(scene, material.bumpMap, true, what + " bump map", material.source);
    checkTextureId(scene, material.opacity, true, what + " opacity", material.source);
    if (material.normalMap != kNone && material.bumpMap != kNone)
        fail(what, material.source, "has both a normal map and a bump map");
    if (!std::isfinite(material.bumpScale)) fail(what, material.source, "bump scale is not finite");
    if (!finite(material.eta) || !finite(material.k))
        fail(what, material.source, "conductor eta/k not finite");
    if (!(material.intIor > 0.0f) || !(material.extIor > 0.0f) || !std::isfinite(material.intIor) ||
        !std::isfinite(material.extIor))
        fail(what, material.source, "IORs must be positive and finite");
    if (!(material.alphaU > 0.0f) || !(material.alphaV > 0.0f) || !std::isfinite(material.alphaU) ||
        !std::isfinite(material.alphaV))
        fail(what, material.source, "roughness must be positive and finite");
    if (material.type == MaterialType::Blend) validateBlend(scene, index, what);
    if (material.type == MaterialType::Principled || material.type == MaterialType::PrincipledThin)
        validatePrincipled(scene, material, what);
    if (material.coating.type != CoatingType::None) validateCoating(scene, material, what);
}

void validateEmitter(const Scene& scene, size_t index) {
    const Emitter& emitter = scene.emitters[index];
    const std::string what = "emitter " + std::to_string(index);
    if (uint32_t(emitter.type) >= uint32_t(kEmitterTypeCount)) fail(what, emitter.source, "unknown type");
    if (!finite(emitter.radiance)) fail(what, emitter.source, "radiance/intensity not finite");
    if (!finite(emitter.position) || !finite(emitter.direction))
        fail(what, emitter.source, "position/direction not finite");
    if (emitter.type == EmitterType::Area) {
        if (emitter.mesh < 0 || size_t(emitter.mesh) >= scene.meshes.size())
            fail(what, emitter.source, "area emitter without a valid mesh");
        if (scene.meshes[size_t(emitter.mesh)].emitter != int32_t(index))
            fail(what, emitter.source, "its mesh does not point back at it");
    } else if (emitter.mesh != kNone) {
        fail(what, emitter.source, "only area emitters may have a mesh");
    }
    const bool projector = emitter.type == EmitterType::Projector;
    checkTextureId(scene, emitter.texture, !projector, what + " texture", emitter.source);
    if (emitter.texture != kNone && emitter.type != EmitterType::Spot &&
        emitter.type != EmitterType::Area && !projector)
        fail(what, emitter.source, "only spot, area and projector lights have a texture");
    if (projector && (!(emitter.projectorCot > 0.0f) || !std::isfinite(emitter.projectorCot) ||
                      !(emitter.projectorAspect > 0.0f) || !std::isfinite(emitter.projectorAspect)))
        fail(what, emitter.source, "projector field of view or aspect not positive and finite");
    if (emitter.type == EmitterType::Envmap &&
        (emitter.image < 0 || size_t(emitter.image) >= scene.images.size()))
        fail(what, emitter.source, "envmap image index out of range");
    if ((emitter.type == EmitterType::Spot || emitter.type == EmitterType::Directional) &&
        std::fabs(glm::length(emitter.direction) - 1.0f) > 1e-3f)
        fail(what, emitter.source, "direction is not a unit vector");
}

void validateMedium(const Scene& scene, size_t index) {
    const Medium& medium = scene.media[index];
    const std::string what = "medium " + std::to_string(index) + " '" + medium.name + "'";
    for (int c = 0; c < 3; ++c) {
        if (!(medium.sigmaA[c] >= 0.0f) || !std::isfinite(medium.sigmaA[c]) ||
            !(medium.sigmaS[c] >= 0.0f) || !std::isfinite(medium.sigmaS[c]))
            fail(what, medium.source, "sigma_a and sigma_s must be finite and >= 0 (channel " +
                                          std::to_string(c) + ": " + std::to_string(medium.sigmaA[c]) +
                                          ", " + std::to_string(medium.sigmaS[c]) + ")");
    }
    if (uint32_t(medium.phase) > uint32_t(PhaseFunctionType::HenyeyGreenstein))
        fail(what, medium.source, "unknown phase function");
    if (!(medium.g > -1.0f && medium.g < 1.0f))
        fail(what, medium.source, "phase function g = " + std::to_string(medium.g) +
                                      " must be in (-1, 1)");
}

// Instance groups list their meshes and the meshes name their group, both ways; an emitting
// mesh is in no group (emitters are not instanced); instances place an existing group with a
// finite, invertible transform and the derived fields makeInstance gives.
void validateInstancing(const Scene& scene) {
    for (size_t m = 0; m < scene.meshes.size(); ++m) {
        const Mesh& mesh = scene.meshes[m];
        if (mesh.group == kNone) continue;
        const std::string what = "mesh " + std::to_string(m) + " '" + mesh.name + "'";
        if (mesh.group < 0 || size_t(mesh.group) >= scene.instanceGroups.size())
            fail(what, mesh.source,
                 "instance group index " + std::to_string(mesh.group) + " out of range (" +
                     std::to_string(scene.instanceGroups.size()) + " groups)");
        const std::vector<int32_t>& members = scene.instanceGroups[size_t(mesh.group)].meshes;
        if (std::find(members.begin(), members.end(), int32_t(m)) == members.end())
            fail(what, mesh.source,
                 "instance group " + std::to_string(mesh.group) + " does not list this mesh");
        if (mesh.emitter != kNone)
            fail(what, mesh.source,
                 "an area emitter cannot be in an instance group (emitters "
                 "are not instanced)");
    }
    for (size_t g = 0; g < scene.instanceGroups.size(); ++g) {
        const InstanceGroup& group = scene.instanceGroups[g];
        const std::string what = "instance group " + std::to_string(g) + " '" + group.name + "'";
        for (const int32_t m : group.meshes)
            if (m < 0 || size_t(m) >= scene.meshes.size() ||
                scene.meshes[size_t(m)].group != int32_t(g))
                fail(what, group.source,
                     "mesh " + std::to_string(m) + " is out of range or not in this group");
    }
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const Instance& instance = scene.instances[i];
        const std::string what = "instance " + std::to_string(i) + " '" + instance.name + "'";
        if (instance.group < 0 || size_t(instance.group) >= scene.instanceGroups.size())
            fail(what, instance.source,
                 "instance group index " + std::to_string(instance.group) + " out of range (" +
                     std::to_string(scene.instanceGroups.size()) + " groups)");
        for (int column = 0; column < 4; ++column)
            if (!finite(glm::vec3(instance.toWorld[column])) ||
                !std::isfinite(instance.toWorld[column][3]))
                fail(what, instance.source, "to_world is not finite");
        const float determinant = glm::determinant(glm::mat3(instance.toWorld));
        if (!(std::fabs(determinant) > 0.0f)) fail(what, instance.source, "to_world is singular");
        if (instance.mirrors != (determinant < 0.0f))
            fail(what, instance.source,
                 "mirrors does not match to_world's determinant (makeInstance)");
        for (int column = 0; column < 3; ++column)
            if (!finite(instance.normalToWorld[column]))
                fail(what, instance.source, "normalToWorld is not finite");
    }
}

}  // namespace

void validateScene(const Scene& scene) {
    const SourceLocation sceneSource{scene.sourcePath, 0};
    for (size_t i = 0; i < scene.meshes.size(); ++i) validateMesh(scene, i);
    validateInstancing(scene);
    for (size_t i = 0; i < scene.materials.size(); ++i) validateMaterial(scene, i);
    for (size_t i = 0; i < scene.emitters.size(); ++i) validateEmitter(scene, i);
    for (size_t i = 0; i < scene.media.size(); ++i) validateMedium(scene, i);
    if (scene.camera.medium != kNone &&
        (scene.camera.medium < 0 || size_t(scene.camera.medium) >= scene.media.size()))
        fail("camera", sceneSource, "medium index " + std::to_string(scene.camera.medium) +
                                        " out of range");
    for (size_t i = 0; i < scene.textures.size(); ++i) {
        const Texture& texture = scene.textures[i];
        const std::string what = "texture " + std::to_string(i);
        if (texture.type == TextureType::Bitmap &&
            (texture.image < 0 || size_t(texture.image) >= scene.images.size()))
            fail(what, texture.source, "image index out of range");
        if (!finite(texture.value) || !finite(texture.color0) || !finite(texture.color1))
            fail(what, texture.source, "colour not finite");
        if (texture.type == TextureType::MeshAttribute &&
            (texture.attributeSlot < 0 || size_t(texture.attributeSlot) >= scene.meshAttributeNames.size() ||
             scene.meshAttributeNames[size_t(texture.attributeSlot)] != texture.attributeName))
            fail(what, texture.source, "mesh attribute '" + texture.attributeName +
                                           "' has no slot (bindMeshAttributes was not called)");
    }
    for (size_t i = 0; i < scene.images.size(); ++i) {
        const Image& image = scene.images[i];
        if (image.width <= 0 || image.height <= 0 ||
            image.rgb.size() != size_t(3) * size_t(image.width) * size_t(image.height))
            throw SceneError(image.path + ": image " + std::to_string(i) + " has inconsistent size");
    }
    for (int column = 0; column < 4; ++column)
        for (int row = 0; row < 4; ++row)
            if (!std::isfinite(scene.camera.cameraToWorld[column][row]))
                fail("camera", sceneSource, "cameraToWorld is not finite");
    if (!(scene.camera.fovDegrees > 0.0f && scene.camera.fovDegrees < 180.0f))
        fail("camera", sceneSource, "field of view must be in (0, 180) degrees");
    if (scene.film.width <= 0 || scene.film.height <= 0)
        fail("film", sceneSource, "size must be positive");
    if (scene.settings.samplesPerPixel <= 0)
        fail("settings", sceneSource, "samples per pixel must be positive");
}

}  // namespace pg
