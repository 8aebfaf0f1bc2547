// Colour conversions (sRGB curve, spectra -> RGB) and the built-in shapes' geometry, each
// against an independent numerical reference.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "loader_test_helpers.h"
#include "scenes/builtin_shapes.h"
#include "scenes/mitsuba/spectrum_to_rgb.h"

namespace pg {
namespace {

using namespace pg::mitsuba;
using loader_test::TemporaryFolder;
using ::testing::HasSubstr;

TEST(SpectrumToRgb, ColorMatchingIntegralsMatchCie1931) {
    // Tabulated CIE 1931 integrals over 360-830 nm are 106.86 (x), 106.86 (y), 106.89 (z);
    // Mitsuba 3's linearly interpolated 5 nm table gives them to within a few 1e-3.
    glm::dvec3 integral(0.0);
    for (double nm = 360.0; nm < 830.0; nm += 0.5) integral += glm::dvec3(cieColorMatching(float(nm + 0.25))) * 0.5;
    EXPECT_NEAR(integral.x, 106.86, 0.6);
    EXPECT_NEAR(integral.y, 106.86, 0.6);
    EXPECT_NEAR(integral.z, 106.77, 0.6);
    // Peak of y-bar near 555 nm with value ~1.
    EXPECT_NEAR(cieColorMatching(555.0f).y, 1.0f, 0.02f);
}

TEST(SpectrumToRgb, ConstantSpectrumHasUnitLuminance) {
    glm::vec3 rgb = sampledSpectrumToLinearSrgb({360.0f, 830.0f}, {1.0f, 1.0f}, SpectrumRole::Emission,
                                                SpectrumDialect::Mitsuba3);
    float luminance = 0.2126f * rgb.x + 0.7152f * rgb.y + 0.0722f * rgb.z;
    EXPECT_NEAR(luminance, 1.0f, 0.01f);
    // Equal-energy white is slightly red in sRGB (its white point is E, not D65).
    EXPECT_GT(rgb.x, rgb.z);
    // A single sample is a constant spectrum and passes through unchanged.
    EXPECT_EQ(sampledSpectrumToLinearSrgb({550.0f}, {0.3f}, SpectrumRole::Reflectance,
                                          SpectrumDialect::Mitsuba3),
              glm::vec3(0.3f));
}

TEST(SpectrumToRgb, MatchesMitsubaDataRgbVersionsOfTheSameCornellBox) {
    // mitsuba-data's cbox ships spectral and RGB variants of the same materials; the RGB
    // reflectances are Mitsuba's own conversion of the spectral ones (bsdfs-spectral.xml vs
    // bsdfs-rgb.xml), so they pin the conversion down to a few 1e-3. Those files predate Mitsuba
    // 3's D65 weighting of reflectances: they are the unweighted rule, which Mitsuba 3 still
    // applies to emitters (SpectrumRole::Emission).
    std::vector<float> wavelengths;
    for (int nm = 400; nm <= 700; nm += 4) wavelengths.push_back(float(nm));
    const std::vector<float> red = {
        0.04f,  0.046f, 0.048f, 0.053f, 0.049f, 0.05f,  0.053f, 0.055f, 0.057f, 0.056f, 0.059f,
        0.057f, 0.061f, 0.061f, 0.06f,  0.062f, 0.062f, 0.062f, 0.061f, 0.062f, 0.06f,  0.059f,
        0.057f, 0.058f, 0.058f, 0.058f, 0.056f, 0.055f, 0.056f, 0.059f, 0.057f, 0.055f, 0.059f,
        0.059f, 0.058f, 0.059f, 0.061f, 0.061f, 0.063f, 0.063f, 0.067f, 0.068f, 0.072f, 0.08f,
        0.09f,  0.099f, 0.124f, 0.154f, 0.192f, 0.255f, 0.287f, 0.349f, 0.402f, 0.443f, 0.487f,
        0.513f, 0.558f, 0.584f, 0.62f,  0.606f, 0.609f, 0.651f, 0.612f, 0.61f,  0.65f,  0.638f,
        0.627f, 0.62f,  0.63f,  0.628f, 0.642f, 0.639f, 0.657f, 0.639f, 0.635f, 0.642f};
    ASSERT_EQ(red.size(), wavelengths.size());
    const auto unweighted = [](const std::vector<float>& nm, const std::vector<float>& v) {
        return sampledSpectrumToLinearSrgb(nm, v, SpectrumRole::Emission, SpectrumDialect::Mitsuba3);
    };
    glm::vec3 redRgb = unweighted(wavelengths, red);
    EXPECT_NEAR(redRgb.x, 0.570068f, 0.005f);
    EXPECT_NEAR(redRgb.y, 0.0430135f, 0.003f);
    EXPECT_NEAR(redRgb.z, 0.0443706f, 0.003f);
    glm::vec3 lightReflectance = unweighted({400, 500, 600, 700}, {0.78f, 0.78f, 0.78f, 0.78f});
    EXPECT_NEAR(lightReflectance.x, 0.936461f, 0.003f);
    EXPECT_NEAR(lightReflectance.y, 0.740433f, 0.003f);
    EXPECT_NEAR(lightReflectance.z, 0.705267f, 0.003f);
    // The light: green and blue agree with cbox-rgb.xml to 1.2 %; its red (18.387) is 11 % below
    // what the same integral gives (20.71), so the two files' lights are not one conversion apart.
    glm::vec3 light = unweighted({400, 500, 600, 700}, {0, 8, 15.6f, 18.4f});
    EXPECT_NEAR(light.y, 10.9873f, 0.02f * 10.9873f);
    EXPECT_NEAR(light.z, 2.75357f, 0.02f * 2.75357f);
}

// <spectrum filename="..."/> (Mitsuba 0.6 .spd, Mitsuba 3): "wavelength value" lines with '#'
// comments; the same RGB as the same samples written inline; bad lines name file and line.
TEST(SpectrumToRgb, SpectrumFilesReadAsTheirInlineSamples) {
    TemporaryFolder folder;
    folder.write("spectra/warm.spd",
                 "# a warm emitter\n400 0.5\n\n500\t1.0   # green\n600 2.0\n700 2.5\n");
    folder.write("spectra/bad.spd", "400 0.5\n500 one\n");
    auto scene = [&](const std::string& spectrum) {
        return folder.write("scene.xml",
                            "<scene version=\"3.0.0\">\n<shape type=\"rectangle\"><emitter type=\"area\">" +
                                spectrum + "</emitter></shape>\n</scene>");
    };
    const Scene fromFile =
        loadMitsubaScene(scene("<spectrum name=\"radiance\" filename=\"spectra/warm.spd\"/>"));
    const Scene inline_ = loadMitsubaScene(
        scene("<spectrum name=\"radiance\" value=\"400:0.5, 500:1.0, 600:2.0, 700:2.5\"/>"));
    ASSERT_EQ(fromFile.emitters.size(), 1u);
    EXPECT_EQ(fromFile.emitters[0].radiance, inline_.emitters[0].radiance);
    EXPECT_GT(fromFile.emitters[0].radiance.x, fromFile.emitters[0].radiance.z);  // warm
    // The file is one of the scene's sources (its fingerprint covers it).
    ASSERT_EQ(fromFile.sourceFiles.size(), 1u);
    EXPECT_THAT(fromFile.sourceFiles[0], HasSubstr("warm.spd"));
    EXPECT_TRUE(inline_.sourceFiles.empty());
    try {
        loadMitsubaScene(scene("<spectrum name=\"radiance\" filename=\"spectra/bad.spd\"/>"));
        FAIL() << "a malformed spectrum file was accepted";
    } catch (const SceneError& error) {
        EXPECT_THAT(error.what(), HasSubstr("bad.spd:2"));
    }
    try {
        loadMitsubaScene(scene("<spectrum name=\"radiance\" filename=\"spectra/none.spd\"/>"));
        FAIL() << "a missing spectrum file was accepted";
    } catch (const SceneError& error) {
        EXPECT_THAT(error.what(), HasSubstr("none.spd"));
        EXPECT_THAT(error.what(), HasSubstr("scene.xml:2"));
    }
}

TEST(SpectrumToRgb, BlackBodyFollowsPlancksLaw) {
    // 2 h c^2 / lambda^5 / (exp(h c / (lambda k T)) - 1) at 500 nm and 5000 K, by hand:
    // 1.191043e-16 / 3.125e-32 / (e^5.755083 - 1) = 1.21069e13 W / (m^2 sr m) = 1.21069e4 per nm.
    EXPECT_NEAR(blackBodyRadiance(500.0, 5000.0), 1.21069e4, 1e-4 * 1.21069e4);
    // Wien's displacement law: the peak at 2.8978e6 nm K / T.
    for (double kelvin : {4000.0, 5000.0, 6000.0}) {
        double peakNm = 0.0, peak = 0.0;
        for (double nm = 300.0; nm <= 1000.0; nm += 0.25) {
            if (blackBodyRadiance(nm, kelvin) > peak) {
                peak = blackBodyRadiance(nm, kelvin);
                peakNm = nm;
            }
        }
        EXPECT_NEAR(peakNm, 2.8978e6 / kelvin, 0.5) << kelvin;
    }
    // Colour: a 2000 K body is red-orange, a 6500 K body close to the D65 white of sRGB (the
    // Planckian locus passes near D65), a 15000 K body blue.
    const glm::vec3 warm = blackBodyToLinearSrgb(2000.0f);
    EXPECT_GT(warm.x, warm.y);
    EXPECT_GT(warm.y, warm.z);
    const glm::vec3 daylight = blackBodyToLinearSrgb(6500.0f);
    EXPECT_NEAR(daylight.x / daylight.y, 1.0, 0.1);
    EXPECT_NEAR(daylight.z / daylight.y, 1.0, 0.1);
    const glm::vec3 hot = blackBodyToLinearSrgb(15000.0f);
    EXPECT_GT(hot.z, hot.x);
}

// Mitsuba 0.6's <blackbody temperature scale/>, wherever a colour is read.
TEST(SpectrumToRgb, BlackBodyElementIsReadWithItsScale) {
    auto scene = [](const std::string& element) {
        return loader_test::load(
            "<shape type=\"rectangle\"><emitter type=\"area\">" + element + "</emitter></shape>",
            {}, "0.6.0");
    };
    const Scene withUnit = scene("<blackbody name=\"radiance\" temperature=\"5000K\" scale=\"2\"/>");
    ASSERT_EQ(withUnit.emitters.size(), 1u);
    const glm::vec3 expected = 2.0f * blackBodyToLinearSrgb(5000.0f);
    EXPECT_EQ(withUnit.emitters[0].radiance, expected);
    const Scene plain = scene("<blackbody name=\"radiance\" temperature=\"5000\"/>");
    EXPECT_EQ(plain.emitters[0].radiance, blackBodyToLinearSrgb(5000.0f));
    for (const char* bad : {"<blackbody name=\"radiance\" temperature=\"-5K\"/>",
                            "<blackbody name=\"radiance\" temperature=\"hot\"/>",
                            "<blackbody name=\"radiance\"/>"}) {
        try {
            scene(bad);
            FAIL() << bad << " was accepted";
        } catch (const SceneError& error) {
            EXPECT_THAT(error.what(), HasSubstr("test.xml:2")) << bad;
            EXPECT_THAT(error.what(), HasSubstr("radiance")) << bad;
        }
    }
}

TEST(SpectrumToRgb, SrgbCurve) {
    EXPECT_FLOAT_EQ(srgbToLinear(0.0f), 0.0f);
    EXPECT_NEAR(srgbToLinear(1.0f), 1.0f, 1e-6f);
    EXPECT_NEAR(srgbToLinear(0.5f), 0.214041f, 1e-5f);
    EXPECT_NEAR(srgbToLinear(0.04045f), 0.04045f / 12.92f, 1e-7f);
}

double meshArea(const Mesh& mesh) {
    double area = 0.0;
    for (const glm::uvec3& t : mesh.triangles) {
        glm::dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), c(mesh.positions[t.z]);
        area += 0.5 * glm::length(glm::cross(b - a, c - a));
    }
    return area;
}

// Every triangle's winding normal agrees with its vertices' shading normals, and the geometric
// normals point away from `inside` (for closed shapes) or along +z (for flat ones).
void expectConsistentOutwardNormals(const Mesh& mesh, bool closed) {
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    ASSERT_EQ(mesh.uvs.size(), mesh.positions.size());
    for (const glm::uvec3& t : mesh.triangles) {
        glm::vec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
        glm::vec3 n = glm::cross(b - a, c - a);
        ASSERT_GT(glm::length(n), 0.0f) << "degenerate triangle";
        glm::vec3 centroid = (a + b + c) / 3.0f;
        if (closed) EXPECT_GT(glm::dot(n, centroid), 0.0f);
        else EXPECT_GT(n.z, 0.0f);
        for (int i = 0; i < 3; ++i) EXPECT_GT(glm::dot(n, mesh.normals[t[i]]), 0.0f);
    }
}

TEST(BuiltinShapes, RectangleIsTheSquareOfSide2) {
    Mesh mesh = makeRectangleMesh();
    EXPECT_NEAR(meshArea(mesh), 4.0, 1e-6);
    expectConsistentOutwardNormals(mesh, false);
}

TEST(BuiltinShapes, CubeHasSixFlatOutwardFaces) {
    Mesh mesh = makeCubeMesh();
    EXPECT_EQ(mesh.triangles.size(), 12u);
    EXPECT_NEAR(meshArea(mesh), 24.0, 1e-5);
    expectConsistentOutwardNormals(mesh, true);
    for (const glm::vec3& p : mesh.positions)
        EXPECT_FLOAT_EQ(std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)}), 1.0f);
}

