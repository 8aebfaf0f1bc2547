// An acceptance grid of our own in the style of Mitsuba 3's render tests (issue #13): small
// Mitsuba 3 XML scenes, loaded by the project's loader and rendered on the CPU path, whose
// region means are compared with closed forms or with an independent numerical calculation:
//  - a grid of spheres of every lossless BSDF under a constant emitter and under an envmap of a
//    constant image (white furnace: everything renders the constant L, whatever the paths);
//  - a diffuse sphere of albedo rho alone under the constant: rho L on the sphere;
//  - a rough conductor sphere (F = 1) alone under the constant: L times its single-scattering
//    albedo, integrated here by quadrature; a grid of the lossy BSDFs never exceeds L;
//  - a diffuse plane under a point light (rho / pi I cos / d^2) and under a parallel rectangle
//    light (rho L times the point-to-rectangle form factor);
//  - a spot projecting a bitmap onto a diffuse plane (I T(uv) falloff cos / d^2);
//  - a mask of opacity alpha over an emitting floor: (1 - alpha) Lb + alpha rho Lsky;
//  - the envmap grid and the spot again on the Vulkan path (skipped without a device).
//  - the silhouette rings of specular spheres (dielectric, conductor, thindielectric), where
//    our tessellated spheres' interpolated normals send delta directions below the triangles.
// Every tolerance is kZ standard errors of the region mean, estimated from the render's
// variance layer (pixels are independent under the box filter), plus float32 rounding
// (kRoundingFloor) for renders whose paths all return the same value.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "render_test_scenes.h"
#include "scenes/io/image_io.h"
#include "scenes/mitsuba/mitsuba_loader.h"
#include "vulkan_availability.h"

namespace pg::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Standard errors allowed between a region mean and its expectation (two-sided 6e-5 each).
constexpr double kZ = 4.0;
// Relative float32 rounding of a radiance that took tens of bounces and a film sum: the only
// error of a render whose every path returns the expectation exactly (variance 0).
constexpr double kRoundingFloor = 1e-5;

// --- scenes -----------------------------------------------------------------------------------

// A Mitsuba 3 scene: an orthographic sensor at height `cameraHeight` looking down -z (image up
// = +y, image right = +x) whose film spans x in [-halfWidth, halfWidth] (and y by the aspect),
// a box filter (one pixel per sample), unbounded path depth, and `body`.
std::string mitsubaScene(int width, int height, float halfWidth, float cameraHeight,
                         const std::string& body) {
    char sensor[1024];
    std::snprintf(sensor, sizeof sensor, R"(<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="-1"/></integrator>
  <sensor type="orthographic">
    <transform name="to_world">
      <scale value="%g"/><lookat origin="0, 0, %g" target="0, 0, 0" up="0, 1, 0"/>
    </transform>
    <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
    <film type="hdrfilm">
      <integer name="width" value="%d"/><integer name="height" value="%d"/>
      <rfilter type="box"/>
    </film>
  </sensor>
)",
                  double(halfWidth), double(cameraHeight), width, height);
    return std::string(sensor) + body + "\n</scene>\n";
}

// Film position (pixels, x right, y down) -> the world point (x, y) it looks at.
struct FilmToWorld {
    int width, height;
    float halfWidth;
    glm::dvec2 operator()(double fx, double fy) const {
        const double halfHeight = double(halfWidth) * height / width;
        return {halfWidth * (2.0 * fx / width - 1.0), halfHeight * (1.0 - 2.0 * fy / height)};
    }
};

// A small folder for the images a scene reads, removed at the end.
class ImageFolder {
public:
    ImageFolder() {
        path_ = std::filesystem::temp_directory_path() /
                ("pg_acceptance_" + std::to_string(::getpid()));
        std::filesystem::create_directories(path_);
    }
    ~ImageFolder() {
        std::error_code ignored;
        std::filesystem::remove_all(path_, ignored);
    }
    std::string writeExr(const std::string& name, int width, int height, std::vector<float> rgb) {
        Image image;
        image.width = width;
        image.height = height;
        image.rgb = std::move(rgb);
        const std::string file = (path_ / name).string();
        pg::writeExr(file, image);
        return file;
    }

private:
    std::filesystem::path path_;
};

RenderResult renderXml(const std::string& xml, int spp, uint64_t seed,
                       RenderBackendKind backend = RenderBackendKind::Cpu) {
    const Scene scene = loadMitsubaSceneFromString(xml, "acceptance.xml");
    RenderOptions options;
    options.computeVariance = true;
    options.backend = backend;
    RenderResult result = renderWith(scene, spp, 2, seed, options);
    EXPECT_TRUE(allFinite(result.color.rgb));
    EXPECT_EQ(result.stats.nonFiniteSamples, 0u);
    return result;
}

