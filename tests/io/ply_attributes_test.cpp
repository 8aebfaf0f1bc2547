// PLY mesh attributes (Mitsuba 3's rules): colours with and without prefix, <prefix>_<postfix>
// groups, integer normalisation and sRGB decoding, face values repeated over fans and dropped
// with degenerate triangles, and the properties that are ignored with a warning.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "io_test_files.h"
#include "scenes/io/mesh_io.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

using io_test::appendBytes;
using io_test::TempDirTest;

class PlyAttributes : public TempDirTest {};

enum class Format { Ascii, LittleEndian, BigEndian };

struct Property {
    std::string type;  // PLY scalar type name
    std::string name;
};

struct Face {
    std::vector<uint32_t> indices;
    std::vector<double> values;  // one per face property
};

void appendTyped(std::string& file, const std::string& type, double value, bool bigEndian) {
    if (type == "char") appendBytes(file, int8_t(value), bigEndian);
    else if (type == "uchar") appendBytes(file, uint8_t(value), bigEndian);
    else if (type == "short") appendBytes(file, int16_t(value), bigEndian);
    else if (type == "ushort") appendBytes(file, uint16_t(value), bigEndian);
    else if (type == "int") appendBytes(file, int32_t(value), bigEndian);
    else if (type == "uint") appendBytes(file, uint32_t(value), bigEndian);
    else if (type == "double") appendBytes(file, value, bigEndian);
    else appendBytes(file, float(value), bigEndian);
}

// A PLY file: float x y z followed by `vertexProperties` (rows hold x y z and then their
// values), and faces with an index list followed by `faceProperties`.
std::string makePly(Format format, const std::vector<Property>& vertexProperties,
                    const std::vector<std::vector<double>>& vertices,
                    const std::vector<Property>& faceProperties, const std::vector<Face>& faces) {
    const char* formatName = format == Format::Ascii          ? "ascii"
                             : format == Format::LittleEndian ? "binary_little_endian"
                                                              : "binary_big_endian";
    std::ostringstream header;
    header << "ply\nformat " << formatName << " 1.0\nelement vertex " << vertices.size()
           << "\nproperty float x\nproperty float y\nproperty float z\n";
    for (const Property& property : vertexProperties)
        header << "property " << property.type << " " << property.name << "\n";
    header << "element face " << faces.size() << "\nproperty list uchar int vertex_indices\n";
    for (const Property& property : faceProperties)
        header << "property " << property.type << " " << property.name << "\n";
    header << "end_header\n";
    std::string file = header.str();
    const bool bigEndian = format == Format::BigEndian;
    if (format == Format::Ascii) {
        std::ostringstream body;
        body.precision(9);
        for (const std::vector<double>& row : vertices) {
            for (double value : row) body << value << " ";
            body << "\n";
        }
        for (const Face& face : faces) {
            body << face.indices.size();
            for (uint32_t index : face.indices) body << " " << index;
            for (double value : face.values) body << " " << value;
            body << "\n";
        }
        return file + body.str();
    }
    for (const std::vector<double>& row : vertices)
        for (size_t k = 0; k < row.size(); ++k)
            appendTyped(file, k < 3 ? "float" : vertexProperties[k - 3].type, row[k], bigEndian);
    for (const Face& face : faces) {
        appendBytes(file, uint8_t(face.indices.size()), bigEndian);
        for (uint32_t index : face.indices) appendBytes(file, int32_t(index), bigEndian);
        for (size_t k = 0; k < face.values.size(); ++k)
            appendTyped(file, faceProperties[k].type, face.values[k], bigEndian);
    }
    return file;
}

const MeshAttribute* findAttribute(const Mesh& mesh, const std::string& name) {
    for (const MeshAttribute& attribute : mesh.attributes)
        if (attribute.name == name) return &attribute;
    return nullptr;
}

std::string joined(const std::vector<std::string>& lines) {
    std::string text;
    for (const std::string& line : lines) text += line + "\n";
    return text;
}

