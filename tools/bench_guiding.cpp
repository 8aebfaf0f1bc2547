// bench_guiding: benchmark of the guiding field (not a test). Prints tables of
//  1. field update throughput (samples/s) for batches of 64k, 256k and 1M synthetic samples over
//     8 incremental iterations, on 1 and 2 threads, first iteration and steady state (mean of
//     iterations 2..8) separately: (a) one region and a 5-lobe parallax target (the case
//     compared with openpgl), with the chi-square (Eq. 19) and KL of the fit after the 8
//     batches; (b) a 10-unit scene with 6 emitters and the kd-tree splitting;
//  2. query throughput (find leaf + warp + cosine product + sample + pdf), scalar vs SIMD;
//  3. memory of the field and of the sample buffers, incremental vs exponential scheme;
//  4. fit quality: chi-square divergence (Eq. 19) and KL of the fitted pdf against the known
//     target, by Monte Carlo, for a multi-lobe target with and without parallax;
//  5. the lobe count the fit ends with on that 5-lobe target for batches of 1k to 1M samples,
//     with the first fit's pruning (FitConfig::pruneShare) and without.
//
//   bench_guiding [--quick] [--write-samples FILE.pgs] [--write-queries FILE.pgq]
//
// --quick runs smaller batches and fewer iterations. --write-samples / --write-queries write
// the synthetic data set used here (8 batches of 64k samples; 64k queries) and exit, to feed
// pg_train and pg_query.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "guiding/field.h"
#include "guiding/fit_quality.h"
#include "guiding/sample_files.h"
#include "guiding/seed_hash.h"
#include "guiding/synthetic_samples.h"