const char* backendLabel(RenderBackendKind backend) {
    return backend == RenderBackendKind::Vulkan ? "vulkan " : "";
}

// --- statistics -------------------------------------------------------------------------------

// A pixel rectangle [x0, x1) x [y0, y1) of the film.
struct Region {
    int x0, y0, x1, y1;
};

// Mean of channel `channel` over a region and its standard error (independent pixels).
MeanWithError regionMean(const RenderResult& result, const Region& region, int channel) {
    const int width = result.color.width;
    MeanWithError out;
    double variance = 0.0;
    int count = 0;
    for (int y = region.y0; y < region.y1; ++y) {
        for (int x = region.x0; x < region.x1; ++x) {
            const size_t i = 3 * (size_t(y) * size_t(width) + size_t(x)) + size_t(channel);
            out.mean += result.color.rgb[i];
            variance += result.variance[i];
            ++count;
        }
    }
    out.mean /= count;
    out.standardError = std::sqrt(variance) / count;
    return out;
}

// The box-filtered expectation of a region: `radiance` (world x, y -> expected value) averaged
// over an n x n midpoint sub-grid of every pixel.
double regionExpectation(const FilmToWorld& film, const Region& region,
                         const std::function<double(glm::dvec2)>& radiance, int n = 8) {
    double sum = 0.0;
    for (int y = region.y0; y < region.y1; ++y)
        for (int x = region.x0; x < region.x1; ++x)
            for (int sy = 0; sy < n; ++sy)
                for (int sx = 0; sx < n; ++sx)
                    sum += radiance(film(x + (sx + 0.5) / n, y + (sy + 0.5) / n));
    return sum / (double(n) * n * (region.x1 - region.x0) * (region.y1 - region.y0));
}

// Expects |measured - expected| <= kZ SE + rounding (+ `systematic`, a bound on a known model
// difference), and prints the ratio for the acceptance report.
void expectMatches(const MeanWithError& measured, double expected, const std::string& what,
                   double systematic = 0.0) {
    const double tolerance =
        kZ * measured.standardError + kRoundingFloor * std::abs(expected) + systematic;
    std::printf("[ accept   ] %-44s rendered/expected = %.5f +- %.5f (expected %.5g)\n",
                what.c_str(), measured.mean / expected, measured.standardError / expected,
                expected);
    EXPECT_NEAR(measured.mean, expected, tolerance)
        << what << ": " << (measured.mean - expected) / std::max(measured.standardError, 1e-30)
        << " standard errors off";
}

// --- the white furnace: spheres under a constant environment ----------------------------------

// Sphere i of a 3 x 2 grid (radius 0.4, centres 1 apart) on a 48 x 32 film spanning x in
// [-1.5, 1.5] and y in [-1, 1] (16 pixels per unit): the 8 x 8 pixels around each centre lie on
// its sphere, and the film's top row (y > 0.9375) on none.
constexpr int kGridWidth = 48, kGridHeight = 32;
constexpr float kGridHalfWidth = 1.5f;

std::string gridSpheres(const std::vector<std::string>& bsdfs) {
    std::string body;
    for (size_t i = 0; i < bsdfs.size(); ++i) {
        const int column = int(i % 3), row = int(i / 3);
        char centre[128];
        std::snprintf(centre, sizeof centre, "%g, %g, 0", -1.0 + column, 0.5 - row);
        body += "  <shape type=\"sphere\"><point name=\"center\" value=\"" + std::string(centre) +
                "\"/><float name=\"radius\" value=\"0.4\"/>\n    " + bsdfs[i] + "\n  </shape>\n";
    }
    return body;
}

Region gridSphereCentre(size_t i) {
    const int x = 16 * int(i % 3) + 4, y = 16 * int(i / 3) + 4;
    return {x, y, x + 8, y + 8};
}

// Every BSDF that loses no energy (albedo 1 in every direction): a scene of only these under a
// constant environment L has radiance L everywhere, interreflections between spheres included.
struct NamedBsdf {
    const char* name;
    const char* xml;
};
const std::vector<NamedBsdf> kLosslessBsdfs = {
    {"diffuse (reflectance 1)",
     R"(<bsdf type="diffuse"><rgb name="reflectance" value="1"/></bsdf>)"},
    {"conductor (none)", R"(<bsdf type="conductor"><string name="material" value="none"/></bsdf>)"},
    {"dielectric (1.5)",
     R"(<bsdf type="dielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf>)"},
    {"thindielectric (1.5)",
     R"(<bsdf type="thindielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf>)"},
    // Lossless when the coating's internal diffuse reflectance is exact; see plasticSystematic.
    {"plastic (white, 1.5)",
     R"(<bsdf type="plastic"><rgb name="diffuse_reflectance" value="1"/><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf>)"},
    {"difftrans (transmittance 1)",
     R"(<bsdf type="difftrans"><rgb name="transmittance" value="1"/></bsdf>)"},
};