// A unit quad and a triangle above it; uchar vertex colours and a float face weight.
std::string colorAndWeightPly(Format format) {
    return makePly(format, {{"uchar", "r"}, {"uchar", "g"}, {"uchar", "b"}},
                   {{0, 0, 0, 255, 128, 0},
                    {1, 0, 0, 0, 0, 0},
                    {1, 1, 0, 255, 255, 255},
                    {0, 1, 0, 128, 0, 255},
                    {0.5, 0.5, 1, 1, 2, 3}},
                   {{"float", "weight_0"}}, {{{0, 1, 2, 3}, {0.25}}, {{0, 1, 4}, {0.75}}});
}

TEST_F(PlyAttributes, UcharColorAndFaceWeightInAsciiAndBothEndians) {
    const float decoded128 = 0.21586f;  // sRGB-decoded 128 / 255
    for (Format format : {Format::Ascii, Format::LittleEndian, Format::BigEndian}) {
        SCOPED_TRACE(int(format));
        const MeshReadResult result =
            readPly(writeFile("color.ply", colorAndWeightPly(format)));
        const Mesh& mesh = result.mesh;
        EXPECT_TRUE(result.warnings.empty()) << joined(result.warnings);
        ASSERT_EQ(mesh.attributes.size(), 2u);
        const MeshAttribute& color = mesh.attributes[0];
        EXPECT_EQ(color.name, "vertex_color");
        EXPECT_FALSE(color.perFace);
        EXPECT_EQ(color.dimension, 3);
        ASSERT_EQ(color.values.size(), 15u);
        EXPECT_EQ(color.values[0], 1.0f);
        EXPECT_NEAR(color.values[1], decoded128, 1e-5f);
        EXPECT_EQ(color.values[2], 0.0f);
        EXPECT_NEAR(color.values[9], decoded128, 1e-5f);
        EXPECT_EQ(color.values[11], 1.0f);
        EXPECT_NEAR(color.values[12], 1.0f / 255.0f / 12.92f, 1e-8f);  // linear part
        // The quad fans into two triangles that both carry its value.
        ASSERT_EQ(mesh.triangles.size(), 3u);
        const MeshAttribute& weight = mesh.attributes[1];
        EXPECT_EQ(weight.name, "face_weight");
        EXPECT_TRUE(weight.perFace);
        EXPECT_EQ(weight.dimension, 1);
        EXPECT_EQ(weight.values, (std::vector<float>{0.25f, 0.25f, 0.75f}));
    }
}

TEST_F(PlyAttributes, FloatRedGreenBlueAlphaIsFourFloatsAsStored) {
    const std::string file =
        makePly(Format::LittleEndian,
                {{"float", "red"}, {"float", "green"}, {"float", "blue"}, {"float", "alpha"}},
                {{0, 0, 0, 0.5, 2.5, -1, 0.25}, {1, 0, 0, 0, 0, 0, 1}, {0, 1, 0, 1, 1, 1, 1}},
                {}, {{{0, 1, 2}, {}}});
    const MeshReadResult result = readPly(writeFile("rgba.ply", file));
    EXPECT_TRUE(result.warnings.empty()) << joined(result.warnings);
    ASSERT_EQ(result.mesh.attributes.size(), 1u);
    const MeshAttribute& color = result.mesh.attributes[0];
    EXPECT_EQ(color.name, "vertex_color");
    EXPECT_EQ(color.dimension, 4);
    ASSERT_EQ(color.values.size(), 12u);
    EXPECT_EQ(color.values[0], 0.5f);
    EXPECT_EQ(color.values[1], 2.5f);
    EXPECT_EQ(color.values[2], -1.0f);
    EXPECT_EQ(color.values[3], 0.25f);
}

