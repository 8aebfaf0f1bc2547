// The evaluation program: what each guiding configuration buys on each scene, at equal samples
// and at equal time, against a cached high-spp reference (issue: the speed/accuracy trade).
//
//   pg_evaluate [--out DIR] [--references DIR] [--set knobs|ladder|table1|all]
//               [--configs NAME,...] [--modes spp,time] [--spp N,...] [--time S,...]
//               [--width W] [--ref-spp N] [--ref-guided] [--seeds K] [--threads N]
//               [SCENE.xml|builtin ...]
//
// For every scene (default: the built-in Cornell box), mode, budget, configuration and seed it
// renders once on the CPU path and appends a row to DIR/results.csv (evaluation_records.h):
// spp of training and rendering, times, average path length, lobes, regions, field and peak
// sample memory, and relMSE against the reference (the authors' definition, image_metrics.h).
// "spp" budgets are render samples per pixel after the configuration's training (32 spp unless
// the configuration says otherwise); "time" budgets are the whole render's seconds, training
// included (RenderOptions::totalTimeSeconds; training gets its default share, 0.3, unless the
// configuration bounds its spp). A run that is interrupted keeps every finished row: started
// again with the same arguments it skips them. After the runs it writes DIR/results.md (per
// scene, mode and budget a table in the shape of the paper's Table 3, with speed-ups over plain
// path tracing and over the baseline configuration) and DIR/trade-<scene>.svg (relMSE against
// time, one curve per configuration, the Pareto front marked; tools/plot_trade.py draws the same
// as PNG and SVG with matplotlib).
//
// References: rendered once per scene file contents (sceneFingerprint), film size, max depth,
// Russian roulette, filter and --ref-spp, unguided (or with --ref-guided guided, defaults and
// 128 training spp: the guided estimator is unbiased too, and converges far faster where light
// arrives indirectly), as two halves with different seeds, and
// cached in the references folder (default DIR/references) as EXR with a .txt beside it. The
// halves estimate the reference's own error: E|(A+B)/2 - truth|^2 = E|A - B|^2 / 4, so its
// relMSE is about relMSE(A, B) / 4; every row carries that next to the relMSE it bounds.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "host/image_metrics.h"
#include "host/render_fingerprint.h"
#include "host/render_scene.h"
#include "scenes/io/image_io.h"
#include "scenes/scene.h"
#include "tools/evaluation_records.h"
#include "tools/guiding_configurations.h"
#include "tools/tool_scenes.h"

