#include "host/film_shard_merge.h"

#include <algorithm>
#include <stdexcept>

namespace pg {
namespace {

std::string rangeText(const FilmShard& shard) {
    return std::to_string(shard.sampleRangeBegin) + ":" + std::to_string(shard.sampleRangeEnd);
}

}  // namespace

std::vector<NamedFilmShard> checkFilmShards(std::vector<NamedFilmShard> shards) {
    if (shards.empty()) throw std::runtime_error("no shards to merge");
    for (NamedFilmShard& input : shards) {
        if (input.shard.layers.empty()) input.shard.layers = filmSumLayers(input.shard.sums);
    }
    // The same render: every identity entry but the informational ones.
    const NamedFilmShard& first = shards.front();
    for (const NamedFilmShard& input : shards) {
        Provenance keys = first.shard.identity;
        keys.insert(input.shard.identity.begin(), input.shard.identity.end());
        for (const auto& entry : keys) {
            const std::string& key = entry.first;  // (clang 14 cannot capture a binding)
            if (key.rfind("info_", 0) == 0) continue;
            auto value = [&](const FilmShard& shard) {
                const auto it = shard.identity.find(key);
                return it == shard.identity.end() ? std::string("(none)") : it->second;
            };
            if (value(first.shard) != value(input.shard)) {
                throw std::runtime_error(
                    input.name + " and " + first.name + " are shards of different renders: " +
                    key + " " + value(input.shard) + " vs " + value(first.shard) +
                    (key == "scene"   ? " (another scene)"
                     : key == "field" ? " (rendered with another guiding field)"
                                      : ""));
            }
        }
    }
    for (const NamedFilmShard& input : shards) {
        const FilmSums& a = input.shard.sums;
        const FilmSums& b = first.shard.sums;
        if (a.width != b.width || a.height != b.height) {
            throw std::runtime_error(input.name + " and " + first.name +
                                     " have different film sizes: " + std::to_string(a.width) +
                                     "x" + std::to_string(a.height) + " vs " +
                                     std::to_string(b.width) + "x" + std::to_string(b.height));
        }
        if (input.shard.layers != first.shard.layers) {
            throw std::runtime_error(input.name + " and " + first.name +
                                     " keep different layers: " + input.shard.layers + " vs " +
                                     first.shard.layers);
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
    return shards;
}

namespace {

// Adds `next` (the shard named `name`) into `merged`, whose first shard was `firstName`.
void addShard(FilmShard& merged, const FilmSums& next, const std::string& name,
              const std::string& firstName) {
    try {
        mergeFilmSums(merged.sums, next);
    } catch (const std::invalid_argument& error) {
        throw std::runtime_error(name + " does not fit " + firstName + ": " + error.what());
    }
}

}  // namespace

FilmShard mergeFilmShards(std::vector<NamedFilmShard> shards) {
    shards = checkFilmShards(std::move(shards));
    FilmShard merged = shards.front().shard;
    merged.sampleRangeEnd = shards.back().shard.sampleRangeEnd;
    for (size_t i = 1; i < shards.size(); ++i)
        addShard(merged, shards[i].shard.sums, shards[i].name, shards.front().name);
    return merged;
}

FilmShard mergeFilmShardFiles(const std::vector<std::string>& paths) {
    std::vector<NamedFilmShard> headers;
    for (const std::string& path : paths) headers.push_back({path, readFilmShard(path, false)});
    headers = checkFilmShards(std::move(headers));
    FilmShard merged = readFilmShard(headers.front().name);
    merged.sampleRangeEnd = headers.back().shard.sampleRangeEnd;
    for (size_t i = 1; i < headers.size(); ++i) {
        const FilmShard next = readFilmShard(headers[i].name);
        if (next.identity != headers[i].shard.identity || next.layers != merged.layers)
            throw std::runtime_error(headers[i].name + " changed while it was being merged");
        addShard(merged, next.sums, headers[i].name, headers.front().name);
    }
    return merged;
}

}  // namespace pg