TEST_F(PlyAttributes, PrefixedGroupsAndFaceColor) {
    const std::string file = makePly(
        Format::Ascii,
        {{"float", "nx"}, {"float", "ny"}, {"float", "nz"}, {"float", "foo_x"},
         {"float", "foo_y"}, {"float", "foo_z"}, {"float", "u"}, {"float", "v"},
         {"float", "albedo_r"}, {"float", "albedo_g"}, {"float", "albedo_b"},
         {"double", "weight_0"}, {"float", "index_1"}},
        {{0, 0, 0, 0, 0, 1, 1, 2, 3, 0, 0, 0.1, 0.2, 0.3, 7, 8},
         {1, 0, 0, 0, 0, 1, 4, 5, 6, 1, 0, 0.4, 0.5, 0.6, 9, 10},
         {0, 1, 0, 0, 0, 1, 7, 8, 9, 0, 1, 0.7, 0.8, 0.9, 11, 12}},
        {{"float", "r"}, {"float", "g"}, {"float", "b"}}, {{{0, 1, 2}, {0.1, 0.2, 0.3}}});
    const MeshReadResult result = readPly(writeFile("groups.ply", file));
    EXPECT_TRUE(result.warnings.empty()) << joined(result.warnings);
    const Mesh& mesh = result.mesh;
    ASSERT_EQ(mesh.uvs.size(), 3u);
    ASSERT_EQ(mesh.attributes.size(), 5u);
    EXPECT_EQ(mesh.attributes[0].name, "vertex_foo");
    EXPECT_EQ(mesh.attributes[1].name, "vertex_albedo_color");
    EXPECT_EQ(mesh.attributes[2].name, "vertex_weight");
    EXPECT_EQ(mesh.attributes[3].name, "vertex_index");
    EXPECT_EQ(mesh.attributes[4].name, "face_color");
    EXPECT_EQ(mesh.attributes[0].dimension, 3);
    EXPECT_EQ(mesh.attributes[0].values,
              (std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8, 9}));
    EXPECT_EQ(mesh.attributes[1].dimension, 3);
    EXPECT_EQ(mesh.attributes[1].values[5], 0.6f);
    EXPECT_EQ(mesh.attributes[2].dimension, 1);
    EXPECT_EQ(mesh.attributes[2].values, (std::vector<float>{7, 9, 11}));
    EXPECT_EQ(mesh.attributes[3].values, (std::vector<float>{8, 10, 12}));
    EXPECT_TRUE(mesh.attributes[4].perFace);
    EXPECT_EQ(mesh.attributes[4].values, (std::vector<float>{0.1f, 0.2f, 0.3f}));
}

TEST_F(PlyAttributes, IntegerAttributesAreNormalisedAndSrgbDecoded) {
    const std::string file =
        makePly(Format::BigEndian,
                {{"char", "tilt_0"}, {"short", "lean_0"}, {"ushort", "mask_1"}, {"uint", "big_0"}},
                {{0, 0, 0, -127, -32768, 65535, 4294967295.0},
                 {1, 0, 0, 127, 0, 0, 0},
                 {0, 1, 0, 64, 32767, 32768, 1}},
                {}, {{{0, 1, 2}, {}}});
    const MeshReadResult result = readPly(writeFile("int.ply", file));
    ASSERT_EQ(result.mesh.attributes.size(), 4u);
    const std::vector<float>& tilt = findAttribute(result.mesh, "vertex_tilt")->values;
    EXPECT_EQ(tilt[0], -1.0f);
    EXPECT_EQ(tilt[1], 1.0f);
    const double encoded = 64.0 / 127.0;
    EXPECT_NEAR(tilt[2], std::pow((encoded + 0.055) / 1.055, 2.4), 1e-6);
    const std::vector<float>& lean = findAttribute(result.mesh, "vertex_lean")->values;
    EXPECT_EQ(lean[0], -1.0f);  // -32768 / 32767 clamped to -1
    EXPECT_EQ(lean[1], 0.0f);
    EXPECT_EQ(lean[2], 1.0f);
    const std::vector<float>& mask = findAttribute(result.mesh, "vertex_mask")->values;
    EXPECT_EQ(mask[0], 1.0f);
    EXPECT_NEAR(mask[2], std::pow((32768.0 / 65535.0 + 0.055) / 1.055, 2.4), 1e-6);
    const std::vector<float>& big = findAttribute(result.mesh, "vertex_big")->values;
    EXPECT_EQ(big[0], 1.0f);
    EXPECT_EQ(big[1], 0.0f);
}

