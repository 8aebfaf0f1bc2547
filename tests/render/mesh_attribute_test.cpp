// Mitsuba 3's mesh_attribute textures end to end, on both backends: a PLY quad's vertex colours
// (uchar, sRGB-decoded as Mitsuba does) as an area light's radiance, seen directly, and its
// per-face weights (one float, read as grey) as a diffuse reflectance under a uniform sky. The
// expected values come from this file's own arithmetic: each pixel centre's ray meets the quad,
// its barycentrics on the triangle there weight the colours the file stores.
// Also: what the loader refuses (a shape without the attribute its material reads, a 4-float
// colour, a bump map's height, a name without vertex_/face_) and the reader's warnings reaching
// the scene.
#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../loader/loader_test_helpers.h"
#include "host/camera_ray.h"
#include "render_test_scenes.h"
#include "scenes/mitsuba/mitsuba_loader.h"
#include "vulkan_availability.h"

namespace pg::test {
namespace {

using ::testing::HasSubstr;

constexpr int kFilmSize = 16;

// The quad [-1, 1]^2 at z = 0 facing +z: triangles (0, 1, 2) and (0, 2, 3). Vertex colours red,
// green, blue, and (128, 255, 64); face weights 0.25 and 0.75.
const char* kQuadPly =
    "ply\n"
    "format ascii 1.0\n"
    "element vertex 4\n"
    "property float x\nproperty float y\nproperty float z\n"
    "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    "element face 2\n"
    "property list uchar int vertex_indices\n"
    "property float weight_0\n"
    "end_header\n"
    "-1 -1 0 255 0 0\n"
    "1 -1 0 0 255 0\n"
    "1 1 0 0 0 255\n"
    "-1 1 0 128 255 64\n"
    "3 0 1 2 0.25\n"
    "3 0 2 3 0.75\n";

float srgbDecode(int value) {
    const double v = double(value) / 255.0;
    return float(v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4));
}

const glm::vec2 kCorners[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
const glm::uvec3 kTriangles[2] = {{0, 1, 2}, {0, 2, 3}};

Rgb vertexColor(uint32_t vertex) {
    const int bytes[4][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {128, 255, 64}};
    return Rgb(srgbDecode(bytes[vertex][0]), srgbDecode(bytes[vertex][1]), srgbDecode(bytes[vertex][2]));
}

// Where pixel (x, y)'s centre ray meets the quad's plane.
glm::vec2 pixelCentreOnQuad(const Scene& scene, int x, int y) {
    const CameraRayGenerator camera(scene.camera, kFilmSize, kFilmSize);
    const Ray ray = camera.generate(glm::vec2(float(x) + 0.5f, float(y) + 0.5f));
    const float t = -ray.origin.z / ray.direction.z;
    return glm::vec2(ray.origin + t * ray.direction);
}

// The triangle containing p and p's barycentrics (b0, b1, b2) on it, or -1 where p is within
// `margin` of an edge of both (the diagonal, where a pixel's footprint straddles two triangles,
// and the quad's border).
int triangleAt(glm::vec2 p, float margin, glm::vec3* barycentrics) {
    for (int t = 0; t < 2; ++t) {
        const glm::vec2 a = kCorners[kTriangles[t].x], b = kCorners[kTriangles[t].y],
                        c = kCorners[kTriangles[t].z];
        const float area = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
        const float b1 = ((p.x - a.x) * (c.y - a.y) - (c.x - a.x) * (p.y - a.y)) / area;
        const float b2 = ((b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y)) / area;
        const float b0 = 1.0f - b1 - b2;
        // Distances to the edges, in the quad's units (its triangles are right isosceles of leg 2).
        if (b0 >= margin && b1 >= margin && b2 >= margin) {
            *barycentrics = glm::vec3(b0, b1, b2);
            return t;
        }
    }
    return -1;
}

std::string sceneXml(const std::string& plyPath, const std::string& surface, int maxDepth,
                     const std::string& extra = "") {
    return "<scene version=\"3.0.0\">\n"
           "<integrator type=\"path\"><integer name=\"max_depth\" value=\"" +
           std::to_string(maxDepth) +
           "\"/></integrator>\n"
           "<sensor type=\"orthographic\">\n"
           "  <transform name=\"to_world\"><lookat origin=\"0, 0, 4\" target=\"0, 0, 0\" "
           "up=\"0, 1, 0\"/></transform>\n"
           "  <film type=\"hdrfilm\"><integer name=\"width\" value=\"" +
           std::to_string(kFilmSize) + "\"/><integer name=\"height\" value=\"" +
           std::to_string(kFilmSize) +
           "\"/><rfilter type=\"box\"/></film>\n"
           "</sensor>\n"
           "<shape type=\"ply\"><string name=\"filename\" value=\"" +
           plyPath + "\"/>\n" + surface + "\n</shape>\n" + extra + "</scene>\n";
}

RenderResult renderScene(const Scene& scene, int spp, RenderBackendKind backend) {
    RenderOptions options;
    options.computeVariance = true;
    options.backend = backend;
    RenderResult result = renderWith(scene, spp, 2, 7, options);
    EXPECT_TRUE(allFinite(result.color.rgb));
    return result;
}

// Vertex colours (times the texture's scale 2) as the radiance of the quad, seen directly:
// each pixel's mean is the colour interpolated at its centre (linear in the footprint, so the
// box filter's average is the centre's value), within 5 standard errors of the pixel.
void expectVertexColoursInterpolated(RenderBackendKind backend) {
    loader_test::TemporaryFolder folder;
    const std::string ply = folder.write("quad.ply", kQuadPly);
    const Scene scene = loadMitsubaSceneFromString(
        sceneXml(ply,
                 "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0\"/></bsdf>"
                 "<emitter type=\"area\"><texture type=\"mesh_attribute\" name=\"radiance\">"
                 "<string name=\"name\" value=\"vertex_color\"/><float name=\"scale\" value=\"2\"/>"
                 "</texture></emitter>",
                 1),
        "mesh_attribute.xml");
    const RenderResult result = renderScene(scene, 64, backend);
    int checked = 0;
    for (int y = 0; y < kFilmSize; ++y) {
        for (int x = 0; x < kFilmSize; ++x) {
            glm::vec3 b;
            const int triangle = triangleAt(pixelCentreOnQuad(scene, x, y), 0.1f, &b);
            if (triangle < 0) continue;
            const glm::uvec3 v = kTriangles[triangle];
            const Rgb expected = 2.0f * (b.x * vertexColor(v.x) + b.y * vertexColor(v.y) +
                                         b.z * vertexColor(v.z));
            for (int c = 0; c < 3; ++c) {
                const size_t i = size_t(3 * (y * kFilmSize + x) + c);
                const double tolerance = 5.0 * std::sqrt(double(result.variance[i])) + 1e-4;
                EXPECT_NEAR(result.color.rgb[i], expected[c], tolerance)
                    << "pixel " << x << ", " << y << " channel " << c;
            }
            ++checked;
        }
    }
    EXPECT_GE(checked, 100);
}

// The face weights (one float: grey) as the reflectance of a diffuse quad under a sky of
// radiance 1: a pixel inside triangle t shows weight t (a lit plane reflects rho times the
// sky); the mean over each triangle's pixels within 4 standard errors.
void expectFaceWeightsPerTriangle(RenderBackendKind backend) {
    loader_test::TemporaryFolder folder;
    const std::string ply = folder.write("quad.ply", kQuadPly);
    const Scene scene = loadMitsubaSceneFromString(
        sceneXml(ply,
                 "<bsdf type=\"diffuse\"><texture type=\"mesh_attribute\" name=\"reflectance\">"
                 "<string name=\"name\" value=\"face_weight\"/></texture></bsdf>",
                 2, "<emitter type=\"constant\"><rgb name=\"radiance\" value=\"1\"/></emitter>\n"),
        "mesh_attribute.xml");
    const RenderResult result = renderScene(scene, 32, backend);
    double sum[2][3] = {}, variance[2][3] = {};
    int pixels[2] = {0, 0};
    for (int y = 0; y < kFilmSize; ++y) {
        for (int x = 0; x < kFilmSize; ++x) {
            glm::vec3 b;
            const int triangle = triangleAt(pixelCentreOnQuad(scene, x, y), 0.1f, &b);
            if (triangle < 0) continue;
            ++pixels[triangle];
            for (int c = 0; c < 3; ++c) {
                const size_t i = size_t(3 * (y * kFilmSize + x) + c);
                sum[triangle][c] += result.color.rgb[i];
                variance[triangle][c] += result.variance[i];
            }
        }
    }
    const float weights[2] = {0.25f, 0.75f};
    for (int t = 0; t < 2; ++t) {
        ASSERT_GE(pixels[t], 40);
        for (int c = 0; c < 3; ++c) {
            const double mean = sum[t][c] / pixels[t];
            const double error = std::sqrt(variance[t][c]) / pixels[t];
            EXPECT_NEAR(mean, weights[t], 4.0 * error + 1e-5)
                << "triangle " << t << " channel " << c << " (standard error " << error << ")";
            EXPECT_LT(error, 0.01 * weights[t]);  // the check can tell 0.25 from its neighbours
        }
    }
}

TEST(MeshAttributeRender, VertexColoursAreInterpolatedOverEachTriangle) {
    expectVertexColoursInterpolated(RenderBackendKind::Cpu);
}

TEST(MeshAttributeRender, FaceWeightsAreConstantOnTheirTriangles) {
    expectFaceWeightsPerTriangle(RenderBackendKind::Cpu);
}

TEST(MeshAttributeRenderVulkan, VertexColoursAreInterpolatedOverEachTriangle) {
    PG_SKIP_WITHOUT_VULKAN();
    expectVertexColoursInterpolated(RenderBackendKind::Vulkan);
}

TEST(MeshAttributeRenderVulkan, FaceWeightsAreConstantOnTheirTriangles) {
    PG_SKIP_WITHOUT_VULKAN();
    expectFaceWeightsPerTriangle(RenderBackendKind::Vulkan);
}

// --- what the loader refuses and reports ----------------------------------------------------

std::string loadErrorOf(const std::string& xml) {
    try {
        loadMitsubaSceneFromString(xml, "mesh_attribute.xml");
    } catch (const SceneError& error) {
        return error.what();
    }
    return "";
}

std::string diffuseReading(const std::string& attribute, const std::string& slot = "reflectance") {
    return "<bsdf type=\"diffuse\"><texture type=\"mesh_attribute\" name=\"" + slot +
           "\"><string name=\"name\" value=\"" + attribute + "\"/></texture></bsdf>";
}

TEST(MeshAttributeLoader, AShapeWithoutTheAttributeItsMaterialReadsIsRefused) {
    loader_test::TemporaryFolder folder;
    const std::string ply = folder.write("quad.ply", kQuadPly);
    const std::string error = loadErrorOf(sceneXml(ply, diffuseReading("vertex_albedo"), 2));
    EXPECT_THAT(error, HasSubstr("(mesh_attribute.xml:7) has no attribute 'vertex_albedo' that "
                                 "its reflectance reads (mesh_attribute texture 'vertex_albedo' "
                                 "(mesh_attribute.xml:8))"));
    EXPECT_THAT(error, HasSubstr("it has vertex_color (3 floats), face_weight (1 float)"));
    // A built-in shape has no attributes at all.
    EXPECT_THAT(loadErrorOf("<scene version=\"3.0.0\"><shape type=\"rectangle\">" +
                            diffuseReading("face_weight") + "</shape></scene>"),
                HasSubstr("it has none"));
}

TEST(MeshAttributeLoader, AttributesOfOtherSizesAndPlacesWithoutAMeshAreRefused) {
    loader_test::TemporaryFolder folder;
    const std::string rgba = folder.write(
        "rgba.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nproperty float r\nproperty float g\nproperty float b\n"
        "property float a\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0 1 0 0 1\n1 0 0 0 1 0 1\n0 1 0 0 0 1 1\n3 0 1 2\n");
    EXPECT_THAT(loadErrorOf(sceneXml(rgba, diffuseReading("vertex_color"), 2)),
                HasSubstr("attribute 'vertex_color' has 4 floats per vertex"));

    const std::string ply = folder.write("quad.ply", kQuadPly);
    EXPECT_THAT(loadErrorOf(sceneXml(
                    ply,
                    "<bsdf type=\"bumpmap\"><texture type=\"mesh_attribute\">"
                    "<string name=\"name\" value=\"face_weight\"/></texture>"
                    "<bsdf type=\"diffuse\"/></bsdf>",
                    2)),
                HasSubstr("used as a bump map's height"));
    EXPECT_THAT(loadErrorOf(sceneXml(
                    ply, diffuseReading("face_weight"), 2,
                    "<emitter type=\"spot\"><texture type=\"mesh_attribute\" name=\"texture\">"
                    "<string name=\"name\" value=\"face_weight\"/></texture></emitter>")),
                HasSubstr("only a surface has mesh attributes"));
    EXPECT_THAT(loadErrorOf(sceneXml(ply, diffuseReading("weight"), 2)),
                HasSubstr("must start with \"vertex_\" or \"face_\" (was \"weight\")"));
}

TEST(MeshAttributeLoader, PropertiesTheReaderIgnoresAreWarnedAbout) {
    loader_test::TemporaryFolder folder;
    const std::string ply = folder.write(
        "scan.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nproperty float confidence\nelement face 1\n"
        "property list uchar int vertex_indices\nend_header\n"
        "0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n");
    const Scene scene = loadMitsubaSceneFromString(
        sceneXml(ply, "<bsdf type=\"diffuse\"/>", 2), "mesh_attribute.xml");
    EXPECT_EQ(loader_test::countWarningsContaining(scene, "confidence"), 1)
        << loader_test::allWarnings(scene);
}

}  // namespace
}  // namespace pg::test
