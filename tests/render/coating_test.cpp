// Coated materials (Mitsuba 0.6's coating and roughcoating, Material::coating) in rendered
// images on the CPU path: a coated white diffuse plane under a uniform sky, seen by an
// orthographic camera from one angle, renders sky * albedo(cos_o) in every pixel, the albedo in
// closed form for the clear smooth layer (R + (1 - R)(1 - Fdr_int): the interface's reflection
// and what the base returns through the layer), also when read from a Mitsuba 0.6 scene, and by
// quadrature of the BSDF for an absorbing rough one.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "host/bsdf/bsdf.h"
#include "host/bsdf/fresnel.h"
#include "render_test_scenes.h"
#include "scenes/mitsuba/mitsuba_loader.h"

namespace pg::test {
namespace {

// A white diffuse quad at z = 0 under `layer`, under a uniform sky of `sky`, seen from polar
// angle theta by an orthographic camera (every pixel sees the same wo).
Scene coatedPlane(const Coating& layer, float theta, Rgb sky) {
    Scene scene;
    scene.sourcePath = "<coated plane>";
    Material material;
    material.name = "coated white";
    material.reflectance = scene.addConstantTexture(Rgb(1.0f));
    material.coating = layer;
    const int32_t index = scene.addMaterial(material);
    addQuad(scene, {-6.0f, -6.0f, 0.0f}, {6.0f, -6.0f, 0.0f}, {6.0f, 6.0f, 0.0f}, {-6.0f, 6.0f, 0.0f},
            index, "plane");
    addSky(scene, sky);
    const glm::vec3 eye = 3.0f * glm::vec3(0.0f, -std::sin(theta), std::cos(theta));
    scene.camera = lookAtCamera(eye, glm::vec3(0.0f), {0.0f, 0.0f, 1.0f}, 30.0f);
    scene.camera.projection = CameraProjection::Orthographic;
    useBoxFilter(scene, 16);
    validateScene(scene);
    return scene;
}

RenderResult render(const Scene& scene, int spp, uint64_t seed) {
    RenderOptions options;
    options.computeVariance = true;
    return renderWith(scene, spp, 2, seed, options);
}

TEST(Coating, ClearSmoothLayerOverWhiteDiffuseRendersItsClosedForm) {
    const float eta = 1.5f;
    // Fdr_int: the hemispherical average of the Fresnel reflectance from inside the layer.
    double fdrInside = 0.0;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
        const double mu = (k + 0.5) / n;
        fdrInside += fresnelDielectric(float(-mu), eta) * 2.0 * mu / n;
    }
    Coating layer;
    layer.type = CoatingType::Smooth;
    layer.intIor = eta;
    layer.extIor = 1.0f;
    const Rgb sky(1.0f, 0.7f, 0.4f);
    for (const float theta : {0.3f, 1.1f}) {
        const double r = fresnelDielectric(std::cos(theta), eta);
        const double albedo = r + (1.0 - r) * (1.0 - fdrInside);
        const ChannelMeans mean = channelMeans(render(coatedPlane(layer, theta, sky), 128, 3));
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(mean.mean[c], sky[c] * albedo, 4.5 * mean.standardError[c] + 1e-6)
                << "theta " << theta << " channel " << c;
            EXPECT_LT(mean.standardError[c], 3e-3 * sky[c]);
        }
    }
}

// An absorbing rough layer: the expected albedo is the quadrature of bsdfEval cos over the
// hemisphere (the non-delta components are all there is), the material resolved as the
// renderer resolves it.
TEST(Coating, AbsorbingRoughLayerRendersTheQuadratureOfItsBsdf) {
    Coating layer;
    layer.type = CoatingType::Rough;
    layer.intIor = 1.6f;
    layer.extIor = 1.0f;
    layer.alpha = 0.25f;
    layer.thickness = 0.5f;
    const float theta = 0.8f;
    const Rgb sky(1.0f);
    Scene scene = coatedPlane(layer, theta, sky);
    scene.materials[0].coating.sigmaA = scene.addConstantTexture(Rgb(0.2f, 0.6f, 1.4f));
    validateScene(scene);
    const BsdfParams params = resolveBsdfParams(scene, scene.materials[0], glm::vec2(0.5f));
    const glm::vec3 wo(0.0f, -std::sin(theta), std::cos(theta));
    double expected[3] = {0, 0, 0};
    const int steps = 400;
    for (int i = 0; i < steps; ++i) {
        for (int j = 0; j < 2 * steps; ++j) {
            const double cosTheta = (i + 0.5) / steps, phi = 3.14159265358979 * (j + 0.5) / steps;
            const double sinTheta = std::sqrt(1.0 - cosTheta * cosTheta);
            const glm::vec3 wi(float(sinTheta * std::cos(phi)), float(sinTheta * std::sin(phi)),
                               float(cosTheta));
            const Rgb f = bsdfEval(params, wo, wi);
            for (int c = 0; c < 3; ++c)
                expected[c] += f[c] * cosTheta * (1.0 / steps) * (3.14159265358979 / steps);
        }
    }
    const ChannelMeans mean = channelMeans(render(scene, 64, 4));
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(mean.mean[c], expected[c], 4.5 * mean.standardError[c] + 2e-3 * expected[c])
            << "channel " << c;
    }
    EXPECT_GT(expected[0], expected[2] * 1.2);  // the absorption shows
}

// The same clear layer read from a Mitsuba 0.6 scene (coating with intIOR, over a white
// diffuse rectangle under a constant emitter, seen straight down by an orthographic sensor):
// the loader's layer renders the closed form at normal incidence.
TEST(Coating, MitsubaSceneWithACoatingRendersTheClosedForm) {
    const Scene scene = loadMitsubaSceneFromString(
        "<scene version=\"0.6.0\">\n"
        "<sensor type=\"orthographic\"><transform name=\"toWorld\"><lookAt origin=\"0, 0, 3\" "
        "target=\"0, 0, 0\" up=\"0, 1, 0\"/></transform>\n"
        "<film type=\"hdrfilm\"><integer name=\"width\" value=\"16\"/><integer name=\"height\" "
        "value=\"16\"/><rfilter type=\"box\"/></film></sensor>\n"
        "<shape type=\"rectangle\"><transform name=\"toWorld\"><scale value=\"4\"/></transform>"
        "<bsdf type=\"coating\"><float name=\"intIOR\" value=\"1.5\"/><float name=\"extIOR\" "
        "value=\"1\"/><bsdf type=\"diffuse\"><spectrum name=\"reflectance\" value=\"1\"/></bsdf>"
        "</bsdf></shape>\n"
        "<emitter type=\"constant\"><spectrum name=\"radiance\" value=\"1\"/></emitter>\n"
        "</scene>",
        "coating.xml");
    ASSERT_EQ(scene.materials.at(size_t(scene.meshes.at(0).material)).coating.type,
              CoatingType::Smooth);
    double fdrInside = 0.0;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
        const double mu = (k + 0.5) / n;
        fdrInside += fresnelDielectric(float(-mu), 1.5f) * 2.0 * mu / n;
    }
    const double r = fresnelDielectric(1.0f, 1.5f);
    const double expected = r + (1.0 - r) * (1.0 - fdrInside);
    const ChannelMeans mean = channelMeans(render(scene, 64, 5));
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(mean.mean[c], expected, 4.5 * mean.standardError[c] + 1e-6) << "channel " << c;
}

}  // namespace
}  // namespace pg::test