namespace {

namespace fs = std::filesystem;
using pg::tools::GuidingConfiguration;
using pg::tools::RunRecord;
using pg::tools::RunSummary;

const char* const kBuiltInName = pg::tools::kBuiltInSceneName;

struct EvaluationConfig {
    std::string outputFolder = "evaluation";
    std::string referenceFolder;  // empty: <out>/references
    std::string set = "knobs";
    std::vector<std::string> configurations;  // empty: the whole set
    std::vector<std::string> modes = {"spp", "time"};
    std::vector<double> sppBudgets = {32};
    std::vector<double> timeBudgets = {10};
    int width = 128;
    int referenceSpp = 1024;
    bool guidedReference = false;
    int seeds = 2;
    int threads = 0;
    std::vector<std::string> scenes;
};

std::vector<std::string> splitList(const std::string& text) {
    std::vector<std::string> items;
    std::stringstream stream(text);
    for (std::string item; std::getline(stream, item, ',');)
        if (!item.empty()) items.push_back(item);
    return items;
}

double parseNumber(const std::string& option, const std::string& text, double minimum,
                   bool integer) {
    size_t used = 0;
    double value = 0.0;
    try {
        value = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != text.size() || !std::isfinite(value) || value < minimum ||
        (integer && value != std::floor(value)) || value > 1e9) {
        throw std::invalid_argument(option + " expects " + (integer ? "an integer" : "a number") +
                                    " >= " + pg::tools::formatNumber(minimum) + ", got '" + text +
                                    "'");
    }
    return value;
}

std::vector<double> parseBudgets(const std::string& option, const std::string& text,
                                 bool integer) {
    std::vector<double> budgets;
    for (const std::string& item : splitList(text))
        budgets.push_back(parseNumber(option, item, integer ? 1 : 1e-3, integer));
    if (budgets.empty()) throw std::invalid_argument(option + " needs at least one value");
    return budgets;
}

std::vector<GuidingConfiguration> configurationSet(const std::string& name) {
    if (name == "knobs") return pg::tools::knobConfigurations();
    if (name == "ladder") return pg::tools::ladderConfigurations();
    if (name == "table1") return pg::tools::table1Configurations();
    if (name == "all") return pg::tools::allConfigurations();
    throw std::invalid_argument("--set: unknown set '" + name +
                                "' (knobs, ladder, table1 or all)");
}

void printUsage() {
    std::printf(
        "usage: pg_evaluate [--out DIR] [--references DIR] [--set knobs|ladder|table1|all]\n"
        "                   [--configs NAME,...] [--modes spp,time] [--spp N,...] [--time S,...]\n"
        "                   [--width W] [--ref-spp N] [--ref-guided] [--seeds K] [--threads N]\n"
        "                   [SCENE.xml|builtin ...]\n"
        "configurations (--set all):");
    for (const GuidingConfiguration& c : pg::tools::allConfigurations())
        std::printf(" '%s'", c.name.c_str());
    std::printf("\n");
}

EvaluationConfig parseArguments(int argc, char** argv) {
    EvaluationConfig config;
    for (int i = 1; i < argc; ++i) {
        const std::string argument = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw std::invalid_argument(argument + " needs a value");
            return argv[++i];
        };
        if (argument == "--out") {
            config.outputFolder = value();
        } else if (argument == "--references") {
            config.referenceFolder = value();
        } else if (argument == "--set") {
            config.set = value();
            configurationSet(config.set);  // refuses an unknown name now
        } else if (argument == "--configs") {
            config.configurations = splitList(value());
        } else if (argument == "--modes") {
            config.modes = splitList(value());
            for (const std::string& mode : config.modes)
                if (mode != "spp" && mode != "time")
                    throw std::invalid_argument("--modes: unknown mode '" + mode +
                                                "' (spp, time)");
            if (config.modes.empty()) throw std::invalid_argument("--modes needs a mode");
        } else if (argument == "--spp") {
            config.sppBudgets = parseBudgets(argument, value(), true);
        } else if (argument == "--time") {
            config.timeBudgets = parseBudgets(argument, value(), false);
        } else if (argument == "--width") {
            config.width = int(parseNumber(argument, value(), 8, true));
        } else if (argument == "--ref-guided") {
            config.guidedReference = true;
        } else if (argument == "--ref-spp") {
            config.referenceSpp = int(parseNumber(argument, value(), 2, true));
        } else if (argument == "--seeds") {
            config.seeds = int(parseNumber(argument, value(), 1, true));
        } else if (argument == "--threads") {
            config.threads = int(parseNumber(argument, value(), 0, true));
        } else if (argument == "--help" || argument == "-h") {
            printUsage();
            std::exit(0);
        } else if (!argument.empty() && argument[0] == '-') {
            throw std::invalid_argument("unknown option '" + argument + "' (see --help)");
        } else {
            config.scenes.push_back(argument);
        }
    }
    if (config.scenes.empty()) config.scenes.push_back(kBuiltInName);
    if (config.referenceFolder.empty())
        config.referenceFolder = (fs::path(config.outputFolder) / "references").string();
    const std::vector<GuidingConfiguration> set = configurationSet(config.set);
    for (const std::string& name : config.configurations) {
        const bool known = std::any_of(set.begin(), set.end(),
                                       [&](const GuidingConfiguration& c) { return c.name == name; });
        if (!known)
            throw std::invalid_argument("--configs: '" + name + "' is not in the set '" +
                                        config.set + "' (see --help)");
    }
    return config;
}