// Exact hemispherical (cosine-weighted) average of the unpolarised dielectric Fresnel
// reflectance from the less dense side: 2 int_0^1 F(mu) mu dmu.
double fresnelDielectric(double cosI, double eta) {
    const double sin2T = (1.0 - cosI * cosI) / (eta * eta);
    if (sin2T >= 1.0) return 1.0;
    const double cosT = std::sqrt(1.0 - sin2T);
    const double rs = (cosI - eta * cosT) / (cosI + eta * cosT);
    const double rp = (eta * cosI - cosT) / (eta * cosI + cosT);
    return 0.5 * (rs * rs + rp * rp);
}
double exactDiffuseFresnel(double eta) {
    const int n = 20000;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        const double mu = (i + 0.5) / n;
        sum += fresnelDielectric(mu, eta) * mu;
    }
    return 2.0 * sum / n;
}

// Mitsuba's plastic divides the base albedo by 1 - Fdr_int, Fdr_int from d'Eon and Irving's
// fit of the diffuse Fresnel reflectance, while light leaves the coating with the exact
// 1 - Fdr: the white plastic's albedo is F + (1 - F) (1 - Fdr_exact) / (1 - Fdr_fit), a
// relative difference of at most |1 - (1 - Fdr_exact) / (1 - Fdr_fit)| from 1 (4e-6 at 1.5).
double plasticSystematic(double eta) {
    const double inv = 1.0 / eta;
    const double fit = 0.919317 - 3.4793 * inv + 6.75335 * inv * inv - 7.80989 * std::pow(inv, 3) +
                       4.98554 * std::pow(inv, 4) - 1.36881 * std::pow(inv, 5);
    return std::abs(1.0 - (1.0 - exactDiffuseFresnel(eta)) / (1.0 - fit));
}

void expectLosslessGridRendersTheConstant(const std::string& emitter, double radiance,
                                          const std::string& label,
                                          RenderBackendKind backend = RenderBackendKind::Cpu) {
    std::vector<std::string> bsdfs;
    for (const NamedBsdf& bsdf : kLosslessBsdfs) bsdfs.push_back(bsdf.xml);
    const RenderResult result = renderXml(
        mitsubaScene(kGridWidth, kGridHeight, kGridHalfWidth, 5.0f, gridSpheres(bsdfs) + emitter),
        backend == RenderBackendKind::Vulkan ? 128 : 512, 11, backend);
    const double plastic = plasticSystematic(1.5);
    std::printf("[ accept   ] white plastic's fit-versus-exact Fdr bound: %.2e (relative)\n",
                plastic);
    for (size_t i = 0; i < kLosslessBsdfs.size(); ++i) {
        // The white plastic's systematic bound, scaled by L, covers the neighbours it lights.
        expectMatches(regionMean(result, gridSphereCentre(i), 0), radiance,
                      label + ": " + kLosslessBsdfs[i].name, plastic * radiance);
    }
    // The film's top row sees the emitter directly (the silhouettes: see
    // SilhouettesOfSpecularSpheresKeepTheConstant).
    expectMatches(regionMean(result, {0, 0, kGridWidth, 1}, 0), radiance, label + ": background");
}

TEST(AcceptanceGrid, LosslessSpheresUnderAConstantEmitterRenderTheConstant) {
    expectLosslessGridRendersTheConstant(
        R"(<emitter type="constant"><rgb name="radiance" value="0.75"/></emitter>)", 0.75,
        "constant");
}

// An envmap of a constant image c with scale s is the constant emitter c s.
void expectLosslessGridUnderAConstantEnvmap(RenderBackendKind backend) {
    ImageFolder folder;
    const std::string file =
        folder.writeExr("constant.exr", 16, 8, std::vector<float>(3 * 16 * 8, 0.5f));
    expectLosslessGridRendersTheConstant(
        "<emitter type=\"envmap\"><string name=\"filename\" value=\"" + file +
            "\"/><float name=\"scale\" value=\"3\"/></emitter>",
        1.5, std::string(backendLabel(backend)) + "envmap", backend);
}

TEST(AcceptanceGrid, LosslessSpheresUnderAConstantEnvmapRenderTheConstant) {
    expectLosslessGridUnderAConstantEnvmap(RenderBackendKind::Cpu);
}

