// Shader-vs-CPU consistency of the guiding field on the device (issue 8): the shared mixture math
// run in compute shaders (shaders/tests/guiding_mixture_ops.comp, guiding_kdtree_lookup*.comp)
// over buffers uploaded by GuidingFieldBuffers, against the library's scalar references.
//  (a) 10^4 random mixture cases (tests/field/mixture_cases.h: 0-32 lobes, kappa 0 .. 2e7,
//      distances 0 .. 1e6 and +inf, query points at / near / far / on a lobe origin, directions
//      on a mean, antipodal, near and uniform): warped lobes vs warpMixtureScalar, pdf vs
//      mixturePdfScalar, samples vs sampleMixture, cosine and BSDF products (with the merge of
//      K*M > 32) vs productWithCosineScalar / productWithBsdfApproximationScalar.
//  (b) a Field trained on synthetic samples (hundreds of leaves): 10^5 points, many exactly on
//      split planes or a float beside them, on and outside the scene bounds: the shader's leaf
//      and region equal KdTree's, its pdf the library's; through texel and storage buffers.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "guiding/field.h"
#include "guiding/field_export.h"
#include "guiding/synthetic_samples.h"
#include "host/vulkan/command_stream.h"
#include "host/vulkan/compute_pipeline.h"
#include "host/vulkan/descriptor_set.h"
#include "host/vulkan/guiding_field_buffers.h"
#include "host/vulkan/vulkan_buffer.h"
#include "shaders/shared/guiding_test_layout.h"
#include "tests/field/mixture_cases.h"
#include "tests/field/mixture_compare.h"
#include "tests/vulkan/vulkan_test_support.h"

