// The light set's samplers against their densities: piecewise-constant tables, the envmap's
// importance sampling (pdf integrates to 1 over the sphere, matches the density lookup, the
// estimator of total power is right), Mitsuba's envmap orientation, spot falloff, selection
// by power, and area-light sample pdfs against the pdf MIS uses at emission hits.
#include <cmath>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "host/rng.h"
#include "host/sampling.h"
#include "host/lights/environment_map.h"
#include "host/lights/light_set.h"
#include "host/lights/piecewise_constant.h"
#include "render_test_scenes.h"

namespace pg::test {
namespace {

TEST(PiecewiseConstant, DiscreteProbabilitiesAreProportionalToWeights) {
    const PiecewiseConstant1D distribution({1.0f, 0.0f, 3.0f, 4.0f});
    EXPECT_FLOAT_EQ(distribution.integral(), 2.0f);
    EXPECT_FLOAT_EQ(distribution.discreteProbability(0), 0.125f);
    EXPECT_FLOAT_EQ(distribution.discreteProbability(1), 0.0f);
    EXPECT_FLOAT_EQ(distribution.discreteProbability(3), 0.5f);
    std::vector<int> counts(4, 0);
    const int n = 80000;
    for (int i = 0; i < n; ++i) {
        float probability = 0.0f;
        const int bin = distribution.sampleDiscrete((float(i) + 0.5f) / float(n), &probability);
        ++counts[size_t(bin)];
        EXPECT_EQ(probability, distribution.discreteProbability(bin));
    }
    EXPECT_EQ(counts[1], 0);  // a zero-weight bin is never chosen
    EXPECT_NEAR(double(counts[2]) / n, 0.375, 1e-3);
}

TEST(PiecewiseConstant, ContinuousSamplesHaveTheReportedDensity) {
    const PiecewiseConstant1D distribution({0.5f, 2.0f, 0.0f, 1.5f, 1.0f});
    for (int i = 0; i < 1000; ++i) {
        const float u = (float(i) + 0.37f) / 1000.0f;
        float density = 0.0f;
        int bin = -1;
        const float x = distribution.sampleContinuous(u, &density, &bin);
        EXPECT_GE(x, 0.0f);
        EXPECT_LT(x, 1.0f);
        EXPECT_EQ(density, distribution.pdf(x));
        EXPECT_EQ(bin, int(x * 5.0f));
    }
    EXPECT_THROW(PiecewiseConstant1D({1.0f, -1.0f}), std::invalid_argument);
    EXPECT_THROW(PiecewiseConstant1D({1.0f, NAN}), std::invalid_argument);
}

TEST(PiecewiseConstant, AllZeroWeightsFallBackToUniform) {
    const PiecewiseConstant1D distribution({0.0f, 0.0f});
    EXPECT_EQ(distribution.integral(), 0.0f);
    EXPECT_FLOAT_EQ(distribution.discreteProbability(1), 0.5f);
}

// A small lat-long image with structure: a bright spot, a gradient and a black band.
Image makeTestEnvironmentImage() {
    Image image;
    image.width = 32;
    image.height = 16;
    image.path = "test-envmap";
    image.rgb.resize(3 * 32 * 16);
    for (int y = 0; y < 16; ++y) {
        for (int x = 0; x < 32; ++x) {
            float value = 0.1f + 0.05f * float(x);
            if (y == 12) value = 0.0f;
            if (x == 5 && y == 4) value = 50.0f;
            float* p = &image.rgb[3 * size_t(y * 32 + x)];
            p[0] = value;
            p[1] = 0.5f * value;
            p[2] = 0.2f + 0.0f * value;
        }
    }
    return image;
}

glm::mat4 testRotation() {
    return glm::rotate(glm::mat4(1.0f), glm::radians(35.0f), glm::normalize(glm::vec3(1, 2, 0.5f)));
}

TEST(EnvironmentMap, PdfIntegratesToOneOverTheSphere) {
    const Image image = makeTestEnvironmentImage();
    const EnvironmentMap envmap(image, 2.0f, testRotation());
    // Midpoint rule over (theta, phi) in world space.
    const int thetaSteps = 400, phiSteps = 800;
    double integral = 0.0;
    for (int i = 0; i < thetaSteps; ++i) {
        const double theta = (i + 0.5) * M_PI / thetaSteps;
        for (int j = 0; j < phiSteps; ++j) {
            const double phi = (j + 0.5) * 2.0 * M_PI / phiSteps;
            const glm::vec3 d(float(std::sin(theta) * std::cos(phi)),
                              float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)));
            integral += envmap.pdf(d) * std::sin(theta) * (M_PI / thetaSteps) * (2.0 * M_PI / phiSteps);
        }
    }
    EXPECT_NEAR(integral, 1.0, 5e-3);
}