// The closed form L holds for Mitsuba's analytic sphere; ours is a mesh (96 x 192 quads) with
// interpolated shading normals, and near the silhouette a mirror (or refraction) about the
// shading normal can point below the flat triangle: on the equator's facets, seen from the
// pole, wherever wo . n_s < (wo . n_g) / (2 n_s . n_g), the bottom quarter of the facet. The
// path tracers used to end such paths (the side rule that keeps light from passing through
// surfaces with bent normals), and this ring rendered 0.99892 +- 0.00004 L for each of the
// three delta BSDFs at 4096 spp (27 standard errors low; all of it those rejected reflections).
// They now mirror a delta direction across the triangle's plane onto the side its lobe belongs
// to, so every path keeps the BSDF's weight 1 and escapes: the ring is L up to float rounding
// (its standard error is ~0, the tolerance kRoundingFloor). At this test's 512 spp the old
// behaviour fails it by ~10 of its standard errors.
TEST(AcceptanceGrid, SilhouettesOfSpecularSpheresKeepTheConstant) {
    const char* bsdfs[][2] = {
        {"dielectric",
         R"(<bsdf type="dielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf>)"},
        {"conductor",
         R"(<bsdf type="conductor"><string name="material" value="none"/></bsdf>)"},
        {"thindielectric",
         R"(<bsdf type="thindielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf>)"},
    };
    for (const auto& bsdf : bsdfs) {
        const RenderResult result = renderXml(
            mitsubaScene(32, 32, 1.0f, 5.0f,
                         std::string(R"(<shape type="sphere"><float name="radius" value="0.9"/>)") +
                             bsdf[1] + R"(</shape>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>)"),
            512, 15);
        // The pixels whose centre lies within 0.06 of the silhouette (r = 0.9): background or
        // sphere, L either way.
        const FilmToWorld film{32, 32, 1.0f};
        MeanWithError ring;
        double variance = 0.0;
        int count = 0;
        for (int y = 0; y < 32; ++y) {
            for (int x = 0; x < 32; ++x) {
                if (std::abs(glm::length(film(x + 0.5, y + 0.5)) - 0.9) > 0.06) continue;
                const size_t i = 3 * size_t(y * 32 + x);
                ring.mean += result.color.rgb[i];
                variance += result.variance[i];
                ++count;
            }
        }
        ring.mean /= count;
        ring.standardError = std::sqrt(variance) / count;
        expectMatches(ring, 1.0, std::string(bsdf[0]) + " sphere silhouette ring");
    }
}

// A diffuse sphere alone under L: it sees only the environment, so every pixel on it is rho L
// (per channel), and the background is L.
TEST(AcceptanceGrid, DiffuseSphereUnderAConstantEmitterRendersAlbedoTimesRadiance) {
    const double albedo[3] = {0.2, 0.5, 0.8}, sky[3] = {1.0, 2.0, 0.5};
    const RenderResult result = renderXml(mitsubaScene(32, 32, 1.0f, 5.0f, R"(
  <shape type="sphere"><float name="radius" value="0.9"/>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.5, 0.8"/></bsdf>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="1, 2, 0.5"/></emitter>)"),
                                          256, 12);
    // Pixels within 0.5 of the centre lie on the sphere; the corners (r > 1.27) do not.
    for (int c = 0; c < 3; ++c) {
        expectMatches(regionMean(result, {8, 8, 24, 24}, c), albedo[c] * sky[c],
                      "diffuse sphere, channel " + std::to_string(c));
        expectMatches(regionMean(result, {0, 0, 2, 2}, c), sky[c],
                      "background, channel " + std::to_string(c));
    }
}

