// Benchmark of the guiding knobs (a program that prints a table, not a test): what each knob
// that trades speed for accuracy does to error and time, measured side by side in one run.
//
//   bench_guided_render [--width W] [--spp N] [--ref-spp N] [--ref-guided] [--seeds K]
//                       [--threads N] [--only NAME,...] [SCENE.xml|builtin ...]
//
// For each scene (default: the built-in Cornell box and ../shared/scenes/cornell-box/scene.xml)
// at width W (height from the scene's aspect):
//   1. a reference with --ref-spp samples per pixel (its own seed), unguided, or with
//      --ref-guided guided (defaults, 128 training spp): for caustics, where an unguided
//      reference keeps fireflies that dominate every relMSE (the guided integrator is
//      unbiased, the tests check it, so either reference converges to the same image);
//   2. every configuration of the knob set (tools/guiding_configurations.h) renders N spp
//      (after its training passes) with K seeds; the table shows the mean relMSE against the
//      reference (paper's metric, the lowest int(0.999 N) per-pixel values kept), the mean
//      training and render wall times, and three ratios against the unguided row of the same
//      run: the render pass's time (the cost of a guided vertex), relMSE at equal render spp,
//      and efficiency = 1 / (relMSE * total time) relative to unguided (> 1: better in equal
//      time, training time included).
// The reference's own noise bounds what relMSE can show: keep --ref-spp >= 16 N.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "host/render_scene.h"
#include "host/image_metrics.h"
#include "scenes/scene.h"
#include "tools/guiding_configurations.h"
#include "tools/tool_scenes.h"