std::vector<GuidingConfiguration> selectedConfigurations(const EvaluationConfig& config) {
    std::vector<GuidingConfiguration> selected;
    for (const GuidingConfiguration& c : configurationSet(config.set)) {
        const bool wanted = config.configurations.empty() ||
                            std::find(config.configurations.begin(), config.configurations.end(),
                                      c.name) != config.configurations.end();
        if (wanted) selected.push_back(c);
    }
    return selected;
}

const char* filterName(pg::FilterType filter) {
    switch (filter) {
        case pg::FilterType::Box: return "box";
        case pg::FilterType::Tent: return "tent";
        case pg::FilterType::Gaussian: return "gaussian";
    }
    return "filter";
}

std::string sceneStem(const std::string& path) {
    return path == kBuiltInName ? std::string(kBuiltInName) : fs::path(path).stem().string();
}

struct Reference {
    pg::Image image;
    double noise = 0.0;  // estimated relMSE of the reference itself
    bool cached = false;
};

// Renders (or reads back) the reference of one scene; see the file comment.
Reference referenceFor(const pg::Scene& scene, const std::string& scenePath,
                       const std::string& fingerprint, const EvaluationConfig& config) {
    const int depth = scene.settings.maxDepth;
    std::ostringstream name;
    name << sceneStem(scenePath) << '-' << fingerprint << '-' << scene.film.width << 'x'
         << scene.film.height << "-depth"
         << (depth < 0 ? std::string("unbounded") : std::to_string(depth)) << "-rr"
         << (scene.settings.russianRoulette ? 1 : 0) << '-' << filterName(scene.film.filter)
         << '-' << config.referenceSpp << "spp" << (config.guidedReference ? "-guided" : "");
    const fs::path folder(config.referenceFolder);
    const fs::path imagePath = folder / (name.str() + ".exr");
    const fs::path notePath = folder / (name.str() + ".txt");
    Reference reference;
    if (fs::exists(imagePath) && fs::exists(notePath)) {
        std::ifstream note(notePath);
        std::string key;
        double noise = -1.0;
        while (note >> key) {
            if (key == "reference_noise") note >> noise;
        }
        if (noise >= 0.0) {
            reference.image = pg::readImage(imagePath.string(), false);
            if (reference.image.width != scene.film.width ||
                reference.image.height != scene.film.height)
                throw std::runtime_error(imagePath.string() + ": cached reference is " +
                                         std::to_string(reference.image.width) + "x" +
                                         std::to_string(reference.image.height) + ", expected " +
                                         std::to_string(scene.film.width) + "x" +
                                         std::to_string(scene.film.height));
            reference.noise = noise;
            reference.cached = true;
            return reference;
        }
    }
    fs::create_directories(folder);
    pg::RenderResult halves[2];
    for (int half = 0; half < 2; ++half) {
        pg::RenderOptions options;
        options.backend = pg::RenderBackendKind::Cpu;
        options.samplesPerPixel = config.referenceSpp / 2;
        options.threads = config.threads;
        options.seed = 987654321u + uint64_t(half);
        if (config.guidedReference) {
            // Unbiased like the plain estimator, and far less noisy where light arrives
            // indirectly: each half trains its own field (128 spp) first.
            options.guiding.enabled = true;
            options.guiding.trainingSamplesPerPixel = 128;
        }
        std::fprintf(stderr, "pg_evaluate: reference %s, half %d of 2 (%d spp)...\n",
                     name.str().c_str(), half + 1, options.samplesPerPixel);
        halves[half] = pg::renderScene(scene, options);
    }
    reference.image = halves[0].color;
    for (size_t i = 0; i < reference.image.rgb.size(); ++i)
        reference.image.rgb[i] = 0.5f * (halves[0].color.rgb[i] + halves[1].color.rgb[i]);
    reference.noise = pg::relMse(halves[0].color, halves[1].color) / 4.0;
    pg::writeExr(imagePath.string(), reference.image);
    std::ofstream note(notePath);
    note << "reference_noise " << pg::tools::formatNumber(reference.noise) << "\nspp "
         << config.referenceSpp << "\nscene " << scenePath << "\n";
    if (!note) throw std::runtime_error(notePath.string() + ": cannot write");
    return reference;
}

