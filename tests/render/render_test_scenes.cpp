#include "render_test_scenes.h"

#include "scenes/builtin_shapes.h"

#include <cmath>

namespace pg::test {

int32_t addDiffuseMaterial(Scene& scene, Rgb reflectance, bool twoSided) {
    Material material;
    material.type = MaterialType::Diffuse;
    material.name = "diffuse";
    material.twoSided = twoSided;
    material.reflectance = scene.addConstantTexture(reflectance);
    return scene.addMaterial(material);
}

int32_t addQuad(Scene& scene, const glm::vec3& c0, const glm::vec3& c1, const glm::vec3& c2,
                const glm::vec3& c3, int32_t material, const char* name) {
    Mesh mesh;
    mesh.name = name;
    mesh.positions = {c0, c1, c2, c3};
    mesh.triangles = {glm::uvec3(0, 1, 2), glm::uvec3(0, 2, 3)};
    mesh.material = material;
    return scene.addMesh(std::move(mesh));
}

int32_t addQuadFacing(Scene& scene, const glm::vec3& c0, const glm::vec3& c1, const glm::vec3& c2,
                      const glm::vec3& c3, const glm::vec3& towards, int32_t material,
                      const char* name) {
    const glm::vec3 normal = glm::cross(c1 - c0, c2 - c0);
    const glm::vec3 centre = 0.25f * (c0 + c1 + c2 + c3);
    if (glm::dot(normal, towards - centre) >= 0.0f) return addQuad(scene, c0, c1, c2, c3, material, name);
    return addQuad(scene, c0, c3, c2, c1, material, name);
}

int32_t addClosedBox(Scene& scene, const glm::vec3& lo, const glm::vec3& hi, int32_t material,
                     bool outward) {
    // Facing a point beyond the opposite wall (outward) or the centre (inward).
    const glm::vec3 middle = 0.5f * (lo + hi);
    auto addQuadFacing = [&](glm::vec3 c0, glm::vec3 c1, glm::vec3 c2, glm::vec3 c3, glm::vec3,
                             int32_t id, const char* name) {
        const glm::vec3 faceCentre = 0.25f * (c0 + c1 + c2 + c3);
        const glm::vec3 towards = outward ? faceCentre + (faceCentre - middle) : middle;
        return test::addQuadFacing(scene, c0, c1, c2, c3, towards, id, name);
    };
    const glm::vec3 centre = middle;
    const int32_t first = int32_t(scene.meshes.size());
    addQuadFacing({lo.x, lo.y, lo.z}, {lo.x, hi.y, lo.z}, {lo.x, hi.y, hi.z}, {lo.x, lo.y, hi.z}, centre, material, "-x");
    addQuadFacing({hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, hi.y, hi.z}, {hi.x, lo.y, hi.z}, centre, material, "+x");
    addQuadFacing({lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, lo.y, hi.z}, {lo.x, lo.y, hi.z}, centre, material, "-y");
    addQuadFacing({lo.x, hi.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}, centre, material, "+y");
    addQuadFacing({lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z}, centre, material, "-z");
    addQuadFacing({lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}, centre, material, "+z");
    return first;
}

void makeAreaLight(Scene& scene, int32_t mesh, Rgb radiance, bool twoSided) {
    Emitter emitter;
    emitter.type = EmitterType::Area;
    emitter.radiance = radiance;
    emitter.mesh = mesh;
    emitter.twoSided = twoSided;
    scene.meshes[size_t(mesh)].emitter = scene.addEmitter(emitter);
}

int32_t addSphereLight(Scene& scene, const glm::vec3& center, float radius, Rgb radiance,
                       bool analytic, bool twoSided) {
    Mesh sphere = makeSphereMesh(48, 96);
    for (glm::vec3& p : sphere.positions) p = center + radius * p;
    sphere.name = "sphere light";
    sphere.analyticSphere = analytic;
    sphere.sphereCenter = center;
    sphere.sphereRadius = radius;
    sphere.material = addDiffuseMaterial(scene, Rgb(0.0f), false);
    const int32_t mesh = scene.addMesh(std::move(sphere));
    makeAreaLight(scene, mesh, radiance, twoSided);
    return mesh;
}

Camera lookAtCamera(const glm::vec3& position, const glm::vec3& target, const glm::vec3& up,
                    float fovDegrees) {
    const glm::vec3 dir = glm::normalize(target - position);
    const glm::vec3 left = glm::normalize(glm::cross(up, dir));
    const glm::vec3 newUp = glm::cross(dir, left);
    Camera camera;
    camera.cameraToWorld = glm::mat4(glm::vec4(left, 0), glm::vec4(newUp, 0), glm::vec4(dir, 0),
                                     glm::vec4(position, 1));
    camera.fovDegrees = fovDegrees;
    camera.fovAxis = FovAxis::X;
    camera.nearClip = 1e-2f;
    return camera;
}

void addFloorUnderPointLight(Scene& scene) {
    const int32_t grey = addDiffuseMaterial(scene, Rgb(0.5f));
    addQuad(scene, {-3.0f, -3.0f, 0.0f}, {3.0f, -3.0f, 0.0f}, {3.0f, 3.0f, 0.0f},
            {-3.0f, 3.0f, 0.0f}, grey, "floor");
    Emitter point;
    point.type = EmitterType::Point;
    point.position = {0.0f, 0.0f, 2.0f};
    point.radiance = Rgb(1.0f);
    scene.addEmitter(point);
}

void addSky(Scene& scene, Rgb radiance) {
    Emitter sky;
    sky.type = EmitterType::Constant;
    sky.radiance = radiance;
    scene.addEmitter(sky);
}

void addFloorLight(Scene& scene) {
    const int32_t black = addDiffuseMaterial(scene, Rgb(0.0f));
    const int32_t light = addQuadFacing(scene, {-3.0f, -3.0f, 0.0f}, {3.0f, -3.0f, 0.0f},
                                        {3.0f, 3.0f, 0.0f}, {-3.0f, 3.0f, 0.0f},
                                        {0.0f, 0.0f, 1.0f}, black, "light");
    makeAreaLight(scene, light, Rgb(1.0f));
}

Camera orthographicCameraLookingDown(float height) {
    Camera camera = lookAtCamera({0.0f, 0.0f, height}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, 30.0f);
    camera.projection = CameraProjection::Orthographic;
    return camera;
}

void useBoxFilter(Scene& scene, int size) {
    scene.film.width = size;
    scene.film.height = size;
    scene.film.filter = FilterType::Box;
    scene.film.filterRadius = 0.5f;
}

Scene makeSmallCornellBox(int width, int height) {
    Scene scene;
    scene.sourcePath = "<test cornell box>";
    const int32_t white = addDiffuseMaterial(scene, Rgb(0.75f));
    const int32_t red = addDiffuseMaterial(scene, Rgb(0.7f, 0.1f, 0.1f));
    const int32_t green = addDiffuseMaterial(scene, Rgb(0.1f, 0.7f, 0.1f));
    const int32_t black = addDiffuseMaterial(scene, Rgb(0.0f));
    // Inward-facing walls of the box [-1, 1]^3; the camera looks along +z from z = -3.4.
    addQuad(scene, {-1, -1, -1}, {-1, -1, 1}, {1, -1, 1}, {1, -1, -1}, white, "floor");
    addQuad(scene, {-1, 1, -1}, {1, 1, -1}, {1, 1, 1}, {-1, 1, 1}, white, "ceiling");
    addQuad(scene, {-1, -1, 1}, {-1, 1, 1}, {1, 1, 1}, {1, -1, 1}, white, "back");
    addQuad(scene, {1, -1, -1}, {1, -1, 1}, {1, 1, 1}, {1, 1, -1}, red, "left (+x)");
    addQuad(scene, {-1, -1, -1}, {-1, 1, -1}, {-1, 1, 1}, {-1, -1, 1}, green, "right (-x)");
    // A short block on the floor (two faces visible), so there is occlusion and indirect light.
    addQuad(scene, {-0.6f, -1, -0.4f}, {-0.6f, -0.2f, -0.4f}, {0.1f, -0.2f, -0.4f},
            {0.1f, -1, -0.4f}, white, "block front");
    addQuad(scene, {-0.6f, -0.2f, -0.4f}, {-0.6f, -0.2f, 0.3f}, {0.1f, -0.2f, 0.3f},
            {0.1f, -0.2f, -0.4f}, white, "block top");
    // The light: a small quad just below the ceiling, facing down.
    const int32_t light = addQuad(scene, {-0.3f, 0.99f, -0.3f}, {0.3f, 0.99f, -0.3f},
                                  {0.3f, 0.99f, 0.3f}, {-0.3f, 0.99f, 0.3f}, black, "light");
    makeAreaLight(scene, light, Rgb(12.0f, 10.0f, 8.0f));
    scene.camera = lookAtCamera({0, 0, -3.4f}, {0, 0, 0}, {0, 1, 0}, 40.0f);
    scene.film.width = width;
    scene.film.height = height;
    scene.film.filter = FilterType::Box;
    scene.film.filterRadius = 0.5f;
    scene.settings.samplesPerPixel = 4;
    scene.settings.maxDepth = -1;
    scene.settings.russianRoulette = true;
    scene.settings.russianRouletteDepth = 5;
    return scene;
}

void transformScene(Scene& scene, float scale, const glm::vec3& offset) {
    for (Mesh& mesh : scene.meshes) {
        for (glm::vec3& p : mesh.positions) p = scale * p + offset;
    }
    for (Emitter& emitter : scene.emitters) emitter.position = scale * emitter.position + offset;
    glm::mat4& toWorld = scene.camera.cameraToWorld;
    toWorld[3] = glm::vec4(scale * glm::vec3(toWorld[3]) + offset, 1.0f);
    scene.camera.nearClip *= scale;
    scene.camera.farClip *= scale;
}

RenderResult renderWith(const Scene& scene, int spp, int threads, uint64_t seed,
                        const RenderOptions& base) {
    RenderOptions options = base;
    options.samplesPerPixel = spp;
    options.threads = threads;
    options.seed = int64_t(seed);
    return renderScene(scene, options);
}

double imageMean(const std::vector<float>& rgb) {
    double sum = 0.0;
    for (float v : rgb) sum += v;
    return rgb.empty() ? 0.0 : sum / double(rgb.size());
}

ChannelMeans channelMeans(const RenderResult& result) {
    ChannelMeans means;
    const size_t pixels = result.color.rgb.size() / 3;
    for (int c = 0; c < 3; ++c) {
        double sum = 0.0, variance = 0.0;
        for (size_t i = 0; i < pixels; ++i) {
            sum += result.color.rgb[3 * i + size_t(c)];
            variance += result.variance.at(3 * i + size_t(c));
        }
        means.mean[c] = sum / double(pixels);
        means.standardError[c] = std::sqrt(variance) / double(pixels);
    }
    return means;
}

double relativeMse(const std::vector<float>& test, const std::vector<float>& reference) {
    constexpr double e = 1e-3;
    double sum = 0.0;
    for (size_t i = 0; i < reference.size(); ++i) {
        const double r = reference[i], x = test[i];
        sum += (r - x) * (r - x) / (r * (r + 2.0 * e) + e * e);
    }
    return sum / double(reference.size() / 3);
}

bool allFinite(const std::vector<float>& values) {
    for (float v : values) {
        if (!std::isfinite(v)) return false;
    }
    return true;
}

MeanWithError imageMeanWithError(const RenderResult& result) {
    MeanWithError out;
    const size_t values = result.color.rgb.size();
    if (values == 0 || result.variance.size() != values) return out;
    double variance = 0.0;
    for (size_t i = 0; i < values; ++i) {
        out.mean += result.color.rgb[i];
        variance += result.variance[i];
    }
    out.mean /= double(values);
    out.standardError = std::sqrt(variance) / double(values);
    return out;
}

}  // namespace pg::test
