#include "guiding/field_io.h"

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <type_traits>

#include "guiding/fnv1a_hash.h"

namespace guiding {

static_assert(std::endian::native == std::endian::little, "field files are little-endian");

namespace {

constexpr size_t kFileHeaderBytes = 32;

class ByteWriter {
public:
    template <typename T>
    void put(const T& value) {
        static_assert(std::is_trivially_copyable_v<T>);
        const auto* data = reinterpret_cast<const uint8_t*>(&value);
        bytes.insert(bytes.end(), data, data + sizeof(T));
    }
    void putVec3(const glm::vec3& v) { put(v.x), put(v.y), put(v.z); }
    void putDvec3(const glm::dvec3& v) { put(v.x), put(v.y), put(v.z); }
    void putBounds(const PositionBounds& b) { putVec3(b.lower), putVec3(b.upper); }
    void putRejections(const SampleRejectionCounts& counts) {
        for (uint64_t count : counts.byReason) put(count);
    }
    void putSamples(const std::vector<TrainingSample>& samples) {
        put(static_cast<uint64_t>(samples.size()));
        for (const TrainingSample& s : samples) {
            putVec3(s.position), putVec3(s.direction);
            put(s.pdf), put(s.radiance), put(s.distance), put(s.flags);
        }
    }
    std::vector<uint8_t> bytes;
};

class ByteReader {
public:
    ByteReader(std::span<const uint8_t> bytes, const std::string& source)
        : bytes_(bytes), source_(source) {}

