#include <cstddef>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "field_test_support.h"
#include "guiding/field_export.h"
#include "guiding/sphere_utils.h"

namespace guiding {
namespace {

using namespace guiding_layout;

TEST(FieldExportLayout, SizesAndOffsetsMatchTheShaderLayout) {
    // std430 / scalar: vec4 members on 16-byte boundaries, structs multiples of 16 bytes.
    EXPECT_EQ(sizeof(GuidingFieldHeader), 48u);
    EXPECT_EQ(offsetof(GuidingFieldHeader, sceneUpper), 16u);
    EXPECT_EQ(offsetof(GuidingFieldHeader, nodeCount), 32u);
    EXPECT_EQ(offsetof(GuidingFieldHeader, layoutVersion), 44u);
    EXPECT_EQ(sizeof(GuidingKdNode), 16u);
    EXPECT_EQ(offsetof(GuidingKdNode, splitPosition), 4u);
    EXPECT_EQ(offsetof(GuidingKdNode, payload), 8u);
    EXPECT_EQ(sizeof(GuidingRegion), 32u);
    EXPECT_EQ(offsetof(GuidingRegion, firstLobe), 16u);
    EXPECT_EQ(offsetof(GuidingRegion, flags), 24u);
    EXPECT_EQ(sizeof(GuidingLobe), 32u);
    EXPECT_EQ(offsetof(GuidingLobe, weightAndDistance), 16u);
    EXPECT_EQ(GUIDING_MAX_LOBES, kMaxLobes);
    EXPECT_EQ(GUIDING_NODE_LEAF, KdNode::kLeaf);
}

// The part of the header GLSL sees (outside `#ifdef __cplusplus`) uses only the shared subset:
// no C++ tokens, no vec3 (whose std430 alignment differs from its size).
TEST(FieldExportLayout, HeaderOutsideCppGuardsIsGlslSubset) {
    std::ifstream in(std::string(PG_SOURCE_DIR) + "/shaders/shared/guiding_layout.h");
    ASSERT_TRUE(in) << "cannot read shaders/shared/guiding_layout.h";
    std::string line, glslPart;
    int cppDepth = 0, lineNumber = 0;
    while (std::getline(in, line)) {
        ++lineNumber;
        if (line.rfind("#ifdef __cplusplus", 0) == 0) { ++cppDepth; continue; }
        if (cppDepth > 0 && line.rfind("#endif", 0) == 0) { --cppDepth; continue; }
        if (cppDepth > 0) continue;
        const std::string code = line.substr(0, line.find("//"));
        for (const char* token : {"::", "namespace", "static_assert", "#include", "vec3",
                                  "uint32_t", "std", "template", "constexpr"})
            EXPECT_EQ(code.find(token), std::string::npos)
                << "line " << lineNumber << " uses '" << token << "': " << line;
        glslPart += code;
    }
    EXPECT_EQ(cppDepth, 0);
    EXPECT_NE(glslPart.find("struct GuidingLobe"), std::string::npos);
}

TEST(FieldExport, BuffersReproduceTheFieldsPdf) {
    const SyntheticTarget target = makeMultiLobeTarget(4, glm::vec3(0.5f), 1.5f, 12);
    Field field(field_test::unitBox(), field_test::smallConfig(800));
    for (const auto& batch : field_test::syntheticBatches(target, field_test::unitBox(), 2, 1200)) {
        field.addSamples(batch);
        field.update();
    }
    const FieldExport exported = exportField(field);
    EXPECT_EQ(exported.header.nodeCount, field.tree().nodes().size());
    EXPECT_EQ(exported.header.regionCount, field.regions().size());
    EXPECT_EQ(exported.header.layoutVersion, uint32_t(GUIDING_LAYOUT_VERSION));
    EXPECT_EQ(exported.header.lobeCount, exported.lobes.size());
    size_t lobes = 0;
    for (size_t r = 0; r < field.regions().size(); ++r) {
        const GuidingRegion& region = exported.regions[r];
        EXPECT_EQ(region.firstLobe, lobes);
        EXPECT_EQ(region.lobeCount, uint32_t(field.regions()[r].fit.mixture.lobeCount));
        EXPECT_TRUE(region.flags & GUIDING_REGION_VALID);
        EXPECT_TRUE(region.flags & GUIDING_REGION_PARALLAX);
        lobes += region.lobeCount;
    }
    EXPECT_EQ(exported.byteSize(), 48 + 16 * exported.nodes.size() + 32 * exported.regions.size() +
                                       32 * exported.lobes.size());
    for (int i = 0; i < 300; ++i) {
        const glm::vec3 x = glm::vec3(0.5f) + 0.49f * sphericalFibonacciPoint(i, 300);
        const glm::vec3 w = sphericalFibonacciPoint((i * 7) % 300, 300);
        const float expected = field.pdf(x, w);
        EXPECT_NEAR(exportedMixturePdf(exported, x, w), expected, 1e-5f * expected + 1e-30f);
    }
}

TEST(FieldExport, UnfittedRegionsAreMarkedInvalid) {
    Field field(field_test::unitBox(), field_test::smallConfig());
    const FieldExport exported = exportField(field);
    ASSERT_EQ(exported.regions.size(), 1u);
    EXPECT_EQ(exported.regions[0].flags & GUIDING_REGION_VALID, 0u);
    EXPECT_EQ(exported.regions[0].lobeCount, 0u);
    EXPECT_EQ(exportedMixturePdf(exported, glm::vec3(0.5f), glm::vec3(0, 0, 1)), 0.0f);
}

}  // namespace
}  // namespace guiding
