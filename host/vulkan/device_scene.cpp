#include "host/vulkan/device_scene.h"

#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "host/bsdf/bsdf.h"
#include "host/camera_ray.h"
#include "host/film.h"
#include "host/lights/light_set.h"
#include "host/scene_bounds.h"
#include "shaders/shared/bsdf_params.h"
#include "shaders/shared/medium_shared.h"

namespace pg {
namespace {

static_assert(uint32_t(FilterType::Box) == PG_FILTER_BOX);
static_assert(uint32_t(FilterType::Tent) == PG_FILTER_TENT);
static_assert(uint32_t(FilterType::Gaussian) == PG_FILTER_GAUSSIAN);
static_assert(uint32_t(MaterialType::RoughPlastic) == PG_MATERIAL_ROUGH_PLASTIC);

// A size as uint32, or an error naming what overflowed.
uint32_t checkedCount(size_t count, const std::string& what) {
    if (count >= size_t(PG_SCENE_NONE)) {
        throw std::runtime_error("device scene: " + what + " (" + std::to_string(count) +
                                 ") does not fit the 32-bit indices of the device layout");
    }
    return uint32_t(count);
}

template <class T>
void append(std::vector<T>& to, const std::vector<T>& from) {
    to.insert(to.end(), from.begin(), from.end());
}

// Appends a distribution's table and record; returns its index.
uint32_t appendDistribution(DeviceSceneData& data, const PiecewiseConstant1D& distribution) {
    const uint32_t offset = checkedCount(data.distributionData.size(), "distribution floats");
    append(data.distributionData, distribution.table());
    data.distributions.push_back(distribution.record(offset));
    return uint32_t(data.distributions.size() - 1);
}

pg_shared::SceneTexture constantTexture(Rgb value) {
    pg_shared::SceneTexture texture{};
    texture.type = PG_TEXTURE_CONSTANT;
    texture.image = PG_SCENE_NONE;
    texture.color0 = value;
    texture.color1 = value;
    texture.uvColumn0 = glm::vec2(1.0f, 0.0f);
    texture.uvColumn1 = glm::vec2(0.0f, 1.0f);
    return texture;
}

pg_shared::SceneTexture flattenTexture(const Scene& scene, const Texture& texture) {
    if (texture.type == TextureType::Constant) return constantTexture(texture.value);
    // evalTexture: a bitmap without a valid image is black.
    if (texture.type == TextureType::Bitmap &&
        (texture.image < 0 || size_t(texture.image) >= scene.images.size())) {
        return constantTexture(Rgb(0.0f));
    }
    pg_shared::SceneTexture flat{};
    flat.type = uint32_t(texture.type);
    flat.image = texture.type == TextureType::Bitmap ? uint32_t(texture.image) : PG_SCENE_NONE;
    if (texture.type == TextureType::MeshAttribute) {
        // evalTexture: an attribute nothing bound reads black.
        if (texture.attributeSlot < 0) return constantTexture(Rgb(0.0f));
        flat.image = uint32_t(texture.attributeSlot);
        flat.color0 = Rgb(texture.attributeScale);
        flat.color1 = flat.color0;
        return flat;
    }
    flat.filterMode = uint32_t(texture.filter);
    flat.wrapMode = uint32_t(texture.wrap);
    flat.color0 = texture.color0;
    flat.color1 = texture.color1;
    // evalTexture computes st = uvTransform * (u, v, 1): column j times component j.
    flat.uvColumn0 = glm::vec2(texture.uvTransform[0][0], texture.uvTransform[0][1]);
    flat.uvColumn1 = glm::vec2(texture.uvTransform[1][0], texture.uvTransform[1][1]);
    flat.uvColumn2 = glm::vec2(texture.uvTransform[2][0], texture.uvTransform[2][1]);
    return flat;
}

// A Scene medium index (kNone: none) as a MEDIA index or PG_SCENE_NONE.
uint32_t mediumIndex(const Scene& scene, int32_t medium, const std::string& what) {
    if (medium == kNone) return PG_SCENE_NONE;
    if (medium < 0 || size_t(medium) >= scene.media.size())
        throw std::runtime_error(what + " is " + std::to_string(medium) + ", not one of the scene's " +
                                 std::to_string(scene.media.size()) + " media");
    return uint32_t(medium);
}

void flattenMedia(const Scene& scene, DeviceSceneData& data) {
    static_assert(uint32_t(PhaseFunctionType::Isotropic) == PG_PHASE_ISOTROPIC);
    static_assert(uint32_t(PhaseFunctionType::HenyeyGreenstein) == PG_PHASE_HENYEY_GREENSTEIN);
    for (const Medium& medium : scene.media) {
        pg_shared::SceneMedium flat{};
        flat.sigmaS = medium.sigmaS;
        flat.g = medium.g;
        flat.sigmaT = medium.sigmaT();
        flat.phase = uint32_t(medium.phase);
        data.media.push_back(flat);
    }
}

void flattenMeshes(const Scene& scene, const LightSet& lights, DeviceSceneData& data) {
    uint32_t globalTriangle = 0;
    for (size_t meshIndex = 0; meshIndex < scene.meshes.size(); ++meshIndex) {
        const Mesh& mesh = scene.meshes[meshIndex];
        const std::string what = "mesh " + std::to_string(meshIndex) + " '" + mesh.name + "'";
        pg_shared::SceneMesh flat{};
        flat.firstTriangle = PG_SCENE_NONE;
        flat.firstNormal = PG_SCENE_NONE;
        flat.firstUv = PG_SCENE_NONE;
        flat.firstAttributeImage = PG_SCENE_NONE;  // flattenMeshAttributes
        flat.material = mesh.material >= 0 && size_t(mesh.material) < scene.materials.size()
                            ? uint32_t(mesh.material)
                            : PG_SCENE_NONE;
        const int light = lights.lightOfMesh(uint32_t(meshIndex));
        flat.light = light >= 0 ? uint32_t(light) : PG_SCENE_NONE;
        flat.interiorMedium = mediumIndex(scene, mesh.interiorMedium, what + " interior medium");
        flat.exteriorMedium = mediumIndex(scene, mesh.exteriorMedium, what + " exterior medium");
        // Only meshes the BVH contains can be hit or sampled: the others keep no attributes.
        if (!mesh.triangles.empty() && !mesh.positions.empty()) {
            flat.flags |= PG_MESH_IN_BVH;
            flat.firstTriangle = globalTriangle;
            flat.triangleCount = checkedCount(mesh.triangles.size(), what + " triangles");
            flat.firstVertex = checkedCount(data.positions.size(), what + " first vertex");
            flat.vertexCount = checkedCount(mesh.positions.size(), what + " vertices");
            append(data.positions, mesh.positions);
            if (!mesh.normals.empty()) {
                flat.flags |= PG_MESH_HAS_NORMALS;
                flat.firstNormal = checkedCount(data.normals.size(), what + " first normal");
                append(data.normals, mesh.normals);
            }
            if (!mesh.uvs.empty()) {
                flat.flags |= PG_MESH_HAS_UVS;
                flat.firstUv = checkedCount(data.uvs.size(), what + " first uv");
                append(data.uvs, mesh.uvs);
            }
            for (const glm::uvec3& triangle : mesh.triangles) {
                data.triangles.emplace_back(triangle, uint32_t(meshIndex));
            }
            globalTriangle = checkedCount(size_t(globalTriangle) + mesh.triangles.size(),
                                          "global triangles after " + what);
        } else {
            flat.firstVertex = checkedCount(data.positions.size(), what + " first vertex");
        }
        data.meshes.push_back(flat);
    }
}

// Each mesh the BVH holds gets one image per slot of Scene::meshAttributeNames, from
// SceneMesh::firstAttributeImage: its attribute of that name as one RGB "pixel" per vertex or
// triangle (a one-float attribute in all three channels), or an empty image where it has no
// such attribute or one of another size (evalTexture reads black there).
void flattenMeshAttributes(const Scene& scene, DeviceSceneData& data) {
    const size_t slots = scene.meshAttributeNames.size();
    if (slots == 0) return;
    for (size_t meshIndex = 0; meshIndex < scene.meshes.size(); ++meshIndex) {
        const Mesh& mesh = scene.meshes[meshIndex];
        pg_shared::SceneMesh& flat = data.meshes[meshIndex];
        if ((flat.flags & PG_MESH_IN_BVH) == 0u || mesh.attributeOfSlot.size() != slots) continue;
        flat.firstAttributeImage = checkedCount(data.images.size(), "images");
        for (size_t slot = 0; slot < slots; ++slot) {
            pg_shared::SceneImage image{};
            image.kind = PG_IMAGE_BITMAP;
            image.firstFloat = checkedCount(data.imagePixels.size(), "image pixels");
            const int32_t index = mesh.attributeOfSlot[slot];
            const MeshAttribute* attribute = index >= 0 ? &mesh.attributes[size_t(index)] : nullptr;
            if (attribute != nullptr && (attribute->dimension == 1 || attribute->dimension == 3)) {
                const size_t count = attribute->values.size() / size_t(attribute->dimension);
                image.kind = attribute->perFace ? PG_IMAGE_FACE_ATTRIBUTE : PG_IMAGE_VERTEX_ATTRIBUTE;
                image.width = checkedCount(count, "mesh '" + mesh.name + "' attribute '" +
                                                      attribute->name + "' values");
                image.height = 1;
                for (size_t e = 0; e < count; ++e)
                    for (int channel = 0; channel < 3; ++channel)
                        data.imagePixels.push_back(
                            attribute->values[e * size_t(attribute->dimension) +
                                              (attribute->dimension == 3 ? size_t(channel) : 0)]);
            }
            data.images.push_back(image);
        }
    }
}

void flattenMaterials(const Scene& scene, DeviceSceneData& data) {
    for (const Texture& texture : scene.textures) data.textures.push_back(flattenTexture(scene, texture));
    // resolveBsdfParams' defaults for empty slots, as two constant textures after the Scene's.
    const uint32_t defaultHalf = uint32_t(data.textures.size());
    data.textures.push_back(constantTexture(Rgb(0.5f)));
    const uint32_t defaultOne = uint32_t(data.textures.size());
    data.textures.push_back(constantTexture(Rgb(1.0f)));
    auto slot = [](TextureId id, uint32_t fallback) {
        return id == kNone ? fallback : uint32_t(id);
    };
    for (const Material& material : scene.materials) {
        // The uv-independent fields exactly as resolveBsdfParams makes them.
        const BsdfParams params = resolveBsdfParams(scene, material, glm::vec2(0.0f));
        pg_shared::SceneMaterial flat{};
        flat.type = uint32_t(params.type);
        flat.flags =
            (params.twoSided ? PG_MATERIAL_TWO_SIDED : 0u) |
            (params.nonlinear ? PG_MATERIAL_NONLINEAR : 0u) |
            (params.distribution == MicrofacetDistribution::Beckmann ? PG_MATERIAL_BECKMANN : 0u) |
            (isAnisotropic(material) ? PG_MATERIAL_ANISOTROPIC : 0u);
        flat.reflectanceTexture = slot(material.reflectance, defaultHalf);
        flat.specularReflectanceTexture = slot(material.specularReflectance, defaultOne);
        flat.specularTransmittanceTexture = slot(material.specularTransmittance, defaultOne);
        flat.eta = params.eta;
        flat.k = params.k;
        flat.eta1 = params.eta1;
        flat.alphaU = params.alphaU;
        flat.alphaV = params.alphaV;
        flat.exponent = params.exponent;
        flat.variant = uint32_t(params.wardVariant);
        flat.normalMapTexture = slot(material.normalMap, PG_SCENE_NONE);
        flat.bumpMapTexture = slot(material.bumpMap, PG_SCENE_NONE);
        flat.bumpScale = material.bumpScale;
        flat.opacityTexture = slot(material.opacity, PG_SCENE_NONE);
        const bool blend = material.type == MaterialType::Blend;
        if (blend && material.blendWeightIsAverage) flat.flags |= PG_MATERIAL_BLEND_WEIGHT_AVERAGE;
        flat.blendWeightTexture = blend ? slot(material.blendWeight, defaultHalf) : PG_SCENE_NONE;
        flat.blendFirst = blend ? uint32_t(material.blendMaterials[0]) : PG_SCENE_NONE;
        flat.blendSecond = blend ? uint32_t(material.blendMaterials[1]) : PG_SCENE_NONE;
        flat.coating = uint32_t(params.coating);
        flat.coatingEta = params.coatingEta;
        flat.coatingThickness = material.coating.usableThickness();
        flat.coatingSigmaATexture = slot(material.coating.sigmaA, PG_SCENE_NONE);
        flat.coatingSpecularTexture = slot(material.coating.specularReflectance, defaultOne);
        flat.coatingAlpha = params.coatingAlpha;
        if (params.coatingDistribution == MicrofacetDistribution::Beckmann)
            flat.flags |= PG_MATERIAL_COATING_BECKMANN;
        flat.principled = PG_SCENE_NONE;
        if (material.type == MaterialType::Principled || material.type == MaterialType::PrincipledThin) {
            const Principled& p = material.principled;
            pg_shared::ScenePrincipled record{};
            record.roughnessTexture = slot(p.roughness, PG_SCENE_NONE);
            record.anisotropicTexture = slot(p.anisotropic, PG_SCENE_NONE);
            record.metallicTexture = slot(p.metallic, PG_SCENE_NONE);
            record.specTransTexture = slot(p.specTrans, PG_SCENE_NONE);
            record.specTintTexture = slot(p.specTint, PG_SCENE_NONE);
            record.sheenTexture = slot(p.sheen, PG_SCENE_NONE);
            record.sheenTintTexture = slot(p.sheenTint, PG_SCENE_NONE);
            record.flatnessTexture = slot(p.flatness, PG_SCENE_NONE);
            record.clearcoatTexture = slot(p.clearcoat, PG_SCENE_NONE);
            record.clearcoatGlossTexture = slot(p.clearcoatGloss, PG_SCENE_NONE);
            record.diffuseRate = p.diffuseRate;
            record.specularRate = p.specularRate;
            record.clearcoatRate = p.clearcoatRate;
            record.diffTransTexture = slot(p.diffTrans, PG_SCENE_NONE);
            record.etaTexture = slot(p.thinEta, PG_SCENE_NONE);
            record.specTransRate = p.specularTransmittanceRate;
            record.diffTransRate = p.diffuseTransmittanceRate;
            flat.principled = uint32_t(data.principled.size());
            data.principled.push_back(record);
        }
        data.materials.push_back(flat);
    }
    for (const Image& image : scene.images) {
        pg_shared::SceneImage flat{};
        flat.width = uint32_t(std::max(image.width, 0));
        flat.height = uint32_t(std::max(image.height, 0));
        flat.firstFloat = checkedCount(data.imagePixels.size(), "image pixels before '" + image.path + "'");
        append(data.imagePixels, image.rgb);
        data.images.push_back(flat);
    }
    flattenMeshAttributes(scene, data);
}

pg_shared::SceneEnvironmentMap flattenEnvironmentMap(const EnvironmentMap& map, uint32_t image,
                                                     DeviceSceneData& data) {
    pg_shared::SceneEnvironmentMap flat{};
    flat.image = image;
    flat.scale = map.scale();
    flat.localToWorld0 = map.localToWorld()[0];
    flat.localToWorld1 = map.localToWorld()[1];
    flat.localToWorld2 = map.localToWorld()[2];
    flat.worldToLocal0 = map.worldToLocal()[0];
    flat.worldToLocal1 = map.worldToLocal()[1];
    flat.worldToLocal2 = map.worldToLocal()[2];
    const PiecewiseConstant2D& distribution = map.distribution();
    flat.marginal = appendDistribution(data, distribution.marginal());
    flat.firstConditional = uint32_t(data.distributions.size());
    for (int row = 0; row < distribution.height(); ++row) {
        appendDistribution(data, distribution.conditional(row));
    }
    return flat;
}

void flattenLights(const Scene& scene, const LightSet& lights, DeviceSceneData& data) {
    data.header.lightSelection = PG_SCENE_NONE;
    if (!lights.empty()) {
        data.header.lightSelection = appendDistribution(data, lights.selectionDistribution());
    }
    for (size_t lightIndex = 0; lightIndex < lights.lights().size(); ++lightIndex) {
        const Light& light = lights.lights()[lightIndex];
        pg_shared::SceneLight flat{};
        flat.type = uint32_t(light.type);
        flat.flags = light.twoSided ? PG_LIGHT_TWO_SIDED : 0u;
        flat.mesh = PG_SCENE_NONE;
        flat.distribution = PG_SCENE_NONE;
        flat.environmentMap = PG_SCENE_NONE;
        flat.texture = PG_SCENE_NONE;
        flat.emission = light.emission;
        flat.selectionProbability = lights.selectionProbability(int(lightIndex));
        switch (light.type) {
            case EmitterType::Area:
                flat.mesh = light.meshIndex;
                flat.area = light.area;
                flat.distribution =
                    appendDistribution(data, lights.triangleDistribution(light.triangleDistribution));
                if (light.texture != kNone) flat.texture = uint32_t(light.texture);
                if (light.sphere) {
                    flat.flags |= PG_LIGHT_SPHERE;
                    flat.position = light.sphereCenter;
                    flat.sphereRadius = light.sphereRadius;
                }
                break;
            case EmitterType::Point:
                flat.position = light.position;
                break;
            case EmitterType::Spot:
                flat.position = light.position;
                flat.direction = light.spotFrame.n;
                flat.cosCutoff = light.cosCutoff;
                flat.cosBeamWidth = light.cosBeamWidth;
                flat.cutoffRadians = light.cutoffRadians;
                flat.beamWidthRadians = light.beamWidthRadians;
                if (light.texture != kNone) {
                    flat.texture = uint32_t(light.texture);
                    flat.worldToLocal0 = light.spotWorldToLocal[0];
                    flat.worldToLocal1 = light.spotWorldToLocal[1];
                    flat.worldToLocal2 = light.spotWorldToLocal[2];
                    flat.tanCutoff = light.tanCutoff;
                }
                break;
            case EmitterType::Constant:
                break;
            case EmitterType::Envmap:
                flat.environmentMap = uint32_t(data.environmentMaps.size());
                data.environmentMaps.push_back(flattenEnvironmentMap(
                    lights.environmentMap(light.environmentMap),
                    uint32_t(scene.emitters[light.emitterIndex].image), data));
                break;
            case EmitterType::Directional:
                flat.direction = light.direction;
                break;
            case EmitterType::Projector:
                flat.position = light.position;
                flat.direction = light.projectorAxis;
                flat.texture = uint32_t(light.texture);
                flat.worldToLocal0 = light.spotWorldToLocal[0];
                flat.worldToLocal1 = light.spotWorldToLocal[1];
                flat.worldToLocal2 = light.spotWorldToLocal[2];
                flat.projectorCot = light.projectorCot;
                flat.projectorAspect = light.projectorAspect;
                break;
        }
        data.lights.push_back(flat);
    }
    for (int lightIndex : lights.environmentLights()) data.environmentLights.push_back(uint32_t(lightIndex));
}

// What the scene uses: material types and texture kinds of the materials of meshes the BVH
// holds, light types of the LightSet, attributes of those meshes, the filter.
pg_shared::SceneFeatures collectFeatures(const Scene& scene, const DeviceSceneData& data) {
    pg_shared::SceneFeatures features{};
    auto useTexture = [&](TextureId id) {
        if (id == kNone) return;
        const TextureType type = scene.textures[size_t(id)].type;
        if (type == TextureType::Bitmap) features.flags |= PG_SCENE_FEATURE_BITMAP_TEXTURES;
        if (type == TextureType::Checkerboard) features.flags |= PG_SCENE_FEATURE_CHECKERBOARD_TEXTURES;
        if (type == TextureType::MeshAttribute) features.flags |= PG_SCENE_FEATURE_MESH_ATTRIBUTES;
    };
    for (size_t meshIndex = 0; meshIndex < data.meshes.size(); ++meshIndex) {
        const pg_shared::SceneMesh& mesh = data.meshes[meshIndex];
        if ((mesh.flags & PG_MESH_IN_BVH) == 0u || mesh.material == PG_SCENE_NONE) continue;
        if ((mesh.flags & PG_MESH_HAS_NORMALS) != 0u) features.flags |= PG_SCENE_FEATURE_SHADING_NORMALS;
        if ((mesh.flags & PG_MESH_HAS_UVS) != 0u) features.flags |= PG_SCENE_FEATURE_UVS;
        const Material& surface = scene.materials[mesh.material];
        useTexture(surface.opacity);
        if (surface.opacity != kNone) features.flags |= PG_SCENE_FEATURE_OPACITY_MASKS;
        // The mesh's material and, for a blend, every material it may pick.
        for (const int32_t node : materialTree(scene, int32_t(mesh.material))) {
            const Material& material = scene.materials[size_t(node)];
            features.materialTypes |= 1u << uint32_t(material.type);
            useTexture(material.blendWeight);
            if (material.type == MaterialType::Principled ||
                material.type == MaterialType::PrincipledThin) {
                features.flags |= PG_SCENE_FEATURE_GGX;  // its main lobes
                const Principled& p = material.principled;
                for (const TextureId id : {p.roughness, p.anisotropic, p.metallic, p.specTrans,
                                           p.specTint, p.sheen, p.sheenTint, p.flatness,
                                           p.clearcoat, p.clearcoatGloss, p.diffTrans, p.thinEta})
                    useTexture(id);
            }
            if (isRoughMaterial(material.type)) {
                features.flags |= material.distribution == MicrofacetDistribution::Beckmann
                                      ? PG_SCENE_FEATURE_BECKMANN
                                      : PG_SCENE_FEATURE_GGX;
            }
            useTexture(material.reflectance);
            useTexture(material.specularReflectance);
            useTexture(material.specularTransmittance);
            useTexture(material.normalMap);
            if (material.normalMap != kNone) features.flags |= PG_SCENE_FEATURE_NORMAL_MAPS;
            useTexture(material.bumpMap);
            if (material.bumpMap != kNone) features.flags |= PG_SCENE_FEATURE_BUMP_MAPS;
            if (isAnisotropic(material)) features.flags |= PG_SCENE_FEATURE_ANISOTROPIC;
            const Coating& coating = material.coating;
            if (coating.type != CoatingType::None) {
                features.flags |= PG_SCENE_FEATURE_COATINGS;
                useTexture(coating.sigmaA);
                useTexture(coating.specularReflectance);
                if (coating.type == CoatingType::Rough) {
                    features.flags |= coating.distribution == MicrofacetDistribution::Beckmann
                                          ? PG_SCENE_FEATURE_BECKMANN
                                          : PG_SCENE_FEATURE_GGX;
                }
            }
        }
    }
    for (const Emitter& emitter : scene.emitters) useTexture(emitter.texture);  // spot textures
    for (const pg_shared::SceneLight& light : data.lights) {
        features.lightTypes |= 1u << light.type;
        if ((light.flags & PG_LIGHT_SPHERE) != 0u) features.flags |= PG_SCENE_FEATURE_SPHERE_LIGHTS;
    }
    if ((features.lightTypes & (1u << PG_LIGHT_ENVMAP)) != 0u) features.flags |= PG_SCENE_FEATURE_ENVMAP;
    if (!data.environmentLights.empty()) features.flags |= PG_SCENE_FEATURE_ENVIRONMENT;
    features.filterType = data.header.pixelFilter.type;
    return features;
}

}  // namespace

pg_shared::SceneFilter makeSceneFilter(const FilterSampler& filter) {
    pg_shared::SceneFilter flat{};
    flat.type = uint32_t(filter.type());
    flat.radius = filter.radius();
    flat.stddev = filter.gaussianStddev();
    if (filter.type() != FilterType::Gaussian) return flat;
    flat.tableSize = uint32_t(FilterSampler::tableSize());
    const double r = filter.radius(), s = filter.gaussianStddev();
    const double argumentScale = 1.0 / (std::sqrt(2.0) * s);
    const double erfcScale = s * std::sqrt(0.5 * M_PI);
    const double weightAtRadius = std::exp(-r * r / (2.0 * s * s));
    flat.erfcScale = float(erfcScale);
    flat.erfcArgumentScale = float(argumentScale);
    flat.erfcAtRadius = float(std::erfc(r * argumentScale));
    flat.weightAtRadius = float(weightAtRadius);
    flat.halfMass = float(erfcScale * std::erf(r * argumentScale) - weightAtRadius * r);
    flat.negativeHalfInverseVariance = float(-1.0 / (2.0 * s * s));
    return flat;
}

DeviceSceneData flattenScene(const Scene& scene, const LightSet& lights,
                             const CameraRayGenerator& camera, const FilterSampler& filter) {
    DeviceSceneData data;
    flattenMeshes(scene, lights, data);
    flattenMaterials(scene, data);
    flattenLights(scene, lights, data);
    flattenMedia(scene, data);
    data.filterTable = filter.inverseCdfTable();

    pg_shared::SceneHeader& header = data.header;
    header.layoutVersion = PG_SCENE_LAYOUT_VERSION;
    header.meshCount = checkedCount(data.meshes.size(), "meshes");
    header.triangleCount = checkedCount(data.triangles.size(), "triangles");
    header.materialCount = checkedCount(data.materials.size(), "materials");
    header.textureCount = checkedCount(data.textures.size(), "textures");
    header.imageCount = checkedCount(data.images.size(), "images");
    header.lightCount = checkedCount(data.lights.size(), "lights");
    header.environmentLightCount = checkedCount(data.environmentLights.size(), "environment lights");
    header.mediumCount = checkedCount(data.media.size(), "media");
    header.cameraMedium = mediumIndex(scene, scene.camera.medium, "the camera's medium");
    header.camera = camera.camera();
    header.pixelFilter = makeSceneFilter(filter);
    header.features = collectFeatures(scene, data);
    return data;
}

DeviceSceneData flattenScene(const Scene& scene, int width, int height) {
    const SceneBounds bounds = computeSceneBounds(scene);
    const LightSet lights(scene, bounds.center(), bounds.radius());
    const CameraRayGenerator camera(scene.camera, width, height);
    const FilterSampler filter(scene.film);
    return flattenScene(scene, lights, camera, filter);
}

std::vector<DeviceSceneTable> deviceSceneTables(const DeviceSceneData& data) {
    auto table = [](const char* name, uint32_t binding, const auto& values) {
        return DeviceSceneTable{name, binding, values.empty() ? nullptr : values.data(),
                                values.size() * sizeof(values[0])};
    };
    return {
        DeviceSceneTable{"header", PG_SCENE_HEADER_BINDING, &data.header, sizeof(data.header)},
        table("meshes", PG_SCENE_MESHES_BINDING, data.meshes),
        table("triangles", PG_SCENE_TRIANGLES_BINDING, data.triangles),
        table("positions", PG_SCENE_POSITIONS_BINDING, data.positions),
        table("normals", PG_SCENE_NORMALS_BINDING, data.normals),
        table("uvs", PG_SCENE_UVS_BINDING, data.uvs),
        table("materials", PG_SCENE_MATERIALS_BINDING, data.materials),
        table("textures", PG_SCENE_TEXTURES_BINDING, data.textures),
        table("images", PG_SCENE_IMAGES_BINDING, data.images),
        table("image pixels", PG_SCENE_IMAGE_PIXELS_BINDING, data.imagePixels),
        table("lights", PG_SCENE_LIGHTS_BINDING, data.lights),
        table("environment lights", PG_SCENE_ENVIRONMENT_LIGHTS_BINDING, data.environmentLights),
        table("distributions", PG_SCENE_DISTRIBUTIONS_BINDING, data.distributions),
        table("distribution data", PG_SCENE_DISTRIBUTION_DATA_BINDING, data.distributionData),
        table("environment maps", PG_SCENE_ENVIRONMENT_MAPS_BINDING, data.environmentMaps),
        table("filter table", PG_SCENE_FILTER_TABLE_BINDING, data.filterTable),
        table("principled", PG_SCENE_PRINCIPLED_BINDING, data.principled),
        table("media", PG_SCENE_MEDIA_BINDING, data.media),
    };
}

std::string describeSceneFeatures(const pg_shared::SceneFeatures& features) {
    static const char* const kMaterialNames[] = {"diffuse",         "conductor",
                                                 "roughconductor",  "dielectric",
                                                 "thindielectric",  "roughdielectric",
                                                 "plastic",         "roughplastic",
                                                 "difftrans",       "phong",
                                                 "ward",            "blendbsdf",
                                                 "principled",      "principledthin"};
    static_assert(std::size(kMaterialNames) == PG_MATERIAL_TYPE_COUNT);
    static const char* const kLightNames[] = {"area",   "point",       "spot",     "constant",
                                              "envmap", "directional", "projector"};
    static_assert(std::size(kLightNames) == PG_LIGHT_TYPE_COUNT);
    static const char* const kFilterNames[] = {"box", "tent", "gaussian"};
    auto names = [](uint32_t mask, const char* const* table, uint32_t count) {
        std::string text;
        for (uint32_t i = 0; i < count; ++i) {
            if ((mask & (1u << i)) == 0u) continue;
            text += (text.empty() ? "" : ", ") + std::string(table[i]);
        }
        return text.empty() ? std::string("none") : text;
    };
    // Appends `name` to the comma-separated `list` when the feature flag `bit` is set.
    auto addIf = [&](std::string& list, uint32_t bit, const char* name) {
        if ((features.flags & bit) != 0u) list += (list.empty() ? "" : ", ") + std::string(name);
    };
    std::string textures;
    addIf(textures, PG_SCENE_FEATURE_BITMAP_TEXTURES, "bitmap");
    addIf(textures, PG_SCENE_FEATURE_CHECKERBOARD_TEXTURES, "checkerboard");
    addIf(textures, PG_SCENE_FEATURE_MESH_ATTRIBUTES, "mesh attributes");
    std::string attributes;
    addIf(attributes, PG_SCENE_FEATURE_SHADING_NORMALS, "normals");
    addIf(attributes, PG_SCENE_FEATURE_UVS, "uvs");
    addIf(textures, PG_SCENE_FEATURE_NORMAL_MAPS, "normal maps");
    addIf(textures, PG_SCENE_FEATURE_BUMP_MAPS, "bump maps");
    addIf(textures, PG_SCENE_FEATURE_OPACITY_MASKS, "opacity masks");
    const std::string coatings =
        (features.flags & PG_SCENE_FEATURE_COATINGS) != 0u ? " (some coated)" : "";
    const std::string sphereLights =
        (features.flags & PG_SCENE_FEATURE_SPHERE_LIGHTS) != 0u ? " (spheres by solid angle)" : "";
    std::string microfacets;
    addIf(microfacets, PG_SCENE_FEATURE_GGX, "ggx");
    addIf(microfacets, PG_SCENE_FEATURE_BECKMANN, "beckmann");
    return "materials " + names(features.materialTypes, kMaterialNames, PG_MATERIAL_TYPE_COUNT) +
           coatings + "; lights " + names(features.lightTypes, kLightNames, PG_LIGHT_TYPE_COUNT) + sphereLights +
           "; textures " + (textures.empty() ? "constant only" : textures) + "; vertex " +
           (attributes.empty() ? "positions only" : attributes) + "; microfacets " +
           (microfacets.empty() ? "none" : microfacets) + "; filter " +
           (features.filterType <= PG_FILTER_GAUSSIAN ? kFilterNames[features.filterType] : "?");
}

}  // namespace pg