TEST(BuiltinShapes, SphereApproximatesTheUnitSphere) {
    Mesh mesh = makeSphereMesh();
    // Inscribed polyhedron: area slightly below 4 pi, by less than 0.1 %.
    double area = meshArea(mesh);
    EXPECT_LT(area, 4.0 * M_PI);
    EXPECT_GT(area, 4.0 * M_PI * 0.999);
    expectConsistentOutwardNormals(mesh, true);
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        EXPECT_NEAR(glm::length(mesh.positions[i]), 1.0f, 1e-6f);
        EXPECT_NEAR(glm::length(mesh.normals[i] - mesh.positions[i]), 0.0f, 1e-6f);
    }
}

TEST(BuiltinShapes, DiskApproximatesTheUnitDisk) {
    Mesh mesh = makeDiskMesh();
    EXPECT_LT(meshArea(mesh), M_PI);
    EXPECT_GT(meshArea(mesh), M_PI * 0.999);
    expectConsistentOutwardNormals(mesh, false);
}

TEST(BuiltinShapes, CylinderIsTheOpenUnitTube) {
    Mesh mesh = makeCylinderMesh();
    // Inscribed prism: 2 pi sin(pi / 256) / (pi / 256) of the tube's area 2 pi.
    const double expected = 2.0 * 256.0 * std::sin(M_PI / 256.0);
    EXPECT_NEAR(meshArea(mesh), expected, 1e-4 * expected);
    EXPECT_GT(meshArea(mesh), 2.0 * M_PI * (1.0 - 3e-5));
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    ASSERT_EQ(mesh.uvs.size(), mesh.positions.size());
    for (const glm::uvec3& t : mesh.triangles) {
        const glm::vec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
        const glm::vec3 n = glm::cross(b - a, c - a);
        ASSERT_GT(glm::length(n), 0.0f);
        const glm::vec3 centroid = (a + b + c) / 3.0f;
        EXPECT_GT(glm::dot(n, glm::vec3(centroid.x, centroid.y, 0.0f)), 0.0f);  // away from the axis
        EXPECT_NEAR(n.z, 0.0f, 1e-6f);
        for (int i = 0; i < 3; ++i) EXPECT_GT(glm::dot(n, mesh.normals[t[i]]), 0.0f);
    }
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3 p = mesh.positions[i];
        EXPECT_NEAR(p.x * p.x + p.y * p.y, 1.0f, 1e-6f);
        EXPECT_TRUE(p.z == 0.0f || p.z == 1.0f);
        EXPECT_EQ(mesh.uvs[i].y, p.z);  // Mitsuba's uv = (phi / 2 pi, z)
    }
}