    [[noreturn]] void fail(const std::string& what) const {
        throw FieldFileError(source_ + ": " + what + " (payload byte " + std::to_string(offset_) +
                             ")");
    }
    template <typename T>
    T get(const char* what) {
        static_assert(std::is_trivially_copyable_v<T>);
        if (bytes_.size() - offset_ < sizeof(T)) fail(std::string("truncated while reading ") + what);
        T value;
        std::memcpy(&value, bytes_.data() + offset_, sizeof(T));
        offset_ += sizeof(T);
        return value;
    }
    float getFinite(const char* what) {
        const float value = get<float>(what);
        if (!std::isfinite(value)) fail(std::string("non-finite ") + what);
        return value;
    }
    glm::vec3 getVec3(const char* what) {
        glm::vec3 v;
        for (int axis = 0; axis < 3; ++axis) v[axis] = get<float>(what);
        return v;
    }
    glm::dvec3 getDvec3(const char* what) {
        glm::dvec3 v;
        for (int axis = 0; axis < 3; ++axis) v[axis] = get<double>(what);
        return v;
    }
    PositionBounds getBounds(const char* what) {
        PositionBounds b;
        b.lower = getVec3(what);
        b.upper = getVec3(what);
        return b;
    }
    SampleRejectionCounts getRejections() {
        SampleRejectionCounts counts;
        for (uint64_t& count : counts.byReason) count = get<uint64_t>("rejection counts");
        return counts;
    }
    uint64_t getCount(size_t minimumBytesPerItem, const char* what) {
        const uint64_t count = get<uint64_t>(what);
        if (count > (bytes_.size() - offset_) / minimumBytesPerItem)
            fail(std::string(what) + " " + std::to_string(count) + " exceeds the remaining data");
        return count;
    }
    std::vector<TrainingSample> getSamples(const char* what) {
        const uint64_t count = getCount(40, what);
        std::vector<TrainingSample> samples(count);
        for (TrainingSample& s : samples) {
            s.position = getVec3(what);
            s.direction = getVec3(what);
            s.pdf = get<float>(what);
            s.radiance = get<float>(what);
            s.distance = get<float>(what);
            s.flags = get<uint32_t>(what);
        }
        return samples;
    }
    std::span<const uint8_t> bytes() const { return bytes_; }
    size_t& offset() { return offset_; }
    bool atEnd() const { return offset_ == bytes_.size(); }

private:
    std::span<const uint8_t> bytes_;
    std::string source_;
    size_t offset_ = 0;
};

void putConfig(ByteWriter& out, const FieldConfig& config) {
    out.put(config.splitSampleThreshold);
    out.put(config.maxTreeDepth);
    out.put(static_cast<uint8_t>(config.spatialSplatting));
    out.put(config.splattingRelativeSize);
    out.put(static_cast<uint32_t>(config.scheme));
    out.put(config.seed);
    out.put(static_cast<int32_t>(config.threads));
    const FitConfig& fit = config.fit;
    out.put(static_cast<int32_t>(fit.initialLobes));
    out.put(static_cast<int32_t>(fit.maxLobes));
    out.put(fit.splitThreshold);
    out.put(fit.mergeThreshold);
    out.put(static_cast<uint8_t>(fit.splitAndMerge));
    out.put(static_cast<uint8_t>(fit.parallax));
    out.put(fit.weightPrior);
    out.put(fit.meanCosinePrior);
    out.put(fit.priorSampleCount);
    out.put(fit.relativeLogLikelihoodThreshold);
    out.put(static_cast<int32_t>(fit.maxEmIterations));
    out.put(fit.subdivisionDecay);
    out.put(fit.initialKappa);
    out.put(static_cast<int32_t>(fit.maxSplitRounds));
    out.put(static_cast<int32_t>(fit.maxPartialEmIterations));
    out.put(static_cast<int32_t>(fit.mergeCheckPoints));
    out.put(fit.splitSignificance);  // version 3
    out.put(static_cast<int32_t>(fit.incrementalEmSteps));  // version 4
    out.put(fit.pruneShare);                                 // version 5
}

FieldConfig getConfig(ByteReader& in, uint32_t version) {
    FieldConfig config;
    config.splitSampleThreshold = in.get<uint64_t>("split threshold");
    config.maxTreeDepth = in.get<uint32_t>("max tree depth");
    config.spatialSplatting = in.get<uint8_t>("splatting flag") != 0;
    config.splattingRelativeSize = in.getFinite("splatting size");
    config.scheme = static_cast<TrainingScheme>(in.get<uint32_t>("training scheme"));
    config.seed = in.get<uint64_t>("seed");
    config.threads = in.get<int32_t>("thread count");
    FitConfig& fit = config.fit;
    fit.initialLobes = in.get<int32_t>("initial lobes");
    fit.maxLobes = in.get<int32_t>("max lobes");
    fit.splitThreshold = in.getFinite("split threshold");
    fit.mergeThreshold = in.getFinite("merge threshold");
    fit.splitAndMerge = in.get<uint8_t>("split-and-merge flag") != 0;
    fit.parallax = in.get<uint8_t>("parallax flag") != 0;
    fit.weightPrior = in.getFinite("weight prior");
    fit.meanCosinePrior = in.getFinite("mean cosine prior");
    fit.priorSampleCount = in.getFinite("prior sample count");
    fit.relativeLogLikelihoodThreshold = in.getFinite("log-likelihood threshold");
    fit.maxEmIterations = in.get<int32_t>("max EM iterations");
    fit.subdivisionDecay = in.getFinite("subdivision decay");
    fit.initialKappa = in.getFinite("initial kappa");
    fit.maxSplitRounds = in.get<int32_t>("max split rounds");
    fit.maxPartialEmIterations = in.get<int32_t>("max partial EM iterations");
    fit.mergeCheckPoints = in.get<int32_t>("merge check points");
    fit.splitSignificance = version >= 3 ? in.getFinite("split significance") : 0.0f;
    // Fields written before version 4 iterated every update to convergence.
    fit.incrementalEmSteps = version >= 4 ? in.get<int32_t>("incremental EM steps") : 0;
    // Fields written before version 5 never pruned lobes.
    fit.pruneShare = version >= 5 ? in.getFinite("prune share") : 0.0f;
    const std::string problem = validateFieldConfig(config);
    if (!problem.empty()) in.fail("invalid configuration: " + problem);
    return config;
}

struct FileCloser {
    void operator()(std::FILE* file) const {
        if (file) std::fclose(file);
    }
};

}  // namespace

std::vector<uint8_t> serializeField(const Field& field, const std::string& provenance) {
    ByteWriter payload;
    payload.put(static_cast<uint32_t>(provenance.size()));
    payload.bytes.insert(payload.bytes.end(), provenance.begin(), provenance.end());
    putConfig(payload, field.config());
    payload.putBounds(field.sceneBounds());
    const Field::PersistentState state = field.persistentState();
    payload.put(state.iteration);
    payload.put(state.nextRefitSampleCount);
    payload.putRejections(state.pendingRejected);
    payload.putRejections(state.totalRejected);

    const std::vector<KdNode>& nodes = field.tree().nodes();
    payload.put(static_cast<uint64_t>(nodes.size()));
    for (const KdNode& node : nodes) {
        payload.put(node.axis);
        payload.put(node.splitPosition);
        payload.put(node.payload);
    }
    payload.put(static_cast<uint64_t>(field.regions().size()));
    for (const FieldRegion& region : field.regions()) {
        payload.putBounds(region.cell);
        const PositionStatistics::State positions = region.positions.state();
        payload.put(positions.count);
        payload.putDvec3(positions.pivot);
        payload.putDvec3(positions.meanOffset);
        payload.putDvec3(positions.m2);
        payload.putBounds(positions.bounds);
        payload.put(region.nonZeroSampleCount);
        payload.put(region.depth);
        serializeRegionState(region.fit, payload.bytes);
    }
    payload.putSamples(state.keptSamples);
    payload.putSamples(state.queuedSamples);

    ByteWriter file;
    file.bytes.insert(file.bytes.end(), kFieldFileMagic, kFieldFileMagic + 8);
    file.put(kFieldFileVersion);
    file.put(uint32_t{0});
    file.put(static_cast<uint64_t>(payload.bytes.size()));
    file.put(fnv1a64(payload.bytes));
    file.bytes.insert(file.bytes.end(), payload.bytes.begin(), payload.bytes.end());
    return std::move(file.bytes);
}

Field deserializeField(std::span<const uint8_t> bytes, const std::string& sourceName,
                       std::string* provenance) {
    auto fail = [&](const std::string& what) -> void {
        throw FieldFileError(sourceName + ": " + what);
    };
    if (bytes.size() < 8 || std::memcmp(bytes.data(), kFieldFileMagic, 8) != 0)
        fail("not a guiding field file (wrong magic; expected \"PGFIELD\\x01\")");
    if (bytes.size() < kFileHeaderBytes)
        fail("truncated header: " + std::to_string(bytes.size()) + " bytes, need " +
             std::to_string(kFileHeaderBytes));
    uint32_t version;
    uint64_t payloadSize, checksum;
    std::memcpy(&version, bytes.data() + 8, 4);
    std::memcpy(&payloadSize, bytes.data() + 16, 8);
    std::memcpy(&checksum, bytes.data() + 24, 8);
    if (version < 1 || version > kFieldFileVersion)
        fail("format version " + std::to_string(version) + " is not supported (this build reads " +
             "1 to " + std::to_string(kFieldFileVersion) + ")");
    const uint64_t available = bytes.size() - kFileHeaderBytes;
    if (payloadSize > available)
        fail("truncated: the header declares " + std::to_string(payloadSize) +
             " payload bytes, the file has " + std::to_string(available));
    if (payloadSize < available)
        fail(std::to_string(available - payloadSize) + " unexpected trailing bytes");
    const std::span<const uint8_t> payload = bytes.subspan(kFileHeaderBytes);
    if (fnv1a64(payload) != checksum) fail("checksum mismatch (the file is corrupted)");

    ByteReader in(payload, sourceName);
    std::string provenanceText;
    if (version >= 2) {
        const uint32_t length = in.get<uint32_t>("provenance length");
        if (length > payload.size() - in.offset()) in.fail("truncated provenance");
        provenanceText.assign(reinterpret_cast<const char*>(payload.data() + in.offset()), length);
        in.offset() += length;
    }
    if (provenance) *provenance = provenanceText;
    const FieldConfig config = getConfig(in, version);
    const PositionBounds sceneBounds = in.getBounds("scene bounds");
    Field::PersistentState state;
    state.iteration = in.get<uint32_t>("iteration");
    state.nextRefitSampleCount = in.get<uint64_t>("refit count");
    state.pendingRejected = in.getRejections();
    state.totalRejected = in.getRejections();

    const uint64_t nodeCount = in.getCount(12, "node count");
    std::vector<KdNode> nodes(nodeCount);
    for (KdNode& node : nodes) {
        node.axis = in.get<uint32_t>("node axis");
        node.splitPosition = in.get<float>("node split position");
        node.payload = in.get<uint32_t>("node payload");
    }
    const uint64_t regionCount = in.getCount(64, "region count");
    std::vector<FieldRegion> regions(regionCount);
    for (FieldRegion& region : regions) {
        region.cell = in.getBounds("region cell");
        PositionStatistics::State positions;
        positions.count = in.get<uint64_t>("position count");
        positions.pivot = in.getDvec3("position pivot");
        positions.meanOffset = in.getDvec3("position mean");
        positions.m2 = in.getDvec3("position variance");
        positions.bounds = in.getBounds("position bounds");
        region.positions = PositionStatistics::fromState(positions);
        region.nonZeroSampleCount = in.get<uint64_t>("non-zero sample count");
        region.depth = in.get<uint32_t>("region depth");
        try {
            deserializeRegionState(in.bytes(), in.offset(), region.fit);
        } catch (const FieldFileError&) {
            throw;
        } catch (const std::exception& error) {
            in.fail(std::string("bad region fit state: ") + error.what());
        }
    }
    state.keptSamples = in.getSamples("kept samples");
    state.queuedSamples = in.getSamples("queued samples");
    if (!in.atEnd()) in.fail("unexpected data after the last section");
    try {
        return Field::fromParts(sceneBounds, config, std::move(nodes), std::move(regions),
                                std::move(state));
    } catch (const std::invalid_argument& error) {
        throw FieldFileError(sourceName + ": " + error.what());
    }
}

void saveField(const Field& field, const std::string& path, const std::string& provenance) {
    const std::vector<uint8_t> bytes = serializeField(field, provenance);
    std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
    if (!file) throw FieldFileError(path + ": cannot open for writing (" + std::strerror(errno) + ")");
    if (std::fwrite(bytes.data(), 1, bytes.size(), file.get()) != bytes.size())
        throw FieldFileError(path + ": write failed (" + std::strerror(errno) + ")");
    if (std::fclose(file.release()) != 0) throw FieldFileError(path + ": close failed");
}

Field loadField(const std::string& path, int threadsOverride, std::string* provenance) {
    std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
    if (!file) throw FieldFileError(path + ": cannot open (" + std::strerror(errno) + ")");
    std::vector<uint8_t> bytes;
    uint8_t chunk[1 << 16];
    size_t read;
    while ((read = std::fread(chunk, 1, sizeof(chunk), file.get())) > 0)
        bytes.insert(bytes.end(), chunk, chunk + read);
    if (std::ferror(file.get())) throw FieldFileError(path + ": read error");
    if (threadsOverride < 0) return deserializeField(bytes, path, provenance);
    // Rebuild with another thread count (it never changes results).
    Field field = deserializeField(bytes, path, provenance);
    if (field.config().threads == threadsOverride) return field;
    FieldConfig config = field.config();
    config.threads = threadsOverride;
    std::vector<KdNode> nodes = field.tree().nodes();
    std::vector<FieldRegion> regions = field.regions();
    return Field::fromParts(field.sceneBounds(), config, std::move(nodes), std::move(regions),
                            field.persistentState());
}

}  // namespace guiding