TEST_F(PlyAttributes, PropertiesThatFormNoAttributeAreIgnoredWithAWarning) {
    const std::vector<std::string> names = {
        "bar_x",  "bar_y",  "quality", "baz_x",  "baz_z",  "baz_w",  "foo_xy", "keep_0",
        "spin_y", "spin_z", "keep_1",  "quat_x", "quat_y", "quat_z", "quat_w"};
    std::vector<Property> properties;
    for (const std::string& name : names) properties.push_back({"float", name});
    std::vector<std::vector<double>> vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    for (size_t i = 0; i < vertices.size(); ++i)
        for (size_t k = 0; k < names.size(); ++k) vertices[i].push_back(double(10 * i + k));
    const MeshReadResult result =
        readPly(writeFile("attrs.ply", makePly(Format::Ascii, properties, vertices, {},
                                               {{{0, 1, 2}, {}}})));
    ASSERT_EQ(result.mesh.attributes.size(), 1u);
    EXPECT_EQ(result.mesh.attributes[0].name, "vertex_keep");
    EXPECT_EQ(result.mesh.attributes[0].values, (std::vector<float>{7, 17, 27}));
    const std::vector<std::string> expected = {
        "attribute must have 1 or 3 fields (had 2): vertex_bar ignored",
        "property 'quality' of element 'vertex' ignored",
        "attribute postfix sequence is invalid: vertex_baz ignored",
        "property 'foo_xy' of element 'vertex' ignored",
        "attribute can't start with postfix 'y': vertex_spin ignored",
        "attribute prefix 'keep' already used by earlier properties: 'keep_1' ignored",
        "attribute must have 1 or 3 fields (had 4): vertex_quat ignored",
    };
    ASSERT_EQ(result.warnings.size(), expected.size()) << joined(result.warnings);
    for (size_t w = 0; w < expected.size(); ++w) {
        EXPECT_NE(result.warnings[w].find("attrs.ply:"), std::string::npos) << result.warnings[w];
        EXPECT_NE(result.warnings[w].find(expected[w]), std::string::npos) << result.warnings[w];
    }
    // The warning names the header line of the group's first property (bar_x: line 7).
    EXPECT_NE(result.warnings[0].find("attrs.ply:7:"), std::string::npos) << result.warnings[0];
}

TEST_F(PlyAttributes, NonFiniteValueIsAnErrorNamingVertexOrFace) {
    const std::string vertexNan =
        makePly(Format::Ascii, {{"float", "foo_0"}}, {{0, 0, 0, 1}, {1, 0, 0, 2}, {0, 1, 0, NAN}},
                {}, {{{0, 1, 2}, {}}});
    EXPECT_SCENE_ERROR_CONTAINING(readPly(writeFile("nan.ply", vertexNan)), "nan.ply",
                                  "vertex 2 has a NaN value in attribute 'vertex_foo'");
    const std::string faceInf = makePly(Format::LittleEndian, {},
                                        {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}},
                                        {{"float", "weight_0"}},
                                        {{{0, 1, 2}, {1}}, {{1, 3, 2}, {INFINITY}}});
    EXPECT_SCENE_ERROR_CONTAINING(readPly(writeFile("inf.ply", faceInf)), "inf.ply",
                                  "face 1 has a +Inf value in attribute 'face_weight'");
}

TEST_F(PlyAttributes, DegenerateAndShortFacesDropTheirEntries) {
    // Face 1 repeats a vertex (zero area), face 2 has only two vertices.
    const std::string file = makePly(
        Format::Ascii, {}, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}},
        {{"float", "weight_0"}},
        {{{0, 1, 2}, {1}}, {{0, 1, 1}, {2}}, {{0, 1}, {3}}, {{1, 3, 2}, {4}}});
    const MeshReadResult result = readPly(writeFile("degenerate.ply", file));
    EXPECT_EQ(result.droppedDegenerateTriangles, 2u);
    ASSERT_EQ(result.mesh.triangles.size(), 2u);
    ASSERT_EQ(result.mesh.attributes.size(), 1u);
    EXPECT_EQ(result.mesh.attributes[0].values, (std::vector<float>{1, 4}));
}

TEST_F(PlyAttributes, TwoAttributesOfOneNameAreAnError) {
    // r g b give vertex_color; color_0 gives vertex_color again.
    const std::string file = makePly(
        Format::Ascii, {{"float", "r"}, {"float", "g"}, {"float", "b"}, {"float", "color_0"}},
        {{0, 0, 0, 1, 1, 1, 1}, {1, 0, 0, 1, 1, 1, 1}, {0, 1, 0, 1, 1, 1, 1}}, {},
        {{{0, 1, 2}, {}}});
    EXPECT_SCENE_ERROR_CONTAINING(readPly(writeFile("twice.ply", file)), "twice.ply",
                                  "attribute 'vertex_color' already exists");
}

}  // namespace
}  // namespace pg
