// serializeRegionState / deserializeRegionState of region_fit.h: a tagged, versioned binary
// image of RegionFitState. Floats and doubles are copied bit for bit, so a round trip is exact.
//   "PGRF" | uint32 version | int32 lobeCount | 6 x 32 float (weight, kappa, meanX/Y/Z,
//   distance) | int32 statisticsLobeCount | 13 x 32 double (statistics arrays) |
//   3 float referencePoint | double sampleCount | uint64 updateCount | uint8 valid
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "guiding/region_fit.h"

namespace guiding {
namespace {

constexpr char kRegionTag[4] = {'P', 'G', 'R', 'F'};
constexpr uint32_t kRegionFormatVersion = 1;

template <typename Value>
void appendValues(std::vector<uint8_t>& out, const Value* values, size_t count) {
    const size_t offset = out.size();
    out.resize(offset + sizeof(Value) * count);
    std::memcpy(out.data() + offset, values, sizeof(Value) * count);
}

template <typename Value>
void appendValue(std::vector<uint8_t>& out, const Value& value) {
    appendValues(out, &value, 1);
}

class Reader {
public:
    Reader(std::span<const uint8_t> bytes, size_t& offset) : bytes_(bytes), offset_(offset) {}

    template <typename Value>
    void read(Value* values, size_t count, const char* what) {
        const size_t size = sizeof(Value) * count;
        if (offset_ > bytes_.size() || bytes_.size() - offset_ < size) {
            fail(std::string("truncated data while reading ") + what + " (need " +
                 std::to_string(size) + " bytes, " +
                 std::to_string(offset_ > bytes_.size() ? 0 : bytes_.size() - offset_) +
                 " left)");
        }
        std::memcpy(values, bytes_.data() + offset_, size);
        offset_ += size;
    }
    template <typename Value>
    Value read(const char* what) {
        Value value{};
        read(&value, 1, what);
        return value;
    }
    [[noreturn]] void fail(const std::string& message) const {
        throw std::runtime_error("region state at byte offset " + std::to_string(offset_) +
                                 ": " + message);
    }

private:
    std::span<const uint8_t> bytes_;
    size_t& offset_;
};

}  // namespace

void serializeRegionState(const RegionFitState& state, std::vector<uint8_t>& out) {
    appendValues(out, kRegionTag, 4);
    appendValue(out, kRegionFormatVersion);
    const VMFMixture& mixture = state.mixture;
    appendValue(out, mixture.lobeCount);
    appendValues(out, mixture.weight, kMaxLobes);
    appendValues(out, mixture.kappa, kMaxLobes);
    appendValues(out, mixture.meanX, kMaxLobes);
    appendValues(out, mixture.meanY, kMaxLobes);
    appendValues(out, mixture.meanZ, kMaxLobes);
    appendValues(out, mixture.distance, kMaxLobes);
    const SufficientStatistics& statistics = state.statistics;
    appendValue(out, statistics.lobeCount);
    appendValues(out, statistics.weightSum, kMaxLobes);
    appendValues(out, statistics.directionSumX, kMaxLobes);
    appendValues(out, statistics.directionSumY, kMaxLobes);
    appendValues(out, statistics.directionSumZ, kMaxLobes);
    for (const auto& entry : statistics.secondMoment) appendValues(out, entry, kMaxLobes);
    appendValues(out, statistics.inverseDistanceSum, kMaxLobes);
    appendValues(out, statistics.distanceWeightSum, kMaxLobes);
    const float reference[3] = {state.referencePoint.x, state.referencePoint.y,
                                state.referencePoint.z};
    appendValues(out, reference, 3);
    appendValue(out, state.sampleCount);
    appendValue(out, state.updateCount);
    appendValue(out, static_cast<uint8_t>(state.valid ? 1 : 0));
}

void deserializeRegionState(std::span<const uint8_t> bytes, size_t& offset,
                            RegionFitState& state) {
    Reader reader(bytes, offset);
    char tag[4];
    reader.read(tag, 4, "tag");
    if (std::memcmp(tag, kRegionTag, 4) != 0) reader.fail("not a region state (wrong tag)");
    const auto version = reader.read<uint32_t>("version");
    if (version != kRegionFormatVersion) {
        reader.fail("unsupported region state version " + std::to_string(version) +
                    " (expected " + std::to_string(kRegionFormatVersion) + ")");
    }
    RegionFitState loaded;
    VMFMixture& mixture = loaded.mixture;
    mixture.lobeCount = reader.read<int32_t>("lobe count");
    if (mixture.lobeCount < 0 || mixture.lobeCount > kMaxLobes) {
        reader.fail("lobe count " + std::to_string(mixture.lobeCount) + " outside 0.." +
                    std::to_string(kMaxLobes));
    }
    reader.read(mixture.weight, kMaxLobes, "lobe weights");
    reader.read(mixture.kappa, kMaxLobes, "lobe kappas");
    reader.read(mixture.meanX, kMaxLobes, "lobe means");
    reader.read(mixture.meanY, kMaxLobes, "lobe means");
    reader.read(mixture.meanZ, kMaxLobes, "lobe means");
    reader.read(mixture.distance, kMaxLobes, "lobe distances");
    for (int k = 0; k < kMaxLobes; ++k) {
        const bool finite = std::isfinite(mixture.weight[k]) && std::isfinite(mixture.kappa[k]) &&
                            std::isfinite(mixture.meanX[k]) && std::isfinite(mixture.meanY[k]) &&
                            std::isfinite(mixture.meanZ[k]) && !std::isnan(mixture.distance[k]);
        if (!finite || mixture.weight[k] < 0.0f || mixture.kappa[k] < 0.0f) {
            reader.fail("invalid parameters of lobe " + std::to_string(k) + " (weight " +
                        std::to_string(mixture.weight[k]) + ", kappa " +
                        std::to_string(mixture.kappa[k]) + ")");
        }
    }
    SufficientStatistics& statistics = loaded.statistics;
    statistics.lobeCount = reader.read<int32_t>("statistics lobe count");
    if (statistics.lobeCount != mixture.lobeCount) {
        reader.fail("statistics lobe count " + std::to_string(statistics.lobeCount) +
                    " differs from mixture lobe count " + std::to_string(mixture.lobeCount));
    }
    reader.read(statistics.weightSum, kMaxLobes, "statistics");
    reader.read(statistics.directionSumX, kMaxLobes, "statistics");
    reader.read(statistics.directionSumY, kMaxLobes, "statistics");
    reader.read(statistics.directionSumZ, kMaxLobes, "statistics");
    for (auto& entry : statistics.secondMoment) reader.read(entry, kMaxLobes, "statistics");
    reader.read(statistics.inverseDistanceSum, kMaxLobes, "statistics");
    reader.read(statistics.distanceWeightSum, kMaxLobes, "statistics");
    if (!statisticsAreFinite(statistics)) reader.fail("non-finite or negative statistics");
    float reference[3];
    reader.read(reference, 3, "reference point");
    loaded.referencePoint = glm::vec3(reference[0], reference[1], reference[2]);
    if (!std::isfinite(reference[0]) || !std::isfinite(reference[1]) ||
        !std::isfinite(reference[2])) {
        reader.fail("non-finite reference point");
    }
    loaded.sampleCount = reader.read<double>("sample count");
    if (!std::isfinite(loaded.sampleCount) || loaded.sampleCount < 0.0) {
        reader.fail("invalid sample count " + std::to_string(loaded.sampleCount));
    }
    loaded.updateCount = reader.read<uint64_t>("update count");
    const auto valid = reader.read<uint8_t>("valid flag");
    if (valid > 1) reader.fail("invalid valid flag " + std::to_string(valid));
    loaded.valid = valid == 1;
    state = loaded;
}

}  // namespace guiding
