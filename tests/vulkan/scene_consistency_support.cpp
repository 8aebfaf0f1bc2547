#include "tests/vulkan/scene_consistency_support.h"

#include "scenes/builtin_shapes.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <span>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "host/scene_bounds.h"
#include "host/vulkan/command_stream.h"
#include "host/vulkan/descriptor_set.h"
#include "host/vulkan/device_scene_buffers.h"
#include "host/vulkan/vulkan_buffer.h"
#include "scenes/mitsuba/mitsuba_loader.h"
#include "shaders/shared/scene_test_layout.h"

namespace pg::test {
namespace {

int32_t addMesh(Scene& scene, std::vector<glm::vec3> positions, std::vector<glm::uvec3> triangles,
                int32_t material, const char* name) {
    Mesh mesh;
    mesh.name = name;
    mesh.positions = std::move(positions);
    mesh.triangles = std::move(triangles);
    mesh.material = material;
    return scene.addMesh(std::move(mesh));
}

void addAreaLight(Scene& scene, int32_t mesh, Rgb radiance, bool twoSided) {
    Emitter emitter;
    emitter.type = EmitterType::Area;
    emitter.radiance = radiance;
    emitter.mesh = mesh;
    emitter.twoSided = twoSided;
    scene.meshes[size_t(mesh)].emitter = scene.addEmitter(emitter);
}

int32_t addDiffuse(Scene& scene, Rgb reflectance) {
    Material material;
    material.type = MaterialType::Diffuse;
    material.name = "diffuse";
    material.reflectance = scene.addConstantTexture(reflectance);
    return scene.addMaterial(material);
}

Camera lookAt(const glm::vec3& position, const glm::vec3& target, const glm::vec3& up, float fov) {
    const glm::vec3 dir = glm::normalize(target - position);
    const glm::vec3 left = glm::normalize(glm::cross(up, dir));
    const glm::vec3 newUp = glm::cross(dir, left);
    Camera camera;
    camera.cameraToWorld = glm::mat4(glm::vec4(left, 0.0f), glm::vec4(newUp, 0.0f),
                                     glm::vec4(dir, 0.0f), glm::vec4(position, 1.0f));
    camera.fovDegrees = fov;
    return camera;
}

// A w x h image of smooth colours with a bright spot (so the envmap's distribution is far from
// uniform) and a few exact zeros (so some bins are empty).
Image makeImage(int width, int height, uint32_t seed, const char* name) {
    Image image;
    image.width = width;
    image.height = height;
    image.path = name;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> noise(0.0f, 0.2f);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const float u = (float(x) + 0.5f) / float(width), v = (float(y) + 0.5f) / float(height);
            Rgb value(0.3f + 0.7f * u, 0.2f + 0.5f * v, 0.5f + 0.4f * std::sin(9.0f * u * v));
            value += Rgb(noise(rng), noise(rng), noise(rng));
            if ((x + 3 * y) % 11 == 0) value = Rgb(0.0f);
            if (x == width / 3 && y == height / 4) value = Rgb(40.0f, 30.0f, 20.0f);
            image.rgb.insert(image.rgb.end(), {value.x, value.y, value.z});
        }
    }
    return image;
}

}  // namespace