TEST(BuiltinShapes, CylinderShapeFollowsItsAxisAndRadius) {
    const Scene scene = loader_test::load(
        "<shape type=\"cylinder\"><point name=\"p0\" x=\"1\" y=\"2\" z=\"3\"/>"
        "<point name=\"p1\" x=\"1\" y=\"5\" z=\"3\"/><float name=\"radius\" value=\"0.5\"/></shape>");
    ASSERT_EQ(scene.meshes.size(), 1u);
    const Mesh& tube = scene.meshes[0];
    double area = 0.0;
    for (const glm::uvec3& t : tube.triangles) {
        const glm::vec3 a = tube.positions[t.x], b = tube.positions[t.y], c = tube.positions[t.z];
        area += 0.5 * glm::length(glm::cross(b - a, c - a));
        // Outward: the face normal points away from the axis x = 1, z = 3.
        const glm::vec3 centroid = (a + b + c) / 3.0f;
        EXPECT_GT(glm::dot(glm::cross(b - a, c - a),
                           glm::vec3(centroid.x - 1.0f, 0.0f, centroid.z - 3.0f)),
                  0.0f);
    }
    EXPECT_NEAR(area, 2.0 * M_PI * 0.5 * 3.0, 1e-3);
    for (const glm::vec3& p : tube.positions) {
        EXPECT_NEAR(std::hypot(p.x - 1.0f, p.z - 3.0f), 0.5f, 1e-5f);
        EXPECT_TRUE(std::fabs(p.y - 2.0f) < 1e-5f || std::fabs(p.y - 5.0f) < 1e-5f) << p.y;
    }
    EXPECT_THAT(loader_test::loadError("<shape type=\"cylinder\">\n<point name=\"p1\" x=\"0\" y=\"0\" z=\"0\"/>\n</shape>"),
                HasSubstr("p0 and p1"));
    EXPECT_THAT(loader_test::loadError("<shape type=\"cylinder\">\n<float name=\"radius\" value=\"0\"/>\n</shape>"),
                HasSubstr("test.xml:3"));
}

}  // namespace
}  // namespace pg