std::string formatDuration(double seconds) {
    char text[32];
    if (seconds < 60) std::snprintf(text, sizeof text, "%.0f s", seconds);
    else if (seconds < 3600) std::snprintf(text, sizeof text, "%.0f min %.0f s", std::floor(seconds / 60), std::fmod(seconds, 60));
    else std::snprintf(text, sizeof text, "%.1f h", seconds / 3600);
    return text;
}

// One planned render.
struct PlannedRun {
    size_t scene;
    std::string mode;
    double budget;
    const GuidingConfiguration* configuration;
    int seed;
};

RunRecord runOne(const pg::Scene& scene, const PlannedRun& run, const Reference& reference,
                 const EvaluationConfig& config) {
    pg::RenderOptions options;
    options.backend = pg::RenderBackendKind::Cpu;
    options.threads = config.threads;
    options.seed = uint64_t(run.seed) + 1;
    if (run.mode == "time") {
        // Training stops at its share of the time unless the configuration bounds its spp.
        options.guiding.trainingSamplesPerPixel = pg::kUnboundedTrainingPasses;
        options.totalTimeSeconds = run.budget;
    } else {
        options.samplesPerPixel = int(run.budget);
    }
    run.configuration->apply(options);
    const pg::RenderResult result = pg::renderScene(scene, options);
    RunRecord record;
    record.trainingSpp = result.stats.guiding.trainingPasses;
    record.renderSpp = result.stats.samplesPerPixel;
    record.trainingSeconds = result.stats.guiding.trainingSeconds;
    record.renderSeconds = result.stats.renderSeconds;
    record.totalSeconds = record.trainingSeconds + record.renderSeconds;
    record.averagePathLength = result.stats.averagePathLength;
    record.averageLobes = result.stats.guiding.averageLobeCount;
    record.regions = double(result.stats.guiding.regions);
    record.fieldBytes = double(result.stats.guiding.fieldBytes);
    record.sampleBytes = double(result.stats.guiding.peakSampleBytes);
    record.relMse = pg::relMse(result.color, reference.image);
    record.referenceNoise = reference.noise;
    return record;
}

std::string kib(double bytes) {
    char text[32];
    std::snprintf(text, sizeof text, "%.0f KiB", bytes / 1024.0);
    return text;
}