Scene makeEveryLightScene() {
    Scene scene;
    scene.sourcePath = "<every-light test scene>";
    const int32_t grey = addDiffuse(scene, Rgb(0.6f));
    // Floor with (tilted) vertex normals and uvs; a tetrahedron with neither.
    Mesh floor;
    floor.name = "floor";
    floor.positions = {{-5, 0, -5}, {5, 0, -5}, {5, 0, 5}, {-5, 0, 5}};
    floor.normals = {glm::normalize(glm::vec3(0.1f, 1, 0)), glm::normalize(glm::vec3(0, 1, 0.2f)),
                     glm::normalize(glm::vec3(-0.1f, 1, 0.1f)), glm::vec3(0, 1, 0)};
    floor.uvs = {{0, 0}, {3, 0}, {3, 2}, {0, 2}};
    floor.triangles = {{0, 2, 1}, {0, 3, 2}};
    floor.material = grey;
    scene.addMesh(std::move(floor));
    addMesh(scene, {{0, 0.2f, 0}, {1, 0.2f, 0.3f}, {0.4f, 0.2f, 1.1f}, {0.5f, 1.3f, 0.5f}},
            {{0, 1, 2}, {0, 3, 1}, {1, 3, 2}, {2, 3, 0}}, grey, "tetrahedron");
    // One-sided quad light facing down, two-sided fan of four unequal triangles.
    const int32_t ceiling = addMesh(scene, {{-1, 4, -1}, {1, 4, -1}, {1, 4, 1}, {-1, 4, 1}},
                                    {{0, 1, 2}, {0, 2, 3}}, grey, "ceiling light");
    addAreaLight(scene, ceiling, Rgb(6.0f, 5.0f, 4.0f), false);
    const int32_t fan = addMesh(
        scene, {{3, 1, 0}, {3, 2.5f, 0.2f}, {3.2f, 2, 1}, {3, 1.2f, 1.6f}, {2.9f, 0.5f, 1.0f}},
        {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}}, grey, "two-sided fan light");
    addAreaLight(scene, fan, Rgb(1.0f, 2.0f, 3.0f), true);
    {  // whose radiance is a checkerboard over its uvs (Mitsuba's (b1, b2) here)
        Texture checker;
        checker.type = TextureType::Checkerboard;
        checker.color0 = Rgb(1.5f, 1.0f, 0.5f);
        checker.color1 = Rgb(0.2f, 0.6f, 1.2f);
        checker.uvTransform = glm::mat3(4.0f, 0.0f, 0.0f, 0.0f, 4.0f, 0.0f, 0.0f, 0.0f, 1.0f);
        scene.emitters.back().texture = scene.addTexture(checker);
    }
    // A small sphere light, sampled by solid angle (Mesh::analyticSphere).
    Mesh sphere = makeSphereMesh(12, 24);
    const glm::vec3 sphereCenter(-1.5f, 1.5f, 1.5f);
    for (glm::vec3& p : sphere.positions) p = sphereCenter + 0.3f * p;
    sphere.name = "sphere light";
    sphere.analyticSphere = true;
    sphere.sphereCenter = sphereCenter;
    sphere.sphereRadius = 0.3f;
    sphere.material = grey;
    const int32_t sphereMesh = scene.addMesh(std::move(sphere));
    addAreaLight(scene, sphereMesh, Rgb(20.0f, 18.0f, 15.0f), false);
    // Intensities balance the selection by power, so that every light is sampled often.
    Emitter point;
    point.type = EmitterType::Point;
    point.position = glm::vec3(1, 3, 1);
    point.radiance = Rgb(50, 40, 30);
    scene.addEmitter(point);
    Emitter spot;  // a wide cone with a long falloff, seen from most reference points
    spot.type = EmitterType::Spot;
    spot.position = glm::vec3(-2, 3.5f, 0);
    spot.direction = glm::normalize(glm::vec3(0.3f, -1, 0.2f));
    spot.cutoffAngleDegrees = 55.0f;
    spot.beamWidthDegrees = 20.0f;
    spot.radiance = Rgb(300, 280, 250);
    {  // with a projected checkerboard, in the frame of its beam axis
        Texture checker;
        checker.type = TextureType::Checkerboard;
        checker.color0 = Rgb(1.0f, 0.8f, 0.6f);
        checker.color1 = Rgb(0.3f, 0.5f, 0.9f);
        checker.uvTransform = glm::mat3(3.0f, 0.0f, 0.0f, 0.0f, 3.0f, 0.0f, 0.0f, 0.0f, 1.0f);
        spot.texture = scene.addTexture(checker);
        const ShadingFrame beam = ShadingFrame::fromNormal(spot.direction);
        spot.toWorld = glm::mat4(glm::vec4(beam.s, 0.0f), glm::vec4(beam.t, 0.0f),
                                 glm::vec4(beam.n, 0.0f), glm::vec4(spot.position, 1.0f));
    }
    scene.addEmitter(spot);
    Emitter directional;
    directional.type = EmitterType::Directional;
    directional.direction = glm::normalize(glm::vec3(-0.4f, -1, -0.3f));
    directional.radiance = Rgb(0.8f, 0.9f, 1.0f);
    scene.addEmitter(directional);
    Emitter constant;
    constant.type = EmitterType::Constant;
    constant.radiance = Rgb(0.05f, 0.07f, 0.1f);
    scene.addEmitter(constant);
    scene.images.push_back(makeImage(32, 16, 7, "<envmap made in code>"));
    Emitter envmap;
    envmap.type = EmitterType::Envmap;
    envmap.image = int32_t(scene.images.size() - 1);
    envmap.scale = 0.05f;
    envmap.toWorld = glm::rotate(glm::mat4(1.0f), 0.5f, glm::vec3(0, 1, 0)) *
                     glm::rotate(glm::mat4(1.0f), 0.35f, glm::vec3(1, 0, 0));
    scene.addEmitter(envmap);
    Emitter projector;  // a bitmap projected down onto the floor, from a scaled, tilted frame
    projector.type = EmitterType::Projector;
    scene.images.push_back(makeImage(6, 4, 9, "<projected image made in code>"));
    Texture projected;
    projected.type = TextureType::Bitmap;
    projected.image = int32_t(scene.images.size() - 1);
    projector.texture = scene.addTexture(projected);
    projector.radiance = Rgb(40.0f);
    projector.toWorld = glm::translate(glm::mat4(1.0f), glm::vec3(1.0f, 4.0f, 0.5f)) *
                        glm::rotate(glm::mat4(1.0f), 1.9f, glm::vec3(1, 0, 0.2f)) *
                        glm::scale(glm::mat4(1.0f), glm::vec3(1.3f));
    projector.position = glm::vec3(projector.toWorld[3]);
    projector.direction = glm::vec3(projector.toWorld * glm::vec4(0, 0, 1, 0));
    projector.projectorCot = 1.0f / std::tan(glm::radians(65.0f));  // a 130 degree wide frustum
    projector.projectorAspect = 1.5f;
    scene.addEmitter(projector);
    scene.camera = lookAt(glm::vec3(0, 2.5f, -9), glm::vec3(0, 1, 0), glm::vec3(0, 1, 0), 45.0f);
    scene.film.width = 64;
    scene.film.height = 48;
    validateScene(scene);
    return scene;
}

