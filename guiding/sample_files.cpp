#include "guiding/sample_files.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

namespace guiding {

static_assert(std::endian::native == std::endian::little,
              "the sample file formats are little-endian; add byte swapping for this host");

namespace {

// The on-disk record layouts (little-endian, no padding).
struct TrainingSampleRecord {
    float position[3];
    float direction[3];
    float pdf;
    float radiance;
    float distance;
    uint32_t flags;
};
static_assert(sizeof(TrainingSampleRecord) == kTrainingSampleRecordSize);

struct QueryFileRecord {
    float position[3];
    float direction[3];
};
static_assert(sizeof(QueryFileRecord) == kQueryRecordSize);

constexpr uint64_t kTrainingHeaderBytes = 16;  // magic + record size + batch count
constexpr uint64_t kQueryHeaderBytes = 16;     // magic + query count

struct FileCloser {
    void operator()(std::FILE* file) const {
        if (file) std::fclose(file);
    }
};
using FilePointer = std::unique_ptr<std::FILE, FileCloser>;

[[noreturn]] void fail(const std::string& path, const std::string& message) {
    throw SampleFileError(path + ": " + message);
}

FilePointer openOrFail(const std::string& path, const char* mode) {
    FilePointer file(std::fopen(path.c_str(), mode));
    if (!file) fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
    return file;
}

uint64_t fileSizeOrFail(std::FILE* file, const std::string& path) {
    if (fseeko(file, 0, SEEK_END) != 0) fail(path, "cannot seek");
    const off_t size = ftello(file);
    if (size < 0) fail(path, "cannot determine the file size");
    if (fseeko(file, 0, SEEK_SET) != 0) fail(path, "cannot seek");
    return static_cast<uint64_t>(size);
}

void readOrFail(std::FILE* file, void* data, size_t bytes, const std::string& path,
                const std::string& what) {
    if (bytes != 0 && std::fread(data, 1, bytes, file) != bytes)
        fail(path, "truncated while reading " + what);
}

void writeOrFail(std::FILE* file, const void* data, size_t bytes, const std::string& path) {
    if (bytes != 0 && std::fwrite(data, 1, bytes, file) != bytes)
        fail(path, "write failed (" + std::string(std::strerror(errno)) + ")");
}

void closeOrFail(FilePointer file, const std::string& path) {
    if (std::fclose(file.release()) != 0) fail(path, "close failed (disk full?)");
}

// Printable form of 8 magic bytes for messages.
std::string printableMagic(const char magic[8]) {
    std::string text;
    for (int i = 0; i < 8; ++i) {
        const unsigned char c = static_cast<unsigned char>(magic[i]);
        if (c >= 32 && c < 127) {
            text += static_cast<char>(c);
        } else {
            char escaped[8];
            std::snprintf(escaped, sizeof(escaped), "\\x%02x", c);
            text += escaped;
        }
    }
    return text;
}

void checkMagic(const char magic[8], const char* expected, const std::string& path,
                const char* kind) {
    if (std::memcmp(magic, expected, 8) != 0)
        fail(path, std::string("not a ") + kind + " file: magic is '" + printableMagic(magic) +
                       "', expected '" + expected + "'");
}

TrainingSample decodeTrainingRecord(const TrainingSampleRecord& record) {
    TrainingSample sample;
    sample.position = glm::vec3(record.position[0], record.position[1], record.position[2]);
    sample.direction = glm::vec3(record.direction[0], record.direction[1], record.direction[2]);
    sample.pdf = record.pdf;
    sample.radiance = record.radiance;
    sample.distance = record.distance;
    sample.flags = record.flags;
    return sample;
}

TrainingSampleRecord encodeTrainingRecord(const TrainingSample& sample) {
    TrainingSampleRecord record;
    for (int axis = 0; axis < 3; ++axis) {
        record.position[axis] = sample.position[axis];
        record.direction[axis] = sample.direction[axis];
    }
    record.pdf = sample.pdf;
    record.radiance = sample.radiance;
    record.distance = sample.distance;
    record.flags = sample.flags;
    return record;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
TrainingSampleFileReader::TrainingSampleFileReader(const std::string& path) : path_(path) {
    FilePointer file = openOrFail(path, "rb");
    const uint64_t fileSize = fileSizeOrFail(file.get(), path);
    if (fileSize < kTrainingHeaderBytes)
        fail(path, "truncated header: " + std::to_string(fileSize) + " bytes, need at least " +
                       std::to_string(kTrainingHeaderBytes));

    char magic[8];
    uint32_t recordSize = 0;
    uint32_t batchCount = 0;
    readOrFail(file.get(), magic, 8, path, "the magic");
    checkMagic(magic, kTrainingSampleMagic, path, ".pgs training-sample");
    readOrFail(file.get(), &recordSize, 4, path, "the record size");
    readOrFail(file.get(), &batchCount, 4, path, "the batch count");
    if (recordSize != kTrainingSampleRecordSize)
        fail(path, "unknown record size " + std::to_string(recordSize) + " (this reader knows " +
                       std::to_string(kTrainingSampleRecordSize) + ")");
    if (batchCount == 0) fail(path, "batch count is 0 (the format requires at least one batch)");

    const uint64_t batchTableBytes = 8ull * batchCount;
    if (fileSize < kTrainingHeaderBytes + batchTableBytes)
        fail(path, "truncated batch table: " + std::to_string(batchCount) + " batches need " +
                       std::to_string(kTrainingHeaderBytes + batchTableBytes) +
                       " bytes, the file has " + std::to_string(fileSize));
    batchRecordCounts_.resize(batchCount);
    readOrFail(file.get(), batchRecordCounts_.data(), batchTableBytes, path, "the batch table");

    const uint64_t maxRecords = (fileSize - kTrainingHeaderBytes - batchTableBytes) /
                                kTrainingSampleRecordSize;
    for (size_t batch = 0; batch < batchRecordCounts_.size(); ++batch) {
        const uint64_t count = batchRecordCounts_[batch];
        if (count > maxRecords || totalRecords_ > maxRecords - count)
            fail(path, "truncated: batch " + std::to_string(batch) + " declares " +
                           std::to_string(count) + " records, but only " +
                           std::to_string(maxRecords) + " records fit in the file in total");
        totalRecords_ += count;
    }
    const uint64_t expectedSize =
        kTrainingHeaderBytes + batchTableBytes + totalRecords_ * kTrainingSampleRecordSize;
    if (fileSize != expectedSize)
        fail(path, "size mismatch: the header declares " + std::to_string(totalRecords_) +
                       " records (" + std::to_string(expectedSize) + " bytes), the file has " +
                       std::to_string(fileSize) + " bytes");
    file_ = file.release();
}

TrainingSampleFileReader::~TrainingSampleFileReader() {
    if (file_) std::fclose(file_);
}

bool TrainingSampleFileReader::readNextBatch(std::vector<TrainingSample>& samples,
                                             SampleRejectionCounts& rejected) {
    samples.clear();
    if (nextBatch_ >= batchRecordCounts_.size()) return false;
    const uint64_t count = batchRecordCounts_[nextBatch_];
    samples.reserve(count);
    constexpr uint64_t kChunkRecords = 16384;
    std::vector<TrainingSampleRecord> chunk(std::min<uint64_t>(count, kChunkRecords));
    for (uint64_t done = 0; done < count;) {
        const uint64_t n = std::min<uint64_t>(count - done, kChunkRecords);
        readOrFail(file_, chunk.data(), n * sizeof(TrainingSampleRecord), path_,
                   "record " + std::to_string(nextRecord_) + " of batch " +
                       std::to_string(nextBatch_));
        for (uint64_t i = 0; i < n; ++i) {
            const TrainingSample sample = decodeTrainingRecord(chunk[i]);
            const SampleRejection reason = classifyTrainingSample(sample);
            if (reason == SampleRejection::None) {
                samples.push_back(sample);
            } else {
                rejected.add(reason);
            }
        }
        done += n;
        nextRecord_ += n;
    }
    ++nextBatch_;
    return true;
}

TrainingSampleFile readTrainingSampleFile(const std::string& path) {
    TrainingSampleFileReader reader(path);
    TrainingSampleFile contents;
    contents.recordCount = reader.totalRecordCount();
    contents.batches.resize(reader.batchCount());
    for (auto& batch : contents.batches) reader.readNextBatch(batch, contents.rejected);
    return contents;
}

namespace {

// The header of a .pgs file: magic, record size, batch count and each batch's record count.
void writeTrainingHeader(std::FILE* file, std::span<const uint64_t> batchRecordCounts,
                         const std::string& path) {
    const uint32_t recordSize = kTrainingSampleRecordSize;
    const auto batchCount = static_cast<uint32_t>(batchRecordCounts.size());
    writeOrFail(file, kTrainingSampleMagic, 8, path);
    writeOrFail(file, &recordSize, 4, path);
    writeOrFail(file, &batchCount, 4, path);
    writeOrFail(file, batchRecordCounts.data(), batchRecordCounts.size() * 8, path);
}

}  // namespace

void writeTrainingSampleFile(const std::string& path,
                             std::span<const std::vector<TrainingSample>> batches) {
    if (batches.empty()) fail(path, "cannot write a .pgs file without batches");
    if (batches.size() > std::numeric_limits<uint32_t>::max())
        fail(path, "too many batches: " + std::to_string(batches.size()));
    FilePointer file = openOrFail(path, "wb");
    std::vector<uint64_t> batchRecordCounts;
    for (const auto& batch : batches) batchRecordCounts.push_back(batch.size());
    writeTrainingHeader(file.get(), batchRecordCounts, path);
    std::vector<TrainingSampleRecord> records;
    for (const auto& batch : batches) {
        records.clear();
        records.reserve(batch.size());
        for (const TrainingSample& sample : batch) records.push_back(encodeTrainingRecord(sample));
        writeOrFail(file.get(), records.data(), records.size() * sizeof(TrainingSampleRecord),
                    path);
    }
    closeOrFail(std::move(file), path);
}

// ---------------------------------------------------------------------------------------------
TrainingSampleFileWriter::TrainingSampleFileWriter(const std::string& path)
    : path_(path), recordsPath_(path + ".records") {
    records_ = openOrFail(recordsPath_, "wb").release();
}

TrainingSampleFileWriter::~TrainingSampleFileWriter() {
    if (records_ == nullptr) return;
    std::fclose(records_);
    std::remove(recordsPath_.c_str());
}

void TrainingSampleFileWriter::addBatch(std::span<const TrainingSample> samples) {
    if (records_ == nullptr) fail(path_, "the file was already finished");
    if (batchRecordCounts_.size() == std::numeric_limits<uint32_t>::max())
        fail(path_, "too many batches");
    std::vector<TrainingSampleRecord> records;
    records.reserve(samples.size());
    for (const TrainingSample& sample : samples) records.push_back(encodeTrainingRecord(sample));
    writeOrFail(records_, records.data(), records.size() * sizeof(TrainingSampleRecord),
                recordsPath_);
    batchRecordCounts_.push_back(samples.size());
    recordCount_ += samples.size();
}

void TrainingSampleFileWriter::finish() {
    if (records_ == nullptr) fail(path_, "the file was already finished");
    if (batchRecordCounts_.empty()) fail(path_, "cannot write a .pgs file without batches");
    // The temporary records are removed however this ends.
    struct RemoveFile {
        const std::string& path;
        ~RemoveFile() { std::remove(path.c_str()); }
    } removeRecords{recordsPath_};
    FilePointer records(records_);
    records_ = nullptr;
    // Reopened for reading: the records follow the header in the final file.
    if (std::fflush(records.get()) != 0)
        fail(recordsPath_, "write failed (" + std::string(std::strerror(errno)) + ")");
    records.reset(std::freopen(recordsPath_.c_str(), "rb", records.release()));
    if (!records) fail(recordsPath_, "cannot reopen the temporary records");
    FilePointer file = openOrFail(path_, "wb");
    writeTrainingHeader(file.get(), batchRecordCounts_, path_);
    std::vector<char> buffer(size_t(1) << 20);
    uint64_t remaining = recordCount_ * kTrainingSampleRecordSize;
    while (remaining > 0) {
        const size_t bytes = static_cast<size_t>(std::min<uint64_t>(remaining, buffer.size()));
        readOrFail(records.get(), buffer.data(), bytes, recordsPath_, "the temporary records");
        writeOrFail(file.get(), buffer.data(), bytes, path_);
        remaining -= bytes;
    }
    closeOrFail(std::move(file), path_);
}

// ---------------------------------------------------------------------------------------------
SampleRejection classifyQueryRecord(const QueryRecord& query) {
    // A query carries only a position and a direction: check them with the training-sample rules
    // (pdf, radiance and distance set to values that are always valid).
    TrainingSample probe;
    probe.position = query.position;
    probe.direction = query.direction;
    probe.pdf = 1.0f;
    probe.radiance = 0.0f;
    probe.distance = std::numeric_limits<float>::infinity();
    return classifyTrainingSample(probe);
}

QueryFile readQueryFile(const std::string& path) {
    FilePointer file = openOrFail(path, "rb");
    const uint64_t fileSize = fileSizeOrFail(file.get(), path);
    if (fileSize < kQueryHeaderBytes)
        fail(path, "truncated header: " + std::to_string(fileSize) + " bytes, need at least " +
                       std::to_string(kQueryHeaderBytes));
    char magic[8];
    uint64_t queryCount = 0;
    readOrFail(file.get(), magic, 8, path, "the magic");
    checkMagic(magic, kQueryMagic, path, ".pgq query");
    readOrFail(file.get(), &queryCount, 8, path, "the query count");
    const uint64_t recordBytes = fileSize - kQueryHeaderBytes;
    if (recordBytes % kQueryRecordSize != 0 || recordBytes / kQueryRecordSize != queryCount) {
        const uint64_t present = recordBytes / kQueryRecordSize;
        if (present < queryCount)
            fail(path, "truncated: the header declares " + std::to_string(queryCount) +
                           " queries, the file holds " + std::to_string(present) +
                           (recordBytes % kQueryRecordSize ? " and a partial record" : ""));
        fail(path, "size mismatch: the header declares " + std::to_string(queryCount) +
                       " queries (" + std::to_string(kQueryHeaderBytes + queryCount * 24) +
                       " bytes), the file has " + std::to_string(fileSize) + " bytes");
    }
    std::vector<QueryFileRecord> raw(queryCount);
    readOrFail(file.get(), raw.data(), raw.size() * sizeof(QueryFileRecord), path, "the queries");

    QueryFile contents;
    contents.records.resize(queryCount);
    contents.accepted.resize(queryCount);
    for (uint64_t i = 0; i < queryCount; ++i) {
        QueryRecord& query = contents.records[i];
        query.position = glm::vec3(raw[i].position[0], raw[i].position[1], raw[i].position[2]);
        query.direction = glm::vec3(raw[i].direction[0], raw[i].direction[1], raw[i].direction[2]);
        const SampleRejection reason = classifyQueryRecord(query);
        contents.accepted[i] = reason == SampleRejection::None ? 1 : 0;
        contents.rejected.add(reason);
    }
    return contents;
}

void writeQueryFile(const std::string& path, std::span<const QueryRecord> queries) {
    FilePointer file = openOrFail(path, "wb");
    const uint64_t count = queries.size();
    writeOrFail(file.get(), kQueryMagic, 8, path);
    writeOrFail(file.get(), &count, 8, path);
    std::vector<QueryFileRecord> raw(queries.size());
    for (size_t i = 0; i < queries.size(); ++i) {
        for (int axis = 0; axis < 3; ++axis) {
            raw[i].position[axis] = queries[i].position[axis];
            raw[i].direction[axis] = queries[i].direction[axis];
        }
    }
    writeOrFail(file.get(), raw.data(), raw.size() * sizeof(QueryFileRecord), path);
    closeOrFail(std::move(file), path);
}

void writeFloatFile(const std::string& path, std::span<const float> values) {
    FilePointer file = openOrFail(path, "wb");
    writeOrFail(file.get(), values.data(), values.size() * sizeof(float), path);
    closeOrFail(std::move(file), path);
}

}  // namespace guiding
