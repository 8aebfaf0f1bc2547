// Readers and writers of the binary sample and query files of ../shared/formats/guiding-samples.md:
// training samples (`.pgs`, batches of 40-byte records, magic "PGSAMPv1") and queries (`.pgq`,
// 24-byte records, magic "PGQUERY1"). All values little-endian.
//
// Structural problems (wrong magic, unknown record size, truncated file, trailing bytes, absurd
// counts) throw SampleFileError with a message naming the file and the offending value. Records
// whose values are invalid (non-finite, non-unit direction, ...) are counted per reason and
// skipped, never silently dropped: the counts come back with the data.
#pragma once

#include <cstdint>
#include <cstdio>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "guiding/sample_rejection_counts.h"
#include "guiding/training_sample.h"

namespace guiding {

class SampleFileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

constexpr char kTrainingSampleMagic[9] = "PGSAMPv1";
constexpr char kQueryMagic[9] = "PGQUERY1";
constexpr uint32_t kTrainingSampleRecordSize = 40;
constexpr uint32_t kQueryRecordSize = 24;

// Streams a .pgs file batch by batch (the whole header is validated on open, including that the
// file size matches the batch sizes exactly, so a truncated file fails before any training).
class TrainingSampleFileReader {
public:
    // Opens and validates `path`. Throws SampleFileError (file named, value named) on any
    // structural problem.
    explicit TrainingSampleFileReader(const std::string& path);
    ~TrainingSampleFileReader();
    TrainingSampleFileReader(const TrainingSampleFileReader&) = delete;
    TrainingSampleFileReader& operator=(const TrainingSampleFileReader&) = delete;

    // Number of batches B in the file, and the record count of batch `batch` (< B).
    size_t batchCount() const { return batchRecordCounts_.size(); }
    uint64_t batchRecordCount(size_t batch) const { return batchRecordCounts_[batch]; }
    uint64_t totalRecordCount() const { return totalRecords_; }

    // Reads the next batch into `samples` (cleared first): only the valid records, in file order.
    // Records refused by classifyTrainingSample are added to `rejected`. Returns false when all
    // batches have been read. Throws SampleFileError on a read failure.
    bool readNextBatch(std::vector<TrainingSample>& samples, SampleRejectionCounts& rejected);

private:
    std::string path_;
    std::FILE* file_ = nullptr;
    std::vector<uint64_t> batchRecordCounts_;
    uint64_t totalRecords_ = 0;
    size_t nextBatch_ = 0;
    uint64_t nextRecord_ = 0;  // index of the next record in the whole file (for messages)
};

// A whole .pgs file in memory.
struct TrainingSampleFile {
    std::vector<std::vector<TrainingSample>> batches;  // valid records per batch, file order
    SampleRejectionCounts rejected;                   // records skipped, per reason
    uint64_t recordCount = 0;                          // records in the file (valid + skipped)
};

// Reads all batches of `path`. Throws SampleFileError on structural problems.
TrainingSampleFile readTrainingSampleFile(const std::string& path);

// Writes `batches` to `path` as a .pgs file (at least one batch; a batch may be empty). Records
// are written verbatim (no validation: tests use this to create bad files). Throws
// SampleFileError if the file cannot be written or `batches` is empty.
void writeTrainingSampleFile(const std::string& path,
                             std::span<const std::vector<TrainingSample>> batches);

// Writes a .pgs file batch by batch, for a producer that learns the number of batches only at
// the end (a render that trains to a time budget): the records go to `path` + ".records" as
// the batches arrive; finish() writes the header to `path`, appends the records and removes
// the temporary file. Records are written verbatim. A writer destroyed without finish()
// removes what it wrote. Throws SampleFileError (file named) when a file cannot be written.
class TrainingSampleFileWriter {
public:
    explicit TrainingSampleFileWriter(const std::string& path);
    ~TrainingSampleFileWriter();
    TrainingSampleFileWriter(const TrainingSampleFileWriter&) = delete;
    TrainingSampleFileWriter& operator=(const TrainingSampleFileWriter&) = delete;

    // Appends one batch (one training iteration; it may be empty).
    void addBatch(std::span<const TrainingSample> samples);
    // Writes the file. Throws SampleFileError when no batch was added.
    void finish();

    size_t batchCount() const { return batchRecordCounts_.size(); }
    uint64_t recordCount() const { return recordCount_; }

private:
    std::string path_;
    std::string recordsPath_;
    std::FILE* records_ = nullptr;
    std::vector<uint64_t> batchRecordCounts_;
    uint64_t recordCount_ = 0;
};

struct QueryRecord {
    glm::vec3 position{0.0f};
    glm::vec3 direction{0.0f, 0.0f, 1.0f};
};

// A whole .pgq file in memory. All records are kept (so results can be written in query order);
// `accepted[i]` says whether record i passed validation.
struct QueryFile {
    std::vector<QueryRecord> records;
    std::vector<uint8_t> accepted;   // 1: valid, 0: skipped
    SampleRejectionCounts rejected;  // skipped records per reason
};

// Classifies a query with the acceptance rules of training samples for position and direction
// (finite values, unit direction). Returns SampleRejection::None when valid.
SampleRejection classifyQueryRecord(const QueryRecord& query);

// Reads `path` (.pgq). Throws SampleFileError on structural problems.
QueryFile readQueryFile(const std::string& path);

// Writes `queries` to `path` verbatim. Throws SampleFileError if the file cannot be written.
void writeQueryFile(const std::string& path, std::span<const QueryRecord> queries);

// Writes `values` as raw little-endian float32 (the query-result format). Throws SampleFileError.
void writeFloatFile(const std::string& path, std::span<const float> values);

}  // namespace guiding
