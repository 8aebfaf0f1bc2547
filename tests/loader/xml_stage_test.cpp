// The textual stage: malformed XML, <default> and $name substitution with -D overrides,
// <include> with relative paths and cycle detection, ids and refs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "loader_test_helpers.h"
#include "scenes/mitsuba/xml_nodes.h"

namespace pg::loader_test {
namespace {

using ::testing::HasSubstr;

TEST(XmlStage, MalformedXmlNamesFileLineAndColumn) {
    std::string xml = "<scene version=\"3.0.0\">\n  <shape type=\"cube\">\n    <float name=\"x\" value=\"1\">\n</scene>\n";
    try {
        loadMitsubaSceneFromString(xml, "broken.xml");
        FAIL() << "malformed XML loaded";
    } catch (const SceneError& error) {
        EXPECT_THAT(error.what(), HasSubstr("broken.xml:4:"));
        EXPECT_THAT(error.what(), HasSubstr("malformed XML"));
    }
}

TEST(XmlStage, RootMustBeScene) {
    try {
        loadMitsubaSceneFromString("<shape type=\"cube\"/>", "root.xml");
        FAIL();
    } catch (const SceneError& error) {
        EXPECT_THAT(error.what(), HasSubstr("root.xml:1"));
        EXPECT_THAT(error.what(), HasSubstr("<scene>"));
    }
}

TEST(XmlStage, NodesRememberTheirLines) {
    mitsuba::XmlDocument document = mitsuba::parseXmlString(
        "<scene version=\"0.6.0\">\n\n  <shape type=\"cube\">\n    <float name=\"a\" value=\"1\"/>\n"
        "  </shape>\n</scene>",
        "lines.xml", {});
    ASSERT_EQ(document.root.children.size(), 1u);
    EXPECT_EQ(document.root.children[0].location.line, 3);
    EXPECT_EQ(document.root.children[0].children[0].location.line, 4);
    EXPECT_EQ(document.majorVersion, 0);
    EXPECT_EQ(document.version, "0.6.0");
}

TEST(XmlStage, DefaultsSubstituteAndOverridesWin) {
    const std::string body =
        "<default name=\"spp\" value=\"7\"/>\n"
        "<default name=\"res\" value=\"32\"/>\n"
        "<default name=\"resx\" value=\"48\"/>\n"
        "<sensor type=\"perspective\">\n"
        "  <sampler type=\"independent\"><integer name=\"sample_count\" value=\"$spp\"/></sampler>\n"
        "  <film type=\"hdrfilm\"><integer name=\"width\" value=\"$resx\"/>"
        "<integer name=\"height\" value=\"$res\"/></film>\n"
        "</sensor>";
    Scene scene = load(body);
    EXPECT_EQ(scene.settings.samplesPerPixel, 7);
    EXPECT_EQ(scene.film.width, 48);  // $resx is not $res followed by "x"
    EXPECT_EQ(scene.film.height, 32);

    MitsubaLoadOptions options;
    options.parameters["spp"] = "3";
    options.parameters["res"] = "16";
    Scene overridden = load(body, options);
    EXPECT_EQ(overridden.settings.samplesPerPixel, 3);
    EXPECT_EQ(overridden.film.height, 16);
    EXPECT_EQ(overridden.film.width, 48);
}

TEST(XmlStage, DefaultAfterUseStillApplies) {
    Scene scene = load(
        "<integrator type=\"path\"><integer name=\"max_depth\" value=\"$depth\"/></integrator>\n"
        "<default name=\"depth\" value=\"9\"/>");
    EXPECT_EQ(scene.settings.maxDepth, 9);
}

TEST(XmlStage, UndefinedParameterIsAnErrorWithLine) {
    std::string message = loadError(
        "<integrator type=\"path\">\n  <integer name=\"max_depth\" value=\"$depth\"/>\n</integrator>");
    EXPECT_THAT(message, HasSubstr("test.xml:3"));
    EXPECT_THAT(message, HasSubstr("$depth"));
}

TEST(XmlStage, UnusedOverrideIsReported) {
    MitsubaLoadOptions options;
    options.parameters["nothing_uses_this"] = "1";
    Scene scene = load("", options);
    EXPECT_EQ(countWarningsContaining(scene, "nothing_uses_this"), 1) << allWarnings(scene);
}

TEST(XmlStage, DefaultWithoutValueIsAnError) {
    EXPECT_THAT(loadError("<default name=\"x\"/>"), HasSubstr("test.xml:2"));
}

TEST(XmlStage, IncludeIsRelativeToTheIncludingFile) {
    TemporaryFolder folder;
    folder.write("fragments/materials.xml",
                 "<scene version=\"3.0.0\">\n<bsdf type=\"diffuse\" id=\"grey\">"
                 "<rgb name=\"reflectance\" value=\"0.25\"/></bsdf>\n"
                 "<include filename=\"more/shape.xml\"/>\n</scene>");
    folder.write("fragments/more/shape.xml",
                 "<scene version=\"3.0.0\">\n<shape type=\"rectangle\"><ref id=\"grey\"/></shape>\n</scene>");
    std::string main = folder.write(
        "main.xml", "<scene version=\"3.0.0\">\n<include filename=\"fragments/materials.xml\"/>\n</scene>");
    Scene scene = loadMitsubaScene(main);
    ASSERT_EQ(scene.meshes.size(), 1u);
    const Material& material = scene.materials[size_t(scene.meshes[0].material)];
    EXPECT_EQ(material.name, "grey");
    EXPECT_FLOAT_EQ(scene.textures[size_t(material.reflectance)].value.x, 0.25f);
    // The shape remembers the file it came from.
    EXPECT_THAT(scene.meshes[0].source.file, HasSubstr("shape.xml"));
    EXPECT_EQ(scene.meshes[0].source.line, 2);
    // Both included files are listed, in the order read (for the scene's fingerprint).
    ASSERT_EQ(scene.sourceFiles.size(), 2u);
    EXPECT_THAT(scene.sourceFiles[0], HasSubstr("materials.xml"));
    EXPECT_THAT(scene.sourceFiles[1], HasSubstr("shape.xml"));
}

// Mitsuba 3's <path value="..."/> (the test suite's scenes start with
// <path value="../../../common"/>): a folder relative to the file that has the element, searched
// for meshes, textures and includes after the file's own folder.
TEST(XmlStage, PathElementAddsASearchFolder) {
    TemporaryFolder folder;
    folder.write("common/meshes/triangle.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    folder.write("common/fragments/material.xml",
                 "<scene version=\"3.0.0\">\n<bsdf type=\"diffuse\" id=\"grey\"/>\n</scene>");
    const std::string main = folder.write(
        "tests/scenes/one/scene.xml",
        "<scene version=\"3.0.0\">\n<path value=\"../../../common\"/>\n"
        "<include filename=\"fragments/material.xml\"/>\n"
        "<shape type=\"obj\"><string name=\"filename\" value=\"meshes/triangle.obj\"/>"
        "<ref id=\"grey\"/></shape>\n</scene>");
    const Scene scene = loadMitsubaScene(main);
    ASSERT_EQ(scene.meshes.size(), 1u);
    EXPECT_EQ(scene.meshes[0].triangles.size(), 1u);
    EXPECT_EQ(scene.materials[size_t(scene.meshes[0].material)].name, "grey");

    // A file next to the scene wins over the search folder.
    folder.write("tests/scenes/one/meshes/triangle.obj",
                 "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n");
    EXPECT_EQ(loadMitsubaScene(main).meshes[0].triangles.size(), 2u);

    // A folder that does not exist is an error naming the file, the line and the folder.
    const std::string broken = folder.write(
        "tests/scenes/two/scene.xml",
        "<scene version=\"3.0.0\">\n\n<path value=\"../nowhere\"/>\n</scene>");
    try {
        loadMitsubaScene(broken);
        FAIL() << "a missing <path> folder was accepted";
    } catch (const SceneError& error) {
        EXPECT_THAT(error.what(), HasSubstr("scene.xml:3"));
        EXPECT_THAT(error.what(), HasSubstr("nowhere"));
        EXPECT_THAT(error.what(), HasSubstr("is not a folder"));
    }
    EXPECT_THAT(loadError("<path/>"), HasSubstr("value"));
}

// <alias id="a" as="b"/>: a second id for the same object.
TEST(XmlStage, AliasGivesAnObjectASecondId) {
    const Scene scene = load(
        "<bsdf type=\"diffuse\" id=\"grey\"><rgb name=\"reflectance\" value=\"0.25\"/></bsdf>\n"
        "<alias id=\"grey\" as=\"wall\"/>\n<alias id=\"wall\" as=\"floor\"/>\n"
        "<shape type=\"rectangle\"><ref id=\"floor\"/></shape>");
    ASSERT_EQ(scene.meshes.size(), 1u);
    EXPECT_EQ(scene.materials[size_t(scene.meshes[0].material)].name, "grey");
    EXPECT_EQ(countWarningsContaining(scene, "never used"), 0) << allWarnings(scene);
    const std::string unknown = loadError("<alias id=\"nothing\" as=\"x\"/>");
    EXPECT_THAT(unknown, HasSubstr("test.xml:2"));
    EXPECT_THAT(unknown, HasSubstr("no object with id \"nothing\""));
    EXPECT_THAT(loadError("<bsdf type=\"diffuse\" id=\"a\"/>\n<bsdf type=\"diffuse\" id=\"b\"/>\n"
                          "<alias id=\"a\" as=\"b\"/>\n<shape type=\"rectangle\"><ref id=\"a\"/>"
                          "</shape>"),
                HasSubstr("id \"b\" is already used"));
}

// Mitsuba 0.x's <null id="..."/>: an id bound to no object; references to it add nothing.
TEST(XmlStage, NullObjectsAreIdsThatReferToNothing) {
    const Scene scene = load(
        "<null id=\"off\"/>\n"
        "<shape type=\"rectangle\"><ref id=\"off\"/></shape>\n"
        "<shape type=\"rectangle\"><ref name=\"bsdf\" id=\"off\"/><emitter type=\"area\"/></shape>",
        {}, "0.6.0");
    ASSERT_EQ(scene.meshes.size(), 2u);
    // No bsdf was added: both get the default diffuse material.
    for (const Mesh& mesh : scene.meshes)
        EXPECT_EQ(scene.materials[size_t(mesh.material)].type, MaterialType::Diffuse);
    EXPECT_THAT(loadError("<null/>"), HasSubstr("test.xml:2"));
    EXPECT_THAT(loadError("<null id=\"a\"/>\n<bsdf type=\"diffuse\" id=\"a\"/>"),
                HasSubstr("already used"));
}

// Media and phase functions at scene level are declarations (referenced by id, reported when
// unused); subsurface integrators are refused as what they are, naming the line.
TEST(XmlStage, SceneLevelMediaAreDeclarationsSubsurfaceIsRefused) {
    Scene scene = load("<integrator type=\"volpath\"/>\n<phase type=\"hg\" id=\"p\"/>\n"
                       "<medium type=\"homogeneous\" id=\"fog\"><ref id=\"p\"/></medium>\n"
                       "<sensor type=\"perspective\"><ref id=\"fog\"/></sensor>");
    ASSERT_EQ(scene.media.size(), 1u);
    EXPECT_EQ(scene.media[0].phase, PhaseFunctionType::HenyeyGreenstein);
    const std::string message = loadError("<subsurface type=\"dipole\" id=\"s\"/>");
    EXPECT_THAT(message, HasSubstr("test.xml:2"));
    EXPECT_THAT(message, HasSubstr("subsurface scattering integrators are not supported"));
}

TEST(XmlStage, IncludeCycleIsDetected) {
    TemporaryFolder folder;
    folder.write("a.xml", "<scene version=\"3.0.0\">\n<include filename=\"b.xml\"/>\n</scene>");
    folder.write("b.xml", "<scene version=\"3.0.0\">\n\n<include filename=\"a.xml\"/>\n</scene>");
    try {
        loadMitsubaScene(folder.path("a.xml"));
        FAIL() << "include cycle not detected";
    } catch (const SceneError& error) {
        EXPECT_THAT(error.what(), HasSubstr("b.xml:3"));
        EXPECT_THAT(error.what(), HasSubstr("include cycle"));
    }
}

TEST(XmlStage, MissingIncludeNamesTheCandidates) {
    std::string message = loadError("<include filename=\"nope/missing.xml\"/>");
    EXPECT_THAT(message, HasSubstr("test.xml:2"));
    EXPECT_THAT(message, HasSubstr("missing.xml"));
}

TEST(XmlStage, MissingSceneFileIsAnError) {
    EXPECT_THROW(loadMitsubaScene("/nonexistent/folder/scene.xml"), SceneError);
}

TEST(XmlStage, DuplicateIdIsAnError) {
    std::string message = loadError("<bsdf type=\"diffuse\" id=\"a\"/>\n<bsdf type=\"diffuse\" id=\"a\"/>");
    EXPECT_THAT(message, HasSubstr("test.xml:3"));
    EXPECT_THAT(message, HasSubstr("test.xml:2"));
}

TEST(XmlStage, RefMayPointForwardAndMustExist) {
    Scene scene = load("<shape type=\"cube\"><ref id=\"later\"/></shape>\n"
                       "<bsdf type=\"diffuse\" id=\"later\"/>");
    EXPECT_EQ(scene.materials[size_t(scene.meshes[0].material)].name, "later");
    std::string message = loadError("<shape type=\"cube\">\n  <ref id=\"nowhere\"/>\n</shape>");
    EXPECT_THAT(message, HasSubstr("test.xml:3"));
    EXPECT_THAT(message, HasSubstr("nowhere"));
}

TEST(XmlStage, MissingVersionWarns) {
    Scene scene = loadMitsubaSceneFromString("<scene><shape type=\"cube\"/></scene>", "v.xml");
    EXPECT_EQ(countWarningsContaining(scene, "version"), 1);
}

TEST(XmlStage, WarningCallbackSeesEveryWarningOnce) {
    static int calls = 0;
    calls = 0;
    MitsubaLoadOptions options;
    options.warningCallback = [](const std::string&) { ++calls; };
    Scene scene = load("<shape type=\"cube\"><float name=\"bogus\" value=\"1\"/></shape>", options);
    EXPECT_EQ(calls, int(scene.warnings.size()));
    EXPECT_EQ(countWarningsContaining(scene, "bogus"), 1);
}

}  // namespace
}  // namespace pg::loader_test
