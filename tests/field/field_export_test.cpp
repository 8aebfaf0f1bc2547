#include <cstddef>
#include <cstring>
#include <limits>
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

// The C++ twin of the shaders' lookup (exportedDistribution: walk, load, warp) against
// Field::findDistribution with the scalar references: same region, the warp bit for bit (the
// shared warp is warpMixtureScalar operation for operation), same weights and kappas.
TEST(FieldExport, ExportedDistributionIsTheFieldsWarpedMixture) {
    const SyntheticTarget target = makeMultiLobeTarget(5, glm::vec3(0.5f), 1.5f, 3);
    Field field(field_test::unitBox(), field_test::smallConfig(800));
    for (const auto& batch : field_test::syntheticBatches(target, field_test::unitBox(), 3, 1500)) {
        field.addSamples(batch);
        field.update();
    }
    ASSERT_GT(field.regions().size(), 2u);
    const FieldExport exported = exportField(field);
    for (int i = 0; i < 500; ++i) {
        const glm::vec3 x = glm::vec3(0.5f) + 0.7f * sphericalFibonacciPoint(i, 500);
        GuidingDistribution distribution;
        const bool guided = field.findDistribution(x, distribution, MixtureKernels::ScalarReference);
        pg_shared::PgVmfMixture shared;
        uint32_t region = 0;
        ASSERT_EQ(exportedDistribution(exported, x, shared, &region), guided) << i;
        EXPECT_EQ(region, field.tree().findRegion(x));
        EXPECT_EQ(exportedLeafNode(exported, x), field.tree().findLeafNode(x));
        if (!guided) continue;
        const VMFMixture& want = distribution.mixture();
        const VMFMixture got = fromSharedMixture(shared);
        ASSERT_EQ(got.lobeCount, want.lobeCount);
        for (int k = 0; k < want.lobeCount; ++k) {
            EXPECT_EQ(got.weight[k], want.weight[k]);
            EXPECT_EQ(got.kappa[k], want.kappa[k]);
            EXPECT_EQ(got.meanX[k], want.meanX[k]);
            EXPECT_EQ(got.meanY[k], want.meanY[k]);
            EXPECT_EQ(got.meanZ[k], want.meanZ[k]);
            EXPECT_EQ(got.distance[k], want.distance[k]);
        }
    }
}

TEST(FieldExport, RegionsWithoutParallaxAreNotWarped) {
    FieldExport exported;
    VMFMixture mixture;
    const VMFLobe lobes[2] = {{{0, 0, 1}, 10.0f, 0.5f}, {{1, 0, 0}, 3.0f, 0.5f}};
    const float distances[2] = {2.0f, 5.0f};
    makeMixture(lobes, mixture, distances);
    appendExportedRegion(exported, mixture, glm::vec3(1.0f), true, false);
    appendExportedRegion(exported, mixture, glm::vec3(1.0f), true, true);
    appendExportedRegion(exported, mixture, glm::vec3(1.0f), false, true);
    ASSERT_EQ(exported.regions.size(), 3u);
    EXPECT_EQ(exported.header.regionCount, 3u);
    EXPECT_EQ(exported.header.lobeCount, 4u);
    EXPECT_EQ(exported.regions[0].flags, GUIDING_REGION_VALID);
    EXPECT_EQ(exported.regions[1].flags, GUIDING_REGION_VALID | GUIDING_REGION_PARALLAX);
    EXPECT_EQ(exported.regions[2].flags, 0u);
    EXPECT_EQ(exported.regions[2].lobeCount, 0u);
    pg_shared::PgVmfMixture shared;
    ASSERT_TRUE(exportedRegionDistribution(exported, 0, glm::vec3(-3.0f), shared));
    EXPECT_EQ(shared.lobes[0].mean, glm::vec3(0, 0, 1));
    EXPECT_EQ(shared.lobes[1].distance, 5.0f);
    ASSERT_TRUE(exportedRegionDistribution(exported, 1, glm::vec3(-3.0f), shared));
    EXPECT_NE(shared.lobes[0].mean, glm::vec3(0, 0, 1));
    const VMFMixture warped = warpMixtureScalar(mixture, glm::vec3(1.0f), glm::vec3(-3.0f));
    EXPECT_EQ(shared.lobes[0].mean, glm::vec3(warped.meanX[0], warped.meanY[0], warped.meanZ[0]));
    EXPECT_EQ(shared.lobes[1].distance, warped.distance[1]);
    EXPECT_FALSE(exportedRegionDistribution(exported, 2, glm::vec3(0.0f), shared));
    EXPECT_EQ(shared.lobeCount, 0u);
}

TEST(FieldExport, SharedMixtureConversionsRoundTrip) {
    VMFMixture mixture;
    for (int k = 0; k < 7; ++k)
        setLobe(mixture, k, VMFLobe{sphericalFibonacciPoint(k, 7), 0.5f * k, 0.1f * (k + 1)},
                k % 2 ? 1.5f * k : std::numeric_limits<float>::infinity());
    mixture.lobeCount = 7;
    const VMFMixture back = fromSharedMixture(toSharedMixture(mixture));
    EXPECT_EQ(std::memcmp(&back, &mixture, offsetof(VMFMixture, lobeCount) + sizeof(int32_t)), 0);
    BsdfApproximation bsdf;
    bsdf.normal = glm::vec3(0, 1, 0);
    bsdf.diffuseWeight = 0.25f;
    bsdf.glossy = VMFLobe{{1, 0, 0}, 40.0f, 0.75f};
    const pg_shared::PgBsdfApproximation shared = toSharedBsdfApproximation(bsdf);
    EXPECT_EQ(shared.normal, bsdf.normal);
    EXPECT_EQ(shared.diffuseWeight, 0.25f);
    EXPECT_EQ(shared.glossyMean, bsdf.glossy.mean);
    EXPECT_EQ(shared.glossyKappa, 40.0f);
    EXPECT_EQ(shared.glossyWeight, 0.75f);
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
