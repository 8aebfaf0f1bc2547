// SIMD kernels (SSE 4-wide, AVX2 8-wide) against the scalar references: within 1e-6 relative.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "guiding/vmm_math.h"
#include "guiding/vmm_simd.h"
#include "vmf_test_utils.h"

namespace guiding {
namespace {

// Values below this are in (or next to) the float denormal range, where a result has fewer
// than 24 significant bits and only an absolute comparison is meaningful.
constexpr float kAbsoluteFloor = 1e-36f;
constexpr double kRelativeTolerance = 1e-6;

VMFMixture randomMixture(std::mt19937& rng, int lobeCount) {
    std::vector<VMFLobe> lobes;
    for (int i = 0; i < lobeCount; ++i) {
        // kappa log-uniform over [1e-8, 1e6], with exact 0 and the cap mixed in.
        float kappa = std::pow(10.0f, -8.0f + 14.0f * test::uniformFloat(rng));
        if (i % 11 == 3) kappa = 0.0f;
        if (i % 13 == 5) kappa = kMaxKappa;
        lobes.push_back(VMFLobe{test::randomUnitVector(rng), kappa, 0.01f + test::uniformFloat(rng)});
    }
    VMFMixture mixture;
    EXPECT_TRUE(makeMixture(lobes, mixture));
    normalizeWeights(mixture);
    return mixture;
}

struct Comparison {
    double worstRelative = 0.0;
    int compared = 0;
    void add(float simd, float scalar) {
        ASSERT_TRUE(std::isfinite(simd));
        if (std::abs(scalar) < kAbsoluteFloor) {
            EXPECT_LE(std::abs(simd - scalar), kAbsoluteFloor);
            return;
        }
        const double relative = std::abs(double(simd) / double(scalar) - 1.0);
        worstRelative = std::max(worstRelative, relative);
        ++compared;
        EXPECT_LE(relative, kRelativeTolerance) << "simd " << simd << " scalar " << scalar;
    }
};

// Probe directions: random, at each lobe mean, antipodal to it, and 90 degrees from it (the
// last ones cover exp arguments from 0 to the underflow limit for every kappa).
std::vector<glm::vec3> probeDirections(const VMFMixture& mixture, std::mt19937& rng) {
    std::vector<glm::vec3> directions;
    for (int i = 0; i < 16; ++i) directions.push_back(test::randomUnitVector(rng));
    for (int lane = 0; lane < mixture.lobeCount; ++lane) {
        const VMFLobe lobe = getLobe(mixture, lane);
        directions.push_back(lobe.mean);
        directions.push_back(-lobe.mean);
        directions.push_back(buildOrthonormalBasis(lobe.mean).tangent);
        const double sigma = 1.0 / std::sqrt(std::max(double(lobe.kappa), 1e-9));
        directions.push_back(glm::vec3(test::directionAroundAxis(glm::dvec3(lobe.mean), std::min(2.0 * sigma, 3.0), 1.0)));
    }
    return directions;
}

template <int Width>
void compareWidth(Comparison& total, Comparison& perLobe) {
    std::mt19937 rng(1000 + Width);
    for (int lobeCount = 1; lobeCount <= kMaxLobes; ++lobeCount) {
        const VMFMixture mixture = randomMixture(rng, lobeCount);
        for (const glm::vec3& direction : probeDirections(mixture, rng)) {
            const float scalar = mixturePdfScalar(mixture, direction);
            total.add(mixturePdfSimd<Width>(mixture, direction), scalar);
            float scalarLobes[kMaxLobes], simdLobes[kMaxLobes];
            const float scalarSum = mixtureLobePdfsScalar(mixture, direction, scalarLobes);
            const float simdSum = mixtureLobePdfsSimd<Width>(mixture, direction, simdLobes);
            total.add(simdSum, scalarSum);
            for (int lane = 0; lane < kMaxLobes; ++lane) {
                if (lane >= lobeCount) {
                    EXPECT_EQ(simdLobes[lane], 0.0f);
                    continue;
                }
                perLobe.add(simdLobes[lane], scalarLobes[lane]);
            }
        }
    }
}

TEST(VmmSimd, SseMatchesScalarWithinOneMicro) {
    Comparison total, perLobe;
    compareWidth<4>(total, perLobe);
    std::printf("[ metric   ] SSE vs scalar: max rel error mixture %.3g (%d values), per lobe %.3g (%d)\n",
                total.worstRelative, total.compared, perLobe.worstRelative, perLobe.compared);
    EXPECT_GT(perLobe.compared, 1000);
}

TEST(VmmSimd, Avx2MatchesScalarWithinOneMicro) {
    if (!cpuSupportsAvx2()) GTEST_SKIP() << "CPU without AVX2+FMA";
    Comparison total, perLobe;
    compareWidth<8>(total, perLobe);
    std::printf("[ metric   ] AVX2 vs scalar: max rel error mixture %.3g (%d values), per lobe %.3g (%d)\n",
                total.worstRelative, total.compared, perLobe.worstRelative, perLobe.compared);
    EXPECT_GT(perLobe.compared, 1000);
}

TEST(VmmSimd, DispatchUsesAWorkingKernel) {
    EXPECT_TRUE(preferredSimdWidth() == 4 || preferredSimdWidth() == 8);
    EXPECT_EQ(preferredSimdWidth() == 8, cpuSupportsAvx2());
    std::mt19937 rng(9);
    Comparison comparison;
    for (int trial = 0; trial < 20; ++trial) {
        const VMFMixture mixture = randomMixture(rng, 1 + trial);
        const glm::vec3 direction = test::randomUnitVector(rng);
        comparison.add(mixturePdf(mixture, direction), mixturePdfScalar(mixture, direction));
        float lobes[kMaxLobes];
        comparison.add(mixtureLobePdfs(mixture, direction, lobes), mixturePdfScalar(mixture, direction));
    }
}

TEST(VmmSimd, ExponentialRangeAndSmallKappaNormalization) {
    // One lobe swept through kappa and angle so that the exp argument runs from 0 to below the
    // float underflow limit, and the normalisation through its series / closed-form switch.
    Comparison comparison;
    for (float kappa = 1e-9f; kappa < 2e7f; kappa *= 1.31f) {
        const VMFLobe lobe{glm::vec3(0, 0, 1), kappa, 1.0f};
        VMFMixture mixture;
        ASSERT_TRUE(makeMixture(std::span<const VMFLobe>(&lobe, 1), mixture));
        for (double theta = 0.0; theta < 3.2; theta += 0.05) {
            const glm::vec3 direction(std::sin(theta), 0.0f, std::cos(theta));
            const float scalar = mixturePdfScalar(mixture, direction);
            comparison.add(mixturePdfSimd<4>(mixture, direction), scalar);
            if (cpuSupportsAvx2()) comparison.add(mixturePdfSimd<8>(mixture, direction), scalar);
        }
    }
    std::printf("[ metric   ] kappa/angle sweep: max rel error %.3g (%d values)\n",
                comparison.worstRelative, comparison.compared);
}

}  // namespace
}  // namespace guiding