// Single-scattering albedo of an isotropic GGX conductor with F = 1 seen from cos(theta_o) =
// muO: int D(h) G(o, i) (o . h) / muO dw_h over the half vectors whose mirror direction i is
// above the surface, with Mitsuba 3's separable G = G1(o) G1(i) (the project's), or the
// height-correlated G2 = 1 / (1 + Lambda(o) + Lambda(i)) of pbrt-v4 when `heightCorrelated`.
// Midpoint quadrature in theta_h (D's width ~ alpha is resolved by > 100 steps) and phi_h.
double ggxAlbedo(double muO, double alpha, bool heightCorrelated) {
    const double a2 = alpha * alpha;
    auto lambda = [&](double cosTheta) {
        const double tan2 = std::max(0.0, 1.0 - cosTheta * cosTheta) / (cosTheta * cosTheta);
        return 0.5 * (std::sqrt(1.0 + a2 * tan2) - 1.0);
    };
    const glm::dvec3 o(std::sqrt(std::max(0.0, 1.0 - muO * muO)), 0.0, muO);
    const double lambdaO = lambda(muO);
    const int thetaSteps = 600, phiSteps = 256;
    double sum = 0.0;
    for (int t = 0; t < thetaSteps; ++t) {
        const double theta = (t + 0.5) / thetaSteps * 0.5 * kPi;
        const double cosH = std::cos(theta), sinH = std::sin(theta);
        const double denominator = (a2 - 1.0) * cosH * cosH + 1.0;
        const double distribution = a2 / (kPi * denominator * denominator);
        for (int p = 0; p < phiSteps; ++p) {
            const double phi = (p + 0.5) / phiSteps * 2.0 * kPi;
            const glm::dvec3 h(sinH * std::cos(phi), sinH * std::sin(phi), cosH);
            const double oDotH = glm::dot(o, h);
            if (oDotH <= 0.0) continue;
            const glm::dvec3 i = 2.0 * oDotH * h - o;
            if (i.z <= 0.0) continue;
            const double lambdaI = lambda(i.z);
            const double g = heightCorrelated ? 1.0 / (1.0 + lambdaO + lambdaI)
                                              : 1.0 / ((1.0 + lambdaO) * (1.0 + lambdaI));
            sum += distribution * g * oDotH / muO * sinH;
        }
    }
    return sum * (0.5 * kPi / thetaSteps) * (2.0 * kPi / phiSteps);
}

// A rough conductor sphere (GGX, alpha 0.3, material none: F = 1) alone under L renders
// L A(cos theta_o) on it: the energy its single-scattering microfacet model keeps. The project
// uses Mitsuba 3's separable Smith G1 G1, which keeps less than pbrt-v4's height-correlated G2;
// both are computed, the render is held to the first and the second is reported.
TEST(AcceptanceGrid, RoughConductorSphereKeepsItsSingleScatteringAlbedo) {
    const double alpha = 0.3, sky = 1.0;
    const int size = 32;
    const float halfWidth = 1.0f, radius = 0.9f;
    const RenderResult result = renderXml(mitsubaScene(size, size, halfWidth, 5.0f, R"(
  <shape type="sphere"><float name="radius" value="0.9"/>
    <bsdf type="roughconductor"><string name="material" value="none"/>
      <string name="distribution" value="ggx"/><float name="alpha" value="0.3"/></bsdf>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>)"),
                                          512, 13);
    // A(mu) tabulated on [0, 1] (smooth: linear interpolation is exact to ~1e-5).
    const int tableSize = 129;
    std::vector<double> separable(tableSize), correlated(tableSize);
    for (int i = 0; i < tableSize; ++i) {
        const double mu = std::max(1e-3, double(i) / (tableSize - 1));
        correlated[size_t(i)] = ggxAlbedo(mu, alpha, true);
        separable[size_t(i)] = ggxAlbedo(mu, alpha, false);
    }
    auto albedoAt = [&](const std::vector<double>& table, glm::dvec2 p) {
        const double r2 = glm::dot(p, p) / (radius * radius);
        const double mu = std::sqrt(std::max(0.0, 1.0 - r2)) * (tableSize - 1);
        const int i = std::min(tableSize - 2, int(mu));
        return sky * (table[size_t(i)] + (mu - i) * (table[size_t(i + 1)] - table[size_t(i)]));
    };
    const FilmToWorld film{size, size, halfWidth};
    // The centre (near-normal view) and the pixels out to r = 0.8 (cos theta_o 0.47).
    for (const Region& region : {Region{12, 12, 20, 20}, Region{7, 7, 25, 25}}) {
        const double expected =
            regionExpectation(film, region, [&](glm::dvec2 p) { return albedoAt(separable, p); });
        const double pbrt =
            regionExpectation(film, region, [&](glm::dvec2 p) { return albedoAt(correlated, p); });
        const MeanWithError measured = regionMean(result, region, 0);
        const std::string name =
            "roughconductor region " + std::to_string(region.x1 - region.x0) + "^2";
        expectMatches(measured, expected, name);
        std::printf("[ accept   ] %-44s rendered/(pbrt-v4 height-correlated G2) = %.5f\n",
                    name.c_str(), measured.mean / pbrt);
    }
}

