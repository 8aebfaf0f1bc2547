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

// The merged shard (range: the union). Throws std::runtime_error naming the files when two
// shards belong to different renders (identity: seed, scene, settings, field; the "info_"
// entries are not compared), have different film sizes or layers, overlap, or leave a gap.
// The order of `shards` does not matter.
FilmShard mergeFilmShards(std::vector<NamedFilmShard> shards);

}  // namespace pg
