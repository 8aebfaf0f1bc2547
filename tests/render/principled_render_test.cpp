// Mitsuba 3's principled bsdf rendered: with metallic 1 and a white base_color its Fresnel is 1
// (Schlick of R0 = 1), so it is Mitsuba's GGX roughconductor 'none' of alpha roughness^2 and
// must render that image (same sampling: a visible normal of wo); and a principled sphere with
// every lobe and a textured roughness renders the same on the Vulkan path as on the CPU path.
// principledthin: a sheet that transmits all light diffusely shows the sky behind it times
// base_color, on both backends; a thin sphere with every lobe renders the CPU image on Vulkan.
// (Mitsuba's principled never reduces to Lambert: its diffuse lobe is Burley's, whose
// (1 - Fo/2)(1 - Fi/2) + retro-reflection is 1 nowhere but in the limit of normal incidence.)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "render_test_scenes.h"
#include "scenes/mitsuba/mitsuba_loader.h"
#include "vulkan_availability.h"

namespace pg::test {
namespace {

std::string sphereUnderSky(const std::string& bsdf) {
    return R"(<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="-1"/></integrator>
  <sensor type="orthographic">
    <transform name="to_world"><scale value="1.2"/><lookat origin="0, -3, 2" target="0, 0, 0" up="0, 0, 1"/></transform>
    <film type="hdrfilm"><integer name="width" value="24"/><integer name="height" value="24"/><rfilter type="box"/></film>
  </sensor>
  <emitter type="constant"><rgb name="radiance" value="1, 0.8, 0.6"/></emitter>
  <shape type="sphere">)" + bsdf + R"(</shape>
</scene>
)";
}

MeanWithError render(const std::string& bsdf, RenderBackendKind backend, int spp, uint64_t seed) {
    const Scene scene = loadMitsubaSceneFromString(sphereUnderSky(bsdf), "principled.xml");
    RenderOptions options;
    options.computeVariance = true;
    options.backend = backend;
    const RenderResult result = renderWith(scene, spp, 2, seed, options);
    EXPECT_TRUE(allFinite(result.color.rgb));
    EXPECT_EQ(result.stats.nonFiniteSamples, 0u);
    return imageMeanWithError(result);
}

void expectSame(const MeanWithError& a, const MeanWithError& b, const std::string& what) {
    const double error = std::sqrt(a.standardError * a.standardError + b.standardError * b.standardError);
    std::printf("[principled] %s: %.6f +- %.6f vs %.6f +- %.6f\n", what.c_str(), a.mean,
                a.standardError, b.mean, b.standardError);
    EXPECT_GT(a.mean, 0.05);
    EXPECT_NEAR(a.mean, b.mean, 4.0 * error + 1e-5 * b.mean) << what;
}

TEST(PrincipledRender, WhiteMetalRendersTheGgxConductorNone) {
    const MeanWithError principled = render(
        R"(<bsdf type="principled"><rgb name="base_color" value="1"/><float name="metallic" value="1"/>
           <float name="roughness" value="0.5"/></bsdf>)",
        RenderBackendKind::Cpu, 64, 5);
    const MeanWithError conductor = render(
        R"(<bsdf type="roughconductor"><string name="material" value="none"/>
           <string name="distribution" value="ggx"/><float name="alpha" value="0.25"/></bsdf>)",
        RenderBackendKind::Cpu, 64, 5);
    expectSame(principled, conductor, "white metal vs roughconductor none");
    // And a sheen tells them apart (the comparison can fail).
    const MeanWithError sheen = render(
        R"(<bsdf type="principled"><rgb name="base_color" value="1"/><float name="metallic" value="0.5"/>
           <float name="sheen" value="1"/></bsdf>)",
        RenderBackendKind::Cpu, 64, 5);
    EXPECT_GT(std::abs(sheen.mean - conductor.mean), 10.0 * conductor.standardError);
}

