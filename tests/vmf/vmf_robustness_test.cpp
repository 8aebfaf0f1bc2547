// No NaN or Inf out of any finite input: every lobe and mixture function is fed extreme and
// random finite values (kappas from 0 to FLT_MAX, denormal and huge weights, non-unit and zero
// vectors, out-of-range random numbers).
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <random>
#include <vector>

#include "guiding/sphere_utils.h"
#include "guiding/vmm_math.h"
#include "guiding/vmm_simd.h"
#include "vmf_test_utils.h"

namespace guiding {
namespace {

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const VMFLobe& lobe) {
    return finite(lobe.mean) && std::isfinite(lobe.kappa) && std::isfinite(lobe.weight);
}
bool finite(const VMFMixture& mixture) {
    for (int lane = 0; lane < kMaxLobes; ++lane) {
        if (!finite(getLobe(mixture, lane)) || std::isnan(mixture.distance[lane])) return false;
    }
    return true;
}

const std::vector<float>& extremeKappas() {
    static const std::vector<float> values = {0.0f,  1e-45f, 1e-38f, 1e-20f, 1e-7f, 1e-2f, 1.0f,
                                              44.0f, 89.0f,  1e4f,   1e6f,   1e7f,  1e20f, FLT_MAX,
                                              -1.0f, -FLT_MAX};
    return values;
}

const std::vector<glm::vec3>& extremeVectors() {
    static const std::vector<glm::vec3> values = {
        {0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, 0, 0}, {1e-30f, 0, 0}, {3, 4, 12},
        {1e30f, -1e30f, 1e30f}, glm::normalize(glm::vec3(1e-7f, 1e-7f, -1.0f)), {-1e-38f, 1e-38f, 1e-38f}};
    return values;
}

TEST(VmfRobustness, LobeFunctionsStayFiniteOnExtremeInputs) {
    const float weights[] = {0.0f, 1e-30f, 1.0f, 1e30f};
    for (float kappa : extremeKappas()) {
        EXPECT_TRUE(std::isfinite(vmfNormalization(kappa))) << kappa;
        EXPECT_TRUE(std::isfinite(vmfLogNormalization(double(kappa)))) << kappa;
        EXPECT_TRUE(std::isfinite(kappaToMeanCosine(kappa))) << kappa;
        EXPECT_TRUE(std::isfinite(meanCosineToKappa(kappa))) << kappa;
        EXPECT_TRUE(std::isfinite(meanCosineToKappaExact(double(kappa)))) << kappa;
        for (float cosTheta : {-2.0f, -1.0f, 0.0f, 1.0f, 3.0f}) {
            EXPECT_TRUE(std::isfinite(vmfPdf(kappa, cosTheta))) << kappa;
        }
        for (const glm::vec3& mean : extremeVectors()) {
            for (float weight : weights) {
                const VMFLobe lobe{mean, kappa, weight};
                for (const glm::vec3& direction : extremeVectors()) {
                    if (glm::length(direction) < 2.0f) {
                        EXPECT_TRUE(std::isfinite(vmfPdf(lobe, direction))) << kappa;
                    }
                }
                EXPECT_TRUE(finite(sampleVMF(mean, kappa, glm::vec2(0.3f, 0.9f)))) << kappa;
                EXPECT_TRUE(std::isfinite(vmfInverse(lobe).scale)) << kappa;
                EXPECT_TRUE(finite(splitLobe(lobe, LobeDirectionStatistics{}).first)) << kappa;
                EXPECT_TRUE(finite(splitLobe(lobe, LobeDirectionStatistics{glm::mat3(1e30f)}).second));
                for (float otherKappa : {0.0f, 1.0f, 1e6f, FLT_MAX}) {
                    const VMFLobe other{{0.0f, 1.0f, 0.0f}, otherKappa, 0.5f};
                    const ScaledVMFLobe product = vmfProduct(lobe, other);
                    EXPECT_TRUE(finite(product.mean) && std::isfinite(product.kappa) &&
                                std::isfinite(product.scale) && std::isfinite(product.logScale));
                    EXPECT_TRUE(finite(vmfWeightedProduct(lobe, other)));
                    EXPECT_TRUE(finite(mergeLobes(lobe, other)));
                    EXPECT_TRUE(std::isfinite(chiSquareMergeCost(lobe, other)));
                    EXPECT_TRUE(std::isfinite(vmfLogProductRatioIntegral(lobe, other, lobe)));
                }
            }
        }
    }
}

TEST(VmfRobustness, MixtureFunctionsStayFiniteOnRandomAndExtremeMixtures) {
    std::mt19937 rng(404);
    for (int trial = 0; trial < 300; ++trial) {
        const int lobeCount = 1 + trial % kMaxLobes;
        std::vector<VMFLobe> lobes;
        std::vector<float> distances;
        for (int i = 0; i < lobeCount; ++i) {
            const float kappa = extremeKappas()[(trial + i) % extremeKappas().size()] *
                                (trial % 2 ? 1.0f : test::uniformFloat(rng));
            const glm::vec3 mean = (i % 5 == 0) ? extremeVectors()[(trial + i) % extremeVectors().size()]
                                                : test::randomUnitVector(rng);
            lobes.push_back(VMFLobe{mean, kappa, std::pow(10.0f, -30.0f + 60.0f * test::uniformFloat(rng))});
            const float distanceChoices[] = {0.0f, 1e-30f, 1e-3f, 1.0f, 1e30f, FLT_MAX, INFINITY};
            distances.push_back(distanceChoices[(trial * 7 + i) % 7]);
        }
        VMFMixture mixture;
        ASSERT_TRUE(makeMixture(lobes, mixture, distances));
        normalizeWeights(mixture);
        ASSERT_TRUE(finite(mixture));
        const glm::vec3 direction = test::randomUnitVector(rng);
        float perLobe[kMaxLobes];
        EXPECT_TRUE(std::isfinite(mixturePdf(mixture, direction)));
        EXPECT_TRUE(std::isfinite(mixturePdfScalar(mixture, direction)));
        EXPECT_TRUE(std::isfinite(mixtureLobePdfs(mixture, direction, perLobe)));
        EXPECT_TRUE(finite(sampleMixture(mixture, glm::vec3(test::uniformFloat(rng), 0.0f, 1.0f))));
        const glm::vec3 points[] = {{0, 0, 0}, {1e6f, -1e6f, 3e5f}, {-3e38f, 3e38f, 0}};
        const VMFMixture warped = warpMixture(mixture, points[trial % 3], points[(trial + 1) % 3]);
        EXPECT_TRUE(finite(warped));
        EXPECT_TRUE(finite(warpMixtureScalar(mixture, points[trial % 3], points[(trial + 1) % 3])));
        const glm::vec3 normal = glm::normalize(test::randomUnitVector(rng));
        const VMFMixture cosineProduct = productWithCosine(warped, normal);
        EXPECT_TRUE(finite(cosineProduct));
        EXPECT_TRUE(std::isfinite(mixturePdf(cosineProduct, direction)));
        BsdfApproximation bsdf;
        bsdf.normal = normal;
        bsdf.diffuseWeight = test::uniformFloat(rng);
        bsdf.glossy = VMFLobe{test::randomUnitVector(rng), extremeKappas()[trial % extremeKappas().size()],
                              trial % 3 == 0 ? 0.0f : 1e30f};
        const VMFMixture bsdfProduct = productWithBsdfApproximation(warped, bsdf);
        EXPECT_TRUE(finite(bsdfProduct));
        EXPECT_TRUE(std::isfinite(mixturePdf(bsdfProduct, direction)));
        EXPECT_LE(bsdfProduct.lobeCount, kMaxLobes);
    }
}

TEST(VmfRobustness, RandomNumbersOutsideTheUnitIntervalAreClamped) {
    const VMFMixture mixture = [] {
        VMFMixture m;
        const VMFLobe lobes[] = {{{0, 0, 1}, 5.0f, 0.5f}, {{1, 0, 0}, 50.0f, 0.5f}};
        makeMixture(lobes, m);
        return m;
    }();
    for (float u : {-1.0f, -0.0f, 1.0f, 2.0f, FLT_MAX, -FLT_MAX}) {
        EXPECT_TRUE(finite(sampleMixture(mixture, glm::vec3(u, u, u))));
        EXPECT_GE(selectLobe(mixture, u), 0);
        EXPECT_LT(selectLobe(mixture, u), 2);
        EXPECT_TRUE(std::isfinite(sampleVMFCosine(3.0f, u)));
    }
}

}  // namespace
}  // namespace guiding