namespace {

using namespace guiding;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// The benchmark scene: a 10-unit box, 6 emitters 3 units around its centre (parallax).
constexpr float kSceneSize = 10.0f;
PositionBounds sceneBox() {
    PositionBounds box;
    box.lower = glm::vec3(0.0f);
    box.upper = glm::vec3(kSceneSize);
    return box;
}
SyntheticTarget benchmarkTarget() {
    return makeMultiLobeTarget(6, glm::vec3(0.5f * kSceneSize), 3.0f, 2020);
}

std::vector<TrainingSample> benchmarkBatch(size_t count, int iteration) {
    return generateSyntheticSamples(benchmarkTarget(), sceneBox(), count, 99, 0.5f,
                                    static_cast<uint64_t>(iteration) * 0x100000000ull);
}

std::string humanCount(double value) {
    char text[32];
    if (value >= 1e6) std::snprintf(text, sizeof(text), "%.2fM", value / 1e6);
    else if (value >= 1e3) std::snprintf(text, sizeof(text), "%.1fk", value / 1e3);
    else std::snprintf(text, sizeof(text), "%.0f", value);
    return text;
}

std::string humanBytes(double bytes) {
    char text[32];
    if (bytes >= 1 << 20) std::snprintf(text, sizeof(text), "%.2f MiB", bytes / (1 << 20));
    else std::snprintf(text, sizeof(text), "%.1f KiB", bytes / 1024.0);
    return text;
}

// ---- 1. update throughput ---------------------------------------------------------------------
// batches: one per iteration (generated outside the timed region).
Field runUpdateBenchmark(const std::vector<std::vector<TrainingSample>>& batches, int threads,
                         bool print) {
    FieldConfig config;
    config.threads = threads;
    Field field(sceneBox(), config);
    double firstSeconds = 0.0, steadySeconds = 0.0;
    FieldUpdateReport last;
    const int iterations = static_cast<int>(batches.size());
    const size_t batchSize = batches.front().size();
    for (int iteration = 0; iteration < iterations; ++iteration) {
        const std::vector<TrainingSample>& batch = batches[iteration];
        const auto start = Clock::now();
        field.addSamples(batch);
        last = field.update();
        const double seconds = secondsSince(start);
        (iteration == 0 ? firstSeconds : steadySeconds) += seconds;
    }
    if (print) {
        const double steadyRate =
            iterations > 1 ? batchSize * (iterations - 1) / steadySeconds : 0.0;
        std::printf("| %6s | %7d | %14s | %15s | %15s | %7zu | %9.2f |\n",
                    humanCount(double(batchSize)).c_str(), threads,
                    humanCount(batchSize / firstSeconds).c_str(), humanCount(steadyRate).c_str(),
                    humanCount(steadyRate / threads).c_str(), last.regionCount,
                    last.averageLobeCount);
    }
    return field;
}

// ---- 1a. one region, 5-lobe parallax target -----------------------------------------------------
// Positions in a unit box around the centre, 5 emitters at distance 3 (fitQuality's target),
// no spatial split: the whole batch is one region's fit.
PositionBounds unitRegionBox() {
    PositionBounds box;
    box.lower = glm::vec3(-0.5f);
    box.upper = glm::vec3(0.5f);
    return box;
}
SyntheticTarget oneRegionTarget() { return makeMultiLobeTarget(5, glm::vec3(0.0f), 3.0f, 77); }  // as fitQuality's

struct DivergenceResult {
    double chiSquare = 0.0, kl = 0.0, lobes = 0.0;
};

// Mean chi-square (Eq. 19) and KL of the field's distribution against the target at 16 points.
DivergenceResult fieldDivergence(const Field& field, const SyntheticTarget& target,
                                 const PositionBounds& box, int monteCarloSamples) {
    DivergenceResult result;
    const int points = 16;
    for (int i = 0; i < points; ++i) {
        const glm::vec3 x = box.lower + box.extent() * glm::vec3(uniformFloat(3, 3 * i),
                                                                 uniformFloat(3, 3 * i + 1),
                                                                 uniformFloat(3, 3 * i + 2));
        GuidingDistribution distribution;
        if (!field.findDistribution(x, distribution)) throw std::runtime_error("no fit");
        const VMFMixture targetMixture = target.mixtureAt(x);
        result.chiSquare +=
            chiSquareDivergence(distribution.mixture(), targetMixture, monteCarloSamples, i).value;
        result.kl += klDivergence(distribution.mixture(), targetMixture, monteCarloSamples, i).value;
        result.lobes += distribution.mixture().lobeCount;
    }
    result.chiSquare /= points;
    result.kl /= points;
    result.lobes /= points;
    return result;
}

void runOneRegionBenchmark(size_t batchSize, int iterations, int threads) {
    const SyntheticTarget target = oneRegionTarget();
    std::vector<std::vector<TrainingSample>> batches;
    for (int iteration = 0; iteration < iterations; ++iteration)
        batches.push_back(generateSyntheticSamples(target, unitRegionBox(), batchSize, 5, 0.5f,
                                                   uint64_t(iteration) * batchSize));
    FieldConfig config;
    config.threads = threads;
    config.splitSampleThreshold = ~0ull;
    Field field(unitRegionBox(), config);
    double firstSeconds = 0.0, steadySeconds = 0.0;
    for (int iteration = 0; iteration < iterations; ++iteration) {
        const auto start = Clock::now();
        field.addSamples(batches[iteration]);
        field.update();
        (iteration == 0 ? firstSeconds : steadySeconds) += secondsSince(start);
    }
    const DivergenceResult divergence = fieldDivergence(field, target, unitRegionBox(), 100000);
    const double steadyRate = iterations > 1 ? batchSize * (iterations - 1) / steadySeconds : 0.0;
    std::printf("| %6s | %7d | %14s | %15s | %15s | %10.5f | %8.5f | %5.1f |\n",
                humanCount(double(batchSize)).c_str(), threads,
                humanCount(batchSize / firstSeconds).c_str(), humanCount(steadyRate).c_str(),
                humanCount(steadyRate / threads).c_str(), divergence.chiSquare, divergence.kl,
                divergence.lobes);
}

// ---- 2. query throughput ----------------------------------------------------------------------
struct QueryInput {
    glm::vec3 position, normal, u;
};

double queryRate(const Field& field, const std::vector<QueryInput>& queries, MixtureKernels kernels,
                 bool cosineProduct, double& checksum) {
    const auto start = Clock::now();
    double sum = 0.0;
    for (const QueryInput& query : queries) {
        GuidingDistribution distribution;
        if (!field.findDistribution(query.position, distribution, kernels)) continue;
        if (cosineProduct) distribution.applyCosineProduct(query.normal);
        const glm::vec3 direction = distribution.sample(query.u);
        sum += distribution.pdf(direction);
    }
    checksum = sum;
    return queries.size() / secondsSince(start);
}

// ---- 4. fit quality -------------------------------------------------------------------------
DivergenceResult fitQuality(float emitterDistance, bool parallaxFit, TrainingScheme scheme,
                            size_t batchSize, int iterations,
                            float pruneShare = FitConfig{}.pruneShare) {
    // One region (no spatial split), positions in a unit box around the centre.
    const PositionBounds box = unitRegionBox();
    const SyntheticTarget target = makeMultiLobeTarget(5, glm::vec3(0.0f), emitterDistance, 77);
    FieldConfig config;
    config.splitSampleThreshold = ~0ull;
    config.scheme = scheme;
    config.fit.parallax = parallaxFit;
    config.fit.pruneShare = pruneShare;
    config.threads = 1;
    Field field(box, config);
    for (int iteration = 0; iteration < iterations; ++iteration) {
        field.addSamples(generateSyntheticSamples(target, box, batchSize, 5, 0.5f,
                                                  uint64_t(iteration) * batchSize));
        field.update();
    }
    return fieldDivergence(field, target, box, 100000);
}

void writeSyntheticFiles(const std::string& samplesPath, const std::string& queriesPath) {
    if (!samplesPath.empty()) {
        std::vector<std::vector<TrainingSample>> batches;
        for (int iteration = 0; iteration < 8; ++iteration)
            batches.push_back(benchmarkBatch(65536, iteration));
        writeTrainingSampleFile(samplesPath, batches);
        std::printf("wrote 8 batches of 65536 samples to %s (scene box 0..%g)\n",
                    samplesPath.c_str(), kSceneSize);
    }
    if (!queriesPath.empty()) {
        std::vector<QueryRecord> queries(65536);
        for (size_t i = 0; i < queries.size(); ++i) {
            queries[i].position = kSceneSize * glm::vec3(uniformFloat(8, 5 * i),
                                                         uniformFloat(8, 5 * i + 1),
                                                         uniformFloat(8, 5 * i + 2));
            const float z = 1.0f - 2.0f * uniformFloat(8, 5 * i + 3);
            const float phi = 6.2831853f * uniformFloat(8, 5 * i + 4);
            const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
            queries[i].direction = glm::vec3(r * std::cos(phi), r * std::sin(phi), z);
        }
        writeQueryFile(queriesPath, queries);
        std::printf("wrote %zu queries to %s\n", queries.size(), queriesPath.c_str());
    }
}

int run(int argc, char** argv) {
    bool quick = false;
    std::string samplesPath, queriesPath;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--quick") quick = true;
        else if (arg == "--write-samples" && i + 1 < argc) samplesPath = argv[++i];
        else if (arg == "--write-queries" && i + 1 < argc) queriesPath = argv[++i];
        else if (arg == "--help" || arg == "-h") {
            std::printf("usage: bench_guiding [--quick] [--write-samples F.pgs] [--write-queries F.pgq]\n");
            return 0;
        } else {
            throw std::invalid_argument("unknown or incomplete argument '" + arg + "'");
        }
    }
    if (!samplesPath.empty() || !queriesPath.empty()) {
        writeSyntheticFiles(samplesPath, queriesPath);
        return 0;
    }

