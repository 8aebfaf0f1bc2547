// Parallax warp (Eq. 31-32): a lobe fitted at p towards a point source o points at o from any
// query point; infinite distances, coincident points and large coordinates stay exact.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "guiding/vmm_math.h"
#include "guiding/vmm_simd.h"
#include "vmf_test_utils.h"

namespace guiding {
namespace {

double angleBetween(glm::dvec3 a, glm::dvec3 b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

void expectSameMixture(const VMFMixture& a, const VMFMixture& b) {
    ASSERT_EQ(a.lobeCount, b.lobeCount);
    for (int lane = 0; lane < kMaxLobes; ++lane) {
        EXPECT_EQ(a.meanX[lane], b.meanX[lane]) << lane;
        EXPECT_EQ(a.meanY[lane], b.meanY[lane]) << lane;
        EXPECT_EQ(a.meanZ[lane], b.meanZ[lane]) << lane;
        EXPECT_EQ(a.distance[lane], b.distance[lane]) << lane;
        EXPECT_EQ(a.weight[lane], b.weight[lane]) << lane;
        EXPECT_EQ(a.kappa[lane], b.kappa[lane]) << lane;
    }
}

// Warps with the scalar reference and every SIMD width, checks they agree bit for bit (same
// operation order, IEEE division and sqrt), returns the dispatched result.
VMFMixture warpAllWays(const VMFMixture& mixture, glm::vec3 reference, glm::vec3 query) {
    const VMFMixture scalar = warpMixtureScalar(mixture, reference, query);
    VMFMixture sse;
    warpMixtureSimd<4>(mixture, reference, query, sse);
    expectSameMixture(scalar, sse);
    if (cpuSupportsAvx2()) {
        VMFMixture avx;
        warpMixtureSimd<8>(mixture, reference, query, avx);
        expectSameMixture(scalar, avx);
    }
    const VMFMixture dispatched = warpMixture(mixture, reference, query);
    expectSameMixture(scalar, dispatched);
    return dispatched;
}

TEST(VmmWarp, LobeAtAPointSourcePointsAtItFromAnyQueryPoint) {
    std::mt19937 rng(4);
    const glm::vec3 referencePoint(0.5f, -0.25f, 1.0f);
    const glm::vec3 sources[] = {{3.0f, 2.0f, 4.0f}, {0.6f, -0.2f, 1.1f}, {-50.0f, 10.0f, 0.0f}};
    double worst = 0.0;
    for (const glm::vec3& source : sources) {
        VMFMixture mixture;
        const glm::vec3 toSource = source - referencePoint;
        const float distance = glm::length(toSource);
        const VMFLobe lobes[] = {{toSource / distance, 500.0f, 0.6f}, {{0, 0, 1}, 2.0f, 0.4f}};
        const float distances[] = {distance, std::numeric_limits<float>::infinity()};
        ASSERT_TRUE(makeMixture(lobes, mixture, distances));
        for (int probe = 0; probe < 200; ++probe) {
            const glm::vec3 query = referencePoint + glm::vec3(test::uniformFloat(rng) - 0.5f,
                                                               test::uniformFloat(rng) - 0.5f,
                                                               test::uniformFloat(rng) - 0.5f);
            const VMFMixture warped = warpAllWays(mixture, referencePoint, query);
            const glm::dvec3 expected = glm::normalize(glm::dvec3(source) - glm::dvec3(query));
            const glm::dvec3 actual(warped.meanX[0], warped.meanY[0], warped.meanZ[0]);
            worst = std::max(worst, angleBetween(actual, expected));
            EXPECT_NEAR(warped.distance[0], glm::length(glm::dvec3(source) - glm::dvec3(query)),
                        1e-5 * distance);
            // Infinite distance: direction unchanged.
            EXPECT_EQ(warped.meanZ[1], 1.0f);
            EXPECT_TRUE(std::isinf(warped.distance[1]));
            EXPECT_EQ(warped.weight[0], 0.6f);
            EXPECT_EQ(warped.kappa[0], 500.0f);
            // Warping the warped mixture back to p restores the original lobe.
            const VMFMixture back = warpMixture(warped, query, referencePoint);
            EXPECT_LT(angleBetween(glm::dvec3(back.meanX[0], back.meanY[0], back.meanZ[0]),
                                   glm::dvec3(lobes[0].mean)),
                      1e-5);
        }
    }
    std::printf("[ metric   ] warp: worst angle to the point source %.3g rad\n", worst);
    EXPECT_LT(worst, 1e-5);
}

TEST(VmmWarp, LargeCoordinatesDoNotCancel) {
    // Scene coordinates around 1e6 (float spacing 0.125 there), lobe origin 1.5 units away,
    // query points a few spacings from p. Forming o_k = p + mu d in float would round o_k to the
    // 0.125 grid (~0.05 rad error); the (p - x) + mu d form keeps the geometry of the inputs.
    const glm::vec3 referencePoint(1.0e6f, -2.0e6f, 5.0e5f);
    const glm::vec3 mean = glm::normalize(glm::vec3(0.3f, -0.5f, 0.7f));
    const float distance = 1.5f;
    const VMFLobe lobe{mean, 1e4f, 1.0f};
    VMFMixture mixture;
    const float distances[] = {distance};
    ASSERT_TRUE(makeMixture(std::span<const VMFLobe>(&lobe, 1), mixture, distances));
    const glm::dvec3 origin = glm::dvec3(referencePoint) + glm::dvec3(mean) * double(distance);
    for (int step = 0; step < 8; ++step) {
        const glm::vec3 query = referencePoint + glm::vec3(0.125f * (step % 3), -0.25f * (step / 4),
                                                           0.0625f * step);
        const VMFMixture warped = warpAllWays(mixture, referencePoint, query);
        const glm::dvec3 expected = glm::normalize(origin - glm::dvec3(query));
        EXPECT_LT(angleBetween(glm::dvec3(warped.meanX[0], warped.meanY[0], warped.meanZ[0]), expected),
                  1e-6)
            << step;
        EXPECT_NEAR(warped.distance[0], glm::length(origin - glm::dvec3(query)), 1e-5);
    }
}

TEST(VmmWarp, DegenerateDistancesAndCoincidentPoints) {
    const glm::vec3 referencePoint(0.0f);
    VMFMixture mixture;
    const VMFLobe lobes[] = {{{0, 0, 1}, 10.0f, 0.25f}, {{0, 1, 0}, 10.0f, 0.25f},
                             {{1, 0, 0}, 10.0f, 0.25f}, {{0, 0, -1}, 10.0f, 0.25f}};
    const float distances[] = {1.0f, 0.0f, std::numeric_limits<float>::quiet_NaN(), 1e-35f};
    ASSERT_TRUE(makeMixture(lobes, mixture, distances));
    // Query exactly at o_0 = (0,0,1): the lobe keeps its mean, nothing is NaN.
    const VMFMixture warped = warpAllWays(mixture, referencePoint, glm::vec3(0, 0, 1));
    for (int lane = 0; lane < kMaxLobes; ++lane) {
        EXPECT_TRUE(std::isfinite(warped.meanX[lane]) && std::isfinite(warped.meanY[lane]) &&
                    std::isfinite(warped.meanZ[lane]));
        EXPECT_FALSE(std::isnan(warped.distance[lane]));
    }
    EXPECT_EQ(warped.meanZ[0], 1.0f);
    EXPECT_LT(warped.distance[0], 1e-5f);
    // Zero, NaN and sub-1e-30 distances keep the mean and become +inf.
    for (int lane = 1; lane < 4; ++lane) {
        EXPECT_EQ(getLobe(warped, lane).mean, lobes[lane].mean);
        EXPECT_TRUE(std::isinf(warped.distance[lane]));
    }
    // Huge but finite inputs: still finite and unit.
    const float huge[] = {3e38f, 1.0f, 1.0f, 1.0f};
    ASSERT_TRUE(makeMixture(lobes, mixture, huge));
    const VMFMixture far = warpAllWays(mixture, glm::vec3(-3e38f), glm::vec3(3e38f));
    for (int lane = 0; lane < 4; ++lane) {
        const glm::vec3 mean = getLobe(far, lane).mean;
        EXPECT_NEAR(glm::length(mean), 1.0f, 1e-5f) << lane;
        EXPECT_TRUE(std::isfinite(far.distance[lane])) << lane;
    }
}

}  // namespace
}  // namespace guiding
