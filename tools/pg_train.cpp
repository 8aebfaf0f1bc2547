// pg_train: trains a guiding field from a .pgs training-sample file (../shared/formats/
// guiding-samples.md), one batch per training iteration, and saves it.
//
//   pg_train SAMPLES.pgs --out FIELD.pgf [--scheme incremental|exponential] [--threads N]
//            [--seed S] [--split-threshold N] [--max-depth D] [--no-splatting]
//            [--splat-size F] [--no-parallax] [--no-split-merge] [--max-lobes K]
//            [--initial-lobes K] [--split-t F] [--split-significance Z] [--merge-t F]
//            [--weight-prior P] [--decay A] [--em-steps N]
//            [--bounds X0 Y0 Z0 X1 Y1 Z1]
//
// Prints one line per iteration: samples used and skipped, update time, regions, average lobe
// count. Without --bounds the scene bounds are the bounding box of all valid sample positions
// (one extra pass over the file). Exit code 0 on success, 1 on bad input (message on stderr).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "guiding/field.h"
#include "guiding/field_io.h"
#include "guiding/sample_files.h"

namespace {

using namespace guiding;

[[noreturn]] void usageError(const std::string& message) {
    throw std::invalid_argument(message + " (see pg_train --help)");
}

double parseNumber(const std::string& flag, const char* text) {
    char* end = nullptr;
    const double value = std::strtod(text, &end);
    if (end == text || *end != '\0' || !std::isfinite(value))
        usageError(flag + ": '" + text + "' is not a finite number");
    return value;
}

long long parseInteger(const std::string& flag, const char* text, long long minimum) {
    char* end = nullptr;
    const long long value = std::strtoll(text, &end, 10);
    if (end == text || *end != '\0') usageError(flag + ": '" + text + "' is not an integer");
    if (value < minimum) usageError(flag + ": " + text + " is below " + std::to_string(minimum));
    return value;
}

struct Options {
    std::string samplesPath;
    std::string outPath;
    FieldConfig config;
    bool haveBounds = false;
    PositionBounds bounds;
};

Options parseOptions(int argc, char** argv) {
    Options options;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        auto next = [&]() -> const char* {
            if (i + 1 >= argc) usageError(arg + " needs a value");
            return argv[++i];
        };
        if (arg == "--help" || arg == "-h") {
            std::printf(
                "usage: pg_train SAMPLES.pgs --out FIELD.pgf [--scheme incremental|exponential]\n"
                "  [--threads N] [--seed S] [--split-threshold N] [--max-depth D]\n"
                "  [--no-splatting] [--splat-size F] [--no-parallax] [--no-split-merge]\n"
                "  [--max-lobes K] [--initial-lobes K] [--split-t F] [--split-significance Z]\n"
                "  [--merge-t F] [--weight-prior P] [--decay A] [--em-steps N]\n"
                "  [--bounds X0 Y0 Z0 X1 Y1 Z1]\n");
            std::exit(0);
        } else if (arg == "--out") {
            options.outPath = next();
        } else if (arg == "--scheme") {
            const std::string scheme = next();
            if (scheme == "incremental") options.config.scheme = TrainingScheme::Incremental;
            else if (scheme == "exponential") options.config.scheme = TrainingScheme::Exponential;
            else usageError("--scheme: unknown scheme '" + scheme + "'");
        } else if (arg == "--threads") {
            options.config.threads = static_cast<int>(parseInteger(arg, next(), 0));
        } else if (arg == "--seed") {
            options.config.seed = static_cast<uint64_t>(parseInteger(arg, next(), 0));
        } else if (arg == "--split-threshold") {
            options.config.splitSampleThreshold = static_cast<uint64_t>(parseInteger(arg, next(), 1));
        } else if (arg == "--max-depth") {
            options.config.maxTreeDepth = static_cast<uint32_t>(parseInteger(arg, next(), 0));
        } else if (arg == "--no-splatting") {
            options.config.spatialSplatting = false;
        } else if (arg == "--splat-size") {
            options.config.splattingRelativeSize = static_cast<float>(parseNumber(arg, next()));
        } else if (arg == "--no-parallax") {
            options.config.fit.parallax = false;
        } else if (arg == "--no-split-merge") {
            options.config.fit.splitAndMerge = false;
        } else if (arg == "--max-lobes") {
            options.config.fit.maxLobes = static_cast<int>(parseInteger(arg, next(), 1));
        } else if (arg == "--initial-lobes") {
            options.config.fit.initialLobes = static_cast<int>(parseInteger(arg, next(), 1));
        } else if (arg == "--split-t") {
            options.config.fit.splitThreshold = static_cast<float>(parseNumber(arg, next()));
        } else if (arg == "--split-significance") {
            options.config.fit.splitSignificance = static_cast<float>(parseNumber(arg, next()));
        } else if (arg == "--em-steps") {
            options.config.fit.incrementalEmSteps = static_cast<int>(parseNumber(arg, next()));
        } else if (arg == "--prune-share") {
            options.config.fit.pruneShare = static_cast<float>(parseNumber(arg, next()));
        } else if (arg == "--weight-prior") {
            options.config.fit.weightPrior = static_cast<float>(parseNumber(arg, next()));
        } else if (arg == "--merge-t") {
            options.config.fit.mergeThreshold = static_cast<float>(parseNumber(arg, next()));
        } else if (arg == "--decay") {
            options.config.fit.subdivisionDecay = static_cast<float>(parseNumber(arg, next()));
        } else if (arg == "--bounds") {
            float v[6];
            for (float& value : v) value = static_cast<float>(parseNumber(arg, next()));
            options.bounds.lower = glm::vec3(v[0], v[1], v[2]);
            options.bounds.upper = glm::vec3(v[3], v[4], v[5]);
            if (options.bounds.empty()) usageError("--bounds: lower corner above upper corner");
            options.haveBounds = true;
        } else if (!arg.empty() && arg[0] == '-') {
            usageError("unknown option '" + arg + "'");
        } else if (options.samplesPath.empty()) {
            options.samplesPath = arg;
        } else {
            usageError("unexpected argument '" + arg + "'");
        }
    }
    if (options.samplesPath.empty()) usageError("missing the .pgs sample file");
    if (options.outPath.empty()) usageError("missing --out FIELD.pgf");
    const std::string problem = validateFieldConfig(options.config);
    if (!problem.empty()) usageError("invalid settings: " + problem);
    return options;
}