// The lossy BSDFs (single-scattering microfacet models, Phong's and Ward's lobes, a coloured
// conductor) in one grid under L: no radiance anywhere exceeds L, since every BSDF's albedo is
// <= 1 (a sampling weight or a normalisation that creates energy breaks it), and none is black.
TEST(AcceptanceGrid, LossySpheresNeverExceedTheConstant) {
    const std::vector<NamedBsdf> lossy = {
        {"roughconductor (none, beckmann 0.2)",
         R"(<bsdf type="roughconductor"><string name="material" value="none"/><float name="alpha" value="0.2"/></bsdf>)"},
        {"roughdielectric (ggx 0.3)",
         R"(<bsdf type="roughdielectric"><string name="distribution" value="ggx"/><float name="alpha" value="0.3"/><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf>)"},
        {"roughplastic (white, ggx 0.3)",
         R"(<bsdf type="roughplastic"><string name="distribution" value="ggx"/><float name="alpha" value="0.3"/><rgb name="diffuse_reflectance" value="1"/><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf>)"},
        {"phong (0.5 + 0.5, exponent 20)",
         R"(<bsdf type="phong"><rgb name="diffuse_reflectance" value="0.5"/><rgb name="specular_reflectance" value="0.5"/><float name="exponent" value="20"/></bsdf>)"},
        {"ward (0.5 + 0.5, 0.2)",
         R"(<bsdf type="ward"><rgb name="diffuse_reflectance" value="0.5"/><rgb name="specular_reflectance" value="0.5"/><float name="alpha_u" value="0.2"/><float name="alpha_v" value="0.2"/></bsdf>)"},
        {"conductor (Au)", R"(<bsdf type="conductor"><string name="material" value="Au"/></bsdf>)"},
    };
    std::vector<std::string> bsdfs;
    for (const NamedBsdf& bsdf : lossy) bsdfs.push_back(bsdf.xml);
    const double sky = 1.0;
    const RenderResult result = renderXml(
        mitsubaScene(kGridWidth, kGridHeight, kGridHalfWidth, 5.0f,
                     gridSpheres(bsdfs) +
                         R"(<emitter type="constant"><rgb name="radiance" value="1"/></emitter>)"),
        32, 14);
    for (size_t i = 0; i < lossy.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            const MeanWithError m = regionMean(result, gridSphereCentre(i), c);
            if (c == 0)
                std::printf("[ accept   ] %-44s rendered/L = %.5f +- %.5f (bound <= 1)\n",
                            lossy[i].name, m.mean / sky, m.standardError / sky);
            EXPECT_LE(m.mean, sky * (1.0 + kRoundingFloor) + kZ * m.standardError)
                << lossy[i].name << " channel " << c;
            EXPECT_GT(m.mean, 0.0) << lossy[i].name << " channel " << c;
        }
    }
}

// --- a diffuse plane under a point light and an area light -------------------------------------

// A 4 x 4 grid of 8 x 8 pixel regions covering a 32 x 32 film.
std::vector<Region> blocks(int size, int block) {
    std::vector<Region> regions;
    for (int y = 0; y < size; y += block)
        for (int x = 0; x < size; x += block) regions.push_back({x, y, x + block, y + block});
    return regions;
}

constexpr const char* kDiffuseFloor = R"(
  <shape type="rectangle"><transform name="to_world"><scale value="10"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.5, 0.3"/></bsdf>
  </shape>)";
constexpr double kFloorAlbedo[3] = {0.8, 0.5, 0.3};

// Point light of intensity I at height h over the floor z = 0: L = rho / pi I h / d^3.
TEST(AcceptanceGrid, DiffusePlaneUnderAPointLightFollowsTheInverseSquareCosineLaw) {
    const double intensity = 5.0, height = 1.0;
    const int size = 32;
    const float halfWidth = 1.5f;
    const RenderResult result =
        renderXml(mitsubaScene(size, size, halfWidth, 3.0f, std::string(kDiffuseFloor) + R"(
  <emitter type="point"><point name="position" value="0, 0, 1"/><rgb name="intensity" value="5"/></emitter>)"),
                  256, 21);
    const FilmToWorld film{size, size, halfWidth};
    auto irradiance = [&](glm::dvec2 p) {
        const double d2 = glm::dot(p, p) + height * height;
        return intensity * height / (d2 * std::sqrt(d2));
    };
    for (const Region& region : blocks(size, 8)) {
        const double e = regionExpectation(film, region, irradiance);
        for (int c = 0; c < 3; ++c) {
            if (c == 0 || region.x0 == region.y0)
                expectMatches(regionMean(result, region, c), kFloorAlbedo[c] / kPi * e,
                              "point light, block " + std::to_string(region.x0 / 8) + "," +
                                  std::to_string(region.y0 / 8) + " channel " + std::to_string(c));
        }
    }
    const double whole = regionExpectation(film, {0, 0, size, size}, irradiance);
    for (int c = 0; c < 3; ++c)
        expectMatches(regionMean(result, {0, 0, size, size}, c), kFloorAlbedo[c] / kPi * whole,
                      "point light, whole image, channel " + std::to_string(c));
}