namespace pg::vk {
namespace {

using namespace guiding::mixture_cases;
using namespace guiding_test_layout;

class GuidingConsistencyTest : public test::VulkanTest {};

constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;

uint32_t groupsFor(size_t count) {
    return uint32_t((count + GUIDING_TEST_WORKGROUP_SIZE - 1) / GUIDING_TEST_WORKGROUP_SIZE);
}

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

GuidingTestCase packCase(const MixtureCase& c) {
    GuidingTestCase packed{};
    packed.queryPoint = glm::vec4(c.queryPoint, 0.0f);
    for (int d = 0; d < kDirections; ++d) packed.directions[d] = glm::vec4(c.directions[d], 0.0f);
    for (int s = 0; s < kSamples; ++s) packed.uniforms[s] = glm::vec4(c.uniforms[s], 0.0f);
    packed.cosineNormal = glm::vec4(c.cosineNormal, 0.0f);
    packed.bsdfNormalAndDiffuse = glm::vec4(c.bsdf.normal, c.bsdf.diffuseWeight);
    packed.bsdfGlossyMeanAndKappa = glm::vec4(c.bsdf.glossy.mean, c.bsdf.glossy.kappa);
    packed.bsdfGlossyWeight = glm::vec4(c.bsdf.glossy.weight, 0.0f, 0.0f, 0.0f);
    return packed;
}

pg_shared::PgVmfMixture unpackMixture(const GuidingLobe* lobes, uint32_t count) {
    pg_shared::PgVmfMixture mixture;
    mixture.lobeCount = count;
    for (uint32_t k = 0; k < GUIDING_MAX_LOBES; ++k)
        mixture.lobes[k] = pg_shared::pgUnpackGuidingLobe(lobes[k].meanAndKappa, lobes[k].weightAndDistance);
    return mixture;
}

SharedResults unpackResults(const GuidingTestMixtures& mixtures, const GuidingTestValues& values) {
    SharedResults got;
    got.valid = mixtures.counts.w == 1u;
    got.warped = unpackMixture(mixtures.warped, mixtures.counts.x);
    got.cosine = unpackMixture(mixtures.cosine, mixtures.counts.y);
    got.bsdf = unpackMixture(mixtures.bsdf, mixtures.counts.z);
    for (int d = 0; d < kDirections; ++d) {
        got.warpedPdf[d] = values.warpedPdf[d / 4][d % 4];
        got.cosinePdf[d] = values.cosinePdf[d / 4][d % 4];
        got.bsdfPdf[d] = values.bsdfPdf[d / 4][d % 4];
    }
    for (int s = 0; s < kSamples; ++s) {
        got.warpedSamples[s] = glm::vec3(values.warpedSamples[s]);
        got.cosineSamples[s] = glm::vec3(values.cosineSamples[s]);
        got.bsdfSamples[s] = glm::vec3(values.bsdfSamples[s]);
    }
    return got;
}

TEST_F(GuidingConsistencyTest, MixtureMathMatchesTheLibrarysScalarReferences) {
    const std::vector<MixtureCase> cases = makeMixtureCases(10000, 2024);
    GuidingFieldBuffers field(context());
    field.upload(exportCases(cases));

    ComputePipelineDescription description;
    description.shader = "tests/guiding_mixture_ops.comp";
    description.bindings = {{GUIDING_TEST_CASES_BINDING, DescriptorKind::StorageBuffer},
                            {GUIDING_TEST_MIXTURES_BINDING, DescriptorKind::StorageBuffer},
                            {GUIDING_TEST_VALUES_BINDING, DescriptorKind::StorageBuffer}};
    for (const PipelineBinding& binding : GuidingFieldBuffers::pipelineBindings())
        description.bindings.push_back(binding);
    description.pushConstantSize = sizeof(GuidingTestPush);
    ComputePipeline pipeline(context(), description);

    std::vector<GuidingTestCase> packed;
    for (const MixtureCase& c : cases) packed.push_back(packCase(c));
    VulkanBuffer input(context(), packed.size() * sizeof(GuidingTestCase), kStorage,
                       VulkanMemoryKind::HostUpload);
    input.uploadValues<GuidingTestCase>(packed);
    VulkanBuffer mixtures(context(), cases.size() * sizeof(GuidingTestMixtures), kStorage,
                          VulkanMemoryKind::HostReadback);
    VulkanBuffer values(context(), cases.size() * sizeof(GuidingTestValues), kStorage,
                        VulkanMemoryKind::HostReadback);
    DescriptorSet set(pipeline);
    set.bindBuffer(GUIDING_TEST_CASES_BINDING, input)
        .bindBuffer(GUIDING_TEST_MIXTURES_BINDING, mixtures)
        .bindBuffer(GUIDING_TEST_VALUES_BINDING, values);
    field.bind(set);

    const auto start = std::chrono::steady_clock::now();
    CommandStream stream(context());
    stream.dispatch(pipeline, set, GuidingTestPush{uint32_t(cases.size())}, groupsFor(cases.size()));
    stream.computeToHostBarrier();
    stream.submitAndWait();
    const double deviceSeconds = secondsSince(start);
    const std::vector<GuidingTestMixtures> gotMixtures = mixtures.downloadValues<GuidingTestMixtures>(cases.size());
    const std::vector<GuidingTestValues> gotValues = values.downloadValues<GuidingTestValues>(cases.size());

    CaseTrackers trackers;
    for (size_t i = 0; i < cases.size(); ++i)
        compareCase(cases[i], referenceResults(cases[i]), unpackResults(gotMixtures[i], gotValues[i]),
                    trackers, i);
    std::printf("%zu mixture cases on %s in %.2f s (first dispatch: includes compiling the "
                "pipeline)\nshader vs library scalar references:\n%s\n",
                cases.size(), context().deviceName().c_str(), deviceSeconds,
                trackers.summary().c_str());
    EXPECT_TRUE(trackers.ok()) << trackers.summary();
    EXPECT_GT(trackers.mergedMixtures, 1000u);
}

// A field with a few hundred leaves from synthetic samples (guiding/synthetic_samples.h).
guiding::Field trainedField() {
    guiding::PositionBounds box;
    box.lower = glm::vec3(-2.0f, 0.0f, -1.0f);
    box.upper = glm::vec3(3.0f, 2.0f, 4.0f);
    guiding::FieldConfig config;
    config.splitSampleThreshold = 400;
    config.threads = 2;
    config.seed = 77;
    config.fit.maxLobes = 8;
    config.fit.initialLobes = 4;
    guiding::Field field(box, config);
    const guiding::SyntheticTarget target = guiding::makeMultiLobeTarget(3, glm::vec3(0.5f, 1.0f, 1.5f), 2.0f, 5);
    for (int iteration = 0; iteration < 3; ++iteration) {
        field.addSamples(guiding::generateSyntheticSamples(target, box, 40000, 9, 0.5f,
                                                           uint64_t(iteration) * 40000));
        field.update();
    }
    return field;
}

// 10^5 points: in and around the box, exactly on split planes and one float beside them, on the
// box faces, and far outside.
std::vector<GuidingTestPoint> lookupPoints(const guiding::Field& field, size_t count) {
    std::mt19937_64 engine(31);
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    const glm::vec3 lower = field.sceneBounds().lower, upper = field.sceneBounds().upper;
    std::vector<uint32_t> inner;
    for (uint32_t n = 0; n < field.tree().nodes().size(); ++n)
        if (!field.tree().nodes()[n].isLeaf()) inner.push_back(n);
    auto inBox = [&](float margin) {
        const glm::vec3 t(uniform(engine), uniform(engine), uniform(engine));
        return lower - margin * (upper - lower) + t * (1.0f + 2.0f * margin) * (upper - lower);
    };
    std::vector<GuidingTestPoint> points(count);
    for (size_t i = 0; i < count; ++i) {
        glm::vec3 p = inBox(0.2f);
        const int kind = int(i % 10);
        if (kind < 4 && !inner.empty()) {  // on a split plane, or the float below / above it
            const guiding::KdNode& node = field.tree().nodes()[inner[engine() % inner.size()]];
            p[node.axis] = node.splitPosition;
            if (kind == 1) p[node.axis] = std::nextafter(node.splitPosition, -INFINITY);
            if (kind == 2) p[node.axis] = std::nextafter(node.splitPosition, INFINITY);
        } else if (kind == 4) {  // on a face of the scene bounds
            const int axis = int(engine() % 3);
            p[axis] = (engine() % 2) ? upper[axis] : lower[axis];
        } else if (kind == 5) {  // far outside
            p = 1e6f * (glm::vec3(uniform(engine), uniform(engine), uniform(engine)) - 0.5f);
        }
        const glm::vec3 w = glm::normalize(glm::vec3(uniform(engine), uniform(engine), uniform(engine)) - 0.5f);
        points[i] = GuidingTestPoint{glm::vec4(p, 0.0f), glm::vec4(w, 0.0f)};
    }
    return points;
}

TEST_F(GuidingConsistencyTest, KdTreeLookupMatchesTheField) {
    const guiding::Field field = trainedField();
    const size_t leaves = field.tree().leafCount();
    EXPECT_GE(leaves, 100u);
    const std::vector<GuidingTestPoint> points = lookupPoints(field, 100000);
    const guiding::FieldExport exported = guiding::exportField(field);
    GuidingFieldBuffers buffers(context());
    buffers.upload(exported);

    // The library's answers: leaf, region, and the pdf with the scalar reference kernels.
    std::vector<GuidingTestLookup> expected(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
        const glm::vec3 p(points[i].position);
        expected[i].leafNode = field.tree().findLeafNode(p);
        ASSERT_EQ(guiding::exportedLeafNode(exported, p), expected[i].leafNode) << "C++ export walk, point " << i;
        expected[i].region = field.tree().findRegion(p);
        guiding::GuidingDistribution distribution;
        const bool guided = field.findDistribution(p, distribution, guiding::MixtureKernels::ScalarReference);
        expected[i].guided = guided ? 1u : 0u;
        expected[i].pdf = guided ? distribution.pdf(glm::vec3(points[i].direction)) : 0.0f;
    }

    VulkanBuffer input(context(), points.size() * sizeof(GuidingTestPoint), kStorage, VulkanMemoryKind::HostUpload);
    input.uploadValues<GuidingTestPoint>(points);
    VulkanBuffer output(context(), points.size() * sizeof(GuidingTestLookup), kStorage,
                        VulkanMemoryKind::HostReadback);
    for (GuidingFieldAccess access : {GuidingFieldAccess::TexelBuffers, GuidingFieldAccess::StorageBuffers}) {
        const bool texel = access == GuidingFieldAccess::TexelBuffers;
        SCOPED_TRACE(texel ? "texel buffers" : "storage buffers");
        ComputePipelineDescription description;
        description.shader = texel ? "tests/guiding_kdtree_lookup.comp" : "tests/guiding_kdtree_lookup_storage.comp";
        description.bindings = {{GUIDING_TEST_POINTS_BINDING, DescriptorKind::StorageBuffer},
                                {GUIDING_TEST_LOOKUPS_BINDING, DescriptorKind::StorageBuffer}};
        for (const PipelineBinding& binding : GuidingFieldBuffers::pipelineBindings(access))
            description.bindings.push_back(binding);
        description.pushConstantSize = sizeof(GuidingTestPush);
        ComputePipeline pipeline(context(), description);
        DescriptorSet set(pipeline);
        set.bindBuffer(GUIDING_TEST_POINTS_BINDING, input).bindBuffer(GUIDING_TEST_LOOKUPS_BINDING, output);
        buffers.bind(set);
        CommandStream stream(context());
        // The first run compiles the pipeline; the next three are timed.
        double seconds = 0.0;
        for (int run = 0; run < 4; ++run) {
            output.fillZero();
            const auto start = std::chrono::steady_clock::now();
            stream.dispatch(pipeline, set, GuidingTestPush{uint32_t(points.size())}, groupsFor(points.size()));
            stream.computeToHostBarrier();
            stream.submitAndWait();
            if (run > 0) seconds += secondsSince(start) / 3.0;
        }
        const std::vector<GuidingTestLookup> got = output.downloadValues<GuidingTestLookup>(points.size());
        ErrorTracker pdf("field pdf", 1e-4, 1e-7);
        size_t leafMismatches = 0;
        for (size_t i = 0; i < points.size(); ++i) {
            const glm::vec3 p(points[i].position);
            if (got[i].leafNode != expected[i].leafNode || got[i].region != expected[i].region ||
                got[i].guided != expected[i].guided) {
                if (++leafMismatches <= 5)
                    ADD_FAILURE() << "point " << i << " (" << p.x << ", " << p.y << ", " << p.z
                                  << "): shader leaf " << got[i].leafNode << " region " << got[i].region
                                  << " guided " << got[i].guided << ", library leaf " << expected[i].leafNode
                                  << " region " << expected[i].region << " guided " << expected[i].guided;
                continue;
            }
            pdf.add(got[i].pdf, expected[i].pdf, "point " + std::to_string(i));
        }
        std::printf("%s: %zu points, %zu leaves: %zu leaf mismatches; %.1f ms per dispatch "
                    "(walk + load + warp + pdf: %.2f M lookups/s)\n%s\n",
                    texel ? "texel buffers" : "storage buffers", points.size(), leaves,
                    leafMismatches, 1e3 * seconds, points.size() / seconds * 1e-6, pdf.summary().c_str());
        EXPECT_EQ(leafMismatches, 0u);
        EXPECT_EQ(pdf.failures, 0u) << pdf.summary();
    }
}

// The buffers start as the empty field (nothing guided); uploads that outgrow the capacity
// recreate the buffers (upload returns true) and a rebound set sees the new field.
TEST_F(GuidingConsistencyTest, FieldBuffersStartEmptyAndGrow) {
    GuidingFieldBuffers buffers(context());
    EXPECT_EQ(buffers.header().nodeCount, 1u);
    EXPECT_EQ(buffers.header().regionCount, 1u);
    ComputePipelineDescription description;
    description.shader = "tests/guiding_kdtree_lookup.comp";
    description.bindings = {{GUIDING_TEST_POINTS_BINDING, DescriptorKind::StorageBuffer},
                            {GUIDING_TEST_LOOKUPS_BINDING, DescriptorKind::StorageBuffer}};
    for (const PipelineBinding& binding : GuidingFieldBuffers::pipelineBindings())
        description.bindings.push_back(binding);
    description.pushConstantSize = sizeof(GuidingTestPush);
    ComputePipeline pipeline(context(), description);
    const std::vector<GuidingTestPoint> points = {
        {glm::vec4(0.5f, 0.5f, 0.5f, 0.0f), glm::vec4(0.0f, 0.0f, 1.0f, 0.0f)},
        {glm::vec4(-1e6f, 3.0f, 0.0f, 0.0f), glm::vec4(1.0f, 0.0f, 0.0f, 0.0f)}};
    VulkanBuffer input(context(), points.size() * sizeof(GuidingTestPoint), kStorage, VulkanMemoryKind::HostUpload);
    input.uploadValues<GuidingTestPoint>(points);
    VulkanBuffer output(context(), points.size() * sizeof(GuidingTestLookup), kStorage,
                        VulkanMemoryKind::HostReadback);
    auto lookUp = [&](DescriptorSet& set) {
        CommandStream stream(context());
        stream.dispatch(pipeline, set, GuidingTestPush{uint32_t(points.size())}, 1);
        stream.computeToHostBarrier();
        stream.submitAndWait();
        return output.downloadValues<GuidingTestLookup>(points.size());
    };
    {
        DescriptorSet set(pipeline);
        set.bindBuffer(GUIDING_TEST_POINTS_BINDING, input).bindBuffer(GUIDING_TEST_LOOKUPS_BINDING, output);
        buffers.bind(set);
        for (const GuidingTestLookup& lookup : lookUp(set)) {
            EXPECT_EQ(lookup.guided, 0u);
            EXPECT_EQ(lookup.leafNode, 0u);
            EXPECT_EQ(lookup.region, 0u);
        }
    }
    // Small fields fit the initial capacity (every array a power of two of at least 64 KiB,
    // so lavapipe's shader variant does not change with the field's size).
    std::vector<MixtureCase> small = makeMixtureCases(40, 3);
    for (MixtureCase& c : small) c.valid = true;
    const size_t initialCapacity = buffers.capacityBytes();
    EXPECT_FALSE(buffers.upload(exportCases(small)));
    EXPECT_EQ(buffers.capacityBytes(), initialCapacity);
    // A field with lobes everywhere: the lobe array outgrows its 64 KiB (2048 lobes).
    std::vector<MixtureCase> cases = makeMixtureCases(300, 3);
    for (MixtureCase& c : cases) c.valid = true;
    guiding::FieldExport exported = exportCases(cases);
    ASSERT_GT(exported.header.lobeCount, 2048u);
    EXPECT_TRUE(buffers.upload(exported));
    EXPECT_FALSE(buffers.upload(exported));  // same size: the buffers are kept
    EXPECT_GT(buffers.capacityBytes(), initialCapacity);
    EXPECT_EQ(buffers.header().regionCount, 300u);
    DescriptorSet set(pipeline);
    set.bindBuffer(GUIDING_TEST_POINTS_BINDING, input).bindBuffer(GUIDING_TEST_LOOKUPS_BINDING, output);
    buffers.bind(set);
    const std::vector<GuidingTestLookup> got = lookUp(set);
    for (size_t i = 0; i < points.size(); ++i) {
        const glm::vec3 p(points[i].position);
        pg_shared::PgVmfMixture mixture;
        ASSERT_TRUE(guiding::exportedDistribution(exported, p, mixture));
        EXPECT_EQ(got[i].guided, 1u);
        EXPECT_EQ(got[i].region, 0u);  // exportCases: one leaf, region 0
        const float want = pg_shared::pgMixturePdf(mixture, glm::vec3(points[i].direction));
        EXPECT_NEAR(got[i].pdf, want, 1e-4f * want + 1e-7f) << i;
    }
}

// validateFieldExport names what is wrong; upload refuses such an export.
TEST(GuidingFieldExportValidation, InvalidExportsAreRefused) {
    const std::vector<MixtureCase> cases = makeMixtureCases(3, 8);
    const guiding::FieldExport valid = exportCases(cases);
    EXPECT_EQ(validateFieldExport(valid), "");
    auto problem = [&](auto change) {
        guiding::FieldExport broken = valid;
        change(broken);
        return validateFieldExport(broken);
    };
    EXPECT_NE(problem([](guiding::FieldExport& e) { e.header.layoutVersion = 99; }).find("layout version 99"),
              std::string::npos);
    EXPECT_NE(problem([](guiding::FieldExport& e) { e.header.lobeCount += 1; }).find("lobeCount"),
              std::string::npos);
    EXPECT_NE(problem([](guiding::FieldExport& e) { e.nodes[0].payload = 7; }).find("region 7"),
              std::string::npos);
    EXPECT_NE(problem([](guiding::FieldExport& e) { e.nodes[0].axis = 5; }).find("axis 5"),
              std::string::npos);
    EXPECT_NE(problem([](guiding::FieldExport& e) {
                  e.nodes[0] = {0u, 0.5f, 0u, 0u};  // an inner node pointing at itself
              }).find("node 0 (inner)"),
              std::string::npos);
    EXPECT_NE(problem([](guiding::FieldExport& e) { e.regions[2].firstLobe = 1000; }).find("region 2"),
              std::string::npos);
    EXPECT_NE(problem([](guiding::FieldExport& e) { e.regions[1].lobeCount = 33; }).find("33 lobes"),
              std::string::npos);
    EXPECT_NE(problem([](guiding::FieldExport& e) {
                  e.nodes.clear();
                  e.header.nodeCount = 0;
              }).find("at least one node"),
              std::string::npos);
}

}  // namespace
}  // namespace pg::vk
