#include "guiding/parallax.h"

#include <cmath>

#include "guiding/fit_random.h"

namespace guiding {

ReprojectedSample reprojectToReferencePoint(glm::vec3 position, glm::vec3 direction,
                                            float distance, glm::vec3 referencePoint) {
    ReprojectedSample result;
    result.direction = direction;
    if (!std::isfinite(distance) || distance <= 0.0f) return result;  // environment: d' = inf
    // Eq. 33, relative to p in double: o_n - p = (x_n - p) + omega_n d_n.
    const glm::dvec3 offset = glm::dvec3(position) - glm::dvec3(referencePoint);
    const glm::dvec3 originFromReference =
        offset + glm::dvec3(direction) * static_cast<double>(distance);
    const double reprojectedDistance = glm::length(originFromReference);
    if (!(reprojectedDistance > 1e-12 * static_cast<double>(distance))) {
        result.inverseDistance = 1.0f / distance;  // origin on p: direction undefined, keep it
        return result;
    }
    const double inverseDistance = 1.0 / reprojectedDistance;
    result.direction = glm::vec3(originFromReference * inverseDistance);
    result.inverseDistance = static_cast<float>(inverseDistance);
    return result;
}

WarpedLobeMean warpLobeMean(glm::vec3 mean, float distance, glm::vec3 referencePoint,
                            glm::vec3 queryPoint) {
    WarpedLobeMean result;
    result.mean = mean;
    if (!std::isfinite(distance) || distance <= 0.0f) return result;
    result.distance = distance;
    // Eq. 32: o_k - x = (p - x) + mu_k d_k.
    const glm::dvec3 originFromQuery = (glm::dvec3(referencePoint) - glm::dvec3(queryPoint)) +
                                       glm::dvec3(mean) * static_cast<double>(distance);
    const double length = glm::length(originFromQuery);
    if (!(length > 1e-12 * static_cast<double>(distance))) return result;
    result.mean = glm::vec3(originFromQuery / length);
    result.distance = static_cast<float>(length);
    return result;
}

glm::vec3 meanSamplePosition(std::span<const TrainingSample> samples, glm::vec3 fallback) {
    bool haveOrigin = false;
    glm::dvec3 origin(0.0);
    glm::dvec3 offsetSum(0.0);
    double count = 0.0;
    for (const TrainingSample& sample : samples) {
        if (classifyTrainingSample(sample) != SampleRejection::None) continue;
        if (!haveOrigin) {
            origin = glm::dvec3(sample.position);
            haveOrigin = true;
        }
        offsetSum += glm::dvec3(sample.position) - origin;
        count += 1.0;
    }
    if (!haveOrigin) return fallback;
    return glm::vec3(origin + offsetSum / count);
}

void drawRegionCheckPoints(const RegionBounds& bounds, glm::vec3 fallback, uint64_t seed,
                           std::span<glm::vec3> out) {
    const glm::dvec3 lower(bounds.lower);
    const glm::dvec3 extent = glm::dvec3(bounds.upper) - lower;
    const bool usable = std::isfinite(extent.x) && std::isfinite(extent.y) &&
                        std::isfinite(extent.z) && extent.x >= 0.0 && extent.y >= 0.0 &&
                        extent.z >= 0.0 && (extent.x + extent.y + extent.z) > 0.0;
    FitRandom random(seed);
    for (glm::vec3& point : out) {
        if (!usable) {
            point = fallback;
            continue;
        }
        const glm::dvec3 u{random.nextDouble(), random.nextDouble(), random.nextDouble()};  // braces: in order
        point = glm::vec3(lower + extent * u);
    }
}

}  // namespace guiding
