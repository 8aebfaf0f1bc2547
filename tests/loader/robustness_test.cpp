// Bad input never crashes or hangs the loader: truncated and corrupted copies of a real scene,
// <ref> cycles, absurd nesting, out-of-range mesh indices. Each either loads or throws SceneError.
#include <fstream>
#include <random>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "loader_test_helpers.h"

namespace pg::loader_test {
namespace {

using ::testing::HasSubstr;

std::string readText(const std::string& path) {
    std::ifstream stream(path, std::ios::binary);
    std::stringstream buffer;
    buffer << stream.rdbuf();
    return buffer.str();
}

// Loads `xml` as if it were `path`; returns true when it loaded, false on SceneError. Any
// other exception (or a crash) fails the test.
bool loadsOrThrowsSceneError(const std::string& xml, const std::string& path) {
    try {
        Scene scene = loadMitsubaSceneFromString(xml, path);
        return true;
    } catch (const SceneError& error) {
        EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
        return false;
    }
}

TEST(Robustness, TruncatedSceneFilesFailCleanly) {
    const std::string path = std::string(PG_SHARED_DIR) + "/scenes/cornell-box/scene.xml";
    const std::string xml = readText(path);
    ASSERT_GT(xml.size(), 1000u);
    int failures = 0;
    for (size_t cut = 0; cut < xml.size(); cut += 37)
        failures += !loadsOrThrowsSceneError(xml.substr(0, cut), path);
    EXPECT_GT(failures, 0);
    EXPECT_TRUE(loadsOrThrowsSceneError(xml, path));
}

TEST(Robustness, CorruptedNumbersFailWithTheirLine) {
    const std::string path = std::string(PG_SHARED_DIR) + "/scenes/veach-mis/scene.xml";
    const std::string xml = readText(path);
    std::mt19937 random(12345);
    const char* replacements[] = {"nan", "inf", "-inf", "1e99999", "x", "", "1.2.3", "--1"};
    int errors = 0, trials = 0;
    for (int trial = 0; trial < 60; ++trial) {
        // Replace one digit run somewhere in the file.
        size_t position = random() % xml.size();
        size_t start = xml.find_first_of("0123456789", position);
        if (start == std::string::npos) continue;
        size_t end = xml.find_first_not_of("0123456789.e-", start);
        std::string corrupted = xml.substr(0, start) + replacements[random() % 8] + xml.substr(end);
        ++trials;
        errors += !loadsOrThrowsSceneError(corrupted, path);
    }
    EXPECT_GT(errors, trials / 2);  // nearly every number in the file matters
}

TEST(Robustness, RefCyclesAreErrors) {
    EXPECT_THAT(loadError("<bsdf type=\"twosided\" id=\"loop\"><ref id=\"loop\"/></bsdf>\n"
                          "<shape type=\"cube\"><ref id=\"loop\"/></shape>"),
                HasSubstr("cycle"));
    EXPECT_THAT(loadError("<bsdf type=\"mask\" id=\"a\"><ref id=\"b\"/></bsdf>\n"
                          "<bsdf type=\"twosided\" id=\"b\"><ref id=\"a\"/></bsdf>\n"
                          "<shape type=\"cube\"><ref id=\"a\"/></shape>"),
                HasSubstr("cycle"));
}

TEST(Robustness, AbsurdNestingIsAnError) {
    std::string open, close;
    for (int i = 0; i < 2000; ++i) {
        open += "<bsdf type=\"twosided\">";
        close += "</bsdf>";
    }
    EXPECT_THAT(loadError("<shape type=\"cube\">" + open + "<bsdf type=\"diffuse\"/>" + close + "</shape>"),
                HasSubstr("nested deeper"));
}

TEST(Robustness, SerializedShapeIndexOutOfRange) {
    std::string xml = sceneXml(
        "<shape type=\"serialized\">\n<string name=\"filename\" value=\"meshes.serialized\"/>"
        "<integer name=\"shape_index\" value=\"99\"/></shape>");
    std::string path = std::string(PG_SHARED_DIR) + "/scenes/torus/virtual.xml";
    try {
        loadMitsubaSceneFromString(xml, path);
        FAIL() << "shape_index 99 accepted";
    } catch (const SceneError& error) {
        EXPECT_THAT(error.what(), HasSubstr("virtual.xml:2"));
        EXPECT_THAT(error.what(), HasSubstr("serialized"));
    }
    EXPECT_THAT(loadError("<shape type=\"serialized\"><string name=\"filename\" value=\"x\"/>"
                          "<integer name=\"shape_index\" value=\"-1\"/></shape>"),
                HasSubstr("test.xml:2"));
}

TEST(Robustness, HugeFilmIsRejected) {
    EXPECT_THAT(loadError("<sensor type=\"perspective\"><film type=\"hdrfilm\">\n"
                          "<integer name=\"width\" value=\"2000000000\"/></film></sensor>"),
                HasSubstr("test.xml:3"));
}

TEST(Robustness, Legacy06SceneLoads) {
    Scene scene = load(
        "<integrator type=\"path\"><integer name=\"maxDepth\" value=\"5\"/></integrator>\n"
        "<sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/><string name=\"fovAxis\" value=\"x\"/>"
        "<transform name=\"toWorld\"><lookat origin=\"0, 0, 5\" target=\"0, 0, 0\" up=\"0, 1, 0\"/></transform>"
        "<sampler type=\"independent\"><integer name=\"sampleCount\" value=\"16\"/></sampler>"
        "<film type=\"hdrfilm\"><integer name=\"width\" value=\"32\"/><integer name=\"height\" value=\"24\"/>"
        "<boolean name=\"banner\" value=\"false\"/><rfilter type=\"gaussian\"/></film></sensor>\n"
        "<bsdf type=\"roughconductor\" id=\"metal\"><string name=\"material\" value=\"Au\"/>"
        "<string name=\"distribution\" value=\"ggx\"/><float name=\"alphaU\" value=\"0.1\"/>"
        "<float name=\"alphaV\" value=\"0.2\"/></bsdf>\n"
        "<shape type=\"sphere\"><float name=\"radius\" value=\"1\"/><ref id=\"metal\"/></shape>\n"
        "<shape type=\"rectangle\"><boolean name=\"flipNormals\" value=\"true\"/>"
        "<transform name=\"toWorld\"><translate z=\"3\"/></transform>"
        "<emitter type=\"area\"><spectrum name=\"radiance\" value=\"10\"/></emitter></shape>\n"
        "<emitter type=\"constant\"><spectrum name=\"radiance\" value=\"0.1\"/></emitter>",
        {}, "0.6.0");
    EXPECT_EQ(scene.meshes.size(), 2u);
    EXPECT_EQ(scene.emitters.size(), 2u);
    EXPECT_EQ(scene.settings.maxDepth, 5);
    EXPECT_EQ(scene.settings.samplesPerPixel, 16);
    EXPECT_EQ(scene.film.width, 32);
    EXPECT_FLOAT_EQ(scene.materials[0].alphaV, 0.2f);
    EXPECT_TRUE(scene.warnings.empty()) << allWarnings(scene);
}

}  // namespace
}  // namespace pg::loader_test