// The Markdown report: per scene, mode and budget, the Table 3 shape.
std::string markdownReport(const std::vector<RunSummary>& summaries) {
    std::ostringstream md;
    md << "# pg_evaluate results\n\n"
          "relMSE: mean over seeds (± its standard error), the lowest int(0.999 N) per-pixel "
          "values; ref. noise: the reference's own estimated relMSE (a relMSE near it says "
          "nothing). Speed-up: 1 / (relMSE x total time) over that of plain path tracing "
          "(\"unguided\") and of the baseline (\"guided (defaults)\", else \"incremental\") in "
          "the same table; time includes training.\n";
    std::vector<std::string> groups;
    std::map<std::string, std::vector<const RunSummary*>> byGroup;
    for (const RunSummary& s : summaries) {
        std::ostringstream key;
        key << s.scene << " (" << s.width << "x" << s.height << "), "
            << (s.mode == "spp" ? "equal spp: " : "equal time: ")
            << pg::tools::formatNumber(s.budget) << (s.mode == "spp" ? " render spp" : " s");
        if (!byGroup.count(key.str())) groups.push_back(key.str());
        byGroup[key.str()].push_back(&s);
    }
    for (const std::string& group : groups) {
        const std::vector<const RunSummary*>& rows = byGroup[group];
        const RunSummary* plain = nullptr;
        const RunSummary* baseline = nullptr;
        for (const RunSummary* s : rows) {
            if (s->configuration == "unguided") plain = s;
            if (s->configuration == "guided (defaults)") baseline = s;
        }
        if (!baseline)
            for (const RunSummary* s : rows)
                if (s->configuration == "incremental") baseline = s;
        md << "\n## " << group << "\n\n"
           << "| configuration | spp T/R | avg path length | avg K | regions | guiding memory | "
              "sample memory | time s | relMSE | ref. noise | speed-up vs plain | vs baseline "
              "|\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (const RunSummary* s : rows) {
            char line[512];
            auto ratio = [&](const RunSummary* other) -> std::string {
                if (!other || efficiency(*other) <= 0.0) return "-";
                char text[32];
                std::snprintf(text, sizeof text, "%.2fx", efficiency(*s) / efficiency(*other));
                return text;
            };
            char error[64];
            if (s->seeds > 1) {
                std::snprintf(error, sizeof error, "%.4g ± %.2g", s->relMse,
                              s->relMseStandardError);
            } else {
                std::snprintf(error, sizeof error, "%.4g (1 seed)", s->relMse);
            }
            std::snprintf(line, sizeof line,
                          "| %s | %.0f/%.0f | %.2f | %.1f | %.0f | %s | %s | %.2f | %s | %.2g | "
                          "%s | %s |\n",
                          s->configuration.c_str(), s->trainingSpp, s->renderSpp,
                          s->averagePathLength, s->averageLobes, s->regions,
                          kib(s->fieldBytes).c_str(), kib(s->sampleBytes).c_str(),
                          s->totalSeconds, error, s->referenceNoise, ratio(plain).c_str(),
                          ratio(baseline).c_str());
            md << line;
        }
        std::vector<double> time, error;
        for (const RunSummary* s : rows) {
            time.push_back(s->totalSeconds);
            error.push_back(s->relMse);
        }
        if (rows.front()->mode == "time") {
            // Equal time: the times differ by a frame at most, so the answer is the lowest
            // error (the Pareto front over budgets is the plot's).
            const size_t best = size_t(std::min_element(error.begin(), error.end()) - error.begin());
            md << "\nLowest relMSE at this time: " << rows[best]->configuration << " ("
               << pg::tools::formatNumber(error[best]) << ").\n";
        } else {
            // The Pareto front of this table: configurations no other beats in time and error.
            md << "\nPareto front (time, relMSE):";
            for (size_t i : pg::tools::paretoFront(time, error))
                md << " " << rows[i]->configuration << " (" << pg::tools::formatNumber(time[i])
                   << " s, " << pg::tools::formatNumber(error[i]) << ");";
            md << "\n";
        }
    }
    return md.str();
}

void writeTextFile(const fs::path& path, const std::string& text) {
    std::ofstream file(path);
    file << text;
    if (!file) throw std::runtime_error(path.string() + ": cannot write");
}