TEST(EnvironmentMap, SamplesAgreeWithPdfAndRadianceLookup) {
    const Image image = makeTestEnvironmentImage();
    const EnvironmentMap envmap(image, 2.0f, testRotation());
    const int n = 20000;
    Rgb powerEstimate(0.0f);
    int zeroPdfSamples = 0;
    for (int i = 0; i < n; ++i) {
        const SampleRng rng(5, uint32_t(i), 0);
        glm::vec3 direction;
        float pdf = 0.0f;
        const Rgb radiance = envmap.sample(rng.get2D(0), &direction, &pdf);
        // A sample within rounding of the border of a zero-weight row can land in that row
        // after the rotation's round trip: it then reports pdf 0 and the light drops it.
        if (pdf == 0.0f) {
            ++zeroPdfSamples;
            continue;
        }
        EXPECT_NEAR(glm::length(direction), 1.0f, 1e-5f);
        EXPECT_EQ(envmap.pdf(direction), pdf) << "sample " << i;
        const Rgb lookup = envmap.radiance(direction);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(lookup[c], radiance[c], 1e-3f * (1.0f + radiance[c]));
        powerEstimate += radiance / pdf;
    }
    EXPECT_LE(zeroPdfSamples, n / 1000);
    // E[L / pdf] = integral of L over the sphere = 4 pi * average radiance.
    const Rgb expected = 4.0f * kPi * envmap.averageRadiance();
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(powerEstimate[c] / float(n), expected[c], 0.03f * expected[c]);
}

TEST(EnvironmentMap, FollowsMitsubaOrientation) {
    // Mitsuba (envmap.cpp, uv_to_direction): local +y is the image's top row, u = 0 (the left
    // edge) looks along -z, u = 0.5 (the centre column) along +z, u = 0.25 along +x.
    EXPECT_NEAR(envmapUvToDirection({0.5f, 0.0f}).y, 1.0f, 1e-6f);
    EXPECT_NEAR(envmapUvToDirection({0.0f, 0.5f}).z, -1.0f, 1e-6f);
    EXPECT_NEAR(envmapUvToDirection({0.5f, 0.5f}).z, 1.0f, 1e-6f);
    EXPECT_NEAR(envmapUvToDirection({0.25f, 0.5f}).x, 1.0f, 1e-6f);
    EXPECT_NEAR(envmapDirectionToUv({0.0f, 0.0f, -1.0f}).x, 0.0f, 1e-6f);
    EXPECT_NEAR(envmapDirectionToUv({-1.0f, 0.0f, 0.0f}).x, 0.75f, 1e-6f);
    for (int i = 0; i < 100; ++i) {
        const glm::vec2 uv((float(i % 10) + 0.5f) / 10.0f, (float(i / 10) + 0.5f) / 10.0f);
        const glm::vec2 back = envmapDirectionToUv(envmapUvToDirection(uv));
        EXPECT_NEAR(back.x, uv.x, 1e-5f);
        EXPECT_NEAR(back.y, uv.y, 1e-5f);
    }
    // toWorld rotates the bright spot with it.
    const Image image = makeTestEnvironmentImage();
    const glm::mat4 rotation = testRotation();
    const EnvironmentMap envmap(image, 1.0f, rotation);
    const glm::vec3 spotLocal = envmapUvToDirection({(5.0f + 0.5f) / 32.0f, (4.0f + 0.5f) / 16.0f});
    const glm::vec3 spotWorld = glm::mat3(rotation) * spotLocal;
    EXPECT_NEAR(envmap.radiance(spotWorld).x, 50.0f, 1e-2f);
}

