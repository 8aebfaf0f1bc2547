#include "host/vulkan/bvh_ray_sets.h"

#include <cmath>
#include <limits>
#include <random>

#include "host/camera_ray.h"
#include "host/ray_offset.h"

namespace pg {
namespace {

struct SurfacePoint {
    PointWithError point;
    glm::vec3 normal{0.0f};
};

class SurfaceSampler {
public:
    explicit SurfaceSampler(const std::vector<BvhTriangle>& triangles) : triangles_(triangles) {
        for (uint32_t i = 0; i < triangles.size(); ++i) {
            const BvhTriangle& t = triangles[i];
            const glm::vec3 n = glm::cross(t.p1 - t.p0, t.p2 - t.p0);
            const float length = glm::length(n);
            if (length > 0.0f && std::isfinite(length)) usable_.push_back(i);
        }
    }
    bool empty() const { return usable_.empty(); }

    SurfacePoint sample(std::mt19937_64& random) const {
        std::uniform_int_distribution<size_t> pick(0, usable_.size() - 1);
        std::uniform_real_distribution<float> unit(0.0f, 1.0f);
        const BvhTriangle& t = triangles_[usable_[pick(random)]];
        // Uniform barycentrics (the square-root warp).
        const float root = std::sqrt(unit(random));
        const float b0 = 1.0f - root;
        const float b1 = unit(random) * root;
        const float b2 = std::max(0.0f, 1.0f - b0 - b1);
        SurfacePoint result;
        result.point = interpolateTrianglePoint(t.p0, t.p1, t.p2, b0, b1, b2);
        result.normal = glm::normalize(glm::cross(t.p1 - t.p0, t.p2 - t.p0));
        return result;
    }

private:
    const std::vector<BvhTriangle>& triangles_;
    std::vector<uint32_t> usable_;
};

glm::vec3 uniformDirection(std::mt19937_64& random) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const float z = 1.0f - 2.0f * unit(random);
    const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    const float phi = 6.2831853f * unit(random);
    return glm::vec3(r * std::cos(phi), r * std::sin(phi), z);
}

RecordedRay toRecorded(const Ray& ray) {
    RecordedRay recorded;
    recorded.origin = ray.origin;
    recorded.direction = ray.direction;
    recorded.tMin = ray.tMin;
    recorded.tMax = ray.tMax;
    return recorded;
}

}  // namespace

std::vector<RecordedRay> primaryRays(const Scene& scene, int width, int height) {
    std::vector<RecordedRay> rays;
    if (width <= 0 || height <= 0) return rays;
    rays.reserve(size_t(width) * size_t(height));
    const CameraRayGenerator camera(scene.camera, width, height);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x)
            rays.push_back(toRecorded(camera.generate(glm::vec2(x + 0.5f, y + 0.5f))));
    }
    return rays;
}

std::vector<RecordedRay> randomCameraRays(const Scene& scene, size_t count, uint64_t seed) {
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const CameraRayGenerator camera(scene.camera, scene.film.width, scene.film.height);
    std::vector<RecordedRay> rays(count);
    for (RecordedRay& ray : rays) {
        const glm::vec2 film(unit(random) * float(scene.film.width),
                             unit(random) * float(scene.film.height));
        ray = toRecorded(camera.generate(film));
    }
    return rays;
}

std::vector<RecordedRay> randomSurfaceRays(const std::vector<BvhTriangle>& triangles, size_t count,
                                           uint64_t seed) {
    std::vector<RecordedRay> rays;
    const SurfaceSampler sampler(triangles);
    if (sampler.empty()) return rays;
    std::mt19937_64 random(seed);
    rays.resize(count);
    for (RecordedRay& ray : rays) {
        const SurfacePoint point = sampler.sample(random);
        ray.direction = uniformDirection(random);
        ray.origin = offsetRayOrigin(point.point, point.normal, ray.direction);
        ray.tMin = 0.0f;
        ray.tMax = std::numeric_limits<float>::infinity();
    }
    return rays;
}

std::vector<RecordedRay> randomShadowSegments(const std::vector<BvhTriangle>& triangles,
                                              size_t count, uint64_t seed) {
    std::vector<RecordedRay> rays;
    const SurfaceSampler sampler(triangles);
    if (sampler.empty()) return rays;
    std::mt19937_64 random(seed);
    rays.resize(count);
    for (RecordedRay& ray : rays) {
        const SurfacePoint from = sampler.sample(random);
        const SurfacePoint to = sampler.sample(random);
        const ShadowSegment segment = spawnShadowSegment(from.point, from.normal, to.point, to.normal);
        ray.origin = segment.origin;
        ray.direction = segment.direction;
        ray.tMin = 0.0f;
        ray.tMax = segment.tMax;
        ray.occlusion = true;
    }
    return rays;
}

}  // namespace pg