// Form factor from a point to the rectangle [x1, x2] x [y1, y2] of a parallel plane at height h
// above it (the point at the origin), the sum of the signed corner rectangles:
// G(X, Y) = (X / a atan(Y / a) + Y / b atan(X / b)) / 2 pi, a = sqrt(X^2 + h^2), b = sqrt(Y^2 +
// h^2).
double parallelRectangleFormFactor(double x1, double x2, double y1, double y2, double h) {
    auto corner = [h](double x, double y) {
        const double a = std::sqrt(x * x + h * h), b = std::sqrt(y * y + h * h);
        return (x / a * std::atan(y / a) + y / b * std::atan(x / b)) / (2.0 * kPi);
    };
    return corner(x2, y2) - corner(x1, y2) - corner(x2, y1) + corner(x1, y1);
}

// A square light [-0.5, 0.5]^2 of radiance Le at height 1 facing the floor, seen from a camera
// between them: L = rho Le F(point -> rectangle).
TEST(AcceptanceGrid, DiffusePlaneUnderARectangleLightFollowsTheFormFactor) {
    const double emitted = 4.0, height = 1.0, half = 0.5;
    const int size = 32;
    const float halfWidth = 1.5f;
    const RenderResult result =
        renderXml(mitsubaScene(size, size, halfWidth, 0.5f, std::string(kDiffuseFloor) + R"(
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.5"/><rotate x="1" angle="180"/><translate z="1"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
    <emitter type="area"><rgb name="radiance" value="4"/></emitter>
  </shape>)"),
                  1024, 22);
    const FilmToWorld film{size, size, halfWidth};
    auto formFactor = [&](glm::dvec2 p) {
        return parallelRectangleFormFactor(-half - p.x, half - p.x, -half - p.y, half - p.y,
                                           height);
    };
    for (const Region& region : blocks(size, 8)) {
        const double f = regionExpectation(film, region, formFactor);
        for (int c = 0; c < 3; ++c) {
            if (c == 0 || region.x0 == region.y0)
                expectMatches(regionMean(result, region, c), kFloorAlbedo[c] * emitted * f,
                              "area light, block " + std::to_string(region.x0 / 8) + "," +
                                  std::to_string(region.y0 / 8) + " channel " + std::to_string(c));
        }
    }
    const double whole = regionExpectation(film, {0, 0, size, size}, formFactor);
    for (int c = 0; c < 3; ++c)
        expectMatches(regionMean(result, {0, 0, size, size}, c), kFloorAlbedo[c] * emitted * whole,
                      "area light, whole image, channel " + std::to_string(c));
}

// --- a spot with a texture ----------------------------------------------------------------------

