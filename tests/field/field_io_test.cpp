#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "field_test_support.h"
#include "guiding/field_export.h"
#include "guiding/field_io.h"
#include "guiding/fnv1a_hash.h"
#include "guiding/sample_files.h"

namespace guiding {
namespace {

using field_test::smallConfig;
using field_test::syntheticBatches;
using field_test::unitBox;

Field trainedField(TrainingScheme scheme = TrainingScheme::Incremental) {
    FieldConfig config = smallConfig(800);
    config.scheme = scheme;
    Field field(unitBox(), config);
    const SyntheticTarget target = makeMultiLobeTarget(3, glm::vec3(0.5f), 2.0f, 6);
    const auto batches = syntheticBatches(target, unitBox(), 3, 1000, 91);
    for (const auto& batch : batches) {
        field.addSamples(batch);
        field.update();
    }
    // Leave something queued and some rejections pending: they are part of the state.
    auto extra = generateSyntheticSamples(target, unitBox(), 10, 92);
    extra[0].pdf = -1.0f;
    field.addSamples(extra);
    return field;
}

template <typename Function>
std::string errorOf(Function&& function) {
    try {
        function();
    } catch (const FieldFileError& error) {
        return error.what();
    }
    return "no error";
}

TEST(FieldIo, RoundTripIsExactAndContinuesIdentically) {
    for (TrainingScheme scheme : {TrainingScheme::Incremental, TrainingScheme::Exponential}) {
        Field original = trainedField(scheme);
        ASSERT_GT(original.regions().size(), 2u);
        const std::string path = std::string(PG_BINARY_DIR) + "/field_test_roundtrip.pgf";
        saveField(original, path);
        Field loaded = loadField(path);
        EXPECT_EQ(serializeField(loaded), serializeField(original));
        EXPECT_EQ(loaded.iteration(), original.iteration());
        for (int i = 0; i < 50; ++i) {
            const glm::vec3 x(0.02f * i, 0.5f, 1.0f - 0.02f * i);
            const glm::vec3 w = glm::normalize(glm::vec3(1.0f, 0.1f * i - 2.5f, 0.3f));
            EXPECT_EQ(loaded.pdf(x, w), original.pdf(x, w));
        }
        // Training on after loading gives the same field as training on the original.
        const SyntheticTarget target = makeMultiLobeTarget(3, glm::vec3(0.5f), 2.0f, 6);
        const auto more = generateSyntheticSamples(target, unitBox(), 1000, 93);
        original.addSamples(more);
        loaded.addSamples(more);
        const FieldUpdateReport a = original.update();
        const FieldUpdateReport b = loaded.update();
        EXPECT_EQ(a.rejected.total(), 1u);
        EXPECT_EQ(b.rejected.total(), 1u);
        EXPECT_EQ(serializeField(loaded), serializeField(original));
    }
}

TEST(FieldIo, ThreadOverrideDoesNotChangeTheField) {
    const Field original = trainedField();
    const std::string path = std::string(PG_BINARY_DIR) + "/field_test_threads.pgf";
    saveField(original, path);
    const Field loaded = loadField(path, 2);
    EXPECT_EQ(loaded.config().threads, 2);
    EXPECT_EQ(exportField(loaded).regions.size(), original.regions().size());
    EXPECT_EQ(serializeField(Field::fromParts(loaded.sceneBounds(), original.config(),
                                              loaded.tree().nodes(), loaded.regions(),
                                              loaded.persistentState())),
              serializeField(original));
}

TEST(FieldIo, TruncatedCorruptedAndForeignFilesAreRejected) {
    const std::vector<uint8_t> good = serializeField(trainedField());
    // Every truncation is caught (header, payload size or checksum), with a clear message.
    for (size_t length : {size_t(0), size_t(4), size_t(8), size_t(20), size_t(31), size_t(32),
                          good.size() / 2, good.size() - 1}) {
        const std::vector<uint8_t> truncated(good.begin(), good.begin() + length);
        const std::string error = errorOf([&] { deserializeField(truncated, "cut.pgf"); });
        EXPECT_NE(error.find("cut.pgf"), std::string::npos) << error;
        EXPECT_TRUE(error.find("truncated") != std::string::npos ||
                    error.find("not a guiding field file") != std::string::npos)
            << "length " << length << ": " << error;
    }
    auto bytes = good;
    bytes[bytes.size() / 2] ^= 0x10;
    EXPECT_NE(errorOf([&] { deserializeField(bytes, "x"); }).find("checksum mismatch"),
              std::string::npos);
    bytes = good;
    bytes[8] = 9;  // version 9
    EXPECT_NE(errorOf([&] { deserializeField(bytes, "x"); }).find("version 9 is not supported"),
              std::string::npos);
    bytes = good;
    bytes.push_back(0);
    EXPECT_NE(errorOf([&] { deserializeField(bytes, "x"); }).find("trailing"), std::string::npos);

    // A training-sample file is a foreign file.
    const std::string foreign = std::string(PG_BINARY_DIR) + "/field_test_foreign.pgs";
    writeTrainingSampleFile(foreign, std::vector<std::vector<TrainingSample>>(1));
    const std::string error = errorOf([&] { loadField(foreign); });
    EXPECT_NE(error.find("not a guiding field file"), std::string::npos) << error;
    EXPECT_NE(error.find(foreign), std::string::npos);
    EXPECT_NE(errorOf([&] { loadField(std::string(PG_BINARY_DIR) + "/no_such_field.pgf"); })
                  .find("cannot open"),
              std::string::npos);
}

// A payload that passes the checksum but holds inconsistent content (e.g. written by a buggy
// writer) is still rejected, not trusted: rebuild a file with a broken tree.
TEST(FieldIo, InconsistentContentIsRejectedEvenWithAValidChecksum) {
    const Field field = trainedField();
    std::vector<KdNode> nodes = field.tree().nodes();
    EXPECT_THROW(Field::fromParts(field.sceneBounds(), field.config(), std::vector<KdNode>(1),
                                  field.regions(), field.persistentState()),
                 std::invalid_argument);
    nodes[0].payload = 0;
    EXPECT_THROW(Field::fromParts(field.sceneBounds(), field.config(), nodes, field.regions(),
                                  field.persistentState()),
                 std::invalid_argument);
}

}  // namespace
}  // namespace guiding

