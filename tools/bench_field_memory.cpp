// bench_field_memory: long-run memory of the guiding field (not a test). Trains a field
// incrementally (Sec. 4.2) on synthetic parallax samples for many iterations and prints the
// growth curve: regions, Field::fieldMemoryBytes() (Field object + kd-tree nodes + regions +
// leaf table, capacity-based), bytes per region, Field::sampleBufferBytes() (queued and kept
// samples, measured after addSamples and before update(), i.e. at their peak) and the process
// resident set size, at iterations 1, 2, 5, 10, 20, 50, ... .
//
//   bench_field_memory [--iterations N] [--batch SAMPLES] [--split-threshold SAMPLES]
//                      [--max-depth D] [--threads T] [--exponential]
//
// Defaults: 1000 iterations of 16384 samples, the paper's split threshold (32768), depth cap
// 40, 2 threads, incremental scheme. --exponential trains the baseline scheme instead, whose
// sample buffer grows with the kept samples.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "guiding/field.h"
#include "guiding/synthetic_samples.h"
#include "tools/tool_arguments.h"

namespace {

using namespace guiding;
using pg::tools::parsePositive;

// Resident set size of this process in KiB (from /proc/self/status), 0 if unavailable.
long residentKiB() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind("VmRSS:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
    return 0;
}

// 1, 2, 5, 10, 20, 50, ... up to and including `last`.
bool isReportedIteration(int iteration, int last) {
    if (iteration == last) return true;
    for (long decade = 1; decade <= iteration; decade *= 10)
        for (long step : {1, 2, 5})
            if (step * decade == iteration) return true;
    return false;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        int iterations = 1000;
        size_t batchSize = 16384;
        FieldConfig config;
        config.threads = 2;
        config.seed = 2020;
        for (int i = 1; i < argc; ++i) {
            const std::string arg = argv[i];
            auto next = [&]() -> const char* {
                if (i + 1 >= argc) throw std::invalid_argument(arg + ": missing value");
                return argv[++i];
            };
            if (arg == "--iterations") iterations = int(parsePositive(arg.c_str(), next()));
            else if (arg == "--batch") batchSize = size_t(parsePositive(arg.c_str(), next()));
            else if (arg == "--split-threshold")
                config.splitSampleThreshold = uint64_t(parsePositive(arg.c_str(), next()));
            else if (arg == "--max-depth") config.maxTreeDepth = uint32_t(parsePositive(arg.c_str(), next()));
            else if (arg == "--threads") config.threads = int(parsePositive(arg.c_str(), next()));
            else if (arg == "--exponential") config.scheme = TrainingScheme::Exponential;
            else throw std::invalid_argument("unknown option '" + arg + "'");
        }

        PositionBounds box;
        box.lower = glm::vec3(0.0f);
        box.upper = glm::vec3(10.0f);
        Field field(box, config);
        const SyntheticTarget target = makeMultiLobeTarget(6, glm::vec3(5.0f), 3.0f, 1);

        std::printf("# %d iterations x %zu samples, split threshold %llu, max depth %u, %s scheme\n",
                    iterations, batchSize, (unsigned long long)config.splitSampleThreshold,
                    config.maxTreeDepth,
                    config.scheme == TrainingScheme::Incremental ? "incremental" : "exponential");
        std::printf("# sizeof(FieldRegion) = %zu, sizeof(KdNode) = %zu, sizeof(Field) = %zu, "
                    "sizeof(TrainingSample) = %zu\n",
                    sizeof(FieldRegion), sizeof(KdNode), sizeof(Field), sizeof(TrainingSample));
        std::printf("%10s %9s %14s %14s %18s %10s\n", "iteration", "regions", "field bytes",
                    "bytes/region", "sample-buf bytes", "RSS KiB");
        for (int it = 1; it <= iterations; ++it) {
            const std::vector<TrainingSample> batch = generateSyntheticSamples(
                target, box, batchSize, 99, 0.5f, uint64_t(it - 1) * batchSize);
            field.addSamples(batch);
            const size_t queuedBytes = field.sampleBufferBytes();  // peak: batch queued
            field.update();
            if (!isReportedIteration(it, iterations)) continue;
            const size_t regions = field.regions().size();
            const size_t bytes = field.fieldMemoryBytes();
            std::printf("%10d %9zu %14zu %14.1f %18zu %10ld\n", it, regions, bytes,
                        double(bytes) / double(regions), queuedBytes, residentKiB());
            std::fflush(stdout);
        }
        return 0;
    } catch (const std::exception& error) {
        std::fprintf(stderr, "bench_field_memory: %s\n", error.what());
        return 1;
    }
}
