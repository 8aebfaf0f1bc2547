#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "guiding/sample_files.h"

namespace guiding {
namespace {

std::string tempPath(const std::string& name) {
    return std::string(PG_BINARY_DIR) + "/field_test_" + name;
}

std::vector<uint8_t> readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

TrainingSample sampleNumber(int i) {
    TrainingSample s;
    s.position = glm::vec3(0.5f * i, -1.0f * i, 1.0e6f + i);
    const float angle = 0.1f * i;
    s.direction = glm::vec3(std::cos(angle), std::sin(angle), 0.0f);
    s.pdf = 0.25f + i;
    s.radiance = 3.0f * i;
    s.distance = i % 3 == 0 ? std::numeric_limits<float>::infinity() : 1.0f + i;
    s.flags = i % 2;
    return s;
}

void expectSameSample(const TrainingSample& a, const TrainingSample& b) {
    EXPECT_EQ(a.position, b.position);
    EXPECT_EQ(a.direction, b.direction);
    EXPECT_EQ(a.pdf, b.pdf);
    EXPECT_EQ(a.radiance, b.radiance);
    EXPECT_EQ(a.distance, b.distance);
    EXPECT_EQ(a.flags, b.flags);
}

template <typename Function>
std::string errorOf(Function&& function) {
    try {
        function();
    } catch (const SampleFileError& error) {
        return error.what();
    }
    return "no error";
}

TEST(SampleFiles, TrainingSamplesRoundTripBatchByBatch) {
    std::vector<std::vector<TrainingSample>> batches(3);
    for (int i = 0; i < 10; ++i) batches[0].push_back(sampleNumber(i));
    for (int i = 10; i < 13; ++i) batches[2].push_back(sampleNumber(i));  // batch 1 empty
    const std::string path = tempPath("roundtrip.pgs");
    writeTrainingSampleFile(path, batches);
    EXPECT_EQ(readBytes(path).size(), 16u + 3 * 8 + 13 * 40);

    const TrainingSampleFile file = readTrainingSampleFile(path);
    EXPECT_EQ(file.recordCount, 13u);
    EXPECT_EQ(file.rejected.total(), 0u);
    ASSERT_EQ(file.batches.size(), 3u);
    for (size_t b = 0; b < 3; ++b) {
        ASSERT_EQ(file.batches[b].size(), batches[b].size());
        for (size_t i = 0; i < batches[b].size(); ++i) expectSameSample(file.batches[b][i], batches[b][i]);
    }
    TrainingSampleFileReader reader(path);
    EXPECT_EQ(reader.batchCount(), 3u);
    EXPECT_EQ(reader.batchRecordCount(0), 10u);
    std::vector<TrainingSample> batch;
    SampleRejectionCounts rejected;
    int batchesRead = 0;
    while (reader.readNextBatch(batch, rejected)) ++batchesRead;
    EXPECT_EQ(batchesRead, 3);
}

// The streaming writer (a render that learns its batch count at the end) writes the same bytes
// as the one-shot writer, empty batches included, and leaves no temporary file behind.
TEST(SampleFiles, StreamingWriterWritesTheSameFile) {
    std::vector<std::vector<TrainingSample>> batches(4);
    for (int i = 0; i < 10; ++i) batches[0].push_back(sampleNumber(i));
    for (int i = 10; i < 13; ++i) batches[2].push_back(sampleNumber(i));
    batches[3].push_back(sampleNumber(13));
    const std::string whole = tempPath("stream_whole.pgs");
    const std::string streamed = tempPath("stream_parts.pgs");
    writeTrainingSampleFile(whole, batches);
    {
        TrainingSampleFileWriter writer(streamed);
        for (const auto& batch : batches) writer.addBatch(batch);
        EXPECT_EQ(writer.batchCount(), 4u);
        EXPECT_EQ(writer.recordCount(), 14u);
        writer.finish();
        EXPECT_NE(errorOf([&] { writer.addBatch(batches[0]); }).find("already finished"),
                  std::string::npos);
    }
    EXPECT_EQ(readBytes(streamed), readBytes(whole));
    EXPECT_FALSE(std::ifstream(streamed + ".records").good());
    EXPECT_EQ(readTrainingSampleFile(streamed).recordCount, 14u);
}

TEST(SampleFiles, StreamingWriterRefusesNoBatchesAndCleansUpUnfinishedFiles) {
    const std::string path = tempPath("stream_unfinished.pgs");
    std::remove(path.c_str());
    {
        TrainingSampleFileWriter writer(path);
        EXPECT_NE(errorOf([&] { writer.finish(); }).find("without batches"), std::string::npos);
    }
    {
        TrainingSampleFileWriter writer(path);
        writer.addBatch(std::vector<TrainingSample>{sampleNumber(1)});
    }  // destroyed without finish(): nothing stays
    EXPECT_FALSE(std::ifstream(path).good());
    EXPECT_FALSE(std::ifstream(path + ".records").good());
    const std::string unwritable = tempPath("no_such_folder/samples.pgs");
    const std::string error = errorOf([&] { TrainingSampleFileWriter writer(unwritable); });
    EXPECT_NE(error.find("no_such_folder/samples.pgs.records"), std::string::npos) << error;
    EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
}

TEST(SampleFiles, InvalidRecordsAreCountedAndSkipped) {
    std::vector<std::vector<TrainingSample>> batches(1);
    for (int i = 0; i < 6; ++i) batches[0].push_back(sampleNumber(i + 1));
    batches[0][0].position.y = std::numeric_limits<float>::quiet_NaN();
    batches[0][1].direction = glm::vec3(0.0f, 0.0f, 2.0f);
    batches[0][2].radiance = -1.0f;
    batches[0][3].pdf = 0.0f;
    const std::string path = tempPath("invalid.pgs");
    writeTrainingSampleFile(path, batches);
    const TrainingSampleFile file = readTrainingSampleFile(path);
    ASSERT_EQ(file.batches[0].size(), 2u);
    expectSameSample(file.batches[0][0], batches[0][4]);
    EXPECT_EQ(file.rejected.total(), 4u);
    EXPECT_EQ(file.rejected.byReason[int(SampleRejection::NonFiniteValue)], 1u);
    EXPECT_EQ(file.rejected.byReason[int(SampleRejection::NonUnitDirection)], 1u);
    EXPECT_EQ(file.rejected.byReason[int(SampleRejection::NegativeRadiance)], 1u);
    EXPECT_EQ(file.rejected.byReason[int(SampleRejection::NonPositivePdf)], 1u);
    EXPECT_NE(file.rejected.describe().find("non-unit direction"), std::string::npos);
}

TEST(SampleFiles, StructurallyBadTrainingFilesAreRejected) {
    std::vector<std::vector<TrainingSample>> batches(2);
    for (int i = 0; i < 4; ++i) batches[i % 2].push_back(sampleNumber(i + 1));
    const std::string goodPath = tempPath("good.pgs");
    writeTrainingSampleFile(goodPath, batches);
    const std::vector<uint8_t> good = readBytes(goodPath);
    const std::string path = tempPath("bad.pgs");
    auto errorFor = [&](std::vector<uint8_t> bytes) {
        writeBytes(path, bytes);
        return errorOf([&] { readTrainingSampleFile(path); });
    };

    auto bytes = good;
    bytes[3] = 'X';
    EXPECT_NE(errorFor(bytes).find("magic is 'PGSXMPv1'"), std::string::npos) << errorFor(bytes);
    bytes = good;
    bytes[8] = 44;
    EXPECT_NE(errorFor(bytes).find("unknown record size 44"), std::string::npos);
    EXPECT_NE(errorFor(std::vector<uint8_t>(good.begin(), good.begin() + 10)).find("truncated header"),
              std::string::npos);
    EXPECT_NE(errorFor(std::vector<uint8_t>(good.begin(), good.end() - 1)).find("truncated"),
              std::string::npos);
    EXPECT_NE(errorFor(std::vector<uint8_t>(good.begin(), good.begin() + 20)).find("batch table"),
              std::string::npos);
    bytes = good;
    bytes.push_back(0);
    EXPECT_NE(errorFor(bytes).find("size mismatch"), std::string::npos);
    bytes = good;
    bytes[12] = bytes[13] = bytes[14] = bytes[15] = 0;  // zero batches
    EXPECT_NE(errorFor(bytes).find("batch count is 0"), std::string::npos);
    bytes = good;
    bytes[16 + 7] = 0x40;  // batch 0 declares ~4.6e18 records
    EXPECT_NE(errorFor(bytes).find("batch 0 declares"), std::string::npos);
    bytes = good;
    bytes[12] = 0xFF, bytes[13] = 0xFF, bytes[14] = 0xFF, bytes[15] = 0x7F;  // 2^31 batches
    EXPECT_NE(errorFor(bytes).find("truncated batch table"), std::string::npos);
    // Every message names the file.
    EXPECT_NE(errorFor(bytes).find(path), std::string::npos);
    EXPECT_NE(errorOf([&] { readTrainingSampleFile(tempPath("does_not_exist.pgs")); }).find("cannot open"),
              std::string::npos);
    // A query file is not a training-sample file.
    const std::string queryPath = tempPath("foreign.pgq");
    writeQueryFile(queryPath, std::vector<QueryRecord>(2));
    EXPECT_NE(errorOf([&] { readTrainingSampleFile(queryPath); }).find("not a .pgs"),
              std::string::npos);
}

TEST(SampleFiles, QueriesRoundTripAndInvalidOnesAreFlagged) {
    std::vector<QueryRecord> queries(5);
    for (int i = 0; i < 5; ++i) {
        queries[i].position = glm::vec3(i, 2 * i, -3.0f * i);
        queries[i].direction = glm::normalize(glm::vec3(1.0f, 0.5f * i, -0.25f));
    }
    queries[1].direction = glm::vec3(0.0f);
    queries[3].position.z = std::numeric_limits<float>::infinity();
    const std::string path = tempPath("queries.pgq");
    writeQueryFile(path, queries);
    EXPECT_EQ(readBytes(path).size(), 16u + 5 * 24);
    const QueryFile file = readQueryFile(path);
    ASSERT_EQ(file.records.size(), 5u);
    EXPECT_EQ(file.accepted, (std::vector<uint8_t>{1, 0, 1, 0, 1}));
    EXPECT_EQ(file.rejected.total(), 2u);
    for (int i = 0; i < 5; ++i) {
        EXPECT_EQ(file.records[i].direction, queries[i].direction);
        if (i != 3) {
            EXPECT_EQ(file.records[i].position, queries[i].position);
        }
    }
}

TEST(SampleFiles, StructurallyBadQueryFilesAreRejected) {
    const std::string goodPath = tempPath("good.pgq");
    writeQueryFile(goodPath, std::vector<QueryRecord>(3));
    const std::vector<uint8_t> good = readBytes(goodPath);
    const std::string path = tempPath("bad.pgq");
    auto errorFor = [&](std::vector<uint8_t> bytes) {
        writeBytes(path, bytes);
        return errorOf([&] { readQueryFile(path); });
    };
    auto bytes = good;
    bytes[0] = 'X';
    EXPECT_NE(errorFor(bytes).find("not a .pgq"), std::string::npos);
    EXPECT_NE(errorFor(std::vector<uint8_t>(good.begin(), good.begin() + 12)).find("truncated header"),
              std::string::npos);
    EXPECT_NE(errorFor(std::vector<uint8_t>(good.begin(), good.end() - 5)).find("partial record"),
              std::string::npos);
    bytes = good;
    bytes.insert(bytes.end(), 24, 0);
    EXPECT_NE(errorFor(bytes).find("size mismatch"), std::string::npos);
    bytes = good;
    bytes[15] = 0x10;  // absurd query count
    EXPECT_NE(errorFor(bytes).find("truncated"), std::string::npos);
}

TEST(SampleFiles, FloatResultsAreRawLittleEndian) {
    const std::vector<float> values = {1.0f, -2.5f, 0.0f};
    const std::string path = tempPath("values.f32");
    writeFloatFile(path, values);
    const std::vector<uint8_t> bytes = readBytes(path);
    ASSERT_EQ(bytes.size(), 12u);
    float second;
    std::memcpy(&second, bytes.data() + 4, 4);
    EXPECT_EQ(second, -2.5f);
}

}  // namespace
}  // namespace guiding
