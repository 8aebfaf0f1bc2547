#include "host/lights/light_set.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "host/sampling.h"

namespace pg {
namespace {

std::string describeEmitter(const Scene& scene, size_t index) {
    const Emitter& emitter = scene.emitters[index];
    std::string text = "emitter " + std::to_string(index);
    if (!emitter.source.file.empty()) text += " (" + emitter.source.str() + ")";
    return text;
}

// Power of a spot light of unit intensity: 2 pi * integral of the falloff over cos(theta),
// midpoint rule (the falloff is continuous and piecewise smooth).
float spotSolidAngleWeight(float cutoffRadians, float beamWidthRadians) {
    constexpr int kSteps = 1024;
    const float cosCutoff = std::cos(cutoffRadians);
    const float step = (1.0f - cosCutoff) / float(kSteps);
    double sum = 0.0;
    for (int i = 0; i < kSteps; ++i) {
        sum += spotFalloff(cosCutoff + (float(i) + 0.5f) * step, cutoffRadians, beamWidthRadians);
    }
    return float(2.0 * double(kPi) * sum * double(step));
}

// The area-weighted mean luminance of mesh attribute texture `texture` over mesh `meshIndex`,
// whose triangles have `triangleAreas` (a triangle's mean of an interpolated attribute is the
// mean of its three vertices' values).
float meanAttributeLuminance(const Scene& scene, TextureId texture, int32_t meshIndex,
                             const std::vector<float>& triangleAreas) {
    if (meshIndex < 0) return 0.0f;
    double sum = 0.0, area = 0.0;
    TextureLookup at;
    at.mesh = meshIndex;
    const glm::vec2 corners[3] = {glm::vec2(0.0f), glm::vec2(1.0f, 0.0f), glm::vec2(0.0f, 1.0f)};
    for (uint32_t t = 0; t < uint32_t(triangleAreas.size()); ++t) {
        at.triangle = t;
        Rgb mean(0.0f);
        for (const glm::vec2 corner : corners) {
            at.barycentric = corner;
            mean += evalTexture(scene, texture, at) / 3.0f;
        }
        sum += double(triangleAreas[t]) * double(luminance(mean));
        area += double(triangleAreas[t]);
    }
    return area > 0.0 ? float(std::max(sum / area, 0.0)) : 0.0f;
}

// The mean luminance of a light's texture over its image, pattern or mesh (`meshIndex` with its
// `triangleAreas`, for a mesh attribute; 1 without a texture): the light selection's estimate of
// what the texture does to the light's power.
float meanTextureLuminance(const Scene& scene, TextureId id, int32_t meshIndex = kNone,
                           const std::vector<float>& triangleAreas = {}) {
    if (id == kNone) return 1.0f;
    const Texture& texture = scene.textures[size_t(id)];
    if (texture.type == TextureType::Constant) return std::max(luminance(texture.value), 0.0f);
    if (texture.type == TextureType::Checkerboard)
        return std::max(0.5f * (luminance(texture.color0) + luminance(texture.color1)), 0.0f);
    if (texture.type == TextureType::MeshAttribute)
        return meanAttributeLuminance(scene, id, meshIndex, triangleAreas);
    const Image& image = scene.images[size_t(texture.image)];
    double sum = 0.0;
    for (size_t i = 0; i + 2 < image.rgb.size(); i += 3)
        sum += double(luminance(Rgb(image.rgb[i], image.rgb[i + 1], image.rgb[i + 2])));
    const size_t pixels = image.rgb.size() / 3;
    return pixels > 0 ? float(std::max(sum / double(pixels), 0.0)) : 0.0f;
}

// The rows of the inverse of toWorld's linear part (world -> the light's frame) into a spot's
// or projector's Light::spotWorldToLocal.
void setWorldToLocalRows(const glm::mat4& toWorld, Light* light) {
    const glm::mat3 worldToLocal = glm::transpose(glm::inverse(glm::mat3(toWorld)));
    for (int row = 0; row < 3; ++row) light->spotWorldToLocal[row] = worldToLocal[row];
}

}  // namespace

float spotFalloff(float cosTheta, float cutoffRadians, float beamWidthRadians) {
    return pg_shared::pgSpotFalloff(cosTheta, std::cos(cutoffRadians), std::cos(beamWidthRadians),
                                    cutoffRadians, beamWidthRadians);
}

LightSet::LightSet(const Scene& scene, glm::vec3 sceneCenter, float sceneRadius)
    : scene_(&scene), lightOfMesh_(scene.meshes.size(), -1) {
    (void)sceneCenter;  // powers only need the radius; directional shadow rays are unbounded
    const float discArea = kPi * sceneRadius * sceneRadius;
    std::vector<float> powers;
    for (size_t emitterIndex = 0; emitterIndex < scene.emitters.size(); ++emitterIndex) {
        const Emitter& emitter = scene.emitters[emitterIndex];
        Light light;
        light.type = emitter.type;
        light.emitterIndex = uint32_t(emitterIndex);
        light.emission = glm::max(emitter.radiance, Rgb(0.0f));
        float power = 0.0f;
        switch (emitter.type) {
            case EmitterType::Area: {
                if (emitter.mesh < 0 || size_t(emitter.mesh) >= scene.meshes.size()) {
                    throw std::runtime_error(describeEmitter(scene, emitterIndex) +
                                             ": area emitter without a valid mesh (index " +
                                             std::to_string(emitter.mesh) + ")");
                }
                const Mesh& mesh = scene.meshes[size_t(emitter.mesh)];
                if (mesh.triangles.empty()) continue;  // nothing to emit from
                std::vector<float> areas(mesh.triangles.size());
                double totalArea = 0.0;
                for (size_t t = 0; t < mesh.triangles.size(); ++t) {
                    const glm::uvec3 tri = mesh.triangles[t];
                    const glm::vec3 cross = glm::cross(mesh.positions[tri.y] - mesh.positions[tri.x],
                                                       mesh.positions[tri.z] - mesh.positions[tri.x]);
                    areas[t] = 0.5f * glm::length(cross);
                    totalArea += areas[t];
                }
                if (!(totalArea > 0.0)) continue;  // degenerate: cannot emit or be hit
                light.meshIndex = uint32_t(emitter.mesh);
                light.area = float(totalArea);
                light.twoSided = emitter.twoSided;
                light.triangleDistribution = int(triangleDistributions_.size());
                // (A textured sphere is sampled by area: the cone's points carry no uv.)
                light.texture = emitter.texture;
                light.sphere = mesh.analyticSphere && mesh.sphereRadius > 0.0f && light.texture == kNone;
                light.sphereCenter = mesh.sphereCenter;
                light.sphereRadius = mesh.sphereRadius;
                power = kPi * light.area * luminance(light.emission) * (light.twoSided ? 2.0f : 1.0f) *
                        meanTextureLuminance(scene, light.texture, emitter.mesh, areas);
                triangleDistributions_.emplace_back(std::move(areas));
                lightOfMesh_[size_t(emitter.mesh)] = int(lights_.size());
                break;
            }
            case EmitterType::Point:
                light.position = emitter.position;
                power = 4.0f * kPi * luminance(light.emission);
                break;
            case EmitterType::Spot: {
                light.position = emitter.position;
                const float axisLength = glm::length(emitter.direction);
                if (!(axisLength > 0.0f)) {
                    throw std::runtime_error(describeEmitter(scene, emitterIndex) +
                                             ": spot light with a zero direction");
                }
                light.spotFrame = ShadingFrame::fromNormal(emitter.direction / axisLength);
                light.cutoffRadians = glm::radians(std::clamp(emitter.cutoffAngleDegrees, 0.0f, 180.0f));
                light.beamWidthRadians =
                    std::min(glm::radians(std::max(emitter.beamWidthDegrees, 0.0f)), light.cutoffRadians);
                light.cosCutoff = std::cos(light.cutoffRadians);
                light.cosBeamWidth = std::cos(light.beamWidthRadians);
                if (emitter.texture != kNone) {
                    light.texture = emitter.texture;
                    setWorldToLocalRows(emitter.toWorld, &light);
                    light.tanCutoff = std::tan(light.cutoffRadians);
                }
                power = luminance(light.emission) *
                        spotSolidAngleWeight(light.cutoffRadians, light.beamWidthRadians) *
                        meanTextureLuminance(scene, emitter.texture);
                break;
            }
            case EmitterType::Constant:
                power = 4.0f * kPi * discArea * luminance(light.emission);
                environmentLights_.push_back(int(lights_.size()));
                break;
            case EmitterType::Envmap: {
                if (emitter.image < 0 || size_t(emitter.image) >= scene.images.size()) {
                    throw std::runtime_error(describeEmitter(scene, emitterIndex) +
                                             ": envmap without a valid image (index " +
                                             std::to_string(emitter.image) + ")");
                }
                light.environmentMap = int(environmentMaps_.size());
                environmentMaps_.push_back(std::make_unique<EnvironmentMap>(
                    scene.images[size_t(emitter.image)], emitter.scale, emitter.toWorld));
                power = 4.0f * kPi * discArea * luminance(environmentMaps_.back()->averageRadiance());
                environmentLights_.push_back(int(lights_.size()));
                break;
            }
            case EmitterType::Projector: {
                light.position = emitter.position;
                light.texture = emitter.texture;
                setWorldToLocalRows(emitter.toWorld, &light);
                light.projectorAxis = emitter.direction;
                light.projectorCot = emitter.projectorCot;
                light.projectorAspect = emitter.projectorAspect;
                // Mitsuba's power: pi * scale * mean irradiance * the image plane's area at depth 1
                // (its sample_ray weight, pi * sensor area).
                const float imageArea =
                    4.0f / (light.projectorAspect * light.projectorCot * light.projectorCot);
                power = kPi * luminance(light.emission) * meanTextureLuminance(scene, light.texture) *
                        imageArea;
                break;
            }
            case EmitterType::Directional: {
                const float length = glm::length(emitter.direction);
                if (!(length > 0.0f)) {
                    throw std::runtime_error(describeEmitter(scene, emitterIndex) +
                                             ": directional light with a zero direction");
                }
                light.direction = emitter.direction / length;
                power = discArea * luminance(light.emission);
                break;
            }
        }
        lights_.push_back(light);
        powers.push_back(std::isfinite(power) ? std::max(power, 0.0f) : 0.0f);
    }
    if (!lights_.empty()) selection_ = PiecewiseConstant1D(std::move(powers));
}

float LightSet::selectionProbability(int lightIndex) const {
    return lights_.empty() ? 0.0f : selection_.discreteProbability(lightIndex);
}

bool LightSet::sample(const glm::vec3& reference, float uSelect, float uTriangle,
                      glm::vec2 uPoint, LightSample* out) const {
    if (lights_.empty()) return false;
    float selectionPdf = 0.0f;
    const int lightIndex = selection_.sampleDiscrete(uSelect, &selectionPdf);
    if (!(selectionPdf > 0.0f)) return false;
    const Light& light = lights_[size_t(lightIndex)];
    LightSample sample;
    sample.lightIndex = lightIndex;
    sample.isDelta = isDeltaLight(light.type);
    sample.isInfinite = isInfiniteLight(light.type);
    switch (light.type) {
        case EmitterType::Area: {
            if (light.sphere &&
                pg_shared::pgSphereConeApplies(reference, light.sphereCenter, light.sphereRadius)) {
                const pg_shared::SphereConeSample cone = pg_shared::pgSampleSphereCone(
                    reference, light.sphereCenter, light.sphereRadius, uPoint);
                sample.wi = cone.direction;
                // Outward normals (Mesh::analyticSphere): the visible cap emits.
                sample.value = light.emission;
                sample.pdf = selectionPdf * cone.pdf;
                sample.pointOnLight.point = cone.point.point;
                sample.pointOnLight.error = cone.point.error;
                sample.lightNormal = cone.normal;
                sample.lightHasSurface = true;
                break;
            }
            const int triangle = triangleDistributions_[size_t(light.triangleDistribution)]
                                     .sampleDiscrete(uTriangle, nullptr);
            const glm::vec2 b = sampleUniformTriangle(uPoint);
            const SurfaceInteraction onLight =
                surfaceAtBarycentrics(*scene_, light.meshIndex, uint32_t(triangle), b.x, b.y);
            const glm::vec3 toLight = onLight.position.point - reference;
            const float distanceSquared = glm::dot(toLight, toLight);
            if (!(distanceSquared > 0.0f)) return false;
            sample.wi = toLight / std::sqrt(distanceSquared);
            const float cosLight = std::abs(glm::dot(onLight.geometricNormal, sample.wi));
            if (!(cosLight > 0.0f)) return false;
            sample.value = areaRadiance(lightIndex, onLight, -sample.wi);
            sample.pdf = pg_shared::pgAreaSolidAnglePdf(selectionPdf, distanceSquared, cosLight, light.area);
            sample.pointOnLight = onLight.position;
            sample.lightNormal = onLight.geometricNormal;
            sample.lightHasSurface = true;
            break;
        }
        case EmitterType::Point:
        case EmitterType::Spot: {
            const glm::vec3 toLight = light.position - reference;
            const float distanceSquared = glm::dot(toLight, toLight);
            if (!(distanceSquared > 0.0f)) return false;
            sample.wi = toLight / std::sqrt(distanceSquared);
            float falloff = 1.0f;
            Rgb projected(1.0f);  // a spot's texture
            if (light.type == EmitterType::Spot) {
                const float cosTheta = glm::dot(-sample.wi, light.spotFrame.n);
                falloff = spotFalloff(cosTheta, light.cutoffRadians, light.beamWidthRadians);
                if (light.texture != kNone && falloff > 0.0f) {
                    const glm::vec3 local(glm::dot(light.spotWorldToLocal[0], -sample.wi),
                                          glm::dot(light.spotWorldToLocal[1], -sample.wi),
                                          glm::dot(light.spotWorldToLocal[2], -sample.wi));
                    projected = evalTexture(*scene_, light.texture,
                                            pg_shared::pgSpotTextureUv(local, light.tanCutoff));
                }
            }
            sample.value = light.emission * projected * (falloff / distanceSquared);
            sample.pdf = selectionPdf;
            sample.pointOnLight.point = light.position;
            break;
        }
        case EmitterType::Projector: {
            const glm::vec3 toLight = light.position - reference;
            const float distanceSquared = glm::dot(toLight, toLight);
            if (!(distanceSquared > 0.0f)) return false;
            sample.wi = toLight / std::sqrt(distanceSquared);
            const glm::vec3 offset = -toLight;  // the reference point relative to the projector
            const glm::vec3 local(glm::dot(light.spotWorldToLocal[0], offset),
                                  glm::dot(light.spotWorldToLocal[1], offset),
                                  glm::dot(light.spotWorldToLocal[2], offset));
            const glm::vec2 uv = pg_shared::pgProjectorUv(local, light.projectorCot, light.projectorAspect);
            if (!pg_shared::pgProjectorSees(local, uv)) return false;
            sample.value = light.emission * evalTexture(*scene_, light.texture, uv) *
                           pg_shared::pgProjectorFactor(local.z, light.projectorAxis, sample.wi);
            sample.pdf = selectionPdf;
            sample.pointOnLight.point = light.position;
            break;
        }
        case EmitterType::Constant:
            sample.wi = sampleUniformSphere(uPoint);
            sample.value = light.emission;
            sample.pdf = selectionPdf * kInv4Pi;
            break;
        case EmitterType::Envmap: {
            float directionPdf = 0.0f;
            sample.value = environmentMaps_[size_t(light.environmentMap)]->sample(
                uPoint, &sample.wi, &directionPdf);
            sample.pdf = selectionPdf * directionPdf;
            break;
        }
        case EmitterType::Directional:
            sample.wi = -light.direction;
            sample.value = light.emission;
            sample.pdf = selectionPdf;
            break;
    }
    if (!(sample.pdf > 0.0f) || maxComponent(sample.value) <= 0.0f) return false;
    *out = sample;
    return true;
}

Rgb LightSet::areaRadiance(int lightIndex, const SurfaceInteraction& hit,
                           const glm::vec3& wo) const {
    const Light& light = lights_[size_t(lightIndex)];
    if (!light.twoSided && !(glm::dot(hit.shadingNormal, wo) > 0.0f)) return Rgb(0.0f);
    if (light.texture == kNone) return light.emission;
    return light.emission * evalTexture(*scene_, light.texture, hit.textureLookup());
}

float LightSet::areaPdf(int lightIndex, const glm::vec3& reference,
                        const SurfaceInteraction& hit) const {
    const Light& light = lights_[size_t(lightIndex)];
    if (light.sphere &&
        pg_shared::pgSphereConeApplies(reference, light.sphereCenter, light.sphereRadius)) {
        return selectionProbability(lightIndex) *
               pg_shared::pgSphereConePdf(reference, light.sphereCenter, light.sphereRadius);
    }
    const glm::vec3 toLight = hit.position.point - reference;
    const float distanceSquared = glm::dot(toLight, toLight);
    if (!(distanceSquared > 0.0f)) return 0.0f;
    const float cosLight =
        std::abs(glm::dot(hit.geometricNormal, toLight)) / std::sqrt(distanceSquared);
    return pg_shared::pgAreaSolidAnglePdf(selectionProbability(lightIndex), distanceSquared, cosLight,
                                          light.area);
}

Rgb LightSet::environmentRadiance(int lightIndex, const glm::vec3& direction) const {
    const Light& light = lights_[size_t(lightIndex)];
    if (light.type == EmitterType::Constant) return light.emission;
    if (light.type == EmitterType::Envmap) {
        return environmentMaps_[size_t(light.environmentMap)]->radiance(direction);
    }
    return Rgb(0.0f);
}

float LightSet::environmentPdf(int lightIndex, const glm::vec3& direction) const {
    const Light& light = lights_[size_t(lightIndex)];
    const float selection = selectionProbability(lightIndex);
    if (light.type == EmitterType::Constant) return selection * kInv4Pi;
    if (light.type == EmitterType::Envmap) {
        return selection * environmentMaps_[size_t(light.environmentMap)]->pdf(direction);
    }
    return 0.0f;
}

}  // namespace pg
