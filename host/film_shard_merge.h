// The merge of render shards (tools/merge.cpp): checks that the shards belong to one render and
// that their sample ranges tile one interval, then adds their exact sums (film_sums.h), so the
// result is bit for bit the film of one render of all those samples.
#pragma once

#include <string>
#include <vector>

#include "host/film_shard_file.h"

namespace pg {

struct NamedFilmShard {
    std::string name;  // the file, for messages
    FilmShard shard;
};

// Checks that the shards are pieces of one render: the same identity (scene, settings, field,
// backend, SIMD level; the "info_" entries are not compared), film size and layers, and
// ranges that tile one interval without overlaps or gaps. Returns them sorted by range;
// throws std::runtime_error naming the files otherwise. Needs only the headers
// (readFilmShard without sums).
std::vector<NamedFilmShard> checkFilmShards(std::vector<NamedFilmShard> shards);

// The merged shard (range: the union) of shards held in memory, after checkFilmShards. The
// order of `shards` does not matter.
FilmShard mergeFilmShards(std::vector<NamedFilmShard> shards);

// The same for shard files, holding one shard's sums at a time besides the result: every
// header is checked first, then the files are read and added one by one.
FilmShard mergeFilmShardFiles(const std::vector<std::string>& paths);

}  // namespace pg
