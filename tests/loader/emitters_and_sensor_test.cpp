// <emitter>, <sensor>/<film>/<rfilter>/<sampler> and <integrator> elements.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "loader_test_helpers.h"
#include "scenes/io/image_io.h"
#include "scenes/mitsuba/sensor_builder.h"
#include "scenes/mitsuba/spectrum_to_rgb.h"

namespace pg::loader_test {
namespace {

using ::testing::HasSubstr;

void expectNear(glm::vec3 actual, glm::vec3 expected, float tolerance = 1e-5f) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

TEST(Emitters, AreaEmitterInsideAShapeIsLinkedBothWays) {
    Scene scene = load("<shape type=\"cube\"/>\n<shape type=\"rectangle\"><emitter type=\"area\">"
                       "<rgb name=\"radiance\" value=\"17, 12, 4\"/></emitter></shape>");
    ASSERT_EQ(scene.emitters.size(), 1u);
    const Emitter& emitter = scene.emitters[0];
    EXPECT_EQ(emitter.type, EmitterType::Area);
    EXPECT_EQ(emitter.mesh, 1);
    EXPECT_EQ(scene.meshes[1].emitter, 0);
    EXPECT_EQ(scene.meshes[0].emitter, kNone);
    EXPECT_EQ(emitter.radiance, Rgb(17, 12, 4));
    EXPECT_FALSE(emitter.twoSided);
}

TEST(Emitters, AreaEmitterByRefMayBeSharedAndDeclaredAfterTheShapes) {
    Scene scene = load(
        "<shape type=\"rectangle\"><ref id=\"light\"/></shape>\n"
        "<shape type=\"disk\"><ref id=\"light\"/></shape>\n"
        "<emitter type=\"area\" id=\"light\"><spectrum name=\"radiance\" value=\"400:0, 500:8, 600:15.6, 700:18.4\"/></emitter>");
    ASSERT_EQ(scene.emitters.size(), 2u);  // one per shape
    EXPECT_EQ(scene.emitters[0].mesh, 0);
    EXPECT_EQ(scene.emitters[1].mesh, 1);
    glm::vec3 expected = mitsuba::sampledSpectrumToLinearSrgb(
        {400, 500, 600, 700}, {0, 8, 15.6f, 18.4f}, mitsuba::SpectrumRole::Emission,
        mitsuba::SpectrumDialect::Mitsuba3);
    expectNear(scene.emitters[0].radiance, expected);
    EXPECT_EQ(scene.emitters[0].radiance, scene.emitters[1].radiance);
}

TEST(Emitters, UnattachedAreaEmitterIsAnError) {
    std::string message = loadError("<shape type=\"cube\"/>\n<emitter type=\"area\" id=\"lonely\"/>");
    EXPECT_THAT(message, HasSubstr("test.xml:3"));
    EXPECT_THAT(message, HasSubstr("area"));
    EXPECT_THAT(loadError("<shape type=\"cube\"><emitter type=\"point\"/></shape>"), HasSubstr("area"));
}

TEST(Emitters, PointSpotConstantDirectional) {
    Scene scene = load(
        "<emitter type=\"point\"><point name=\"position\" value=\"1, 2, 3\"/><rgb name=\"intensity\" value=\"5\"/></emitter>\n"
        "<emitter type=\"point\"><transform name=\"to_world\"><translate x=\"4\"/></transform></emitter>\n"
        "<emitter type=\"spot\"><transform name=\"to_world\"><lookat origin=\"0, 5, 0\" target=\"0, 0, 0\" up=\"0, 0, 1\"/>"
        "</transform><float name=\"cutoff_angle\" value=\"30\"/><rgb name=\"intensity\" value=\"100\"/></emitter>\n"
        "<emitter type=\"constant\"><rgb name=\"radiance\" value=\"0.25\"/></emitter>\n"
        "<emitter type=\"directional\"><vector name=\"direction\" x=\"0\" y=\"-2\" z=\"0\"/>"
        "<rgb name=\"irradiance\" value=\"3\"/></emitter>\n"
        "<emitter type=\"directional\"><transform name=\"to_world\"><rotate y=\"1\" angle=\"90\"/></transform></emitter>");
    ASSERT_EQ(scene.emitters.size(), 6u);
    EXPECT_EQ(scene.emitters[0].type, EmitterType::Point);
    expectNear(scene.emitters[0].position, {1, 2, 3});
    EXPECT_EQ(scene.emitters[0].radiance, Rgb(5));
    expectNear(scene.emitters[1].position, {4, 0, 0});
    const Emitter& spot = scene.emitters[2];
    EXPECT_EQ(spot.type, EmitterType::Spot);
    expectNear(spot.position, {0, 5, 0});
    expectNear(spot.direction, {0, -1, 0});
    EXPECT_FLOAT_EQ(spot.cutoffAngleDegrees, 30.0f);
    EXPECT_FLOAT_EQ(spot.beamWidthDegrees, 22.5f);  // Mitsuba: 3/4 of the cutoff
    EXPECT_EQ(scene.emitters[3].type, EmitterType::Constant);
    EXPECT_EQ(scene.emitters[3].radiance, Rgb(0.25f));
    EXPECT_EQ(scene.emitters[4].type, EmitterType::Directional);
    expectNear(scene.emitters[4].direction, {0, -1, 0});
    EXPECT_EQ(scene.emitters[4].radiance, Rgb(3));
    expectNear(scene.emitters[5].direction, {1, 0, 0});  // to_world * +z
    EXPECT_TRUE(scene.warnings.empty()) << allWarnings(scene);
}

TEST(Emitters, EnvmapReadsItsImage) {
    TemporaryFolder folder;
    Image image;
    image.width = 4;
    image.height = 2;
    image.rgb.assign(24, 0.5f);
    writeExr(folder.path("sky.exr"), image);
    std::string xml = sceneXml(
        "<emitter type=\"envmap\"><string name=\"filename\" value=\"sky.exr\"/><float name=\"scale\" value=\"3\"/>"
        "<transform name=\"to_world\"><rotate y=\"1\" angle=\"90\"/></transform></emitter>");
    Scene scene = loadMitsubaSceneFromString(xml, folder.path("scene.xml"));
    ASSERT_EQ(scene.emitters.size(), 1u);
    const Emitter& envmap = scene.emitters[0];
    EXPECT_EQ(envmap.type, EmitterType::Envmap);
    EXPECT_FLOAT_EQ(envmap.scale, 3.0f);
    ASSERT_EQ(scene.images.size(), 1u);
    EXPECT_EQ(scene.images[size_t(envmap.image)].width, 4);
    expectNear(glm::vec3(envmap.toWorld * glm::vec4(0, 0, 1, 0)), {1, 0, 0});
    EXPECT_THAT(loadError("<emitter type=\"envmap\">\n<string name=\"filename\" value=\"none.exr\"/>\n</emitter>"),
                HasSubstr("test.xml:3"));
}

TEST(Emitters, SunskyWarnsAndFallsBackToAConstantSky) {
    Scene scene = load("<emitter type=\"sunsky\"><float name=\"turbidity\" value=\"3\"/>"
                       "<float name=\"scale\" value=\"2\"/></emitter>");
    ASSERT_EQ(scene.emitters.size(), 1u);
    EXPECT_EQ(scene.emitters[0].type, EmitterType::Constant);
    EXPECT_EQ(scene.emitters[0].radiance, Rgb(2.0f));
    ASSERT_EQ(scene.warnings.size(), 1u) << allWarnings(scene);
    EXPECT_THAT(scene.warnings[0], HasSubstr("constant environment"));
}

TEST(Emitters, BadEmittersNameLineAndParameter) {
    EXPECT_THAT(loadError("<emitter type=\"spot\">\n<float name=\"cutoff_angle\" value=\"120\"/>\n</emitter>"),
                HasSubstr("cutoff_angle"));
    EXPECT_THAT(loadError("<emitter type=\"directional\">\n<vector name=\"direction\" value=\"0, 0, 0\"/>\n</emitter>"),
                HasSubstr("test.xml:3"));
    EXPECT_THAT(loadError("<emitter type=\"point\">\n<rgb name=\"intensity\" value=\"inf\"/>\n</emitter>"),
                HasSubstr("intensity"));
    EXPECT_THAT(loadError("<emitter type=\"laser\"/>"), HasSubstr("laser"));
}

TEST(Sensor, PerspectiveFilmFilterSampler) {
    Scene scene = load(
        "<sensor type=\"perspective\">\n"
        "  <float name=\"fov\" value=\"45\"/><string name=\"fov_axis\" value=\"smaller\"/>\n"
        "  <float name=\"near_clip\" value=\"0.5\"/><float name=\"focus_distance\" value=\"10\"/>\n"
        "  <transform name=\"to_world\"><lookat origin=\"0, 0, -5\" target=\"0, 0, 0\" up=\"0, 1, 0\"/></transform>\n"
        "  <sampler type=\"independent\"><integer name=\"sample_count\" value=\"32\"/><integer name=\"seed\" value=\"7\"/></sampler>\n"
        "  <film type=\"hdrfilm\"><integer name=\"width\" value=\"64\"/><integer name=\"height\" value=\"48\"/>\n"
        "    <rfilter type=\"gaussian\"><float name=\"stddev\" value=\"0.25\"/></rfilter></film>\n"
        "</sensor>");
    EXPECT_FLOAT_EQ(scene.camera.fovDegrees, 45.0f);
    EXPECT_EQ(scene.camera.fovAxis, FovAxis::Smaller);
    EXPECT_FLOAT_EQ(scene.camera.nearClip, 0.5f);
    expectNear(glm::vec3(scene.camera.cameraToWorld[3]), {0, 0, -5});
    expectNear(glm::vec3(scene.camera.cameraToWorld[2]), {0, 0, 1});   // looks along +z
    expectNear(glm::vec3(scene.camera.cameraToWorld[0]), {1, 0, 0});   // left = up x dir
    EXPECT_EQ(scene.settings.samplesPerPixel, 32);
    EXPECT_EQ(scene.settings.seed, 7u);
    EXPECT_EQ(scene.film.width, 64);
    EXPECT_EQ(scene.film.height, 48);
    EXPECT_EQ(scene.film.filter, FilterType::Gaussian);
    EXPECT_FLOAT_EQ(scene.film.gaussianStddev, 0.25f);
    EXPECT_FLOAT_EQ(scene.film.filterRadius, 1.0f);
    EXPECT_TRUE(scene.warnings.empty()) << allWarnings(scene);
}

TEST(Sensor, OrthographicHasNoFieldOfView) {
    Scene scene = load(
        "<sensor type=\"orthographic\">\n"
        "  <float name=\"near_clip\" value=\"0.1\"/><float name=\"far_clip\" value=\"50\"/>\n"
        "  <transform name=\"to_world\"><scale x=\"2\" y=\"2\"/><lookat origin=\"0, 0, -5\" target=\"0, 0, 0\" up=\"0, 1, 0\"/></transform>\n"
        "</sensor>");
    EXPECT_EQ(scene.camera.projection, CameraProjection::Orthographic);
    EXPECT_FLOAT_EQ(scene.camera.nearClip, 0.1f);
    EXPECT_FLOAT_EQ(scene.camera.farClip, 50.0f);
    EXPECT_NEAR(glm::length(glm::vec3(scene.camera.cameraToWorld[0])), 2.0f, 1e-6f);  // the film's size
    EXPECT_TRUE(scene.warnings.empty()) << allWarnings(scene);
    EXPECT_EQ(load("<sensor type=\"perspective\"/>").camera.projection, CameraProjection::Perspective);
    EXPECT_THAT(loadError("<sensor type=\"fisheye\"/>"), HasSubstr("perspective, orthographic"));
}

TEST(Sensor, LegacyDialectAndFilters) {
    Scene scene = load(
        "<sensor type=\"perspective\"><float name=\"fov\" value=\"30\"/><string name=\"fovAxis\" value=\"y\"/>"
        "<transform name=\"toWorld\"><translate x=\"1\"/></transform>"
        "<sampler type=\"ldsampler\"><integer name=\"sampleCount\" value=\"8\"/></sampler>"
        "<film type=\"hdrfilm\"><rfilter type=\"box\"/></film></sensor>\n"
        "<integrator type=\"path\"><integer name=\"maxDepth\" value=\"4\"/><integer name=\"rrDepth\" value=\"3\"/></integrator>",
        {}, "0.6.0");
    EXPECT_EQ(scene.camera.fovAxis, FovAxis::Y);
    EXPECT_EQ(scene.settings.samplesPerPixel, 8);
    EXPECT_EQ(scene.settings.maxDepth, 4);
    EXPECT_EQ(scene.settings.russianRouletteDepth, 3);
    EXPECT_EQ(scene.film.filter, FilterType::Box);
    EXPECT_FLOAT_EQ(scene.film.filterRadius, 0.5f);
    EXPECT_EQ(scene.film.width, 768);  // Mitsuba's default film
    EXPECT_EQ(countWarningsContaining(scene, "ldsampler"), 1) << allWarnings(scene);
    Scene tent = load("<sensor type=\"perspective\"><film type=\"hdrfilm\"><rfilter type=\"tent\"/></film></sensor>");
    EXPECT_EQ(tent.film.filter, FilterType::Tent);
    EXPECT_FLOAT_EQ(tent.film.filterRadius, 1.0f);
    Scene mitchell = load("<sensor type=\"perspective\"><film type=\"hdrfilm\"><rfilter type=\"mitchell\"/></film></sensor>");
    EXPECT_EQ(mitchell.film.filter, FilterType::Gaussian);
    EXPECT_EQ(countWarningsContaining(mitchell, "mitchell"), 1);
}

TEST(Sensor, UnusedParametersAreReportedWithLocation) {
    Scene scene = load("<sensor type=\"perspective\">\n<float name=\"shutter_open\" value=\"0\"/>\n</sensor>");
    ASSERT_EQ(countWarningsContaining(scene, "shutter_open"), 1) << allWarnings(scene);
    EXPECT_EQ(countWarningsContaining(scene, "test.xml:3"), 1);
    EXPECT_EQ(countWarningsContaining(scene, "sensor 'perspective'"), 1);
}

TEST(Sensor, FarClipIsReadWithMitsubasDefault) {
    EXPECT_FLOAT_EQ(load("<sensor type=\"perspective\"/>").camera.farClip, 1e4f);
    const Scene scene = load(
        "<sensor type=\"perspective\"><float name=\"near_clip\" value=\"0.5\"/>"
        "<float name=\"far_clip\" value=\"80\"/></sensor>");
    EXPECT_FLOAT_EQ(scene.camera.farClip, 80.0f);
    EXPECT_EQ(countWarningsContaining(scene, "far_clip"), 0) << allWarnings(scene);
    const std::string error = loadError(
        "<sensor type=\"perspective\">\n<float name=\"near_clip\" value=\"2\"/>"
        "<float name=\"far_clip\" value=\"1\"/></sensor>");
    EXPECT_THAT(error, HasSubstr("far_clip"));
    EXPECT_THAT(error, HasSubstr("greater than near_clip"));
}

TEST(Sensor, FocalLengthUsesTheFilmDiagonal) {
    float fov = 0.0f;
    ASSERT_TRUE(mitsuba::focalLengthToDiagonalFov("50mm", &fov));
    EXPECT_NEAR(fov, 46.7930f, 1e-3f);  // 2 atan(43.27 / 100)
    EXPECT_FALSE(mitsuba::focalLengthToDiagonalFov("long", &fov));
    Scene scene = load("<sensor type=\"perspective\"><string name=\"focal_length\" value=\"35mm\"/></sensor>");
    EXPECT_EQ(scene.camera.fovAxis, FovAxis::Diagonal);
    EXPECT_NEAR(scene.camera.fovDegrees, 63.4400f, 1e-3f);
    Scene defaults = load("<sensor type=\"perspective\"/>");  // Mitsuba: 50mm when no fov
    EXPECT_EQ(defaults.camera.fovAxis, FovAxis::Diagonal);
    EXPECT_NEAR(defaults.camera.fovDegrees, 46.7930f, 1e-3f);
    EXPECT_THAT(loadError("<sensor type=\"perspective\">\n<float name=\"fov\" value=\"30\"/>"
                          "<string name=\"focal_length\" value=\"35mm\"/></sensor>"),
                HasSubstr("test.xml:2"));
}

TEST(Sensor, BadValuesNameLineAndParameter) {
    for (const char* parameter :
         {"<float name=\"fov\" value=\"180\"/>", "<float name=\"fov\" value=\"abc\"/>",
          "<float name=\"fov\" value=\"30\"/><string name=\"fov_axis\" value=\"z\"/>", "<float name=\"near_clip\" value=\"-1\"/>"}) {
        std::string message = loadError(std::string("<sensor type=\"perspective\">\n") + parameter + "\n</sensor>");
        EXPECT_THAT(message, HasSubstr("test.xml:3")) << parameter;
        EXPECT_THAT(message, HasSubstr("sensor 'perspective'")) << parameter;
    }
    EXPECT_THAT(loadError("<sensor type=\"perspective\"><film type=\"hdrfilm\">\n<integer name=\"width\" value=\"0\"/>\n"
                          "</film></sensor>"),
                HasSubstr("width"));
    EXPECT_THAT(loadError("<sensor type=\"perspective\"><sampler type=\"independent\">\n"
                          "<integer name=\"sample_count\" value=\"2.5\"/>\n</sampler></sensor>"),
                HasSubstr("sample_count"));
    EXPECT_THAT(loadError("<sensor type=\"irradiancemeter\"/>"), HasSubstr("irradiancemeter"));
}

TEST(Integrator, UnknownTypesMapToThePathTracerWithAWarning) {
    Scene scene = load("<integrator type=\"path_guiding_integrator\"><integer name=\"max_depth\" value=\"30\"/>"
                       "<integer name=\"rr_depth\" value=\"8\"/></integrator>");
    EXPECT_EQ(scene.settings.maxDepth, 30);
    EXPECT_EQ(scene.settings.russianRouletteDepth, 8);
    EXPECT_EQ(scene.settings.integratorType, "path_guiding_integrator");
    EXPECT_EQ(countWarningsContaining(scene, "path_guiding_integrator"), 1) << allWarnings(scene);
    Scene direct = load("<integrator type=\"direct\"/>");
    EXPECT_EQ(direct.settings.maxDepth, 2);
    Scene plain = load("<integrator type=\"path\"/>");
    EXPECT_EQ(plain.settings.maxDepth, -1);
    EXPECT_TRUE(plain.warnings.empty()) << allWarnings(plain);
    EXPECT_THAT(loadError("<integrator type=\"path\">\n<integer name=\"max_depth\" value=\"-5\"/>\n</integrator>"),
                HasSubstr("max_depth"));
}

// Mitsuba 3's moment integrator: its nested integrator is rendered (its settings read) and the
// render writes the second moment as a layer; more than one nested integrator renders the first
// with a warning. aov still renders its nested integrator, with a warning.
TEST(Integrator, MomentRendersItsNestedIntegratorWithASecondMomentLayer) {
    Scene scene = load("<integrator type=\"moment\"><integrator type=\"volpath\">"
                       "<integer name=\"max_depth\" value=\"7\"/></integrator></integrator>");
    EXPECT_TRUE(scene.settings.secondMomentLayer);
    EXPECT_EQ(scene.settings.maxDepth, 7);
    EXPECT_EQ(scene.settings.integratorType, "volpath");
    EXPECT_TRUE(scene.warnings.empty()) << allWarnings(scene);
    scene = load("<integrator type=\"moment\"><integrator type=\"path\"/>"
                 "<integrator type=\"direct\"/></integrator>");
    EXPECT_TRUE(scene.settings.secondMomentLayer);
    EXPECT_EQ(scene.settings.maxDepth, -1);
    EXPECT_EQ(countWarningsContaining(scene, "renders the first"), 1) << allWarnings(scene);
    scene = load("<integrator type=\"aov\"><integrator type=\"path\"/></integrator>");
    EXPECT_FALSE(scene.settings.secondMomentLayer);
    EXPECT_EQ(countWarningsContaining(scene, "'aov' is not supported"), 1) << allWarnings(scene);
    EXPECT_FALSE(load("<integrator type=\"path\"/>").settings.secondMomentLayer);
}

// ptracer is rendered by our path tracer, saying so once; hide_emitters is read.
TEST(Integrator, PtracerAndHideEmitters) {
    const Scene scene = load("<integrator type=\"ptracer\"><integer name=\"max_depth\" value=\"4\"/>"
                             "<integer name=\"samples_per_pass\" value=\"64\"/>"
                             "<boolean name=\"hide_emitters\" value=\"true\"/></integrator>");
    EXPECT_EQ(scene.settings.maxDepth, 4);
    EXPECT_TRUE(scene.settings.hideEmitters);
    EXPECT_EQ(scene.warnings.size(), 1u) << allWarnings(scene);
    EXPECT_EQ(countWarningsContaining(scene, "'ptracer' (a particle tracer) is rendered by our path tracer"), 1);
}

TEST(SceneLevel, UnsupportedElementsAndUnusedDeclarations) {
    EXPECT_THAT(loadError("<medium type=\"grid\"/>"), HasSubstr("test.xml:2"));
    Scene scene = load("<bsdf type=\"diffuse\" id=\"spare\"/>\n<shape type=\"cube\"/>");
    EXPECT_EQ(countWarningsContaining(scene, "spare"), 1) << allWarnings(scene);
    EXPECT_EQ(scene.materials.size(), 1u);  // only the default one is built
}

}  // namespace
}  // namespace pg::loader_test
