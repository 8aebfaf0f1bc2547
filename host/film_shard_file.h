// A shard of a render (render --sample-range A:B) as an OpenEXR file that is an ordinary image
// and carries what an exact merge needs: R, G, B (and the variance, albedo and normal layers
// when kept) as 32-bit float means like any render output, plus the film's exact sums
// (film_sums.h) as 32-bit UINT channels "pgsum.<layer>.<R|G|B>.<w>" (w = 0: the window's
// lowest digit, 1-6: the counters' words; layers color, squares, albedo, normal) and string
// header attributes:
//   pg.sample_range  "A:B"        sample indices A .. B-1 of the image's passes
//   pg.spp           B - A
//   pg.sums_format   "1"          the layout above
//   pg.<key>         the render's identity (seed, scene fingerprint, settings, field) that a
//                    merge requires to be the same in every shard (FilmShard::identity)
// The merge (tools/merge.cpp) adds the sums of shards whose ranges tile A..B and writes the
// result in the same format, so merged files merge again.
#pragma once

#include <string>

#include "host/film_sums.h"
#include "host/render_fingerprint.h"

namespace pg {

struct FilmShard {
    FilmSums sums;           // (readFilmShard without sums: width, height and passes only)
    int sampleRangeBegin = 0;
    int sampleRangeEnd = 0;  // sums.passes == end - begin
    std::string layers;      // the kept sum layers, e.g. "color,squares,albedo" (filmSumLayers)
    // What must match between shards (keys without the "pg." prefix): seed, scene, settings,
    // field, and informational ones whose names start with "info_" (not compared).
    Provenance identity;
};

// Writes `shard` (its layers computed with filmImageFromSums). Throws std::runtime_error
// naming the file on failure or when the shard is inconsistent (passes != range length).
void writeFilmShard(const std::string& path, const FilmShard& shard);

// Reads a file written by writeFilmShard; `withSums` false reads the header only (identity,
// range, size, layers), for checking many shards before holding any of their sums. Throws
// std::runtime_error naming the file and what is missing or malformed (not a shard: no sums;
// a channel or attribute missing; a bad range or spp; more than 2^27 pixels; a sum whose
// window lies outside its grid).
FilmShard readFilmShard(const std::string& path, bool withSums = true);

// "color" plus ",squares", ",albedo", ",normal" for the layers `sums` keeps.
std::string filmSumLayers(const FilmSums& sums);

}  // namespace pg
