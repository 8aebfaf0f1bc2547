// Benchmark of the CPU reference renderer (a program that prints a table, not a test).
//
//   bench_render [--spp N] [--threads N] [--width W] [--replay-seconds S] [SCENE.xml|builtin ...]
//
// For the built-in Cornell box and two shared scenes (or the scenes given; "builtin" names the
// built-in Cornell box), at a modest
// resolution (width W, height from the scene's aspect) and N samples per pixel:
//   1. a one-pass render records the rays the integrator traces (RenderOptions::recordedRays:
//      intersection and occlusion rays of the first pass, in row order);
//   2. a timed render without recording gives the integrator's paths/s and rays/s;
//   3. the recorded rays are replayed through Embree alone (traceRecordedRays, the calls the
//      integrator makes, split over the same number of threads), repeated for at least S
//      seconds, giving raw Embree rays/s for the same ray set.
// The last column, Embree rays/s divided by integrator rays/s, is the integrator's overhead
// over pure ray traversal (shading, sampling, film, BVH build): 1 would mean no overhead. The
// integrator's wall time includes its BVH build; the replay's BVH is built before timing.
// The same rates per second of process CPU time follow (less sensitive to other processes on
// the machine), and "CPU share" shows how much of the cores the timed render actually got: a
// busy machine lowers every wall-time rate, less so the ratios measured in the same run.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "host/render_scene.h"
#include "host/cpu/embree_scene.h"
#include "host/parallel_for.h"
#include "host/render_stats_json.h"
#include "scenes/mitsuba/mitsuba_loader.h"
#include "scenes/scene.h"

