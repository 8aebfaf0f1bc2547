// merge --out OUT.exr [--png OUT.png] SHARD.exr ...: adds the exact film sums of render shards
// (render --sample-range A:B, host/film_shard_file.h) into one image. Shards whose ranges tile
// A..B (in any order, of any sizes) give exactly the image one render of those samples gives,
// bit for bit (host/film_sums.h). Refused, naming the files: overlapping ranges, gaps, and
// shards of another scene, seed, settings, field, film size or set of layers. The output is a
// shard of the whole range, so merged files merge again.
// Exit status: 0 on success, 1 on a refused or unreadable input, 2 on a usage error.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <ImfThreading.h>

#include "host/film_shard_file.h"
#include "host/film_shard_merge.h"
#include "host/film_sums.h"
#include "scenes/io/image_io.h"

namespace {

struct Arguments {
    std::string outPath;
    std::string pngPath;
    std::vector<std::string> shards;
};

void printUsage(std::FILE* stream) {
    std::fprintf(stream,
                 "usage: merge --out OUT.exr [--png OUT.png] SHARD.exr [SHARD.exr ...]\n"
                 "  Adds render shards (render --sample-range A:B) into one image: shards whose\n"
                 "  sample ranges tile A..B-1, given in any order, give exactly the image of one\n"
                 "  render of those samples. Overlapping ranges, gaps and shards of another\n"
                 "  scene, seed, settings or guiding field are refused.\n");
}

class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

Arguments parseArguments(int argc, char** argv) {
    Arguments arguments;
    for (int i = 1; i < argc; ++i) {
        const std::string argument = argv[i];
        if (argument == "--out" || argument == "--png") {
            if (i + 1 >= argc) throw UsageError(argument + " needs a file name after it");
            (argument == "--out" ? arguments.outPath : arguments.pngPath) = argv[++i];
        } else if (argument.rfind("--", 0) == 0) {
            throw UsageError("unknown option '" + argument + "'");
        } else {
            arguments.shards.push_back(argument);
        }
    }
    if (arguments.outPath.empty()) throw UsageError("missing --out OUT.exr");
    if (arguments.shards.empty()) throw UsageError("no shard files given");
    return arguments;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc == 2 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help")) {
        printUsage(stdout);
        return 0;
    }
    Arguments arguments;
    try {
        arguments = parseArguments(argc, argv);
    } catch (const UsageError& error) {
        std::fprintf(stderr, "merge: error: %s\n", error.what());
        printUsage(stderr);
        return 2;
    }
    try {
        // OpenEXR decodes (ZIP) and encodes the shards' scanlines on all cores.
        Imf::setGlobalThreadCount(int(std::max(1u, std::thread::hardware_concurrency())));
        const auto start = std::chrono::steady_clock::now();
        const size_t count = arguments.shards.size();
        const pg::FilmShard merged = pg::mergeFilmShardFiles(arguments.shards);
        pg::writeFilmShard(arguments.outPath, merged);
        if (!arguments.pngPath.empty()) {
            pg::Image image;
            image.width = merged.sums.width;
            image.height = merged.sums.height;
            image.rgb = pg::filmImageFromSums(merged.sums).color;
            pg::writePngPreview(arguments.pngPath, image);
        }
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::printf("merge: %zu shards, samples %d..%d (%u spp), %dx%d, %.2f s -> %s\n",
                    count, merged.sampleRangeBegin, merged.sampleRangeEnd - 1,
                    merged.sums.passes, merged.sums.width, merged.sums.height, seconds,
                    arguments.outPath.c_str());
        return 0;
    } catch (const std::exception& error) {
        std::fprintf(stderr, "merge: error: %s\n", error.what());
        return 1;
    }
}