// Bounding box of the valid sample positions of the whole file, padded by 0.1 % of its size.
PositionBounds boundsOfSamples(const std::string& path) {
    TrainingSampleFileReader reader(path);
    PositionBounds bounds;
    std::vector<TrainingSample> batch;
    SampleRejectionCounts ignored;
    while (reader.readNextBatch(batch, ignored))
        for (const TrainingSample& sample : batch) bounds.extend(sample.position);
    if (bounds.empty()) throw SampleFileError(path + ": no valid sample, nothing to train");
    const glm::vec3 padding = 1e-3f * (bounds.upper - bounds.lower) + glm::vec3(1e-6f);
    bounds.lower -= padding;
    bounds.upper += padding;
    return bounds;
}

int run(int argc, char** argv) {
    const Options options = parseOptions(argc, argv);
    const PositionBounds bounds =
        options.haveBounds ? options.bounds : boundsOfSamples(options.samplesPath);
    TrainingSampleFileReader reader(options.samplesPath);
    Field field(bounds, options.config);
    std::printf("pg_train: %s: %zu batches, %llu records, scheme %s, %d threads\n",
                options.samplesPath.c_str(), reader.batchCount(),
                static_cast<unsigned long long>(reader.totalRecordCount()),
                options.config.scheme == TrainingScheme::Incremental ? "incremental"
                                                                      : "exponential",
                options.config.threads);
    std::printf("%5s %10s %8s %11s %8s %9s %7s %s\n", "iter", "samples", "skipped", "update_ms",
                "regions", "avg_lobes", "splits", "note");
    std::vector<TrainingSample> batch;
    SampleRejectionCounts fileRejected;
    double totalSeconds = 0.0;
    while (true) {
        SampleRejectionCounts batchRejected;
        if (!reader.readNextBatch(batch, batchRejected)) break;
        fileRejected.add(batchRejected);
        // The field's whole work on a batch: queueing (validation) and the update.
        const auto start = std::chrono::steady_clock::now();
        field.addSamples(batch);
        const FieldUpdateReport report = field.update();
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        totalSeconds += seconds;
        std::printf("%5u %10llu %8llu %11.2f %8zu %9.2f %7u %s\n", report.iteration,
                    static_cast<unsigned long long>(report.samplesUsed),
                    static_cast<unsigned long long>(batchRejected.total() + report.rejected.total()),
                    seconds * 1e3, report.regionCount, report.averageLobeCount,
                    report.regionsSplit, report.refitted ? "refit" : "");
    }
    if (fileRejected.total() > 0)
        std::fprintf(stderr, "pg_train: %s: skipped %llu invalid records (%s)\n",
                     options.samplesPath.c_str(),
                     static_cast<unsigned long long>(fileRejected.total()),
                     fileRejected.describe().c_str());
    saveField(field, options.outPath);
    std::printf("pg_train: total update time %.3f s; field saved to %s (%zu regions)\n",
                totalSeconds, options.outPath.c_str(), field.regions().size());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& error) {
        std::fprintf(stderr, "pg_train: error: %s\n", error.what());
        return 1;
    }
}
