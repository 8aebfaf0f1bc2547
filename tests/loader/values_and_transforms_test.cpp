// Strict number parsing, dialect name normalisation, and <transform> composition.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "loader_test_helpers.h"
#include "scenes/mitsuba/transforms.h"
#include "scenes/mitsuba/value_parsing.h"
#include "scenes/mitsuba/xml_nodes.h"

namespace pg::loader_test {
namespace {

using ::testing::HasSubstr;
using namespace pg::mitsuba;

const SourceLocation kWhere{"f.xml", 12};

TEST(ValueParsing, AcceptsPlainNumbers) {
    EXPECT_FLOAT_EQ(parseFiniteFloat(" 0.5 ", kWhere, "p"), 0.5f);
    EXPECT_FLOAT_EQ(parseFiniteFloat("-1e-3", kWhere, "p"), -1e-3f);
    EXPECT_FLOAT_EQ(parseFiniteFloat("+2", kWhere, "p"), 2.0f);
    EXPECT_EQ(parseFloatList("1, 2 3,4", kWhere, "p"), (std::vector<float>{1, 2, 3, 4}));
    EXPECT_EQ(parseInteger("-1", kWhere, "p"), -1);
    EXPECT_TRUE(parseBoolean("TRUE", kWhere, "p"));
    EXPECT_FALSE(parseBoolean("false", kWhere, "p"));
}

TEST(ValueParsing, RejectsGarbageNanInfAndOverflow) {
    for (const char* bad : {"", "abc", "1.0x", "nan", "NaN", "inf", "-inf", "1e999", "1,"}) {
        try {
            parseFiniteFloat(bad, kWhere, "bsdf 'diffuse': parameter 'alpha'");
            ADD_FAILURE() << "accepted '" << bad << "'";
        } catch (const SceneError& error) {
            EXPECT_THAT(error.what(), HasSubstr("f.xml:12"));
            EXPECT_THAT(error.what(), HasSubstr("alpha"));
        }
    }
    EXPECT_THROW(parseFloatList("1 nan 2", kWhere, "p"), SceneError);
    EXPECT_THROW(parseFloatList(" , ", kWhere, "p"), SceneError);
    EXPECT_THROW(parseInteger("1.5", kWhere, "p"), SceneError);
    EXPECT_THROW(parseInteger("1e3", kWhere, "p"), SceneError);
    EXPECT_THROW(parseInteger("99999999999", kWhere, "p"), SceneError);
    EXPECT_THROW(parseBoolean("yes", kWhere, "p"), SceneError);
}

TEST(ValueParsing, NormalisesBothDialectsToSnakeCase) {
    EXPECT_EQ(normalizeParameterName("toWorld"), "to_world");
    EXPECT_EQ(normalizeParameterName("intIOR"), "int_ior");
    EXPECT_EQ(normalizeParameterName("extIOR"), "ext_ior");
    EXPECT_EQ(normalizeParameterName("sampleCount"), "sample_count");
    EXPECT_EQ(normalizeParameterName("shapeIndex"), "shape_index");
    EXPECT_EQ(normalizeParameterName("fovAxis"), "fov_axis");
    EXPECT_EQ(normalizeParameterName("diffuseReflectance"), "diffuse_reflectance");
    EXPECT_EQ(normalizeParameterName("alphaU"), "alpha_u");
    EXPECT_EQ(normalizeParameterName("max_depth"), "max_depth");
    EXPECT_EQ(normalizeParameterName("uvscale"), "uvscale");
    EXPECT_EQ(normalizeParameterName("color0"), "color0");
}

XmlNode transformOf(const std::string& operations) {
    XmlDocument document = parseXmlString(
        "<scene version=\"3.0.0\"><transform name=\"t\">" + operations + "</transform></scene>",
        "t.xml", {});
    return document.root.children.at(0);
}

void expectNear(glm::vec3 actual, glm::vec3 expected, float tolerance = 1e-5f) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

glm::vec3 apply(const glm::mat4& m, glm::vec3 p) { return glm::vec3(m * glm::vec4(p, 1.0f)); }

TEST(Transforms, OperationsComposeInFileOrder) {
    // scale first, then translate: (1,0,0) -> (2,0,0) -> (2,0,5).
    glm::mat4 m = parseTransform(transformOf("<scale value=\"2\"/><translate z=\"5\"/>"));
    expectNear(apply(m, {1, 0, 0}), {2, 0, 5});
    // translate first, then scale: (1,0,0) -> (1,0,5) -> (2,0,10).
    glm::mat4 n = parseTransform(transformOf("<translate z=\"5\"/><scale value=\"2\"/>"));
    expectNear(apply(n, {1, 0, 0}), {2, 0, 10});
}

TEST(Transforms, RotateIsRightHandedInDegrees) {
    expectNear(apply(parseTransform(transformOf("<rotate z=\"1\" angle=\"90\"/>")), {1, 0, 0}), {0, 1, 0});
    expectNear(apply(parseTransform(transformOf("<rotate x=\"1\" angle=\"90\"/>")), {0, 1, 0}), {0, 0, 1});
    expectNear(apply(parseTransform(transformOf("<rotate value=\"0, 1, 0\" angle=\"90\"/>")), {0, 0, 1}),
               {1, 0, 0});
    expectNear(apply(parseTransform(transformOf("<rotate y=\"2\" angle=\"180\"/>")), {1, 0, 0}), {-1, 0, 0});
}

TEST(Transforms, ScaleAcceptsPerAxisAndUniformValues) {
    expectNear(apply(parseTransform(transformOf("<scale x=\"2\" y=\"3\"/>")), {1, 1, 1}), {2, 3, 1});
    expectNear(apply(parseTransform(transformOf("<scale value=\"1, 2, 3\"/>")), {1, 1, 1}), {1, 2, 3});
}

TEST(Transforms, MatrixIsRowMajor) {
    glm::mat4 m = parseTransform(transformOf("<matrix value=\"1 0 0 10  0 1 0 20  0 0 1 30  0 0 0 1\"/>"));
    expectNear(apply(m, {0, 0, 0}), {10, 20, 30});
    glm::mat4 r = parseTransform(transformOf("<matrix value=\"0 -1 0 0 1 0 0 0 0 0 1 0 0 0 0 1\"/>"));
    expectNear(apply(r, {1, 0, 0}), {0, 1, 0});
}

TEST(Transforms, LookAtHasMitsubaColumns) {
    glm::mat4 m;
    ASSERT_TRUE(lookAtMatrix({1, 2, 3}, {1, 2, 10}, {0, 1, 0}, &m));
    expectNear(glm::vec3(m[2]), {0, 0, 1});   // dir
    expectNear(glm::vec3(m[1]), {0, 1, 0});   // up
    expectNear(glm::vec3(m[0]), {1, 0, 0});   // left = cross(up, dir)
    expectNear(glm::vec3(m[3]), {1, 2, 3});   // origin
    EXPECT_FALSE(lookAtMatrix({0, 0, 0}, {0, 0, 0}, {0, 1, 0}, &m));
    EXPECT_FALSE(lookAtMatrix({0, 0, 0}, {0, 1, 0}, {0, 1, 0}, &m));
    glm::mat4 parsed = parseTransform(
        transformOf("<lookat origin=\"1, 2, 3\" target=\"1, 2, 10\" up=\"0, 1, 0\"/>"));
    for (int c = 0; c < 4; ++c) expectNear(glm::vec3(parsed[c]), glm::vec3(m[c]));
    // The camel-case spelling Mitsuba's schema also accepts.
    const glm::mat4 camel = parseTransform(
        transformOf("<lookAt origin=\"1, 2, 3\" target=\"1, 2, 10\" up=\"0, 1, 0\"/>"));
    for (int c = 0; c < 4; ++c) expectNear(glm::vec3(camel[c]), glm::vec3(m[c]));
}

TEST(Transforms, BadOperationsNameLineAndAttribute) {
    auto expectError = [](const std::string& ops, const std::string& needle) {
        try {
            parseTransform(transformOf(ops));
            ADD_FAILURE() << "accepted " << ops;
        } catch (const SceneError& error) {
            EXPECT_THAT(error.what(), HasSubstr("t.xml:1"));
            EXPECT_THAT(error.what(), HasSubstr(needle));
        }
    };
    expectError("<shear value=\"1\"/>", "shear");
    expectError("<matrix value=\"1 2 3\"/>", "16");
    expectError("<translate x=\"nan\"/>", "'x'");
    expectError("<rotate x=\"0\" angle=\"5\"/>", "axis");
    expectError("<rotate x=\"1\"/>", "angle");
    expectError("<lookat origin=\"0,0,0\" target=\"0,0,0\"/>", "degenerate");
    expectError("<scale/>", "scale");
}

}  // namespace
}  // namespace pg::loader_test
