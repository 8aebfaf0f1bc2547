#include <gtest/gtest.h>

#include <cmath>

#include "guiding/sphere_utils.h"

namespace guiding {
namespace {

TEST(SphereUtils, SafeFunctionsClampTheirDomain) {
    EXPECT_EQ(safeSqrt(-1e-7f), 0.0f);
    EXPECT_FLOAT_EQ(safeSqrt(4.0f), 2.0f);
    EXPECT_EQ(safeAcos(1.0000001f), 0.0f);
    EXPECT_FLOAT_EQ(safeAcos(-1.5f), 3.14159265f);
    EXPECT_DOUBLE_EQ(safeAcos(0.0), std::acos(0.0));
}

TEST(SphereUtils, OrthonormalBasisIsOrthonormalAndRightHanded) {
    const glm::vec3 normals[] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, -1, 0},
                                 glm::normalize(glm::vec3(1, 2, 3)),
                                 glm::normalize(glm::vec3(1e-4f, -2e-4f, -1.0f)),
                                 glm::normalize(glm::vec3(-0.3f, 0.9f, -1e-6f))};
    for (const glm::vec3& n : normals) {
        const OrthonormalBasis frame = buildOrthonormalBasis(n);
        EXPECT_NEAR(glm::length(frame.tangent), 1.0f, 1e-6f);
        EXPECT_NEAR(glm::length(frame.bitangent), 1.0f, 1e-6f);
        EXPECT_NEAR(glm::dot(frame.tangent, frame.bitangent), 0.0f, 1e-6f);
        EXPECT_NEAR(glm::dot(frame.tangent, n), 0.0f, 1e-6f);
        EXPECT_NEAR(glm::dot(frame.bitangent, n), 0.0f, 1e-6f);
        const glm::vec3 cross = glm::cross(frame.tangent, frame.bitangent);
        EXPECT_NEAR(glm::length(cross - n), 0.0f, 1e-6f);
        const glm::vec3 local(0.3f, -0.4f, 0.866f);
        EXPECT_NEAR(glm::length(frame.toLocal(frame.toWorld(local)) - local), 0.0f, 1e-6f);
    }
}

TEST(SphereUtils, SphericalFibonacciPointsAreUnitAndBalanced) {
    const uint32_t count = 4096;
    glm::dvec3 centroid(0.0);
    int upper = 0;
    for (uint32_t i = 0; i < count; ++i) {
        const glm::vec3 point = sphericalFibonacciPoint(i, count);
        EXPECT_NEAR(glm::length(point), 1.0f, 1e-6f);
        centroid += glm::dvec3(point);
        upper += point.z > 0.0f;
    }
    EXPECT_LT(glm::length(centroid / double(count)), 1e-3);
    EXPECT_EQ(upper, int(count / 2));
    // Every direction has a point within ~2 mean spacings (no holes).
    const double spacing = std::sqrt(4.0 * 3.14159265358979 / count);
    for (uint32_t probe = 0; probe < 64; ++probe) {
        const glm::vec3 direction = glm::normalize(glm::vec3(std::sin(probe * 1.7f),
                                                             std::cos(probe * 2.3f), std::sin(probe * 0.7f + 0.3f)));
        double best = 10.0;
        for (uint32_t i = 0; i < count; ++i) {
            best = std::min(best, double(glm::length(sphericalFibonacciPoint(i, count) - direction)));
        }
        EXPECT_LT(best, 2.0 * spacing);
    }
}

}  // namespace
}  // namespace guiding
