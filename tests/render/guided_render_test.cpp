// Guided path tracing end to end (renderScene with RenderOptions::guiding, paper Sec. 5-6) on
// the small Cornell box: the training phase fits a real field (small tree threshold, so the
// kd-tree splits), the render phase samples Eq. 3 with it. Checked:
//  - unbiasedness: guided image means agree with a high-spp unguided reference for every
//    product, NEE-aware training on and off, and with BSDF sampling only,
//  - equal-spp error against the reference is not worse than unguided beyond noise,
//  - determinism across thread counts (training included), and training 0 = unguided,
//  - the guiding statistics, and the errors for invalid options.
#include <atomic>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "render_test_scenes.h"

namespace pg::test {
namespace {

constexpr int kSide = 24;

// Guiding options of a tiny, fast training: 12 spp in iterations of 4, NEE burn-in 4 spp (so
// NEE-aware weighting is active for the last 8), a tree threshold of 2000 non-zero samples
// (a training pass of the 24 x 24 box yields ~1500 samples: the root splits in the first
// iterations).
GuidingOptions smallGuiding(GuidingProduct product, bool neeAware) {
    GuidingOptions guiding;
    guiding.enabled = true;
    guiding.trainingSamplesPerPixel = 12;
    guiding.samplesPerIteration = 4;
    guiding.neeBurnInSamplesPerPixel = 4;
    guiding.neeAwareTraining = neeAware;
    guiding.product = product;
    guiding.field.splitSampleThreshold = 2000;
    return guiding;
}

RenderResult renderGuided(const Scene& scene, const GuidingOptions& guiding, int spp, int threads,
                          uint64_t seed, LightingStrategy strategy = LightingStrategy::NeeMis) {
    RenderOptions options;
    options.guiding = guiding;
    options.computeVariance = true;
    options.lightingStrategy = strategy;
    return renderWith(scene, spp, threads, seed, options);
}

// The unguided high-spp reference of the box (NEE + MIS), shared by the tests of this file.
const RenderResult& reference() {
    static const RenderResult result = [] {
        RenderOptions options;
        options.computeVariance = true;
        return renderWith(makeSmallCornellBox(kSide, kSide), 1024, 2, 1, options);
    }();
    return result;
}

// Compares one guided image's mean with the reference's; returns the guided mean.
MeanWithError expectSameMean(const RenderResult& guided, const char* what) {
    const MeanWithError a = imageMeanWithError(guided);
    const MeanWithError b = imageMeanWithError(reference());
    const double combined = std::hypot(a.standardError, b.standardError);
    std::printf("%-46s mean %.5f +- %.5f vs reference %.5f +- %.5f (%.2f sigma)\n", what, a.mean,
                a.standardError, b.mean, b.standardError, std::abs(a.mean - b.mean) / combined);
    // 4 sigma: with ~10 comparisons in this file a correct renderer fails with probability
    // ~6e-4 (and the seeds are fixed). One image is a coarse check (a bias of 3% of the mean is
    // ~4.3 sigma); the pooled comparison below is the sharp one.
    EXPECT_LT(std::abs(a.mean - b.mean), 4.0 * combined) << what;
    EXPECT_LT(combined, 0.02 * b.mean) << what << ": the comparison must be sharp";
    EXPECT_EQ(guided.stats.nonFiniteSamples, 0u) << what;
    EXPECT_TRUE(allFinite(guided.color.rgb)) << what;
    return a;
}

TEST(GuidedRender, UnbiasedForEveryProductWithAndWithoutNeeAwareTraining) {
    const Scene scene = makeSmallCornellBox(kSide, kSide);
    uint64_t seed = 10;
    double pooledMean = 0.0, pooledVariance = 0.0;
    int renders = 0;
    for (GuidingProduct product :
         {GuidingProduct::Radiance, GuidingProduct::Cosine, GuidingProduct::Bsdf}) {
        for (bool neeAware : {true, false}) {
            const RenderResult guided =
                renderGuided(scene, smallGuiding(product, neeAware), 64, 2, seed++);
            const std::string what = std::string("guided, ") + guidingProductName(product) +
                                     (neeAware ? ", NEE-aware" : ", NEE-unaware");
            const MeanWithError mean = expectSameMean(guided, what.c_str());
            pooledMean += mean.mean;
            pooledVariance += mean.standardError * mean.standardError;
            ++renders;
            EXPECT_GT(guided.stats.guiding.guidedVertices, 0u) << what;
        }
    }
    // All six guided images together (independent seeds): a common bias of 1% of the mean is
    // ~3 sigma of this comparison.
    pooledMean /= renders;
    const double pooledError = std::sqrt(pooledVariance) / renders;
    const MeanWithError b = imageMeanWithError(reference());
    const double combined = std::hypot(pooledError, b.standardError);
    std::printf("%-46s mean %.5f +- %.5f vs reference %.5f +- %.5f (%.2f sigma)\n",
                "all six guided images", pooledMean, pooledError, b.mean, b.standardError,
                std::abs(pooledMean - b.mean) / combined);
    EXPECT_LT(std::abs(pooledMean - b.mean), 4.0 * combined);
}

TEST(GuidedRender, UnbiasedWithBsdfSamplingOnly) {
    // Without NEE the guided estimator must find the light itself; w_path is 1 everywhere.
    const Scene scene = makeSmallCornellBox(kSide, kSide);
    for (GuidingProduct product : {GuidingProduct::Cosine, GuidingProduct::Bsdf}) {
        const RenderResult guided = renderGuided(scene, smallGuiding(product, true), 128, 2,
                                                 30 + uint64_t(product),
                                                 LightingStrategy::BsdfSamplingOnly);
        const std::string what =
            std::string("guided, BSDF sampling only, ") + guidingProductName(product);
        expectSameMean(guided, what.c_str());
    }
}

TEST(GuidedRender, UnbiasedWithTheExponentialSchemeAndWithoutParallaxOrSplatting) {
    // The other field configurations the render tool exposes (--guide-scheme, --guide-parallax,
    // --guide-splatting) change only what is learned, never the expectation.
    const Scene scene = makeSmallCornellBox(kSide, kSide);
    GuidingOptions exponential = smallGuiding(GuidingProduct::Cosine, true);
    exponential.field.scheme = guiding::TrainingScheme::Exponential;
    const RenderResult a = renderGuided(scene, exponential, 64, 2, 36);
    expectSameMean(a, "guided, cosine, exponential scheme");
    EXPECT_GT(a.stats.guiding.validRegions, 0u);
    EXPECT_GT(a.stats.guiding.guidedVertices, 0u);
    GuidingOptions plain = smallGuiding(GuidingProduct::Bsdf, true);
    plain.field.fit.parallax = false;
    plain.field.spatialSplatting = false;
    const RenderResult b = renderGuided(scene, plain, 64, 2, 37);
    expectSameMean(b, "guided, bsdf, no parallax, no splatting");
    EXPECT_GT(b.stats.guiding.guidedVertices, 0u);
}

// The box lit only indirectly: the light faces up from the middle of the box (its black back
// hides it from below), so NEE finds nothing for most vertices and all light comes from the
// ceiling patch above it: a case guiding is made for.
Scene makeIndirectlyLitBox() {
    Scene scene = makeSmallCornellBox(kSide, kSide);
    for (Mesh& mesh : scene.meshes) {
        if (mesh.name != "light") continue;
        // Wound so that the geometric normal (the emitting side) is +y.
        mesh.positions = {{-0.2f, 0.4f, -0.2f}, {-0.2f, 0.4f, 0.2f}, {0.2f, 0.4f, 0.2f},
                          {0.2f, 0.4f, -0.2f}};
    }
    return scene;
}

const RenderResult& indirectReference() {
    static const RenderResult result = [] {
        RenderOptions options;
        options.computeVariance = true;
        return renderWith(makeIndirectlyLitBox(), 1024, 2, 2, options);
    }();
    return result;
}

TEST(GuidedRender, UnbiasedInAnIndirectlyLitBox) {
    const RenderResult guided = renderGuided(
        makeIndirectlyLitBox(), smallGuiding(GuidingProduct::Cosine, true), 64, 2, 35);
    const MeanWithError a = imageMeanWithError(guided);
    const MeanWithError b = imageMeanWithError(indirectReference());
    const double combined = std::hypot(a.standardError, b.standardError);
    std::printf("indirectly lit box, guided (cosine)            mean %.5f +- %.5f vs reference "
                "%.5f +- %.5f (%.2f sigma)\n",
                a.mean, a.standardError, b.mean, b.standardError,
                std::abs(a.mean - b.mean) / combined);
    EXPECT_LT(std::abs(a.mean - b.mean), 4.0 * combined);
    EXPECT_LT(combined, 0.03 * b.mean);
    EXPECT_EQ(guided.stats.nonFiniteSamples, 0u);
}

// relMSE against the 1024 spp reference of an unguided and a guided render at 64 spp.
struct EqualSppErrors {
    double unguided = 0.0;
    double guided = 0.0;
};
EqualSppErrors equalSppErrors(const Scene& scene, const RenderResult& reference,
                              GuidingProduct product, uint64_t seed, const char* what) {
    EqualSppErrors errors;
    errors.unguided = relativeMse(renderWith(scene, 64, 2, seed).color.rgb, reference.color.rgb);
    GuidingOptions guiding = smallGuiding(product, true);
    guiding.trainingSamplesPerPixel = 16;
    errors.guided = relativeMse(renderGuided(scene, guiding, 64, 2, seed + 1).color.rgb,
                                reference.color.rgb);
    std::printf("relMSE at 64 spp, %-30s unguided %.5f, guided (%s, 16 training spp) %.5f, "
                "ratio %.3f\n",
                what, errors.unguided, guidingProductName(product), errors.guided,
                errors.guided / errors.unguided);
    return errors;
}

TEST(GuidedRender, EqualSppErrorIsNotWorseThanUnguided) {
    // The reference's own noise (1/16 of a 64 spp image's variance) is in every number below.
    //
    // The Cornell box is lit directly by one small light that NEE handles well, so guiding can
    // only help the indirect part, and the training (16 spp over 576 pixels) is short. Measured
    // over five seeds while writing this test (same settings), guided / unguided relMSE was
    // 0.86-1.21 for the cosine product (alpha 0.5): a 64 spp relMSE of this tiny image
    // fluctuates by ~20% with the seed. Asserted: < 1.5, "not worse beyond that noise".
    // The BSDF product differs here only by its alpha of 0.25 (for diffuse surfaces its
    // approximation is the cosine lobe): guiding 75% of the directions with a field trained on
    // 16 spp measured 1.0-1.8 times the unguided relMSE (1.0-1.25 after 32 training spp), so
    // it is only guarded against a breakdown (< 2.5).
    const Scene box = makeSmallCornellBox(kSide, kSide);
    const EqualSppErrors cosine =
        equalSppErrors(box, reference(), GuidingProduct::Cosine, 40, "Cornell box");
    EXPECT_LT(cosine.guided, 1.5 * cosine.unguided);
    const EqualSppErrors bsdf =
        equalSppErrors(box, reference(), GuidingProduct::Bsdf, 42, "Cornell box");
    EXPECT_LT(bsdf.guided, 2.5 * bsdf.unguided);
    // Lit indirectly, guiding must win clearly: measured ratios 0.45-0.6 for the cosine
    // product over two seeds (0.6-0.7 for the BSDF product); asserted < 0.8.
    const EqualSppErrors indirect = equalSppErrors(makeIndirectlyLitBox(), indirectReference(),
                                                   GuidingProduct::Cosine, 45,
                                                   "indirectly lit box");
    EXPECT_LT(indirect.guided, 0.8 * indirect.unguided);
}

TEST(GuidedRender, BitIdenticalForOneAndTwoThreads) {
    const Scene scene = makeSmallCornellBox(kSide, kSide);
    GuidingOptions guiding = smallGuiding(GuidingProduct::Bsdf, true);
    guiding.trainingSamplesPerPixel = 8;
    const RenderResult one = renderGuided(scene, guiding, 4, 1, 50);
    const RenderResult two = renderGuided(scene, guiding, 4, 2, 50);
    EXPECT_EQ(one.color.rgb, two.color.rgb);
    EXPECT_EQ(one.variance, two.variance);
    EXPECT_EQ(one.stats.guiding.trainingSamples, two.stats.guiding.trainingSamples);
    EXPECT_EQ(one.stats.guiding.regions, two.stats.guiding.regions);
    EXPECT_EQ(one.stats.guiding.validRegions, two.stats.guiding.validRegions);
    EXPECT_EQ(one.stats.guiding.averageLobeCount, two.stats.guiding.averageLobeCount);
    EXPECT_EQ(one.stats.guiding.guidedVertices, two.stats.guiding.guidedVertices);
    EXPECT_EQ(one.stats.rays, two.stats.rays);
    EXPECT_GT(one.stats.guiding.guidedVertices, 0u) << "the field must actually be used";
}

TEST(GuidedRender, NoTrainingIsBitIdenticalToUnguided) {
    // With 0 training passes the render passes use sample indices 0.. like an unguided render,
    // and an unfitted field guides nothing: same image bit for bit, for every product.
    const Scene scene = makeSmallCornellBox(kSide, kSide);
    RenderOptions plainOptions;
    plainOptions.computeVariance = true;
    const RenderResult unguided = renderWith(scene, 8, 2, 60, plainOptions);
    for (GuidingProduct product :
         {GuidingProduct::Radiance, GuidingProduct::Cosine, GuidingProduct::Bsdf}) {
        GuidingOptions guiding = smallGuiding(product, true);
        guiding.trainingSamplesPerPixel = 0;
        const RenderResult guided = renderGuided(scene, guiding, 8, 2, 60);
        EXPECT_EQ(guided.color.rgb, unguided.color.rgb) << guidingProductName(product);
        EXPECT_EQ(guided.variance, unguided.variance) << guidingProductName(product);
        EXPECT_EQ(guided.stats.rays, unguided.stats.rays);
        const GuidingStats& stats = guided.stats.guiding;
        EXPECT_TRUE(stats.enabled);
        EXPECT_EQ(stats.trainingPasses, 0);
        EXPECT_EQ(stats.trainingIterations, 0);
        EXPECT_EQ(stats.trainingSamples, 0u);
        EXPECT_EQ(stats.regions, 1u);
        EXPECT_EQ(stats.validRegions, 0u);
        EXPECT_EQ(stats.guidableVertices, 0u);
        EXPECT_EQ(stats.guidedVertices, 0u);
    }
    EXPECT_FALSE(unguided.stats.guiding.enabled);
}

TEST(GuidedRender, StatisticsDescribeTrainingAndGuiding) {
    const Scene scene = makeSmallCornellBox(kSide, kSide);
    GuidingOptions guiding = smallGuiding(GuidingProduct::Cosine, true);
    guiding.trainingSamplesPerPixel = 10;  // iterations of 4, 4 and 2 passes
    guiding.bsdfSelectionProbability = 0.4f;
    const RenderResult result = renderGuided(scene, guiding, 8, 2, 70);
    const GuidingStats& stats = result.stats.guiding;
    std::printf("training: %d passes, %d iterations, %llu samples (%llu rejected), %zu regions "
                "(%zu fitted, %.1f lobes), %zu bytes; render: %llu of %llu vertices guided "
                "(%.3f, alpha %.2f)\n",
                stats.trainingPasses, stats.trainingIterations,
                (unsigned long long)stats.trainingSamples,
                (unsigned long long)stats.rejectedSamples, stats.regions, stats.validRegions,
                stats.averageLobeCount, stats.fieldBytes,
                (unsigned long long)stats.guidedVertices,
                (unsigned long long)stats.guidableVertices,
                double(stats.guidedVertices) / double(stats.guidableVertices),
                stats.bsdfSelectionProbability);
    EXPECT_TRUE(stats.enabled);
    EXPECT_EQ(stats.trainingPasses, 10);
    EXPECT_EQ(stats.trainingIterations, 3);  // ceil(10 / 4)
    EXPECT_EQ(result.stats.samplesPerPixel, 8);
    EXPECT_EQ(result.stats.paths, uint64_t(8 * kSide * kSide)) << "training paths not counted";
    EXPECT_GT(stats.trainingSamples, uint64_t(10 * kSide * kSide))
        << "about one sample per non-delta vertex of every training path";
    EXPECT_EQ(stats.rejectedSamples, 0u);
    EXPECT_GT(stats.regions, 1u) << "the tree threshold of 2000 must split the root";
    EXPECT_GT(stats.validRegions, 0u);
    EXPECT_LE(stats.validRegions, stats.regions);
    EXPECT_GE(stats.averageLobeCount, 1.0);
    EXPECT_GT(stats.fieldBytes, 0u);
    EXPECT_FLOAT_EQ(stats.bsdfSelectionProbability, 0.4f);
    EXPECT_GE(stats.trainingSeconds, stats.updateSeconds);
    EXPECT_EQ(result.stats.nonFiniteSamples, 0u);
    // Every surface of the box is diffuse: a fitted vertex draws from p_g with probability
    // 1 - alpha (Eq. 3), and counts as guided unless the direction lands below the surface
    // (the cosine-product lobe keeps ~10% of its mass there): between 0.8 (1 - alpha) and
    // (1 - alpha) + 5 binomial sigma.
    ASSERT_GT(stats.guidableVertices, 1000u);
    const double n = double(stats.guidableVertices);
    const double fraction = double(stats.guidedVertices) / n;
    const double p = 1.0 - 0.4;
    EXPECT_LT(fraction, p + 5.0 * std::sqrt(p * (1.0 - p) / n));
    EXPECT_GT(fraction, 0.8 * p);

    // alpha = 1 uses the field nowhere, although vertices have a distribution.
    guiding.bsdfSelectionProbability = 1.0f;
    const RenderResult bsdfOnly = renderGuided(scene, guiding, 2, 2, 71);
    EXPECT_GT(bsdfOnly.stats.guiding.guidableVertices, 0u);
    EXPECT_EQ(bsdfOnly.stats.guiding.guidedVertices, 0u);
    // The paper's defaults for alpha: 0.25 with the BSDF product, 0.5 otherwise.
    guiding.bsdfSelectionProbability = -1.0f;
    guiding.trainingSamplesPerPixel = 4;
    EXPECT_FLOAT_EQ(renderGuided(scene, guiding, 1, 2, 72).stats.guiding.bsdfSelectionProbability,
                    0.5f);
    guiding.product = GuidingProduct::Bsdf;
    EXPECT_FLOAT_EQ(renderGuided(scene, guiding, 1, 2, 72).stats.guiding.bsdfSelectionProbability,
                    0.25f);
}

TEST(GuidedRender, ProgressReportsTrainingPassesThenRenderPasses) {
    const Scene scene = makeSmallCornellBox(8, 8);
    RenderOptions options;
    options.guiding = smallGuiding(GuidingProduct::Cosine, true);
    options.guiding.trainingSamplesPerPixel = 6;  // iterations of 4 and 2
    std::vector<RenderProgress> reports;
    options.onProgress = [&](const RenderProgress& progress) { reports.push_back(progress); };
    const RenderResult result = renderWith(scene, 3, 2, 80, options);
    ASSERT_EQ(reports.size(), 9u);
    for (int i = 0; i < 6; ++i) {
        EXPECT_TRUE(reports[size_t(i)].training);
        EXPECT_EQ(reports[size_t(i)].passesDone, i + 1);
        EXPECT_EQ(reports[size_t(i)].passesTotal, 6);
    }
    for (int i = 0; i < 3; ++i) {
        EXPECT_FALSE(reports[size_t(6 + i)].training);
        EXPECT_EQ(reports[size_t(6 + i)].passesDone, i + 1);
        EXPECT_EQ(reports[size_t(6 + i)].passesTotal, 3);
    }
    EXPECT_EQ(result.stats.guiding.trainingIterations, 2);
}

TEST(GuidedRender, CancelDuringTrainingStopsWithWholePassesOnly) {
    const Scene scene = makeSmallCornellBox(8, 8);
    std::atomic<bool> cancel{false};
    RenderOptions options;
    options.guiding = smallGuiding(GuidingProduct::Cosine, true);
    options.cancel = &cancel;
    // Cancelled after the 6th training pass: inside the second iteration (passes 5-8).
    options.onProgress = [&](const RenderProgress& progress) {
        if (progress.training && progress.passesDone == 6) cancel = true;
    };
    const RenderResult result = renderWith(scene, 4, 2, 81, options);
    EXPECT_TRUE(result.stats.cancelled);
    EXPECT_EQ(result.stats.samplesPerPixel, 0);
    EXPECT_EQ(result.stats.guiding.trainingPasses, 4) << "only completed iterations count";
    EXPECT_EQ(result.stats.guiding.trainingIterations, 1);
    EXPECT_TRUE(allFinite(result.color.rgb));
    EXPECT_EQ(result.color.rgb.size(), size_t(3 * 8 * 8));
}

TEST(GuidedRender, TimeLimitCountsFromTheEndOfTraining) {
    // A time limit shorter than the training still renders one whole pass after the training.
    const Scene scene = makeSmallCornellBox(8, 8);
    RenderOptions options;
    options.guiding = smallGuiding(GuidingProduct::Cosine, true);
    options.guiding.trainingSamplesPerPixel = 8;
    options.timeLimitSeconds = 1e-9;
    options.threads = 2;
    options.seed = 82;
    const RenderResult result = renderScene(scene, options);
    EXPECT_EQ(result.stats.guiding.trainingPasses, 8);
    EXPECT_EQ(result.stats.samplesPerPixel, 1);
    EXPECT_FALSE(result.stats.cancelled);
}

TEST(GuidedRender, SceneWithoutGeometryRendersTheEnvironment) {
    // No surface: no vertex, no training sample, an empty scene box for the field.
    Scene scene;
    scene.sourcePath = "<sky only>";
    scene.camera = lookAtCamera({0, 0, 0}, {0, 0, 1}, {0, 1, 0}, 40.0f);
    scene.film.width = scene.film.height = 4;
    scene.film.filter = FilterType::Box;
    scene.film.filterRadius = 0.5f;
    Emitter sky;
    sky.type = EmitterType::Constant;
    sky.radiance = Rgb(0.25f, 0.5f, 0.75f);
    scene.addEmitter(sky);
    RenderOptions options;
    options.guiding = smallGuiding(GuidingProduct::Bsdf, true);
    const RenderResult result = renderWith(scene, 2, 2, 83, options);
    EXPECT_EQ(result.stats.guiding.trainingPasses, 12);
    EXPECT_EQ(result.stats.guiding.trainingSamples, 0u);
    EXPECT_EQ(result.stats.guiding.validRegions, 0u);
    for (size_t i = 0; i < result.color.rgb.size(); i += 3) {
        EXPECT_FLOAT_EQ(result.color.rgb[i], 0.25f);
        EXPECT_FLOAT_EQ(result.color.rgb[i + 1], 0.5f);
        EXPECT_FLOAT_EQ(result.color.rgb[i + 2], 0.75f);
    }
}

// renderScene must refuse `guiding` with a message that names `knob`.
void expectRejected(const GuidingOptions& guiding, const std::string& knob) {
    const Scene scene = makeSmallCornellBox(4, 4);
    RenderOptions options;
    options.guiding = guiding;
    try {
        renderWith(scene, 1, 1, 1, options);
        ADD_FAILURE() << "no error for invalid " << knob;
    } catch (const std::runtime_error& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("guiding"), std::string::npos) << message;
        EXPECT_NE(message.find(knob), std::string::npos) << message;
    }
}

TEST(GuidedRender, InvalidOptionsAreRejectedNamingTheKnob) {
    GuidingOptions valid = smallGuiding(GuidingProduct::Cosine, true);
    GuidingOptions bad = valid;
    bad.samplesPerIteration = 0;
    expectRejected(bad, "samples per training iteration");
    bad = valid;
    bad.trainingSamplesPerPixel = -1;
    expectRejected(bad, "training samples per pixel");
    bad = valid;
    bad.neeBurnInSamplesPerPixel = -3;
    expectRejected(bad, "burn-in");
    for (float alpha : {2.0f, 0.0f, 1e-4f, std::nanf("")}) {
        bad = valid;
        bad.bsdfSelectionProbability = alpha;
        expectRejected(bad, "BSDF selection probability");
    }
    bad = valid;
    bad.product = static_cast<GuidingProduct>(7);
    expectRejected(bad, "guiding product");
    bad = valid;
    bad.field.fit.splitThreshold = 0.0f;
    expectRejected(bad, "split threshold");
    bad = valid;
    bad.field.fit.mergeThreshold = -1.0f;
    expectRejected(bad, "merge threshold");
    bad = valid;
    bad.field.splitSampleThreshold = 0;
    expectRejected(bad, "splitSampleThreshold");
    bad = valid;
    bad.field.fit.maxLobes = 40;
    expectRejected(bad, "maxLobes");
    // The same options with guiding off are not looked at.
    bad.enabled = false;
    RenderOptions options;
    options.guiding = bad;
    EXPECT_NO_THROW(renderWith(makeSmallCornellBox(4, 4), 1, 1, 1, options));
}

}  // namespace
}  // namespace pg::test