TEST(PrincipledRender, VulkanRendersTheCpuImage) {
    PG_SKIP_WITHOUT_VULKAN();
    const std::string bsdf = R"(<bsdf type="principled">
        <rgb name="base_color" value="0.8, 0.5, 0.3"/>
        <texture type="checkerboard" name="roughness"><float name="color0" value="0.2"/><float name="color1" value="0.7"/></texture>
        <float name="anisotropic" value="0.4"/><float name="metallic" value="0.3"/>
        <float name="spec_trans" value="0.3"/><float name="spec_tint" value="0.5"/>
        <float name="sheen" value="0.5"/><float name="sheen_tint" value="0.5"/>
        <float name="clearcoat" value="0.7"/><float name="clearcoat_gloss" value="0.5"/></bsdf>)";
    const MeanWithError cpu = render(bsdf, RenderBackendKind::Cpu, 64, 9);
    const MeanWithError gpu = render(bsdf, RenderBackendKind::Vulkan, 64, 9);
    expectSame(gpu, cpu, "vulkan vs cpu");
}

// A principledthin sheet filling the view under a sky of radiance L: with diff_trans 2 and no
// specular transmission nothing reflects and everything passes as Lambertian transmission, so
// every pixel is base_color times L (the sky behind, seen through it), per channel.
void expectThinSheetShowsTheSkyThroughIt(RenderBackendKind backend) {
    const std::string xml = R"(<scene version="3.0.0">
  <sensor type="orthographic">
    <transform name="to_world"><lookat origin="0, 0, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/><rfilter type="box"/></film>
  </sensor>
  <emitter type="constant"><rgb name="radiance" value="1, 0.8, 0.6"/></emitter>
  <shape type="rectangle"><transform name="to_world"><scale value="3"/></transform>
    <bsdf type="principledthin"><rgb name="base_color" value="0.6, 0.4, 0.2"/>
      <float name="diff_trans" value="2"/><float name="roughness" value="0.3"/></bsdf></shape>
</scene>
)";
    const Scene scene = loadMitsubaSceneFromString(xml, "thin.xml");
    RenderOptions options;
    options.computeVariance = true;
    options.backend = backend;
    const RenderResult result = renderWith(scene, 16, 2, 3, options);
    const ChannelMeans means = channelMeans(result);
    const double expected[3] = {0.6 * 1.0, 0.4 * 0.8, 0.2 * 0.6};
    for (int c = 0; c < 3; ++c) {
        std::printf("[principledthin] channel %d: %.6f +- %.6f (expected %.6f)\n", c, means.mean[c],
                    means.standardError[c], expected[c]);
        EXPECT_NEAR(means.mean[c], expected[c], 4.0 * means.standardError[c] + 1e-5) << "channel " << c;
        EXPECT_LT(means.standardError[c], 0.01 * expected[c]);
    }
}

TEST(PrincipledThinRender, ADiffuseTransmitterSheetShowsTheSkyTimesBaseColor) {
    expectThinSheetShowsTheSkyThroughIt(RenderBackendKind::Cpu);
}

TEST(PrincipledThinRender, VulkanShowsTheSkyThroughTheSheetToo) {
    PG_SKIP_WITHOUT_VULKAN();
    expectThinSheetShowsTheSkyThroughIt(RenderBackendKind::Vulkan);
}

TEST(PrincipledThinRender, VulkanRendersTheCpuImage) {
    PG_SKIP_WITHOUT_VULKAN();
    const std::string bsdf = R"(<bsdf type="principledthin">
        <rgb name="base_color" value="0.8, 0.5, 0.3"/>
        <texture type="checkerboard" name="roughness"><float name="color0" value="0.2"/><float name="color1" value="0.7"/></texture>
        <float name="anisotropic" value="0.4"/><float name="spec_trans" value="0.5"/>
        <float name="spec_tint" value="0.5"/><float name="diff_trans" value="0.6"/>
        <float name="sheen" value="0.5"/><float name="sheen_tint" value="0.5"/>
        <float name="flatness" value="0.3"/><float name="eta" value="1.33"/></bsdf>)";
    const MeanWithError cpu = render(bsdf, RenderBackendKind::Cpu, 64, 9);
    const MeanWithError gpu = render(bsdf, RenderBackendKind::Vulkan, 64, 9);
    expectSame(gpu, cpu, "principledthin vulkan vs cpu");
}

}  // namespace
}  // namespace pg::test