Scene makeEveryTextureScene() {
    Scene scene;
    scene.sourcePath = "<every-texture test scene>";
    scene.images.push_back(makeImage(5, 3, 11, "<5x3 image>"));
    scene.images.push_back(makeImage(7, 4, 12, "<7x4 image>"));
    std::vector<int32_t> textures;
    for (int image = 0; image < 2; ++image) {
        for (TextureWrap wrap : {TextureWrap::Repeat, TextureWrap::Mirror, TextureWrap::Clamp}) {
            Texture bitmap;
            bitmap.type = TextureType::Bitmap;
            bitmap.image = image;
            bitmap.filter = image == 0 ? TextureFilter::Nearest : TextureFilter::Bilinear;
            bitmap.wrap = wrap;
            textures.push_back(scene.addTexture(bitmap));
        }
    }
    Texture checker;
    checker.type = TextureType::Checkerboard;
    checker.color0 = Rgb(0.9f, 0.1f, 0.2f);
    checker.color1 = Rgb(0.1f, 0.8f, 0.3f);
    checker.uvTransform = glm::mat3(3.0f, 0.0f, 0.0f, 0.0f, 2.0f, 0.0f, 0.25f, -0.5f, 1.0f);
    textures.push_back(scene.addTexture(checker));
    Texture transformed;  // rotated, scaled and offset uvs on the bilinear image
    transformed.type = TextureType::Bitmap;
    transformed.image = 1;
    transformed.wrap = TextureWrap::Mirror;
    transformed.uvTransform = glm::mat3(1.5f, 0.7f, 0.0f, -0.6f, 2.0f, 0.0f, 0.3f, 0.1f, 1.0f);
    textures.push_back(scene.addTexture(transformed));
    textures.push_back(scene.addConstantTexture(Rgb(0.25f, 0.5f, 0.75f)));
    // Mesh attributes (Mitsuba 3's mesh_attribute), which every quad below carries.
    Texture vertexColor;
    vertexColor.type = TextureType::MeshAttribute;
    vertexColor.attributeName = "vertex_color";
    vertexColor.attributeScale = 0.8f;
    textures.push_back(scene.addTexture(vertexColor));
    Texture faceWeight;
    faceWeight.type = TextureType::MeshAttribute;
    faceWeight.attributeName = "face_weight";
    textures.push_back(scene.addTexture(faceWeight));

    for (int type = 0; type < kMaterialTypeCount; ++type) {
        Material material;
        material.type = MaterialType(type);
        material.name = "material " + std::to_string(type);
        material.twoSided = type % 2 == 0;
        material.nonlinear = type == int(MaterialType::Plastic);
        material.reflectance = textures[size_t(type) % textures.size()];
        material.specularReflectance = type % 3 == 0 ? kNone : textures[size_t(type + 3) % textures.size()];
        material.specularTransmittance = type % 2 == 0 ? kNone : textures[size_t(type + 5) % textures.size()];
        material.eta = Rgb(0.2f, 0.9f, 1.1f);
        material.k = Rgb(3.9f, 2.4f, 2.2f);
        material.intIor = 1.3f + 0.05f * float(type);
        material.extIor = type == 5 ? 1.33f : 1.000277f;
        material.alphaU = 1e-6f + 0.1f * float(type);  // the first is clamped
        material.alphaV = 0.05f + 0.2f * float(type);
        material.exponent = 5.0f + float(type);
        material.wardVariant = WardVariant(uint32_t(type) % 3u);
        // The rough dielectric takes the Beckmann distribution, the other rough materials GGX.
        if (material.type == MaterialType::RoughDielectric)
            material.distribution = MicrofacetDistribution::Beckmann;
        if (material.type == MaterialType::Plastic) {  // under a rough, textured-absorption layer
            material.coating.type = CoatingType::Rough;
            material.coating.intIor = 1.6f;
            material.coating.alpha = 0.15f;
            material.coating.distribution = MicrofacetDistribution::Ggx;
            material.coating.thickness = 0.7f;
            material.coating.sigmaA = textures[3];
            material.coating.specularReflectance = textures[8];
        }
        if (material.type == MaterialType::Blend) {  // the rough conductor and the Phong, by a checker
            material.blendWeight = textures[6];
            material.blendMaterials[0] = int32_t(MaterialType::RoughConductor);
            material.blendMaterials[1] = int32_t(MaterialType::Phong);
        }
        const int32_t materialIndex = scene.addMaterial(material);
        Mesh quad;
        quad.name = "quad " + std::to_string(type);
        const float x = float(type % 4) * 1.2f, z = float(type / 4) * 1.2f;
        quad.positions = {{x, 0, z}, {x + 1, 0, z}, {x + 1, 0, z + 1}, {x, 0, z + 1}};
        quad.uvs = {{-0.3f, -0.2f}, {1.4f, 0.0f}, {1.7f, 2.5f}, {-0.1f, 1.2f}};
        quad.triangles = {{0, 2, 1}, {0, 3, 2}};
        quad.material = materialIndex;
        const float shade = 0.1f * float(type);
        quad.attributes.push_back({"vertex_color", false, 3,
                                   {0.9f, shade, 0.1f, 0.2f, 0.7f, shade, shade, 0.3f, 1.0f,
                                    0.5f, 0.5f, 0.05f}});
        quad.attributes.push_back({"face_weight", true, 1, {0.25f + shade, 0.75f}});
        scene.addMesh(std::move(quad));
    }
    const int32_t light = addMesh(scene, {{0, 3, 0}, {4, 3, 0}, {4, 3, 2}, {0, 3, 2}},
                                  {{0, 1, 2}, {0, 2, 3}}, addDiffuse(scene, Rgb(0.5f)), "light");
    addAreaLight(scene, light, Rgb(3.0f), false);
    scene.camera = lookAt(glm::vec3(2, 4, -3), glm::vec3(2, 0, 1), glm::vec3(0, 1, 0), 50.0f);
    scene.camera.fovAxis = FovAxis::Y;
    scene.film.width = 40;
    scene.film.height = 50;
    scene.film.filter = FilterType::Box;
    scene.film.filterRadius = 0.5f;
    bindMeshAttributes(scene);
    validateScene(scene);
    return scene;
}