namespace {

// The scene argument that names the built-in Cornell box.
const char* const kBuiltInName = "builtin";

struct BenchConfig {
    int samplesPerPixel = 8;
    int threads = 0;
    int width = 256;
    double replaySeconds = 0.5;
    std::vector<std::string> scenes;  // empty: the defaults
};

struct BenchRow {
    std::string name;
    int width = 0, height = 0;
    int samplesPerPixel = 0;
    int threads = 0;
    double pathsPerSecond = 0, raysPerSecond = 0, averagePathLength = 0;
    size_t recordedRays = 0;
    double shadowRayFraction = 0;
    double embreeRaysPerSecond = 0;
    // The same rates per second of process CPU time (all threads): less sensitive than wall
    // time to other processes sharing the cores.
    double raysPerCpuSecond = 0, embreeRaysPerCpuSecond = 0;
    // Process CPU time of the timed render / (wall time * threads): below 1 when other
    // processes shared the cores, which depresses every wall-time rate in the row.
    double cpuShare = 0;
};

struct ReplayRates {
    double raysPerSecond = 0;     // per second of wall time
    double raysPerCpuSecond = 0;  // per second of process CPU time
};

double processCpuSeconds() {
    timespec now{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
    return double(now.tv_sec) + 1e-9 * double(now.tv_nsec);
}

int parsePositive(const std::string& option, const std::string& value, int minimum) {
    try {
        size_t used = 0;
        int parsed = std::stoi(value, &used);
        if (used == value.size() && parsed >= minimum) return parsed;
    } catch (const std::exception&) {
    }
    throw std::invalid_argument(option + " expects an integer >= " + std::to_string(minimum) +
                                ", got '" + value + "'");
}

// The shared scenes folder: ../shared/scenes from the working directory (the repository root,
// where tests and tools are run), else next to this source tree (../shared beside the repo).
std::string findSharedScenes() {
    namespace fs = std::filesystem;
    std::error_code error;
    fs::path fromWorkingDirectory = fs::path("..") / "shared" / "scenes";
    if (fs::is_directory(fromWorkingDirectory, error)) return fromWorkingDirectory.string();
    fs::path fromSource =
        fs::path(__FILE__).parent_path().parent_path().parent_path() / "shared" / "scenes";
    if (fs::is_directory(fromSource, error)) return fromSource.string();
    throw std::runtime_error("cannot find the shared scenes (looked for ../shared/scenes and " +
                             fromSource.string() + "); pass scene files as arguments");
}

// "cornell-box/scene.xml" for .../scenes/cornell-box/scene.xml: short names for the table.
std::string shortSceneName(const std::string& path) {
    if (path == kBuiltInName) return "built-in cornell box";
    std::filesystem::path file(path);
    return (file.parent_path().filename() / file.filename()).string();
}

BenchConfig parseArguments(int argc, char** argv) {
    BenchConfig config;
    for (int i = 1; i < argc; ++i) {
        std::string argument = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw std::invalid_argument(argument + " needs a value");
            return argv[++i];
        };
        if (argument == "--spp") {
            config.samplesPerPixel = parsePositive(argument, value(), 1);
        } else if (argument == "--threads") {
            config.threads = parsePositive(argument, value(), 0);
        } else if (argument == "--width") {
            config.width = parsePositive(argument, value(), 1);
        } else if (argument == "--replay-seconds") {
            std::string text = value();
            size_t used = 0;
            double seconds = 0;
            try {
                seconds = std::stod(text, &used);
            } catch (const std::exception&) {
            }
            if (used != text.size() || !(seconds > 0.0 && seconds < 3600.0)) {
                throw std::invalid_argument("--replay-seconds expects seconds in (0, 3600), got '" +
                                            text + "'");
            }
            config.replaySeconds = seconds;
        } else if (argument == "--help" || argument == "-h") {
            std::printf(
                "usage: bench_render [--spp N] [--threads N] [--width W] [--replay-seconds S] "
                "[SCENE.xml|builtin ...]\n"
                "default: builtin, ../shared/scenes/cornell-box/scene.xml, "
                "../shared/scenes/veach-mis/scene.xml at width 256, 8 spp\n");
            std::exit(0);
        } else if (!argument.empty() && argument[0] == '-') {
            throw std::invalid_argument("unknown option '" + argument + "'");
        } else {
            config.scenes.push_back(argument);
        }
    }
    if (config.scenes.empty()) {
        std::string shared = findSharedScenes();
        config.scenes = {kBuiltInName, shared + "/cornell-box/scene.xml",
                         shared + "/veach-mis/scene.xml"};
    }
    return config;
}

pg::Scene loadBenchScene(const std::string& path, int width) {
    pg::Scene scene = path == kBuiltInName ? pg::makeCornellBoxScene() : pg::loadMitsubaScene(path);
    for (const std::string& warning : scene.warnings) {
        std::fprintf(stderr, "bench_render: warning: %s\n", warning.c_str());
    }
    double aspect = double(scene.film.height) / double(scene.film.width);
    scene.film.width = width;
    scene.film.height = std::max(1, int(std::lround(width * aspect)));
    pg::validateScene(scene);
    return scene;
}

// Replays `rays` through Embree on `threads` threads, repeating the whole set until at least
// `minimumSeconds` have passed.
ReplayRates replayRecordedRays(const pg::EmbreeScene& embree,
                               const std::vector<pg::RecordedRay>& rays, int threads,
                               double minimumSeconds) {
    if (rays.empty()) return {};
    constexpr size_t kChunk = 4096;
    const int64_t chunks = int64_t((rays.size() + kChunk - 1) / kChunk);
    std::vector<uint64_t> hitsPerThread(size_t(threads), 0);
    uint64_t traced = 0;
    const auto start = std::chrono::steady_clock::now();
    const double cpuStart = processCpuSeconds();
    double elapsed = 0.0;
    do {
        pg::parallelFor(chunks, threads, [&](int64_t chunk, int thread) {
            size_t begin = size_t(chunk) * kChunk;
            size_t end = std::min(rays.size(), begin + kChunk);
            hitsPerThread[size_t(thread)] += pg::traceRecordedRays(embree, rays, begin, end);
        });
        traced += rays.size();
        elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    } while (elapsed < minimumSeconds);
    uint64_t hits = 0;
    for (uint64_t h : hitsPerThread) hits += h;
    if (hits > traced) throw std::logic_error("more hits than rays");  // keeps `hits` live
    ReplayRates rates;
    rates.raysPerSecond = double(traced) / elapsed;
    const double cpuSeconds = processCpuSeconds() - cpuStart;
    if (cpuSeconds > 0.0) rates.raysPerCpuSecond = double(traced) / cpuSeconds;
    return rates;
}

BenchRow benchmarkScene(const std::string& path, const BenchConfig& config) {
    pg::Scene scene = loadBenchScene(path, config.width);
    BenchRow row;
    row.name = shortSceneName(path);
    row.width = scene.film.width;
    row.height = scene.film.height;
    row.threads = pg::resolveThreadCount(config.threads);

    // 1. Record the first pass's rays.
    std::vector<pg::RecordedRay> rays;
    pg::RenderOptions recording;
    recording.samplesPerPixel = 1;
    recording.threads = config.threads;
    recording.recordedRays = &rays;
    pg::renderScene(scene, recording);
    row.recordedRays = rays.size();
    size_t shadow = 0;
    for (const pg::RecordedRay& ray : rays) shadow += ray.occlusion ? 1 : 0;
    row.shadowRayFraction = rays.empty() ? 0.0 : double(shadow) / double(rays.size());

    // 2. The timed render.
    pg::RenderOptions timed;
    timed.samplesPerPixel = config.samplesPerPixel;
    timed.threads = config.threads;
    const double cpuBefore = processCpuSeconds();
    pg::RenderResult result = pg::renderScene(scene, timed);
    const double cpuSeconds = processCpuSeconds() - cpuBefore;
    row.samplesPerPixel = result.stats.samplesPerPixel;
    row.threads = result.stats.threads;
    row.pathsPerSecond = pg::perSecond(result.stats.paths, result.stats.wallSeconds);
    row.raysPerSecond = pg::perSecond(result.stats.rays, result.stats.wallSeconds);
    row.averagePathLength = result.stats.averagePathLength;
    if (result.stats.wallSeconds > 0.0 && row.threads > 0) {
        row.cpuShare = cpuSeconds / (result.stats.wallSeconds * double(row.threads));
    }
    if (cpuSeconds > 0.0) row.raysPerCpuSecond = double(result.stats.rays) / cpuSeconds;

    // 3. Raw Embree on the same rays (the BVH is built outside the timing).
    pg::EmbreeScene embree(scene);
    ReplayRates replay = replayRecordedRays(embree, rays, row.threads, config.replaySeconds);
    row.embreeRaysPerSecond = replay.raysPerSecond;
    row.embreeRaysPerCpuSecond = replay.raysPerCpuSecond;
    return row;
}

std::string millions(double perSecond) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f M", perSecond * 1e-6);
    return text;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        BenchConfig config = parseArguments(argc, argv);
        std::vector<BenchRow> rows;
        for (const std::string& scene : config.scenes) {
            std::fprintf(stderr, "bench_render: %s ...\n", shortSceneName(scene).c_str());
            rows.push_back(benchmarkScene(scene, config));
        }
        std::printf(
            "| scene | resolution | spp | threads | avg path length | recorded rays (shadow) | "
            "paths/s | rays/s (integrator) | Embree rays/s (same rays) | Embree / integrator | "
            "rays/CPU-s (integrator) | Embree rays/CPU-s | Embree / integrator (CPU) | "
            "CPU share |\n");
        std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
        auto ratio = [](double a, double b) { return b > 0.0 ? a / b : 0.0; };
        for (const BenchRow& row : rows) {
            std::printf(
                "| %s | %dx%d | %d | %d | %.2f | %zu (%.0f%%) | %s | %s | %s | %.2fx | %s | %s | "
                "%.2fx | %.0f%% |\n",
                row.name.c_str(), row.width, row.height, row.samplesPerPixel, row.threads,
                row.averagePathLength, row.recordedRays, 100.0 * row.shadowRayFraction,
                millions(row.pathsPerSecond).c_str(), millions(row.raysPerSecond).c_str(),
                millions(row.embreeRaysPerSecond).c_str(),
                ratio(row.embreeRaysPerSecond, row.raysPerSecond),
                millions(row.raysPerCpuSecond).c_str(),
                millions(row.embreeRaysPerCpuSecond).c_str(),
                ratio(row.embreeRaysPerCpuSecond, row.raysPerCpuSecond), 100.0 * row.cpuShare);
        }
        return 0;
    } catch (const std::exception& error) {
        std::fprintf(stderr, "bench_render: error: %s\n", error.what());
        return 1;
    }
}
