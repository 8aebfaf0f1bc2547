// Fit quality in the sense of Eq. 19 (chi-square divergence = normalised variance): split and
// merge against plain wEM on data that makes plain wEM collapse modes (paper Fig. 2), and the
// Monte Carlo estimator of guiding/fit_quality.h against closed forms.
#include <gtest/gtest.h>

#include <iostream>

#include "fit_test_support.h"
#include "guiding/fit_quality.h"

namespace fit_test {
namespace {

// Many small, bright "sun reflections" in a few tight clusters (cf. the TORUS of Fig. 2):
// 6 clusters of 4 lobes (kappa 20000, ~0.4 degree wide) 5 degrees from the cluster centre.
VMFMixture clusteredReflections() {
    std::vector<VMFLobe> lobes;
    for (int cluster = 0; cluster < 6; ++cluster) {
        const glm::vec3 center = sphericalFibonacciPoint(cluster, 6);
        const OrthonormalBasis basis = buildOrthonormalBasis(center);
        for (int member = 0; member < 4; ++member) {
            const float angle = glm::radians(5.0f);
            const float phi = 0.5f * kPi * member + 0.3f * cluster;
            const glm::vec3 local(std::sin(angle) * std::cos(phi), std::sin(angle) * std::sin(phi),
                                  std::cos(angle));
            lobes.push_back(VMFLobe{glm::normalize(basis.toWorld(local)), 20000.0f,
                                    1.0f + 0.25f * member});
        }
    }
    return mixtureOf(lobes);
}

TEST(FitQuality, ChiSquareEstimatorMatchesClosedFormForSingleLobes) {
    // D(p || q) = integral p^2 / q - 1 = exp(log integral v_p v_p / v_q) - 1 in closed form.
    const VMFLobe p{{0, 0, 1}, 40.0f, 1.0f};
    const VMFLobe q{glm::normalize(glm::vec3(0.1f, 0, 1)), 25.0f, 1.0f};
    const double exact = std::exp(vmfLogProductRatioIntegral(p, p, q)) - 1.0;
    const DivergenceEstimate estimate =
        chiSquareDivergence(mixtureOf({q}), mixtureOf({p}), 200000, 3);
    EXPECT_NEAR(estimate.value, exact, 4.0 * estimate.standardError + 1e-3 * exact);
    EXPECT_LT(estimate.standardError, 0.05 * exact);
    // Identical distributions: both divergences vanish.
    EXPECT_NEAR(chiSquareDivergence(mixtureOf({p}), mixtureOf({p}), 20000, 1).value, 0.0, 1e-9);
    EXPECT_NEAR(klDivergence(mixtureOf({p}), mixtureOf({p}), 20000, 1).value, 0.0, 1e-9);
}

TEST(FitQuality, KlEstimatorMatchesClosedFormForSingleLobes) {
    // KL(v1 || v2) for vMFs: log(C1/C2) + kappa1 (A(k1)) - kappa2 A(k1) mu2.mu1 + (k2 - k1)
    // with the Eq. 6 form: log C1 - log C2 + k1 (A1 - 1) - k2 (A1 mu1.mu2 - 1), A = coth k - 1/k.
    const VMFLobe p{{0, 0, 1}, 30.0f, 1.0f};
    const VMFLobe q{glm::normalize(glm::vec3(0.2f, 0, 1)), 10.0f, 1.0f};
    const double a1 = kappaToMeanCosine(double(p.kappa));
    const double exact = vmfLogNormalization(double(p.kappa)) -
                         vmfLogNormalization(double(q.kappa)) + p.kappa * (a1 - 1.0) -
                         q.kappa * (a1 * glm::dot(p.mean, q.mean) - 1.0);
    const DivergenceEstimate estimate = klDivergence(mixtureOf({q}), mixtureOf({p}), 200000, 4);
    EXPECT_NEAR(estimate.value, exact, 4.0 * estimate.standardError + 1e-3);
}

// Paper Fig. 2: plain wEM collapses modes (divergence 335.9 there), split and merge resolve
// them (24.9). Here: at least 5 times lower divergence with split and merge.
TEST(FitQuality, SplitAndMergeBeatPlainWeightedEmOnCollapsingModes) {
    const VMFMixture target = clusteredReflections();
    const auto samples = drawWeightedSamples(target, blurredProposal(target), 30000, 21);
    FitConfig plain;
    plain.splitAndMerge = false;
    RegionFitState plainState, adaptiveState;
    initializeRegion(plainState, plain, glm::vec3(0.0f));
    initializeRegion(adaptiveState, FitConfig{}, glm::vec3(0.0f));
    fitRegionBatch(plainState, samples, unitBox(), plain, 1);
    const FitReport adaptive = fitRegionBatch(adaptiveState, samples, unitBox(), FitConfig{}, 1);
    const DivergenceEstimate plainDivergence =
        chiSquareDivergence(plainState.mixture, target, 100000, 77);
    const DivergenceEstimate adaptiveDivergence =
        chiSquareDivergence(adaptiveState.mixture, target, 100000, 77);
    std::cout << "[ measured ] chi-square plain wEM " << plainDivergence.value << " +- "
              << plainDivergence.standardError << ", split+merge " << adaptiveDivergence.value
              << " +- " << adaptiveDivergence.standardError << " (" << adaptive.splits
              << " splits, " << adaptive.merges << " merges, " << adaptiveState.mixture.lobeCount
              << " lobes)\n";
    EXPECT_GT(adaptive.splits, 0);
    EXPECT_GT(plainDivergence.value, 5.0 * adaptiveDivergence.value);
}

}  // namespace
}  // namespace fit_test
