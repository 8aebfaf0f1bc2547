// The JSON statistics file of a render (`render --stats F.json`): one object with the wall
// time, samples per pixel, paths and rays per second, average path length, threads, scene and
// resolution (and the count of NaN/Inf samples the renderer discarded), for scripts to read.
#pragma once

#include <string>

#include "host/render_options.h"

namespace pg {

// What the file describes besides RenderStats.
struct RenderStatsContext {
    std::string scenePath;  // the scene file, or the built-in scene's name
    int width = 0;          // film size actually rendered
    int height = 0;
    int64_t seed = 0;        // seed actually used
    int maxDepth = -1;       // path depth limit actually used (-1: unbounded)
    std::string outputPath;  // the EXR written
};

// The JSON text (an object, keys in a fixed order, a trailing newline). Rates are per second
// of wall time (0 when no time was measured); non-finite numbers become null; strings are
// escaped per RFC 8259.
std::string renderStatsToJson(const RenderStats& stats, const RenderStatsContext& context);

// Writes renderStatsToJson(...) to `path`. Throws std::runtime_error naming the path and the
// reason if the file cannot be written.
void writeRenderStatsJson(const std::string& path, const RenderStats& stats,
                          const RenderStatsContext& context);

// Paths (or rays) per second of wall time; 0 when wallSeconds is not positive.
double perSecond(uint64_t count, double wallSeconds);

}  // namespace pg