TEST(Lights, SpotFalloffFollowsMitsuba) {
    const float cutoff = glm::radians(20.0f), beam = glm::radians(10.0f);
    EXPECT_EQ(spotFalloff(1.0f, cutoff, beam), 1.0f);
    EXPECT_EQ(spotFalloff(std::cos(glm::radians(9.0f)), cutoff, beam), 1.0f);
    EXPECT_NEAR(spotFalloff(std::cos(glm::radians(15.0f)), cutoff, beam), 0.5f, 1e-4f);
    EXPECT_EQ(spotFalloff(std::cos(glm::radians(21.0f)), cutoff, beam), 0.0f);
}

TEST(Lights, SelectionIsProportionalToPowerAndAreaPdfsAgree) {
    Scene scene;
    const int32_t material = addDiffuseMaterial(scene, Rgb(0.5f));
    const int32_t small = addQuad(scene, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, material, "1x1");
    const int32_t large = addQuad(scene, {0, 0, 2}, {0, 2, 2}, {2, 2, 2}, {2, 0, 2}, material, "2x2");
    makeAreaLight(scene, small, Rgb(1.0f));
    makeAreaLight(scene, large, Rgb(1.0f), true);
    Emitter point;
    point.type = EmitterType::Point;
    point.radiance = Rgb(1.0f);
    point.position = glm::vec3(0.5f, 0.5f, 1.0f);
    scene.addEmitter(point);
    const LightSet lights(scene, glm::vec3(1.0f), 2.0f);
    ASSERT_EQ(lights.lights().size(), 3u);
    // Powers: pi * 1 * 1, pi * 4 * 2 (two-sided), 4 pi.
    EXPECT_NEAR(lights.selectionProbability(1) / lights.selectionProbability(0), 8.0, 1e-4);
    EXPECT_NEAR(lights.selectionProbability(2) / lights.selectionProbability(0), 4.0, 1e-4);

    const glm::vec3 reference(0.7f, 0.4f, 1.2f);
    int areaSamples = 0;
    for (int i = 0; i < 2000; ++i) {
        const SampleRng rng(3, uint32_t(i), 0);
        LightSample sample;
        if (!lights.sample(reference, rng.get1D(0), rng.get1D(1), rng.get2D(2), &sample)) continue;
        if (sample.isDelta) {
            EXPECT_FLOAT_EQ(sample.pdf, lights.selectionProbability(2));
            continue;
        }
        ++areaSamples;
        SurfaceInteraction onLight;
        onLight.position = sample.pointOnLight;
        onLight.geometricNormal = sample.lightNormal;
        EXPECT_NEAR(lights.areaPdf(sample.lightIndex, reference, onLight), sample.pdf, 1e-4f * sample.pdf);
    }
    EXPECT_GT(areaSamples, 1000);
}

