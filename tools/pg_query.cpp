// pg_query: loads a saved guiding field and writes the pdf of the plain warped mixture
// (Eq. 31-32, no cosine or BSDF product) at every query of a .pgq file, as raw little-endian
// float32 in query order (../shared/formats/guiding-samples.md).
//
//   pg_query FIELD.pgf QUERIES.pgq --out PDFS.f32
//
// Queries with non-finite values or a non-unit direction are counted, reported and skipped;
// their output value is 0 so that the output stays aligned with the query order. A point whose
// region has no fitted mixture also gives 0. Exit code 0 on success, 1 on bad input.
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "guiding/field.h"
#include "guiding/field_io.h"
#include "guiding/sample_files.h"

namespace {

using namespace guiding;

int run(int argc, char** argv) {
    std::string fieldPath, queryPath, outPath;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--help" || arg == "-h") {
            std::printf("usage: pg_query FIELD.pgf QUERIES.pgq --out PDFS.f32\n");
            return 0;
        } else if (arg == "--out") {
            if (i + 1 >= argc) throw std::invalid_argument("--out needs a value");
            outPath = argv[++i];
        } else if (!arg.empty() && arg[0] == '-') {
            throw std::invalid_argument("unknown option '" + arg + "' (see pg_query --help)");
        } else if (fieldPath.empty()) {
            fieldPath = arg;
        } else if (queryPath.empty()) {
            queryPath = arg;
        } else {
            throw std::invalid_argument("unexpected argument '" + arg + "'");
        }
    }
    if (fieldPath.empty() || queryPath.empty() || outPath.empty())
        throw std::invalid_argument("usage: pg_query FIELD.pgf QUERIES.pgq --out PDFS.f32");

    const Field field = loadField(fieldPath, 1);
    const QueryFile queries = readQueryFile(queryPath);
    std::vector<float> pdfs(queries.records.size(), 0.0f);
    uint64_t unguided = 0;
    for (size_t i = 0; i < queries.records.size(); ++i) {
        if (!queries.accepted[i]) continue;
        GuidingDistribution distribution;
        if (!field.findDistribution(queries.records[i].position, distribution)) {
            ++unguided;
            continue;
        }
        pdfs[i] = distribution.pdf(queries.records[i].direction);
    }
    writeFloatFile(outPath, pdfs);
    if (queries.rejected.total() > 0)
        std::fprintf(stderr, "pg_query: %s: skipped %llu invalid queries (%s), written as 0\n",
                     queryPath.c_str(), static_cast<unsigned long long>(queries.rejected.total()),
                     queries.rejected.describe().c_str());
    std::printf("pg_query: %zu queries, %llu skipped, %llu in regions without a fit; pdfs "
                "written to %s\n",
                queries.records.size(), static_cast<unsigned long long>(queries.rejected.total()),
                static_cast<unsigned long long>(unguided), outPath.c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& error) {
        std::fprintf(stderr, "pg_query: error: %s\n", error.what());
        return 1;
    }
}