int evaluate(const EvaluationConfig& config) {
    fs::create_directories(config.outputFolder);
    const fs::path resultsPath = fs::path(config.outputFolder) / "results.csv";
    bool droppedLastLine = false;
    std::vector<RunRecord> records =
        pg::tools::readRunRecords(resultsPath.string(), &droppedLastLine);
    if (droppedLastLine)
        std::fprintf(stderr,
                     "pg_evaluate: %s: its last line was incomplete (an interrupted write): "
                     "dropped, that run is done again\n",
                     resultsPath.string().c_str());
    // Rewrite the file from what was read (drops an incomplete last line), then append.
    {
        std::ofstream rewrite(resultsPath, std::ios::trunc);
        rewrite << pg::tools::runRecordHeader() << "\n";
        for (const RunRecord& r : records) rewrite << pg::tools::runRecordLine(r) << "\n";
        if (!rewrite) throw std::runtime_error(resultsPath.string() + ": cannot write");
    }
    std::set<std::string> done;
    for (const RunRecord& r : records) done.insert(r.key());

    const std::vector<GuidingConfiguration> configurations = selectedConfigurations(config);
    std::vector<pg::Scene> scenes;
    std::vector<std::string> fingerprints;
    for (const std::string& path : config.scenes) {
        scenes.push_back(pg::tools::loadToolScene(path, config.width));
        fingerprints.push_back(pg::sceneFingerprint(scenes.back(), {}));
    }
    std::vector<PlannedRun> plan;
    size_t skipped = 0;
    for (size_t s = 0; s < scenes.size(); ++s) {
        for (const std::string& mode : config.modes) {
            for (double budget : mode == "spp" ? config.sppBudgets : config.timeBudgets) {
                for (const GuidingConfiguration& configuration : configurations) {
                    for (int seed = 0; seed < config.seeds; ++seed) {
                        RunRecord key;
                        key.fingerprint = fingerprints[s];
                        key.width = scenes[s].film.width;
                        key.height = scenes[s].film.height;
                        key.configuration = configuration.name;
                        key.mode = mode;
                        key.budget = budget;
                        key.seed = seed;
                        if (done.count(key.key())) {
                            ++skipped;
                            continue;
                        }
                        plan.push_back(PlannedRun{s, mode, budget, &configuration, seed});
                    }
                }
            }
        }
    }
    std::fprintf(stderr, "pg_evaluate: %zu runs to do, %zu already in %s\n", plan.size(),
                 skipped, resultsPath.string().c_str());

    std::ofstream results(resultsPath, std::ios::app);
    const auto start = std::chrono::steady_clock::now();
    std::vector<Reference> references(scenes.size());
    std::vector<bool> haveReference(scenes.size(), false);
    for (size_t n = 0; n < plan.size(); ++n) {
        const PlannedRun& run = plan[n];
        if (!haveReference[run.scene]) {
            references[run.scene] =
                referenceFor(scenes[run.scene], config.scenes[run.scene], fingerprints[run.scene],
                             config);
            haveReference[run.scene] = true;
            std::fprintf(stderr, "pg_evaluate: reference of %s %s (its relMSE ~%.3g)\n",
                         config.scenes[run.scene].c_str(),
                         references[run.scene].cached ? "read from the cache" : "rendered",
                         references[run.scene].noise);
        }
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::string eta = "?";
        if (n > 0) eta = formatDuration(elapsed / double(n) * double(plan.size() - n));
        std::fprintf(stderr, "pg_evaluate: [%zu/%zu] %s | %s | %s %s | seed %d (ETA %s)\n",
                     n + 1, plan.size(), config.scenes[run.scene].c_str(),
                     run.configuration->name.c_str(), run.mode.c_str(),
                     pg::tools::formatNumber(run.budget).c_str(), run.seed, eta.c_str());
        RunRecord record = runOne(scenes[run.scene], run, references[run.scene], config);
        record.scene = config.scenes[run.scene];
        record.fingerprint = fingerprints[run.scene];
        record.width = scenes[run.scene].film.width;
        record.height = scenes[run.scene].film.height;
        record.configuration = run.configuration->name;
        record.mode = run.mode;
        record.budget = run.budget;
        record.seed = run.seed;
        results << pg::tools::runRecordLine(record) << "\n" << std::flush;
        if (!results) throw std::runtime_error(resultsPath.string() + ": cannot append");
        records.push_back(record);
    }

    // Reports over everything in the file (earlier runs included).
    const std::vector<RunSummary> summaries = pg::tools::summarizeRuns(records);
    writeTextFile(fs::path(config.outputFolder) / "results.md", markdownReport(summaries));
    std::map<std::string, std::vector<RunSummary>> byScene;
    for (const RunSummary& s : summaries) byScene[s.scene].push_back(s);
    for (auto& [scene, runs] : byScene) {
        // The trade over time budgets when there are any, else over spp budgets.
        const bool anyTime = std::any_of(runs.begin(), runs.end(),
                                         [](const RunSummary& s) { return s.mode == "time"; });
        std::vector<RunSummary> chosen;
        for (const RunSummary& s : runs)
            if ((s.mode == "time") == anyTime) chosen.push_back(s);
        writeTextFile(fs::path(config.outputFolder) / ("trade-" + sceneStem(scene) + ".svg"),
                      pg::tools::tradeSvg(scene + (anyTime ? ": equal time" : ": equal spp"),
                                          chosen));
    }
    std::printf("pg_evaluate: %zu runs done, %zu rows in %s; report %s\n", plan.size(),
                records.size(), resultsPath.string().c_str(),
                (fs::path(config.outputFolder) / "results.md").string().c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return evaluate(parseArguments(argc, argv));
    } catch (const std::exception& error) {
        std::fprintf(stderr, "pg_evaluate: error: %s\n", error.what());
        return 1;
    }
}