const std::vector<NamedScene>& consistencyScenes() {
    namespace fs = std::filesystem;
    static std::vector<NamedScene> scenes;
    static std::vector<std::string> loadErrors;
    static bool loaded = false;
    if (!loaded) {
        loaded = true;
        std::vector<fs::path> folders;
        for (const auto& entry : fs::directory_iterator(fs::path(PG_SHARED_DIR) / "scenes")) {
            if (entry.is_directory()) folders.push_back(entry.path());
        }
        std::sort(folders.begin(), folders.end());
        for (const fs::path& folder : folders) {
            std::vector<fs::path> files;
            for (const auto& entry : fs::directory_iterator(folder)) {
                if (entry.path().extension() == ".xml") files.push_back(entry.path());
            }
            if (files.empty()) continue;
            std::sort(files.begin(), files.end());
            try {
                scenes.push_back({folder.filename().string(),
                                  std::make_shared<Scene>(loadMitsubaScene(files.front().string()))});
            } catch (const std::exception& error) {
                loadErrors.push_back(files.front().string() + ": " + error.what());
            }
        }
        scenes.push_back({"every-light", std::make_shared<Scene>(makeEveryLightScene())});
        scenes.push_back({"every-texture", std::make_shared<Scene>(makeEveryTextureScene())});
    }
    for (const std::string& error : loadErrors) ADD_FAILURE() << error;
    return scenes;
}