    const std::vector<size_t> batchSizes =
        quick ? std::vector<size_t>{16384, 65536} : std::vector<size_t>{65536, 262144, 1048576};
    const int iterations = quick ? 3 : 8;
    std::printf("## Field update throughput, one region (%d incremental iterations, 5-lobe target, "
                "emitters at distance 3 around a unit box; chi-square and KL after the last "
                "batch, 16 points x 100k MC samples)\n\n",
                iterations);
    std::printf("| batch  | threads | first (smp/s)  | steady (smp/s)  | steady per core | chi-square | KL       | lobes |\n");
    std::printf("|--------|---------|----------------|-----------------|-----------------|------------|----------|-------|\n");
    for (size_t batchSize : batchSizes) {
        for (int threads : {1, 2}) runOneRegionBenchmark(batchSize, iterations, threads);
    }
    std::printf("\n");
    std::printf("## Field update throughput (%d incremental iterations, scene %gx%gx%g, 6 emitters "
                "at distance 3, split at 32k non-zero samples)\n\n",
                iterations, kSceneSize, kSceneSize, kSceneSize);
    std::printf("| batch  | threads | first (smp/s)  | steady (smp/s)  | steady per core | regions | avg lobes |\n");
    std::printf("|--------|---------|----------------|-----------------|-----------------|---------|-----------|\n");
    auto makeBatches = [&](size_t batchSize) {
        std::vector<std::vector<TrainingSample>> batches;
        for (int iteration = 0; iteration < iterations; ++iteration)
            batches.push_back(benchmarkBatch(batchSize, iteration));
        return batches;
    };
    for (size_t batchSize : batchSizes) {
        const auto batches = makeBatches(batchSize);
        for (int threads : {1, 2}) runUpdateBenchmark(batches, threads, true);
    }

