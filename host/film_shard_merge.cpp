#include "host/film_shard_merge.h"

#include <algorithm>
#include <stdexcept>

namespace pg {
namespace {

std::string rangeText(const FilmShard& shard) {
    return std::to_string(shard.sampleRangeBegin) + ":" + std::to_string(shard.sampleRangeEnd);
}

}  // namespace

FilmShard mergeFilmShards(std::vector<NamedFilmShard> shards) {
    if (shards.empty()) throw std::runtime_error("no shards to merge");
    // The same render: every identity entry but the informational ones.
    const NamedFilmShard& first = shards.front();
    for (const NamedFilmShard& input : shards) {
        Provenance keys = first.shard.identity;
        keys.insert(input.shard.identity.begin(), input.shard.identity.end());
        for (const auto& [key, unused] : keys) {
            if (key.rfind("info_", 0) == 0) continue;
            auto value = [&](const FilmShard& shard) {
                const auto it = shard.identity.find(key);
                return it == shard.identity.end() ? std::string("(none)") : it->second;
            };
            if (value(first.shard) != value(input.shard)) {
                throw std::runtime_error(
                    input.name + " and " + first.name + " are shards of different renders: " +
                    key + " " + value(input.shard) + " vs " + value(first.shard) +
                    (key == "scene"      ? " (another scene)"
                     : key == "field"    ? " (rendered with another guiding field)"
                     : key == "settings" ? " (other render or guiding settings)"
                                         : ""));
            }
        }
    }
    // Ranges tiling one interval.
    std::sort(shards.begin(), shards.end(), [](const NamedFilmShard& a, const NamedFilmShard& b) {
        return a.shard.sampleRangeBegin < b.shard.sampleRangeBegin;
    });
    for (size_t i = 1; i < shards.size(); ++i) {
        const NamedFilmShard& previous = shards[i - 1];
        const NamedFilmShard& next = shards[i];
        if (next.shard.sampleRangeBegin < previous.shard.sampleRangeEnd) {
            throw std::runtime_error("overlapping sample ranges: " + previous.name + " (" +
                                     rangeText(previous.shard) + ") and " + next.name + " (" +
                                     rangeText(next.shard) + ")");
        }
        if (next.shard.sampleRangeBegin > previous.shard.sampleRangeEnd) {
            throw std::runtime_error(
                "gap in the sample ranges: samples " +
                std::to_string(previous.shard.sampleRangeEnd) + ".." +
                std::to_string(next.shard.sampleRangeBegin - 1) + " are in no shard (between " +
                previous.name + " (" + rangeText(previous.shard) + ") and " + next.name +
                " (" + rangeText(next.shard) + "))");
        }
    }
    FilmShard merged;
    merged.sums = shards.front().shard.sums;
    merged.identity = shards.front().shard.identity;
    merged.sampleRangeBegin = shards.front().shard.sampleRangeBegin;
    merged.sampleRangeEnd = shards.back().shard.sampleRangeEnd;
    for (size_t i = 1; i < shards.size(); ++i) {
        try {
            mergeFilmSums(merged.sums, shards[i].shard.sums);
        } catch (const std::invalid_argument& error) {
            throw std::runtime_error(shards[i].name + " does not fit " + shards.front().name +
                                     ": " + error.what());
        }
    }
    return merged;
}

}  // namespace pg