namespace {
SceneBounds boundsOf(const Scene& scene) { return computeSceneBounds(scene); }
}  // namespace

FlattenedScene::FlattenedScene(const Scene& scene, int width, int height)
    : FlattenedScene(scene, width, height, scene.film) {}

FlattenedScene::FlattenedScene(const Scene& scene, int width, int height, const Film& film)
    : scene(scene),
      lights(scene, boundsOf(scene).center(), boundsOf(scene).radius()),
      camera(scene.camera, width, height),
      filter(film),
      data(flattenScene(scene, lights, camera, filter)) {
    for (uint32_t mesh = 0; mesh < data.meshes.size(); ++mesh) {
        if ((data.meshes[mesh].flags & PG_MESH_IN_BVH) == 0u) continue;
        for (uint32_t t = 0; t < data.meshes[mesh].triangleCount; ++t) {
            triangleOwners.emplace_back(mesh, t);
        }
    }
}

void SceneShaderRunner::runBytes(const std::string& shader, const vk::DeviceSceneBuffers& scene,
                                 const void* queries, size_t queryBytes, void* results,
                                 size_t resultBytes, uint32_t count,
                                 const std::vector<vk::SpecializationConstant>& specialization) {
    std::string key = shader;
    for (const vk::SpecializationConstant& constant : specialization) {
        key += " " + std::to_string(constant.id) + "=" + std::to_string(constant.value);
    }
    std::unique_ptr<vk::ComputePipeline>& pipeline = pipelines_[key];
    if (!pipeline) {
        vk::ComputePipelineDescription description;
        description.shader = "tests/" + shader;
        description.bindings = vk::DeviceSceneBuffers::pipelineBindings();
        description.bindings.push_back({SCENE_TEST_QUERIES_BINDING, vk::DescriptorKind::StorageBuffer});
        description.bindings.push_back({SCENE_TEST_RESULTS_BINDING, vk::DescriptorKind::StorageBuffer});
        description.pushConstantSize = sizeof(pg_shared::SceneTestPush);
        description.specialization = specialization;
        pipeline = std::make_unique<vk::ComputePipeline>(context_, description);
    }
    vk::VulkanBuffer queryBuffer(context_, queryBytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                 vk::VulkanMemoryKind::HostUpload);
    vk::VulkanBuffer resultBuffer(context_, resultBytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                  vk::VulkanMemoryKind::HostReadback);
    if (queryBytes > 0) queryBuffer.upload(std::span(static_cast<const std::byte*>(queries), queryBytes));
    vk::DescriptorSet set(*pipeline);
    scene.bind(set);
    set.bindBuffer(SCENE_TEST_QUERIES_BINDING, queryBuffer)
        .bindBuffer(SCENE_TEST_RESULTS_BINDING, resultBuffer);
    vk::CommandStream stream(context_);
    stream.dispatch(*pipeline, set, pg_shared::SceneTestPush{count},
                    std::max(1u, (count + SCENE_TEST_WORKGROUP_SIZE - 1) / SCENE_TEST_WORKGROUP_SIZE));
    stream.computeToHostBarrier();
    stream.submitAndWait();
    if (resultBytes > 0) resultBuffer.download(std::span(static_cast<std::byte*>(results), resultBytes));
}

double relativeDifference(const glm::vec3& a, const glm::vec3& b, double floor) {
    double scale = floor, difference = 0.0;
    for (int c = 0; c < 3; ++c) {
        if (std::isnan(a[c]) != std::isnan(b[c]) || std::isinf(a[c]) != std::isinf(b[c])) return INFINITY;
        if (std::isnan(a[c]) || std::isinf(a[c])) {
            if (std::isinf(a[c]) && a[c] != b[c]) return INFINITY;
            continue;
        }
        scale = std::max({scale, std::abs(double(a[c])), std::abs(double(b[c]))});
        difference = std::max(difference, std::abs(double(a[c]) - double(b[c])));
    }
    return difference / scale;
}

double relativeDifference(float a, float b, double floor) {
    return relativeDifference(glm::vec3(a), glm::vec3(b), floor);
}

std::string format(const glm::vec3& v) {
    std::ostringstream text;
    text.precision(9);
    text << "(" << v.x << ", " << v.y << ", " << v.z << ")";
    return text.str();
}

}  // namespace pg::test