    // Query throughput on a field trained with the middle batch size.
    const Field field = runUpdateBenchmark(makeBatches(batchSizes[batchSizes.size() / 2]), 2, false);
    std::vector<QueryInput> queries(quick ? 200000 : 1000000);
    for (size_t i = 0; i < queries.size(); ++i) {
        auto u = [&](int k) { return uniformFloat(17, 8 * i + k); };
        queries[i].position = kSceneSize * glm::vec3(u(0), u(1), u(2));
        const float z = 1.0f - 2.0f * u(3), phi = 6.2831853f * u(4);
        const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
        queries[i].normal = glm::vec3(r * std::cos(phi), r * std::sin(phi), z);
        queries[i].u = glm::vec3(u(5), u(6), u(7));
    }
    std::printf("\n## Query throughput (1 thread, %zu random queries; %zu regions, %.1f lobes on "
                "average)\n\n",
                queries.size(), field.regions().size(), [&] {
                    double lobes = 0;
                    for (const auto& region : field.regions()) lobes += region.fit.mixture.lobeCount;
                    return lobes / field.regions().size();
                }());
    std::printf("| per query                                        | kernels | queries/s | ns/query |\n");
    std::printf("|--------------------------------------------------|---------|-----------|----------|\n");
    for (bool cosine : {true, false}) {
        double checksumSimd = 0.0, checksumScalar = 0.0;
        const double scalarRate =
            queryRate(field, queries, MixtureKernels::ScalarReference, cosine, checksumScalar);
        const double simdRate = queryRate(field, queries, MixtureKernels::Simd, cosine, checksumSimd);
        const char* what = cosine ? "find leaf + warp + cosine product + sample + pdf"
                                  : "find leaf + warp + sample + pdf (no product)";
        std::printf("| %-48s | scalar  | %9s | %8.1f |\n", what, humanCount(scalarRate).c_str(),
                    1e9 / scalarRate);
        std::printf("| %-48s | SIMD    | %9s | %8.1f |\n", what, humanCount(simdRate).c_str(),
                    1e9 / simdRate);
        if (std::abs(checksumSimd - checksumScalar) > 1e-4 * std::abs(checksumScalar))
            std::printf("WARNING: scalar and SIMD pdf checksums differ: %.9g vs %.9g\n",
                        checksumScalar, checksumSimd);
    }
    std::printf("(scalar/SIMD selects the warp, product and pdf kernels; sampling has one "
                "implementation)\n");