TEST(Lights, AreaLightSamplingEstimatesIrradiance) {
    // Irradiance at the centre below a square light of radiance L at height h, side 2a:
    // E = 4 L * integral (solid-angle form), compared with a fine midpoint quadrature.
    Scene scene;
    const int32_t material = addDiffuseMaterial(scene, Rgb(0.5f));
    const float a = 0.5f, h = 1.0f;
    const int32_t mesh = addQuadFacing(scene, {-a, h, -a}, {a, h, -a}, {a, h, a}, {-a, h, a},
                                       {0, 0, 0}, material, "light");
    makeAreaLight(scene, mesh, Rgb(2.0f));
    const LightSet lights(scene, glm::vec3(0.0f), 2.0f);
    double estimate = 0.0;
    const int n = 40000;
    for (int i = 0; i < n; ++i) {
        const SampleRng rng(8, uint32_t(i), 0);
        LightSample sample;
        if (!lights.sample(glm::vec3(0.0f), rng.get1D(0), rng.get1D(1), rng.get2D(2), &sample)) continue;
        estimate += sample.value.x * std::max(sample.wi.y, 0.0f) / sample.pdf;
    }
    estimate /= n;
    double quadrature = 0.0;
    const int steps = 400;
    for (int i = 0; i < steps; ++i) {
        for (int j = 0; j < steps; ++j) {
            const double x = -a + (i + 0.5) * 2 * a / steps, z = -a + (j + 0.5) * 2 * a / steps;
            const double d2 = x * x + z * z + h * h;
            quadrature += 2.0 * h * h / (d2 * d2) * (2 * a / steps) * (2 * a / steps);
        }
    }
    EXPECT_NEAR(estimate, quadrature, 0.01 * quadrature);
}

Scene makeSphereLightScene(glm::vec3 center, float radius, bool analytic, bool twoSided = false) {
    Scene scene;
    addSphereLight(scene, center, radius, Rgb(3.0f), analytic, twoSided);
    return scene;
}

TEST(Lights, SphereLightsAreSampledBySolidAngleFromOutside) {
    // Irradiance at a point facing a sphere of radiance L: E = pi L sin^2(theta_max) exactly.
    // Cone sampling and area sampling of the triangles both estimate it; the cone with a small
    // fraction of the variance (no back-facing half, no 1 / cos).
    const glm::vec3 center(0.0f, 2.0f, 0.0f);
    const float radius = 0.25f;
    const double exact = kPi * 3.0 * (radius * radius) / (2.0 * 2.0);
    double mean[2] = {0, 0}, meanSquare[2] = {0, 0};
    const int n = 20000;
    for (int analytic = 0; analytic < 2; ++analytic) {
        const Scene scene = makeSphereLightScene(center, radius, analytic == 1);
        const LightSet lights(scene, glm::vec3(0.0f), 3.0f);
        for (int i = 0; i < n; ++i) {
            const SampleRng rng(9, uint32_t(i), 0);
            LightSample sample;
            if (!lights.sample(glm::vec3(0.0f), rng.get1D(0), rng.get1D(1), rng.get2D(2), &sample))
                continue;
            const double value = sample.value.x * std::max(sample.wi.y, 0.0f) / sample.pdf;
            mean[analytic] += value / n;
            meanSquare[analytic] += value * value / n;
            if (analytic == 1) {
                // The point lies on the analytic sphere, faces the reference, and MIS's density of
                // that direction (at any hit of the mesh) is the sample's.
                ASSERT_NEAR(glm::length(sample.pointOnLight.point - center), radius, 1e-5f);
                ASSERT_GT(glm::dot(sample.lightNormal, -sample.wi), 0.0f);
                SurfaceInteraction anyHit;
                anyHit.position.point = sample.pointOnLight.point;
                anyHit.geometricNormal = sample.lightNormal;
                ASSERT_FLOAT_EQ(lights.areaPdf(0, glm::vec3(0.0f), anyHit), sample.pdf);
            }
        }
    }
    const double variance[2] = {meanSquare[0] - mean[0] * mean[0], meanSquare[1] - mean[1] * mean[1]};
    for (int analytic = 0; analytic < 2; ++analytic) {
        // The triangles' area is 0.07 % below the sphere's: the area estimate is that much low.
        EXPECT_NEAR(mean[analytic], exact, 4.0 * std::sqrt(variance[analytic] / n) + 1e-3 * exact)
            << analytic;
    }
    std::printf("sphere light irradiance %.6f: cone %.6f (variance %.3g), area %.6f (variance %.3g)\n",
                exact, mean[1], variance[1], mean[0], variance[0]);
    EXPECT_LT(variance[1], 0.1 * variance[0]);
}

