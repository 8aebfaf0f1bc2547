// bindMeshAttributes (scene.h): numbers the attribute names that mesh_attribute textures read,
// points every mesh's slots at its attributes of those names, and refuses a scene in which a
// lookup would find no attribute (Mitsuba 3 raises "Invalid attribute requested" or "requested
// but had size N" at the first such lookup; we say so before rendering, naming both sides).
#include <map>
#include <string>

#include "scenes/scene.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

// Every texture a hit on `material` may read, with the role it plays (for messages).
std::vector<std::pair<TextureId, const char*>> materialTextures(const Material& material) {
    std::vector<std::pair<TextureId, const char*>> textures = {
        {material.reflectance, "reflectance"},
        {material.specularReflectance, "specular reflectance"},
        {material.specularTransmittance, "specular transmittance"},
        {material.normalMap, "normal map"},
        {material.bumpMap, "bump map"},
        {material.opacity, "opacity"},
        {material.blendWeight, "blend weight"},
        {material.coating.sigmaA, "coating sigma_a"},
        {material.coating.specularReflectance, "coating specular reflectance"},
    };
    if (material.type == MaterialType::Principled || material.type == MaterialType::PrincipledThin) {
        const Principled& p = material.principled;
        for (const auto& [id, role] : std::initializer_list<std::pair<TextureId, const char*>>{
                 {p.roughness, "roughness"}, {p.anisotropic, "anisotropic"},
                 {p.metallic, "metallic"}, {p.specTrans, "spec_trans"},
                 {p.specTint, "spec_tint"}, {p.sheen, "sheen"}, {p.sheenTint, "sheen_tint"},
                 {p.flatness, "flatness"}, {p.clearcoat, "clearcoat"},
                 {p.clearcoatGloss, "clearcoat_gloss"}, {p.diffTrans, "diff_trans"},
                 {p.thinEta, "eta"}})
            textures.emplace_back(id, role);
    }
    return textures;
}

bool isMeshAttribute(const Scene& scene, TextureId id) {
    return id >= 0 && size_t(id) < scene.textures.size() &&
           scene.textures[size_t(id)].type == TextureType::MeshAttribute;
}

std::string describeTexture(const Texture& texture) {
    return "mesh_attribute texture '" + texture.attributeName + "' (" + texture.source.str() + ")";
}

std::string describeMesh(const Mesh& mesh) {
    return "shape '" + mesh.name + "' (" + mesh.source.str() + ")";
}

std::string attributeList(const Mesh& mesh) {
    if (mesh.attributes.empty()) return "it has none";
    std::string list = "it has";
    for (size_t i = 0; i < mesh.attributes.size(); ++i)
        list += (i == 0 ? " " : ", ") + mesh.attributes[i].name + " (" +
                std::to_string(mesh.attributes[i].dimension) + " float" +
                (mesh.attributes[i].dimension == 1 ? "" : "s") + ")";
    return list;
}

// A hit on `mesh` may evaluate texture `id` in `role`: it must find a 1- or 3-float attribute.
void requireAttribute(const Scene& scene, const Mesh& mesh, TextureId id, const char* role) {
    if (!isMeshAttribute(scene, id)) return;
    const Texture& texture = scene.textures[size_t(id)];
    if (std::string(role) == "bump map")
        throw SceneError(describeTexture(texture) +
                         " is used as a bump map's height: a mesh attribute has no uv gradient "
                         "(give the bumpmap a bitmap texture)");
    const int32_t index = mesh.attributeOfSlot[size_t(texture.attributeSlot)];
    if (index < 0)
        throw SceneError(describeMesh(mesh) + " has no attribute '" + texture.attributeName +
                         "' that its " + role + " reads (" + describeTexture(texture) + "); " +
                         attributeList(mesh));
    const MeshAttribute& attribute = mesh.attributes[size_t(index)];
    if (attribute.dimension != 1 && attribute.dimension != 3)
        throw SceneError(describeMesh(mesh) + ": attribute '" + attribute.name + "' has " +
                         std::to_string(attribute.dimension) + " floats per " +
                         (attribute.perFace ? "face" : "vertex") + "; its " + role + " (" +
                         describeTexture(texture) + ") reads 1 (grey) or 3 (RGB)");
}

}  // namespace

void bindMeshAttributes(Scene& scene) {
    scene.meshAttributeNames.clear();
    std::map<std::string, int32_t> slotOfName;
    for (Texture& texture : scene.textures) {
        if (texture.type != TextureType::MeshAttribute) continue;
        auto [it, inserted] = slotOfName.emplace(texture.attributeName,
                                                 int32_t(scene.meshAttributeNames.size()));
        if (inserted) scene.meshAttributeNames.push_back(texture.attributeName);
        texture.attributeSlot = it->second;
    }
    for (Mesh& mesh : scene.meshes) {
        mesh.attributeOfSlot.assign(scene.meshAttributeNames.size(), kNone);
        for (size_t a = 0; a < mesh.attributes.size(); ++a) {
            auto it = slotOfName.find(mesh.attributes[a].name);
            if (it != slotOfName.end()) mesh.attributeOfSlot[size_t(it->second)] = int32_t(a);
        }
    }
    if (scene.meshAttributeNames.empty()) return;

    for (const Mesh& mesh : scene.meshes) {
        if (mesh.material >= 0 && size_t(mesh.material) < scene.materials.size())
            for (int32_t node : materialTree(scene, mesh.material))
                for (const auto& [id, role] : materialTextures(scene.materials[size_t(node)]))
                    requireAttribute(scene, mesh, id, role);
        if (mesh.emitter >= 0 && size_t(mesh.emitter) < scene.emitters.size())
            requireAttribute(scene, mesh, scene.emitters[size_t(mesh.emitter)].texture,
                             "area emitter's radiance");
    }
    for (const Emitter& emitter : scene.emitters)
        if (emitter.type != EmitterType::Area && isMeshAttribute(scene, emitter.texture))
            throw SceneError(describeTexture(scene.textures[size_t(emitter.texture)]) +
                             " is the image of an emitter that is not on a shape (" +
                             emitter.source.str() + "): only a surface has mesh attributes");
}

}  // namespace pg