    // Memory: the same data with both schemes.
    std::printf("\n## Memory after %d iterations of %s samples\n\n", iterations,
                humanCount(double(batchSizes[0])).c_str());
    std::printf("| scheme      | field      | sample buffers | regions |\n");
    std::printf("|-------------|------------|----------------|---------|\n");
    for (TrainingScheme scheme : {TrainingScheme::Incremental, TrainingScheme::Exponential}) {
        FieldConfig config;
        config.scheme = scheme;
        config.threads = 2;
        Field memoryField(sceneBox(), config);
        size_t peakBuffer = 0;
        for (int iteration = 0; iteration < iterations; ++iteration) {
            memoryField.addSamples(benchmarkBatch(batchSizes[0], iteration));
            peakBuffer = std::max(peakBuffer, memoryField.sampleBufferBytes());
            memoryField.update();
            peakBuffer = std::max(peakBuffer, memoryField.sampleBufferBytes());
        }
        std::printf("| %-11s | %10s | %14s | %7zu |\n",
                    scheme == TrainingScheme::Incremental ? "incremental" : "exponential",
                    humanBytes(double(memoryField.fieldMemoryBytes())).c_str(),
                    humanBytes(double(peakBuffer)).c_str(), memoryField.regions().size());
    }
    std::printf("(sample buffers: peak bytes held by queued + kept samples, %zu bytes per sample)\n",
                sizeof(TrainingSample));

    // Fit quality.
    const size_t qualityBatch = quick ? 8192 : 32768;
    const int qualityIterations = quick ? 4 : 8;
    std::printf("\n## Fit quality (one region, 5-lobe target, %d x %s samples, 16 query points, "
                "100k MC samples each)\n\n",
                qualityIterations, humanCount(double(qualityBatch)).c_str());
    std::printf("| target                  | fit            | scheme      | chi-square | KL      | lobes |\n");
    std::printf("|-------------------------|----------------|-------------|------------|---------|-------|\n");
    struct Case {
        const char* target;
        float distance;
        bool parallax;
        const char* fit;
        TrainingScheme scheme;
    };
    const Case cases[] = {
        {"emitters at infinity", 0.0f, true, "parallax-aware", TrainingScheme::Incremental},
        {"emitters at distance 3", 3.0f, true, "parallax-aware", TrainingScheme::Incremental},
        {"emitters at distance 3", 3.0f, false, "no parallax", TrainingScheme::Incremental},
        {"emitters at infinity", 0.0f, true, "parallax-aware", TrainingScheme::Exponential},
        {"emitters at distance 3", 3.0f, true, "parallax-aware", TrainingScheme::Exponential},
    };
    for (const Case& c : cases) {
        const DivergenceResult result =
            fitQuality(c.distance, c.parallax, c.scheme, qualityBatch, qualityIterations);
        std::printf("| %-23s | %-14s | %-11s | %10.5f | %7.5f | %5.1f |\n", c.target, c.fit,
                    c.scheme == TrainingScheme::Incremental ? "incremental" : "exponential",
                    result.chiSquare, result.kl, result.lobes);
    }

    // Lobes against the sample count: the fit should end near the target's 5 at any batch size.
    std::printf("\n## Lobes against batch size (one region, 5-lobe target at distance 3, "
                "parallax-aware, 4 incremental batches; default first-fit pruning vs none)\n\n");
    std::printf("| batch  | lobes | chi-square | lobes, no pruning | chi-square, no pruning |\n");
    std::printf("|--------|-------|------------|-------------------|------------------------|\n");
    for (size_t batch : {size_t(1) << 10, size_t(1) << 12, size_t(1) << 14, size_t(1) << 16,
                         size_t(1) << 18, size_t(1) << 20}) {
        if (quick && batch > (size_t(1) << 16)) break;
        const DivergenceResult pruned =
            fitQuality(3.0f, true, TrainingScheme::Incremental, batch, 4);
        const DivergenceResult kept =
            fitQuality(3.0f, true, TrainingScheme::Incremental, batch, 4, 0.0f);
        std::printf("| %6s | %5.1f | %10.5f | %17.1f | %22.5f |\n", humanCount(double(batch)).c_str(),
                    pruned.lobes, pruned.chiSquare, kept.lobes, kept.chiSquare);
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& error) {
        std::fprintf(stderr, "bench_guiding: error: %s\n", error.what());
        return 1;
    }
}