namespace guiding {
namespace {

TEST(FieldIo, ProvenanceTravelsWithTheFieldAndOlderVersionsStillLoad) {
    const Field original = trainedField();
    const std::string provenance = "scene=0123456789abcdef\nsetting.seed=3\n";
    const std::vector<uint8_t> bytes = serializeField(original, provenance);
    std::string read;
    const Field loaded = deserializeField(bytes, "with provenance", &read);
    EXPECT_EQ(read, provenance);
    EXPECT_EQ(serializeField(loaded, provenance), bytes);
    // The same field as older builds wrote it: version 4 has no prune share (the last
    // configuration value, after 99 bytes of configuration), version 3 no incremental EM step
    // count either (the 4 bytes before it), version 2 no split significance either (the 4 bytes
    // before that), version 1 no provenance either. They load with share 0 (no lobe pruned),
    // versions 1-3 with 0 steps (every update iterated to convergence) and versions 1-2 with
    // significance 0 (the plain split test): the settings their fields were trained with.
    const std::vector<uint8_t> plain = serializeField(original);
    constexpr size_t kSignificanceOffset = 32 + 4 + 91;
    constexpr size_t kEmStepsOffset = kSignificanceOffset + 4;
    constexpr size_t kPruneShareOffset = kEmStepsOffset + 4;
    float significance = -1.0f;
    std::memcpy(&significance, plain.data() + kSignificanceOffset, 4);
    ASSERT_EQ(significance, original.config().fit.splitSignificance) << "layout changed";
    ASSERT_GT(significance, 0.0f);
    int32_t emSteps = -1;
    std::memcpy(&emSteps, plain.data() + kEmStepsOffset, 4);
    ASSERT_EQ(emSteps, original.config().fit.incrementalEmSteps) << "layout changed";
    ASSERT_GT(emSteps, 0);
    float pruneShare = -1.0f;
    std::memcpy(&pruneShare, plain.data() + kPruneShareOffset, 4);
    ASSERT_EQ(pruneShare, original.config().fit.pruneShare) << "layout changed";
    ASSERT_GT(pruneShare, 0.0f);
    auto withFit = [&](float splitSignificance, int incrementalEmSteps) {
        FieldConfig config = original.config();
        config.fit.splitSignificance = splitSignificance;
        config.fit.incrementalEmSteps = incrementalEmSteps;
        config.fit.pruneShare = 0.0f;
        return serializeField(Field::fromParts(original.sceneBounds(), config,
                                               original.tree().nodes(), original.regions(),
                                               original.persistentState()));
    };
    auto withHeader = [](std::vector<uint8_t> file, uint32_t version) {
        const uint64_t payloadSize = file.size() - 32;
        const uint64_t checksum = fnv1a64(std::span<const uint8_t>(file).subspan(32));
        std::memcpy(file.data() + 8, &version, 4);
        std::memcpy(file.data() + 16, &payloadSize, 8);
        std::memcpy(file.data() + 24, &checksum, 8);
        return file;
    };
    std::vector<uint8_t> v4(plain.begin(), plain.begin() + kPruneShareOffset);
    v4.insert(v4.end(), plain.begin() + kPruneShareOffset + 4, plain.end());
    std::vector<uint8_t> v3(v4.begin(), v4.begin() + kEmStepsOffset);
    v3.insert(v3.end(), v4.begin() + kEmStepsOffset + 4, v4.end());
    std::vector<uint8_t> v2(v3.begin(), v3.begin() + kSignificanceOffset);
    v2.insert(v2.end(), v3.begin() + kSignificanceOffset + 4, v3.end());
    std::vector<uint8_t> v1(v2.begin(), v2.begin() + 32);
    v1.insert(v1.end(), v2.begin() + 36, v2.end());  // drop the empty provenance's length
    read = "not cleared";
    const Field fromV4 = deserializeField(withHeader(v4, 4), "v4 file", &read);
    EXPECT_EQ(read, "");
    EXPECT_EQ(fromV4.config().fit.pruneShare, 0.0f);
    EXPECT_EQ(fromV4.config().fit.incrementalEmSteps, emSteps);
    EXPECT_EQ(serializeField(fromV4), withFit(significance, emSteps));
    read = "not cleared";
    const Field fromV3 = deserializeField(withHeader(v3, 3), "v3 file", &read);
    EXPECT_EQ(read, "");
    EXPECT_EQ(fromV3.config().fit.incrementalEmSteps, 0);
    EXPECT_EQ(fromV3.config().fit.splitSignificance, significance);
    EXPECT_EQ(serializeField(fromV3), withFit(significance, 0));
    read = "not cleared";
    const Field fromV2 = deserializeField(withHeader(v2, 2), "v2 file", &read);
    EXPECT_EQ(read, "");
    EXPECT_EQ(fromV2.config().fit.splitSignificance, 0.0f);
    EXPECT_EQ(serializeField(fromV2), withFit(0.0f, 0));
    read = "not cleared";
    const Field fromV1 = deserializeField(withHeader(v1, 1), "v1 file", &read);
    EXPECT_EQ(read, "");
    EXPECT_EQ(serializeField(fromV1), withFit(0.0f, 0));
    // A provenance length beyond the payload is refused.
    std::vector<uint8_t> broken = bytes;
    const uint32_t huge = 1u << 30;
    std::memcpy(broken.data() + 32, &huge, 4);
    const uint64_t brokenChecksum = fnv1a64(std::span<const uint8_t>(broken).subspan(32));
    std::memcpy(broken.data() + 24, &brokenChecksum, 8);
    EXPECT_NE(errorOf([&] { deserializeField(broken, "broken.pgf"); }).find("truncated provenance"),
              std::string::npos);
}

}  // namespace
}  // namespace guiding
