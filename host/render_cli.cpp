#include "host/render_cli.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

namespace pg {
namespace {

// Largest film side we accept: far beyond any real use, small enough that w * h * 3 floats
// cannot overflow size_t arithmetic downstream.
constexpr int kMaxFilmSide = 65536;

std::string quoted(const std::string& text) { return "'" + text + "'"; }

// Parses all of `text` as an integer in [minimum, maximum]; throws naming `option`.
int64_t parseInteger(const std::string& option, const std::string& text, int64_t minimum,
                     int64_t maximum, const char* expectation) {
    int64_t value = 0;
    const char* begin = text.data();
    const char* end = text.data() + text.size();
    auto [next, error] = std::from_chars(begin, end, value);
    if (text.empty() || error != std::errc() || next != end || value < minimum || value > maximum) {
        throw CommandLineError(option + " expects " + expectation + ", got " + quoted(text));
    }
    return value;
}

// All of `text` as a finite number; nothing for anything else (empty, trailing characters,
// NaN, infinities, out of double's range).
std::optional<double> parseFiniteNumber(const std::string& text) {
    double value = 0.0;
    const char* begin = text.data();
    const char* end = text.data() + text.size();
    auto [next, error] = std::from_chars(begin, end, value);
    if (text.empty() || error != std::errc() || next != end || !std::isfinite(value))
        return std::nullopt;
    return value;
}

double parsePositiveSeconds(const std::string& option, const std::string& text) {
    const std::optional<double> value = parseFiniteNumber(text);
    if (!value || *value <= 0.0) {
        throw CommandLineError(option + " expects a positive number of seconds, got " +
                               quoted(text));
    }
    return *value;
}

// A share strictly between 0 and 1 (both phases of a total time budget get some of it).
double parseOpenFraction(const std::string& option, const std::string& text) {
    const std::optional<double> value = parseFiniteNumber(text);
    if (!value || !(*value > 0.0 && *value < 1.0)) {
        throw CommandLineError(option + " expects a fraction strictly between 0 and 1 (e.g. "
                               "0.3), got " + quoted(text));
    }
    return *value;
}

void parseResolution(const std::string& option, const std::string& text, int* width, int* height) {
    size_t separator = text.find_first_of("xX");
    if (separator == std::string::npos) {
        throw CommandLineError(option + " expects WIDTHxHEIGHT (e.g. 256x256), got " +
                               quoted(text));
    }
    const char* expectation = "WIDTHxHEIGHT with each side an integer in 1..65536";
    try {
        *width = int(parseInteger(option, text.substr(0, separator), 1, kMaxFilmSide, expectation));
        *height =
            int(parseInteger(option, text.substr(separator + 1), 1, kMaxFilmSide, expectation));
    } catch (const CommandLineError&) {
        throw CommandLineError(option + " expects " + expectation + ", got " + quoted(text));
    }
}

int parseOnOff(const std::string& option, const std::string& text) {
    if (text == "on") return 1;
    if (text == "off") return 0;
    throw CommandLineError(option + " expects 'on' or 'off', got " + quoted(text));
}

void parseLayers(const std::string& option, const std::string& text, RenderCommandLine* out) {
    if (text.empty()) {
        throw CommandLineError(option +
                               " expects a comma-separated list of variance, albedo, "
                               "normal, m2; got an empty value");
    }
    std::stringstream stream(text);
    std::string layer;
    while (std::getline(stream, layer, ',')) {
        if (layer == "variance") {
            out->varianceLayer = true;
        } else if (layer == "albedo") {
            out->albedoLayer = true;
        } else if (layer == "normal") {
            out->normalLayer = true;
        } else if (layer == "m2") {
            out->secondMomentLayer = true;
        } else {
            throw CommandLineError(option + ": unknown layer " + quoted(layer) + " in " +
                                   quoted(text) + " (known: variance, albedo, normal, m2)");
        }
    }
    if (!text.empty() && text.back() == ',') {
        throw CommandLineError(option + ": empty layer name in " + quoted(text));
    }
}

void parseDefinition(const std::string& text, RenderCommandLine* out) {
    size_t equals = text.find('=');
    if (equals == std::string::npos || equals == 0) {
        throw CommandLineError("-D expects name=value, got " + quoted(text));
    }
    out->parameters[text.substr(0, equals)] = text.substr(equals + 1);
}

// Parses all of `text` as a finite number in [minimum, maximum]; throws naming `option`.
float parseNumber(const std::string& option, const std::string& text, double minimum,
                  double maximum, const char* expectation) {
    const std::optional<double> value = parseFiniteNumber(text);
    if (!value || *value < minimum || *value > maximum) {
        throw CommandLineError(option + " expects " + expectation + ", got " + quoted(text));
    }
    return float(*value);
}

// The path-guiding options (guiding_options.h); all but --guiding need --guiding on.
const char* const kGuidingOptions[] = {
    "--guide-train-spp", "--guide-iteration-spp", "--guide-bsdf-prob", "--guide-product",
    "--guide-nee-aware", "--guide-burn-in",       "--guide-max-lobes", "--guide-split",
    "--guide-merge",     "--guide-tree-threshold", "--guide-scheme",   "--guide-parallax",
    "--guide-splatting", "--guide-overlap",       "--guide-train-time", "--guide-train-share",
    "--guide-split-significance", "--guide-weight-prior", "--guide-em-steps",
    "--guide-prune"};

bool isGuidingOption(const std::string& name) {
    for (const char* option : kGuidingOptions) {
        if (name == option) return true;
    }
    return false;
}

void applyGuidingOption(const std::string& name, const std::string& value, GuidingOptions* out) {
    constexpr int64_t kMaxInt = std::numeric_limits<int>::max();
    if (name == "--guide-train-spp") {
        out->trainingSamplesPerPixel =
            int(parseInteger(name, value, 0, kMaxInt, "a non-negative integer"));
    } else if (name == "--guide-train-time") {
        out->trainingTimeSeconds = parsePositiveSeconds(name, value);
    } else if (name == "--guide-train-share") {
        out->trainingShareOfTotalTime = parseOpenFraction(name, value);
    } else if (name == "--guide-iteration-spp") {
        out->samplesPerIteration = int(parseInteger(name, value, 1, kMaxInt, "a positive integer"));
    } else if (name == "--guide-bsdf-prob") {
        out->bsdfSelectionProbability =
            parseNumber(name, value, 0.001, 1.0, "a probability in [0.001, 1]");
    } else if (name == "--guide-product") {
        if (!parseGuidingProduct(value, &out->product)) {
            throw CommandLineError(name + " expects radiance, cosine or bsdf, got " +
                                   quoted(value));
        }
    } else if (name == "--guide-nee-aware") {
        out->neeAwareTraining = parseOnOff(name, value) != 0;
    } else if (name == "--guide-burn-in") {
        out->neeBurnInSamplesPerPixel =
            int(parseInteger(name, value, 0, kMaxInt, "a non-negative integer"));
    } else if (name == "--guide-max-lobes") {
        out->field.fit.maxLobes = int(parseInteger(
            name, value, 1, guiding::kMaxLobes, "an integer in 1..32"));
        // The Fibonacci initialisation (16 lobes, Sec. 5) cannot exceed the cap.
        out->field.fit.initialLobes =
            std::min(guiding::FitConfig{}.initialLobes, out->field.fit.maxLobes);
    } else if (name == "--guide-split") {
        out->field.fit.splitThreshold =
            parseNumber(name, value, 1e-6, 1e30, "a positive number");
    } else if (name == "--guide-split-significance") {
        out->field.fit.splitSignificance = parseNumber(name, value, 0.0, 1e3, "a number in 0..1000");
    } else if (name == "--guide-em-steps") {
        out->field.fit.incrementalEmSteps = int(parseInteger(
            name, value, 0, guiding::FitConfig{}.maxEmIterations, "an integer in 0..100"));
    } else if (name == "--guide-prune") {
        out->field.fit.pruneShare = parseNumber(name, value, 0.0, 0.999, "a share in [0, 0.999]");
    } else if (name == "--guide-weight-prior") {
        out->field.fit.weightPrior = parseNumber(name, value, 0.0, 1.0, "a number in 0..1");
    } else if (name == "--guide-merge") {
        out->field.fit.mergeThreshold = parseNumber(name, value, 0.0, 1e30, "a number >= 0");
    } else if (name == "--guide-tree-threshold") {
        out->field.splitSampleThreshold = uint64_t(
            parseInteger(name, value, 1, std::numeric_limits<int64_t>::max(), "a positive integer"));
    } else if (name == "--guide-scheme") {
        if (value == "incremental") {
            out->field.scheme = guiding::TrainingScheme::Incremental;
        } else if (value == "exponential") {
            out->field.scheme = guiding::TrainingScheme::Exponential;
        } else {
            throw CommandLineError(name + " expects incremental or exponential, got " +
                                   quoted(value));
        }
    } else if (name == "--guide-parallax") {
        out->field.fit.parallax = parseOnOff(name, value) != 0;
    } else if (name == "--guide-splatting") {
        out->field.spatialSplatting = parseOnOff(name, value) != 0;
    } else if (name == "--guide-overlap") {
        out->overlapTraining = parseOnOff(name, value) != 0;
    }
}

bool isOptionWithValue(const std::string& name) {
    if (isGuidingOption(name)) return true;
    static const char* const kOptions[] = {"--spp",  "--time",    "--out",       "--png",
                                           "--seed", "--threads", "--max-depth", "--res",
                                           "--rr",   "--layers",  "--stats",     "--guiding",
                                           "--backend", "--device", "--simd",
                                           "--save-field", "--load-field", "--sample-range",
                                           "--save-training-samples",
                                           "--total-time"};
    for (const char* option : kOptions) {
        if (name == option) return true;
    }
    return false;
}

void applyOption(const std::string& name, const std::string& value, RenderCommandLine* out) {
    if (name == "--spp") {
        // 0 (train only) is allowed with --save-field, checked once all options are known.
        out->samplesPerPixel = int(parseInteger(name, value, 0, std::numeric_limits<int>::max(),
                                                "a positive integer"));
    } else if (name == "--save-field" || name == "--load-field") {
        if (value.empty()) throw CommandLineError(name + " expects a file name, got ''");
        (name == "--save-field" ? out->saveFieldPath : out->loadFieldPath) = value;
    } else if (name == "--save-training-samples") {
        if (value.empty()) throw CommandLineError(name + " expects a file name, got ''");
        out->saveTrainingSamplesPath = value;
    } else if (name == "--sample-range") {
        const size_t colon = value.find(':');
        const char* expectation = "A:B with integers 0 <= A < B (sample indices A..B-1)";
        if (colon == std::string::npos)
            throw CommandLineError(name + " expects " + expectation + ", got " + quoted(value));
        const int maximum = std::numeric_limits<int>::max();
        const int64_t begin = parseInteger(name, value.substr(0, colon), 0, maximum, expectation);
        const int64_t end = parseInteger(name, value.substr(colon + 1), 1, maximum, expectation);
        if (end <= begin)
            throw CommandLineError(name + " expects " + expectation + ", got " + quoted(value));
        out->sampleRangeBegin = int(begin);
        out->sampleRangeEnd = int(end);
    } else if (name == "--time") {
        out->timeLimitSeconds = parsePositiveSeconds(name, value);
    } else if (name == "--total-time") {
        out->totalTimeSeconds = parsePositiveSeconds(name, value);
    } else if (name == "--out") {
        if (value.empty()) throw CommandLineError("--out expects a file name, got ''");
        out->exrPath = value;
    } else if (name == "--png") {
        if (value.empty()) throw CommandLineError("--png expects a file name, got ''");
        out->pngPath = value;
    } else if (name == "--seed") {
        out->seed = parseInteger(name, value, 0, std::numeric_limits<int64_t>::max(),
                                 "a non-negative integer");
    } else if (name == "--threads") {
        out->threads =
            int(parseInteger(name, value, 0, 4096, "an integer in 0..4096 (0: all cores)"));
    } else if (name == "--max-depth") {
        out->maxDepth =
            int(parseInteger(name, value, -1, 1 << 20, "-1 (unbounded) or a path depth >= 0"));
    } else if (name == "--res") {
        parseResolution(name, value, &out->filmWidth, &out->filmHeight);
    } else if (name == "--rr") {
        out->russianRoulette = parseOnOff(name, value);
    } else if (name == "--layers") {
        parseLayers(name, value, out);
    } else if (name == "--stats") {
        if (value.empty()) throw CommandLineError("--stats expects a file name, got ''");
        out->statsPath = value;
    } else if (name == "--guiding") {
        out->guiding.enabled = parseOnOff(name, value) != 0;
    } else if (name == "--backend") {
        if (!parseRenderBackend(value, &out->backend)) {
            throw CommandLineError("--backend expects auto, vulkan or cpu, got " + quoted(value));
        }
    } else if (name == "--device") {
        if (value.empty()) {
            throw CommandLineError(
                "--device expects a device index or a part of its name, got ''");
        }
        out->device = value;
    } else if (name == "--simd") {
        guiding::SimdLevel level;
        if (!guiding::parseSimdLevel(value, &level)) {
            throw CommandLineError("--simd expects scalar, sse4 or avx2, got " + quoted(value));
        }
        out->simd = level;
    } else if (isGuidingOption(name)) {
        applyGuidingOption(name, value, &out->guiding);
        out->guidingOptionGiven = name;
        if (name == "--guide-train-spp") out->trainingSppGiven = true;
        if (name == "--guide-train-share") out->trainingShareGiven = true;
    }
}

}  // namespace

RenderCommandLine parseRenderCommandLine(const std::vector<std::string>& arguments) {
    RenderCommandLine result;
    for (size_t i = 0; i < arguments.size(); ++i) {
        const std::string& argument = arguments[i];
        if (argument == "--help" || argument == "-h") {
            result.showHelp = true;
            continue;
        }
        if (argument == "-D") {
            if (i + 1 >= arguments.size()) throw CommandLineError("-D needs name=value after it");
            parseDefinition(arguments[++i], &result);
            continue;
        }
        if (argument.size() > 2 && argument.rfind("-D", 0) == 0) {
            parseDefinition(argument.substr(2), &result);
            continue;
        }
        if (argument.rfind("--", 0) == 0) {
            size_t equals = argument.find('=');
            std::string name = argument.substr(0, equals);
            if (!isOptionWithValue(name)) {
                throw CommandLineError("unknown option " + quoted(name) + " (see --help)");
            }
            std::string value;
            if (equals != std::string::npos) {
                value = argument.substr(equals + 1);
            } else {
                if (i + 1 >= arguments.size()) {
                    throw CommandLineError(name + " needs a value after it (see --help)");
                }
                value = arguments[++i];
            }
            applyOption(name, value, &result);
            continue;
        }
        if (argument.size() > 1 && argument[0] == '-') {
            throw CommandLineError("unknown option " + quoted(argument) + " (see --help)");
        }
        if (!result.scenePath.empty()) {
            throw CommandLineError("more than one scene file given: " + quoted(result.scenePath) +
                                   " and " + quoted(argument));
        }
        if (argument.empty()) throw CommandLineError("empty scene file name");
        result.scenePath = argument;
    }
    if (!result.guiding.enabled && !result.guidingOptionGiven.empty()) {
        throw CommandLineError(result.guidingOptionGiven +
                               " has no effect without --guiding on (see --help)");
    }
    if (!result.guiding.enabled && (!result.saveFieldPath.empty() || !result.loadFieldPath.empty()))
        throw CommandLineError(std::string(result.saveFieldPath.empty() ? "--load-field"
                                                                        : "--save-field") +
                               " needs --guiding on and the guiding options of the training run");
    if (!result.saveTrainingSamplesPath.empty() && !result.guiding.enabled)
        throw CommandLineError("--save-training-samples needs --guiding on (it writes the "
                               "training iterations' samples)");
    if (!result.saveTrainingSamplesPath.empty() && !result.loadFieldPath.empty())
        throw CommandLineError("--save-training-samples and --load-field exclude each other (a "
                               "loaded field is not trained: there are no samples to write)");
    if (!result.saveFieldPath.empty() && !result.loadFieldPath.empty())
        throw CommandLineError("--save-field and --load-field exclude each other (a loaded "
                               "field is not trained again)");
    if (result.samplesPerPixel == 0 && result.saveFieldPath.empty() &&
        result.saveTrainingSamplesPath.empty())
        throw CommandLineError("--spp expects a positive integer, got '0' (0 only with "
                               "--save-field or --save-training-samples: train the field and "
                               "render nothing)");
    if (result.samplesPerPixel == 0 &&
        (!result.pngPath.empty() || !result.statsPath.empty() || result.varianceLayer ||
         result.albedoLayer || result.normalLayer || result.secondMomentLayer)) {
        throw CommandLineError(std::string("--spp 0 renders no image: ") +
                               (!result.pngPath.empty()     ? "--png"
                                : !result.statsPath.empty() ? "--stats"
                                                            : "--layers") +
                               " has nothing to write (only --save-field and "
                               "--save-training-samples are written)");
    }
    if (result.totalTimeSeconds > 0.0) {
        if (result.timeLimitSeconds > 0.0)
            throw CommandLineError("--total-time and --time exclude each other: --total-time S "
                                   "covers training and rendering, --time S only the rendering "
                                   "after training");
        if (result.guiding.trainingTimeSeconds > 0.0)
            throw CommandLineError("--total-time and --guide-train-time exclude each other: "
                                   "with --total-time, training gets --guide-train-share of it "
                                   "(default 0.3); or give --guide-train-time S and --time S");
        if (result.samplesPerPixel == 0)
            throw CommandLineError("--spp 0 trains only: give its budget with --guide-train-time "
                                   "S, not --total-time");
    }
    if (result.trainingShareGiven && !(result.totalTimeSeconds > 0.0))
        throw CommandLineError("--guide-train-share has no effect without --total-time (it is "
                               "the share of the total time that training gets)");
    if (result.sampleRangeEnd >= 0) {
        if (result.timeLimitSeconds > 0.0)
            throw CommandLineError("--sample-range and --time exclude each other");
        if (result.totalTimeSeconds > 0.0 || result.guiding.trainingTimeSeconds > 0.0)
            throw CommandLineError(std::string("--sample-range and ") +
                                   (result.totalTimeSeconds > 0.0 ? "--total-time"
                                                                  : "--guide-train-time") +
                                   " exclude each other (a shard renders exactly its range "
                                   "with a field trained to a fixed spp)");
        if (result.samplesPerPixel >= 0)
            throw CommandLineError("--sample-range and --spp exclude each other (the range "
                                   "sets the samples)");
        if (!result.saveFieldPath.empty())
            throw CommandLineError("--sample-range renders a shard with a trained field: train "
                                   "it with --save-field first, then pass --load-field");
        if (result.guiding.enabled && result.loadFieldPath.empty())
            throw CommandLineError("--sample-range with guiding needs --load-field (every shard "
                                   "must render with the same field)");
    }
    if (!result.loadFieldPath.empty()) {
        if (result.guiding.trainingTimeSeconds > 0.0)
            throw CommandLineError("--guide-train-time has no effect with --load-field: a loaded "
                                   "field is not trained again (a field trained to a time budget "
                                   "records the passes it ran as its --guide-train-spp: pass "
                                   "that instead)");
        if (result.trainingShareGiven)
            throw CommandLineError("--guide-train-share has no effect with --load-field: a loaded "
                                   "field is not trained again (--total-time renders for the "
                                   "whole time)");
    }
    // A training time budget alone: no spp budget (training runs until the time is up).
    const bool trainingTimed =
        result.guiding.trainingTimeSeconds > 0.0 ||
        (result.totalTimeSeconds > 0.0 && result.loadFieldPath.empty());
    if (result.guiding.enabled && trainingTimed && !result.trainingSppGiven)
        result.guiding.trainingSamplesPerPixel = kUnboundedTrainingPasses;
    return result;
}

std::string renderUsage(const std::string& programName) {
    std::ostringstream text;
    text << "usage: " << programName
         << " [SCENE.xml] [options]\n"
            "\n"
            "Renders a Mitsuba scene (0.6 or 3.x XML), or the built-in Cornell box when no scene\n"
            "is given, on the Vulkan compute path or the CPU path (Embree), and writes an\n"
            "OpenEXR image.\n"
            "\n"
            "options:\n"
            "  --spp N              samples per pixel (default: the scene's sample count)\n"
            "  --time S             stop after the pass during which S seconds elapse; without\n"
            "                       --spp the render runs until then, with it at whichever\n"
            "                       comes first\n"
            "  --total-time S       training and rendering together take about S seconds (the\n"
            "                       render stops after the pass during which they are up; with\n"
            "                       --spp at whichever comes first); with --guiding on training\n"
            "                       gets --guide-train-share of it. Not with --time or\n"
            "                       --guide-train-time\n"
            "  --out F.exr          output image (default: render.exr)\n"
            "  --png F.png          also write an sRGB preview PNG\n"
            "  --seed S             random seed, a non-negative integer (default: the scene's)\n"
            "  --backend B          auto, vulkan or cpu (default auto: the Vulkan path on a\n"
            "                       hardware GPU if there is one, else on lavapipe; the CPU path\n"
            "                       when no Vulkan device exists)\n"
            "  --device D           Vulkan device: an index or a part of its name (default:\n"
            "                       auto, a discrete GPU first)\n"
            "  --simd S             instruction set of the guiding kernels on the CPU: scalar,\n"
            "                       sse4 or avx2 (default: the widest the CPU has); scalar is\n"
            "                       the reference the shaders are tested against\n"
            "  --threads N          CPU worker threads: the CPU path and the guiding fit\n"
            "                       (default 0: all cores); the image does not depend on it\n"
            "  --max-depth D        maximum path depth (Mitsuba's: 1 = emitters seen directly,\n"
            "                       0 = black), -1 for unbounded (default: the scene's)\n"
            "  --res WxH            override the film size, e.g. --res 128x128\n"
            "  --rr on|off          Russian roulette (default: the scene's, normally on)\n"
            "  --layers L,...       extra EXR layers: variance, albedo, normal, m2 (the\n"
            "                       second moment of the samples; also for a scene whose\n"
            "                       integrator is Mitsuba's moment)\n"
            "  --stats F.json       write render statistics (time, spp, paths/s, rays/s, ...)\n"
            "  -D name=value        set a scene parameter ($name / <default name=...>)\n"
            "\n"
            "path guiding (Ruppert et al. 2020; training passes run before the --spp passes,\n"
            "their images are discarded; --time counts from the end of training):\n"
            "  --guiding on|off           guide path directions with a trained VMM field\n"
            "                             (default off)\n"
            "  --guide-train-spp N        training budget in samples per pixel (default 32;\n"
            "                             with --guide-train-time: none unless given)\n"
            "  --guide-train-time S       training budget in seconds: stop after the iteration\n"
            "                             during which S seconds of training elapse (with\n"
            "                             --guide-train-spp at whichever comes first)\n"
            "  --guide-train-share F      with --total-time: the share of it that training\n"
            "                             gets, 0 < F < 1 (default 0.3)\n"
            "  --guide-iteration-spp N    samples per pixel per training iteration (default 4)\n"
            "  --guide-bsdf-prob A        BSDF selection probability alpha of Eq. 3 (default:\n"
            "                             0.25 with --guide-product bsdf, else 0.5)\n"
            "  --guide-product P          radiance, cosine or bsdf (default cosine)\n"
            "  --guide-nee-aware on|off   weight trained direct light by its MIS weight after\n"
            "                             the burn-in (default on)\n"
            "  --guide-burn-in N          training spp before NEE-aware weighting (default 12)\n"
            "  --guide-max-lobes K        most lobes per region mixture, 1..32 (default 32)\n"
            "  --guide-split T            split threshold t_split (default 0.5)\n"
            "  --guide-split-significance Z\n"
            "                             a lobe splits only when its chi-square estimate\n"
            "                             exceeds t_split by Z standard errors (default 2;\n"
            "                             0: the paper's plain test, which splits on the noise\n"
            "                             of path-traced samples)\n"
            "  --guide-merge T            merge threshold t_merge (default 0.025)\n"
            "  --guide-em-steps N         E+M steps per update of a region already fitted\n"
            "                             (default 1: the incremental EM of Sec. 4.2, one\n"
            "                             E-step of the batch; 0: iterate to convergence,\n"
            "                             as a region's first fit does)\n"
            "  --guide-weight-prior P     MAP weight prior pi_prior of Eq. 37 (default 0.01):\n"
            "                             every lobe keeps about P of the weight, whatever the\n"
            "                             sample count (0: weights follow the data alone)\n"
            "  --guide-prune S            a region's first fit removes the lobes holding less\n"
            "                             than this share of its samples (default 0.005; 0:\n"
            "                             keep them at the weight prior)\n"
            "  --guide-tree-threshold N   non-zero samples before a region splits (default 32768)\n"
            "  --guide-scheme S           incremental or exponential training (default\n"
            "                             incremental)\n"
            "  --guide-parallax on|off    parallax-aware lobes (default on)\n"
            "  --guide-splatting on|off   spatial splatting of training samples (default on)\n"
            "  --guide-overlap on|off     Vulkan path: render the next training frame while the\n"
            "                             CPU fits the last one (one update of lag; default off)\n"
            "\n"
            "rendering in pieces (README \"Rendering on a cluster\"):\n"
            "  --save-field F.pgf   write the trained field after training (with --spp 0:\n"
            "                       train only); it records the scene and the settings\n"
            "  --load-field F.pgf   render with a saved field instead of training; refused\n"
            "                       when trained for another scene or other settings\n"
            "  --save-training-samples F.pgs\n"
            "                       write every training iteration's samples (one batch per\n"
            "                       iteration, ../shared/formats/guiding-samples.md) for\n"
            "                       pg_train and other guiding implementations\n"
            "  --sample-range A:B   render only sample indices A..B-1 of every pixel (after the\n"
            "                       field's training passes); the EXR carries the exact sums\n"
            "                       that `merge` adds into the image of all the ranges\n"
            "\n"
            "  -h, --help           show this help\n"
            "\n"
            "Ctrl-C stops after the current pass and writes the completed passes; a second\n"
            "Ctrl-C quits at once without writing.\n";
    return text.str();
}

RenderOptions makeRenderOptions(const RenderCommandLine& commandLine,
                                const std::atomic<bool>* cancel) {
    RenderOptions options;
    options.samplesPerPixel = commandLine.samplesPerPixel;
    options.timeLimitSeconds = commandLine.timeLimitSeconds;
    options.totalTimeSeconds = commandLine.totalTimeSeconds;
    options.threads = commandLine.threads;
    options.seed = commandLine.seed;
    options.maxDepth = commandLine.maxDepth;
    options.russianRoulette = commandLine.russianRoulette;
    options.computeVariance = commandLine.varianceLayer;
    options.computeAlbedo = commandLine.albedoLayer;
    options.computeNormal = commandLine.normalLayer;
    options.computeSecondMoment = commandLine.secondMomentLayer;
    options.cancel = cancel;
    options.guiding = commandLine.guiding;
    options.backend = commandLine.backend;
    options.device = commandLine.device;
    options.simd = commandLine.simd;
    options.sampleRangeBegin = commandLine.sampleRangeEnd >= 0 ? commandLine.sampleRangeBegin : 0;
    options.sampleRangeEnd = commandLine.sampleRangeEnd;
    return options;
}

}  // namespace pg