namespace {

const char* const kBuiltInName = pg::tools::kBuiltInSceneName;

struct BenchConfig {
    int width = 128;
    int samplesPerPixel = 32;
    int referenceSamplesPerPixel = 1024;
    int seeds = 2;
    bool guidedReference = false;
    int threads = 0;
    std::vector<std::string> only;    // configuration names to run (empty: all)
    std::vector<std::string> scenes;  // empty: the defaults
};

// The rows of the table: the knob set of guiding_configurations.h.
using Configuration = pg::tools::GuidingConfiguration;
std::vector<Configuration> configurations() { return pg::tools::knobConfigurations(); }

int parseCount(const char* name, const char* text, int minimum) {
    char* end = nullptr;
    const long value = std::strtol(text, &end, 10);
    if (end == text || *end != '\0' || value < minimum || value > 1 << 20) {
        throw std::invalid_argument(std::string(name) + " expects an integer >= " +
                                    std::to_string(minimum) + ", got '" + text + "'");
    }
    return int(value);
}

std::vector<std::string> splitList(const std::string& text) {
    std::vector<std::string> items;
    std::stringstream stream(text);
    std::string item;
    while (std::getline(stream, item, ',')) {
        if (!item.empty()) items.push_back(item);
    }
    return items;
}

BenchConfig parseArguments(int argc, char** argv) {
    BenchConfig config;
    for (int i = 1; i < argc; ++i) {
        const std::string argument = argv[i];
        auto value = [&](const char* name) -> const char* {
            if (i + 1 >= argc) throw std::invalid_argument(std::string(name) + " needs a value");
            return argv[++i];
        };
        if (argument == "--width") {
            config.width = parseCount("--width", value("--width"), 8);
        } else if (argument == "--spp") {
            config.samplesPerPixel = parseCount("--spp", value("--spp"), 1);
        } else if (argument == "--ref-spp") {
            config.referenceSamplesPerPixel = parseCount("--ref-spp", value("--ref-spp"), 1);
        } else if (argument == "--ref-guided") {
            config.guidedReference = true;
        } else if (argument == "--seeds") {
            config.seeds = parseCount("--seeds", value("--seeds"), 1);
        } else if (argument == "--threads") {
            config.threads = parseCount("--threads", value("--threads"), 0);
        } else if (argument == "--only") {
            config.only = splitList(value("--only"));
        } else if (argument == "--help" || argument == "-h") {
            std::printf(
                "usage: bench_guided_render [--width W] [--spp N] [--ref-spp N] [--ref-guided]\n"
                "                           [--seeds K] [--threads N] [--only NAME,...] "
                "[SCENE.xml|builtin ...]\n"
                "configurations:");
            for (const Configuration& c : configurations()) std::printf(" '%s'", c.name.c_str());
            std::printf("\n");
            std::exit(0);
        } else if (!argument.empty() && argument[0] == '-') {
            throw std::invalid_argument("unknown option '" + argument + "' (see --help)");
        } else {
            config.scenes.push_back(argument);
        }
    }
    if (config.scenes.empty()) {
        config.scenes.push_back(kBuiltInName);
        // ../shared from the working directory (the repository root), else beside the source.
        namespace fs = std::filesystem;
        const fs::path relative = fs::path("cornell-box") / "scene.xml";
        const fs::path fromWorkingDirectory = fs::path("..") / "shared" / "scenes" / relative;
        const fs::path fromSource = fs::path(__FILE__).parent_path().parent_path().parent_path() /
                                    "shared" / "scenes" / relative;
        std::error_code error;
        if (fs::exists(fromWorkingDirectory, error)) {
            config.scenes.push_back(fromWorkingDirectory.string());
        } else if (fs::exists(fromSource, error)) {
            config.scenes.push_back(fromSource.string());
        }
    }
    for (const std::string& name : config.only) {
        bool known = false;
        for (const Configuration& c : configurations()) known = known || c.name == name;
        if (!known) throw std::invalid_argument("--only: unknown configuration '" + name + "'");
    }
    return config;
}

struct Row {
    std::string name;
    double relMse = 0, trainSeconds = 0, renderSeconds = 0;
    double regions = 0, lobes = 0;
};

void benchScene(const std::string& path, const BenchConfig& config) {
    const pg::Scene scene = pg::tools::loadToolScene(path, config.width);
    std::printf("\n## %s (%dx%d), %d spp per render after training, reference %d spp %s, "
                "%d seeds\n\n",
                path == kBuiltInName ? "built-in Cornell box" : path.c_str(), scene.film.width,
                scene.film.height, config.samplesPerPixel, config.referenceSamplesPerPixel,
                config.guidedReference ? "guided (128 training spp)" : "unguided", config.seeds);
    std::fflush(stdout);

    pg::RenderOptions referenceOptions;
    referenceOptions.samplesPerPixel = config.referenceSamplesPerPixel;
    referenceOptions.threads = config.threads;
    referenceOptions.seed = 987654321;
    if (config.guidedReference) {
        referenceOptions.guiding.enabled = true;
        referenceOptions.guiding.trainingSamplesPerPixel = 128;
    }
    const pg::RenderResult reference = pg::renderScene(scene, referenceOptions);
    std::printf("reference: %.2f s\n\n", reference.stats.wallSeconds);

    std::vector<Row> rows;
    for (const Configuration& configuration : configurations()) {
        const bool wanted = config.only.empty() || configuration.name == "unguided" ||
                            std::find(config.only.begin(), config.only.end(),
                                      configuration.name) != config.only.end();
        if (!wanted) continue;
        Row row;
        row.name = configuration.name;
        for (int seed = 0; seed < config.seeds; ++seed) {
            pg::RenderOptions options;
            options.samplesPerPixel = config.samplesPerPixel;
            options.threads = config.threads;
            options.seed = 1 + seed;
            configuration.apply(options);
            const pg::RenderResult result = pg::renderScene(scene, options);
            const double train = result.stats.guiding.trainingSeconds;
            row.relMse += pg::relMse(result.color, reference.color) / config.seeds;
            row.trainSeconds += train / config.seeds;
            row.renderSeconds += result.stats.renderSeconds / config.seeds;
            row.regions += double(result.stats.guiding.regions) / config.seeds;
            row.lobes += result.stats.guiding.averageLobeCount / config.seeds;
        }
        rows.push_back(row);
        std::fprintf(stderr, "  %s done\n", row.name.c_str());
    }

    const Row& unguided = rows.front();
    const double unguidedEfficiency =
        1.0 / (unguided.relMse * (unguided.trainSeconds + unguided.renderSeconds));
    // "render / unguided": the render pass's time over the unguided render's at the same spp,
    // the cost of a guided vertex (the target: <= 1.5x).
    std::printf("| configuration | relMSE | train s | render s | render / unguided | "
                "relMSE / unguided | efficiency vs unguided | regions | avg lobes |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    for (const Row& row : rows) {
        const double total = row.trainSeconds + row.renderSeconds;
        const double efficiency = 1.0 / (row.relMse * total);
        std::printf("| %s | %.4f | %.2f | %.2f | %.2fx | %.3f | %.2fx | %.0f | %.1f |\n",
                    row.name.c_str(), row.relMse, row.trainSeconds, row.renderSeconds,
                    row.renderSeconds / unguided.renderSeconds, row.relMse / unguided.relMse,
                    efficiency / unguidedEfficiency, row.regions, row.lobes);
    }
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const BenchConfig config = parseArguments(argc, argv);
        for (const std::string& scene : config.scenes) benchScene(scene, config);
        return 0;
    } catch (const std::exception& error) {
        std::fprintf(stderr, "bench_guided_render: error: %s\n", error.what());
        return 1;
    }
}