TEST(Lights, SphereLightsUseAreaSamplingFromInsideOrOnThem) {
    const glm::vec3 center(0.0f, 0.0f, 0.0f);
    // (Two-sided, so that its inside emits towards the references in it.)
    const Scene scene = makeSphereLightScene(center, 1.0f, true, true);
    const LightSet lights(scene, glm::vec3(0.0f), 3.0f);
    for (const glm::vec3 reference : {glm::vec3(0.0f), glm::vec3(0.5f, 0.0f, 0.0f), glm::vec3(0.0f, 1.0005f, 0.0f)}) {
        const SampleRng rng(3, 7, 0);
        LightSample sample;
        ASSERT_TRUE(lights.sample(reference, rng.get1D(0), rng.get1D(1), rng.get2D(2), &sample));
        // A point of the triangles (inside the analytic sphere), with the area density.
        EXPECT_LE(glm::length(sample.pointOnLight.point - center), 1.0f + 1e-6f);
        EXPECT_FALSE(pg_shared::pgSphereConeApplies(reference, center, 1.0f));
    }
    EXPECT_TRUE(pg_shared::pgSphereConeApplies(glm::vec3(0.0f, 1.01f, 0.0f), center, 1.0f));
}

TEST(Lights, SphereConeSamplesAreUniformInTheCone) {
    // The cone's directions against its constant density, also for a far, tiny sphere (the
    // small-angle regime where 1 - cos(theta_max) must not cancel).
    for (float distance : {1.5f, 4000.0f}) {
        const glm::vec3 center(0.3f, -0.2f, distance);
        const float radius = 1.0f;
        const glm::vec3 axis = glm::normalize(center);
        const float sin2 = radius * radius / glm::dot(center, center);
        const double oneMinusCosMax = double(sin2) / (1.0 + std::sqrt(1.0 - double(sin2)));
        EXPECT_NEAR(pg_shared::pgSphereConeOneMinusCos(sin2), oneMinusCosMax, 1e-6 * oneMinusCosMax);
        EXPECT_FLOAT_EQ(pg_shared::pgSphereConePdf(glm::vec3(0.0f), center, radius),
                        float(1.0 / (2.0 * kPi * oneMinusCosMax)));
        // Histogram of 1 - cos(angle to the axis) in 10 bins: uniform on [0, 1 - cos max].
        int bins[10] = {};
        const int n = 50000;
        for (int i = 0; i < n; ++i) {
            const SampleRng rng(4, uint32_t(i), 0);
            const pg_shared::SphereConeSample s =
                pg_shared::pgSampleSphereCone(glm::vec3(0.0f), center, radius, rng.get2D(0));
            const double oneMinusCos = 1.0 - double(glm::dot(glm::dvec3(s.direction), glm::dvec3(axis)));
            const int bin = std::min(9, int(10.0 * std::max(oneMinusCos, 0.0) / oneMinusCosMax));
            ++bins[bin];
            ASSERT_NEAR(glm::length(s.point.point - center), radius, 2e-6f * distance) << i;
            // The direction reaches the point.
            ASSERT_GT(glm::dot(s.direction, glm::normalize(s.point.point)), 1.0f - 1e-5f) << i;
        }
        if (distance < 10.0f) {  // (far away, float directions cannot resolve the cone's bins)
            for (int b = 0; b < 10; ++b) EXPECT_NEAR(bins[b], n / 10, 5.0 * std::sqrt(n / 10.0)) << b;
        }
    }
}

}  // namespace
}  // namespace pg::test