// A spot at height h looking down (lookat up +y: its frame's +x is world -x, +y is world +y)
// projects a 2 x 2 bitmap (rows top to bottom: red, green / blue, white; nearest texels) at
// uv = 0.5 + 0.5 (x, y) / (z tan(cutoff)) in its frame, v = 0 the top row; the floor shows
// rho / pi I T(uv) falloff(theta) h / d^3, the falloff 1 inside the beam width and linear in
// angle to 0 at the cutoff (Mitsuba's spot). Regions around the four texels' centres reach into
// the falloff; the film's corners are outside the cutoff.
void expectSpotProjectsItsTexture(RenderBackendKind backend) {
    ImageFolder folder;
    const std::string file =
        folder.writeExr("corners.exr", 2, 2, {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1});
    const double intensity = 8.0, height = 1.5;
    const double cutoff = 45.0 * kPi / 180.0, beamWidth = 30.0 * kPi / 180.0;
    const int size = 32;
    const float halfWidth = 1.6f;
    const RenderResult result = renderXml(
        mitsubaScene(size, size, halfWidth, 3.0f,
                     std::string(kDiffuseFloor) + R"(
  <emitter type="spot">
    <transform name="to_world"><lookat origin="0, 0, 1.5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <rgb name="intensity" value="8"/>
    <float name="cutoff_angle" value="45"/><float name="beam_width" value="30"/>
    <texture type="bitmap" name="texture"><string name="filename" value=")" +
                         file + R"("/><string name="filter_type" value="nearest"/></texture>
  </emitter>)"),
        1024, 23, backend);
    const double texels[2][2][3] = {{{1, 0, 0}, {0, 1, 0}},
                                    {{0, 0, 1}, {1, 1, 1}}};  // [row][column]
    auto radiance = [&](glm::dvec2 p, int channel) {
        const glm::dvec3 local(-p.x, p.y, height);  // the light's frame
        const double cosTheta = local.z / glm::length(local);
        const double angle = std::acos(cosTheta);
        const double falloff = angle <= beamWidth ? 1.0
                               : angle >= cutoff  ? 0.0
                                                  : (cutoff - angle) / (cutoff - beamWidth);
        const double u = 0.5 + 0.5 * local.x / (local.z * std::tan(cutoff));
        const double v = 0.5 + 0.5 * local.y / (local.z * std::tan(cutoff));
        if (falloff == 0.0) return 0.0;
        const int column = u < 0.5 ? 0 : 1, row = v < 0.5 ? 0 : 1;
        const double d2 = glm::dot(local, local);
        return kFloorAlbedo[channel] / kPi * intensity * texels[row][column][channel] * falloff *
               height / (d2 * std::sqrt(d2));
    };
    const FilmToWorld film{size, size, halfWidth};
    // Texel centres at |x| = |y| = h tan(cutoff) / 2 = 0.75 (pixels 10 per unit): 5 x 5 pixels
    // around them, and the film's corners (theta > 53 deg).
    const char* names[4] = {"top left (world -x, +y)", "top right", "bottom left", "bottom right"};
    int k = 0;
    for (int y0 : {6, 21}) {
        for (int x0 : {6, 21}) {
            const Region region{x0, y0, x0 + 5, y0 + 5};
            for (int c = 0; c < 3; ++c) {
                const double expected =
                    regionExpectation(film, region, [&](glm::dvec2 p) { return radiance(p, c); });
                const MeanWithError measured = regionMean(result, region, c);
                if (expected == 0.0) {
                    EXPECT_EQ(measured.mean, 0.0) << names[k] << " channel " << c;
                } else {
                    expectMatches(measured, expected,
                                  std::string(backendLabel(backend)) + "spot " + names[k] + " ch " +
                                      std::to_string(c));
                }
            }
            ++k;
        }
    }
    for (const Region& corner : {Region{0, 0, 2, 2}, Region{30, 30, 32, 32}})
        for (int c = 0; c < 3; ++c) EXPECT_EQ(regionMean(result, corner, c).mean, 0.0);
}

TEST(AcceptanceGrid, SpotProjectsItsTextureWithTheFalloff) {
    expectSpotProjectsItsTexture(RenderBackendKind::Cpu);
}

// --- a mask over a known background -------------------------------------------------------------

// A diffuse quad of albedo rho with opacity alpha at z = 1 under a constant sky Ls, over a black
// floor at z = 0 emitting Lb upwards, seen from above: the quad (lit by the sky alone) shows
// rho Ls where it is opaque and the floor's Lb where the mask lets the camera ray through.
TEST(AcceptanceGrid, MaskBlendsTheSurfaceOverTheBackground) {
    const double alpha = 0.3, albedo[3] = {0.8, 0.5, 0.2}, sky[3] = {1.5, 1.0, 0.5},
                 floor[3] = {0.2, 0.6, 1.0};
    const RenderResult result = renderXml(mitsubaScene(32, 32, 1.0f, 3.0f, R"(
  <shape type="rectangle"><transform name="to_world"><scale value="3"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
    <emitter type="area"><rgb name="radiance" value="0.2, 0.6, 1"/></emitter>
  </shape>
  <shape type="rectangle"><transform name="to_world"><scale value="2"/><translate z="1"/></transform>
    <bsdf type="mask"><float name="opacity" value="0.3"/>
      <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.5, 0.2"/></bsdf>
    </bsdf>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="1.5, 1, 0.5"/></emitter>)"),
                                          512, 31);
    for (int c = 0; c < 3; ++c) {
        expectMatches(regionMean(result, {0, 0, 32, 32}, c),
                      (1.0 - alpha) * floor[c] + alpha * albedo[c] * sky[c],
                      "mask 0.3, channel " + std::to_string(c));
    }
}

// --- the same on the Vulkan path (lavapipe where there is no GPU) --------------------------------
// Two of the scenes, for the device's envmap sampling, BSDFs and projected spot textures
// (each costs ~5 s of pipeline set-up on lavapipe, so not the whole grid).

TEST(AcceptanceGridVulkan, LosslessSpheresUnderAConstantEnvmapRenderTheConstant) {
    PG_SKIP_WITHOUT_VULKAN();
    expectLosslessGridUnderAConstantEnvmap(RenderBackendKind::Vulkan);
}

TEST(AcceptanceGridVulkan, SpotProjectsItsTextureWithTheFalloff) {
    PG_SKIP_WITHOUT_VULKAN();
    expectSpotProjectsItsTexture(RenderBackendKind::Vulkan);
}

}  // namespace
}  // namespace pg::test
