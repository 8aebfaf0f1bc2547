// Training samples as the path tracer records them (PathTracer::trace with a PathGuiding that
// has a TrainingPathRecorder, paper Eq. 9 and Sec. 5), on the Cornell box with a mirror wall
// and an environment seen through the open front:
//  - recording changes nothing in the rendered radiance,
//  - every sample is valid, starts where a non-delta vertex was (never on the mirror), and
//    its distance is where its ray really ends (+inf when it escaped),
//  - the DirectLight flag is set exactly when the ray ends on an emitter's emitting side,
//  - NEE-aware weighting (w_path of Eq. 36) changes only DirectLight samples, never upwards,
//    and nothing at all when the integrator has no NEE.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "host/camera_ray.h"
#include "host/cpu/embree_scene.h"
#include "host/cpu/path_tracer.h"
#include "host/rng.h"
#include "host/lights/light_set.h"
#include "render_test_scenes.h"

namespace pg::test {
namespace {

constexpr int kSide = 12;
constexpr int kSamplesPerPixel = 4;

Scene makeMirrorBoxWithSky() {
    Scene scene = makeSmallCornellBox(kSide, kSide);
    Material mirror;
    mirror.type = MaterialType::Conductor;
    mirror.name = "mirror";
    mirror.eta = Rgb(0.2f);
    mirror.k = Rgb(3.0f);
    mirror.specularReflectance = scene.addConstantTexture(Rgb(1.0f));
    const int32_t mirrorId = scene.addMaterial(mirror);
    for (Mesh& mesh : scene.meshes) {
        if (mesh.name == "right (-x)") mesh.material = mirrorId;
    }
    Emitter sky;
    sky.type = EmitterType::Constant;
    sky.radiance = Rgb(0.3f);
    scene.addEmitter(sky);
    return scene;
}

struct TracedSamples {
    std::vector<Rgb> pathRadiance;
    std::vector<guiding::TrainingSample> samples;
    std::vector<size_t> firstSampleOfPath;
};

// Traces kSamplesPerPixel paths per pixel, unguided, recording training samples.
TracedSamples traceAll(const Scene& scene, const EmbreeScene& embree, LightingStrategy strategy,
                       bool misWeightedDirectLight, bool record) {
    const LightSet lights(scene, embree.bounds().center(), embree.bounds().radius());
    PathTracerSettings settings;
    settings.strategy = strategy;
    const PathTracer tracer(scene, embree, lights, settings);
    const CameraRayGenerator camera(scene.camera, kSide, kSide);
    TrainingPathRecorder recorder;
    TracedSamples out;
    PathGuiding guiding;
    guiding.recorder = &recorder;
    guiding.trainingSamples = &out.samples;
    guiding.misWeightedDirectLight = misWeightedDirectLight;
    PathCounters counters;
    for (uint32_t pixel = 0; pixel < uint32_t(kSide * kSide); ++pixel) {
        for (uint32_t s = 0; s < uint32_t(kSamplesPerPixel); ++s) {
            const SampleRng rng(7, pixel, s);
            const glm::vec2 film(float(pixel % kSide) + rng.get2D(0).x,
                                 float(pixel / kSide) + rng.get2D(0).y);
            out.firstSampleOfPath.push_back(out.samples.size());
            const PathResult result = tracer.trace(camera.generate(film), rng, &counters, nullptr,
                                                   record ? &guiding : nullptr);
            out.pathRadiance.push_back(result.radiance);
        }
    }
    EXPECT_EQ(counters.guidableVertices, 0u) << "no field: nothing is guided";
    EXPECT_EQ(counters.nonFiniteSamples, 0u);
    return out;
}

TEST(TrainingPathTracer, RecordingDoesNotChangeTheRenderedRadiance) {
    const Scene scene = makeMirrorBoxWithSky();
    const EmbreeScene embree(scene);
    const TracedSamples plain = traceAll(scene, embree, LightingStrategy::NeeMis, false, false);
    const TracedSamples recorded = traceAll(scene, embree, LightingStrategy::NeeMis, true, true);
    EXPECT_TRUE(plain.samples.empty());
    ASSERT_EQ(plain.pathRadiance.size(), recorded.pathRadiance.size());
    for (size_t i = 0; i < plain.pathRadiance.size(); ++i)
        ASSERT_EQ(plain.pathRadiance[i], recorded.pathRadiance[i]) << "path " << i;
}

TEST(TrainingPathTracer, SamplesAreValidAndEndWhereTheirRayEnds) {
    const Scene scene = makeMirrorBoxWithSky();
    const EmbreeScene embree(scene);
    int lightMesh = -1;
    for (size_t m = 0; m < scene.meshes.size(); ++m) {
        if (scene.meshes[m].name == "light") lightMesh = int(m);
    }
    ASSERT_GE(lightMesh, 0);
    const TracedSamples traced = traceAll(scene, embree, LightingStrategy::NeeMis, true, true);
    const size_t paths = traced.pathRadiance.size();
    ASSERT_GT(traced.samples.size(), paths) << "more than one sample per path on average";
    size_t escaped = 0, direct = 0, onLight = 0;
    for (const guiding::TrainingSample& sample : traced.samples) {
        ASSERT_EQ(guiding::classifyTrainingSample(sample), guiding::SampleRejection::None);
        ASSERT_GT(sample.pdf, 0.0f);
        // Inside the box, never on the mirror (a delta vertex makes no sample).
        ASSERT_LE(std::abs(sample.position.x), 1.0f + 1e-4f);
        ASSERT_GT(sample.position.x, -1.0f + 1e-6f) << "a sample on the mirror wall";
        // The distance is where the sampled ray ends (re-traced from just off the surface).
        const RayHit hit = embree.intersect(sample.position, sample.direction, 1e-4f,
                                            std::numeric_limits<float>::infinity());
        const bool isDirect = (sample.flags & guiding::TrainingSampleFlags::DirectLight) != 0;
        if (std::isinf(sample.distance)) {
            ++escaped;
            EXPECT_FALSE(hit.hit) << "an escaped sample whose ray hits the box";
            EXPECT_TRUE(isDirect) << "the sky is an emitter";
        } else {
            ASSERT_TRUE(hit.hit);
            EXPECT_NEAR(hit.t, sample.distance, 1e-3f * std::max(1.0f, sample.distance));
            // The light is one-sided and faces down: seen from above (from the ceiling) it is
            // black and no direct light.
            const bool reachesLight = int(hit.meshIndex) == lightMesh && sample.direction.y > 0.0f;
            if (reachesLight) ++onLight;
            EXPECT_EQ(isDirect, reachesLight) << "distance " << sample.distance;
        }
        if (isDirect) ++direct;
    }
    std::printf("%zu paths, %zu training samples: %zu escaped, %zu on the light, %zu direct\n",
                paths, traced.samples.size(), escaped, onLight, direct);
    EXPECT_GT(escaped, 0u);
    EXPECT_GT(onLight, 0u);
}

TEST(TrainingPathTracer, NeeAwareWeightingChangesOnlyDirectLightSamples) {
    const Scene scene = makeMirrorBoxWithSky();
    const EmbreeScene embree(scene);
    const TracedSamples unweighted = traceAll(scene, embree, LightingStrategy::NeeMis, false, true);
    const TracedSamples weighted = traceAll(scene, embree, LightingStrategy::NeeMis, true, true);
    ASSERT_EQ(unweighted.samples.size(), weighted.samples.size());
    size_t lowered = 0;
    for (size_t i = 0; i < weighted.samples.size(); ++i) {
        const guiding::TrainingSample& a = unweighted.samples[i];
        const guiding::TrainingSample& b = weighted.samples[i];
        ASSERT_EQ(a.position, b.position);
        ASSERT_EQ(a.direction, b.direction);
        ASSERT_EQ(a.pdf, b.pdf);
        ASSERT_EQ(a.distance, b.distance);
        ASSERT_EQ(a.flags, b.flags);
        if ((a.flags & guiding::TrainingSampleFlags::DirectLight) == 0) {
            ASSERT_EQ(a.radiance, b.radiance) << "sample " << i << " has no direct light";
            continue;
        }
        // w_path <= 1: the MIS-weighted emission never exceeds the unweighted one.
        ASSERT_LE(b.radiance, a.radiance * (1.0f + 1e-5f) + 1e-7f) << "sample " << i;
        if (b.radiance < a.radiance * (1.0f - 1e-3f)) ++lowered;
    }
    EXPECT_GT(lowered, 0u) << "the area light is reachable by NEE: w_path < 1 somewhere";

    // Without NEE every emission is weighted 1: both trainings record the same samples.
    const TracedSamples bsdfA =
        traceAll(scene, embree, LightingStrategy::BsdfSamplingOnly, false, true);
    const TracedSamples bsdfB =
        traceAll(scene, embree, LightingStrategy::BsdfSamplingOnly, true, true);
    ASSERT_EQ(bsdfA.samples.size(), bsdfB.samples.size());
    for (size_t i = 0; i < bsdfA.samples.size(); ++i)
        ASSERT_EQ(bsdfA.samples[i].radiance, bsdfB.samples[i].radiance) << "sample " << i;
}

}  // namespace
}  // namespace pg::test
