#include "host/render_command.h"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <new>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "guiding/field_io.h"
#include "guiding/sample_files.h"
#include "guiding/vmm_simd_level.h"
#include "host/film_shard_file.h"
#include "host/progress_bar.h"
#include "host/render_fingerprint.h"
#include "host/render_stats_json.h"
#include "scenes/io/image_io.h"
#include "scenes/mitsuba/mitsuba_loader.h"
#include "scenes/scene.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

Scene loadRequestedScene(const RenderCommandLine& commandLine) {
    if (commandLine.scenePath.empty()) {
        if (!commandLine.parameters.empty()) {
            throw std::runtime_error("-D " + commandLine.parameters.begin()->first +
                                     "=... needs a scene file; the built-in Cornell box has no "
                                     "parameters");
        }
        return makeCornellBoxScene();
    }
    std::error_code error;
    if (!std::filesystem::is_regular_file(commandLine.scenePath, error)) {
        throw std::runtime_error("scene file '" + commandLine.scenePath + "' " +
                                 (std::filesystem::exists(commandLine.scenePath, error)
                                      ? "is not a regular file"
                                      : "does not exist"));
    }
    MitsubaLoadOptions options;
    options.parameters = commandLine.parameters;
    return loadMitsubaScene(commandLine.scenePath, options);
}

// The extra EXR layers asked for, taken from the render result; a requested layer the
// renderer did not produce is an error, never a silent omission.
std::vector<ExrLayer> requestedLayers(const RenderCommandLine& commandLine, bool secondMoment,
                                      RenderResult& result) {
    const size_t expected = 3 * size_t(result.color.width) * size_t(result.color.height);
    std::vector<ExrLayer> layers;
    auto take = [&](bool wanted, const char* name, std::vector<float>& values) {
        if (!wanted) return;
        if (values.size() != expected) {
            throw std::runtime_error(std::string("the renderer returned a '") + name +
                                     "' layer of " + std::to_string(values.size()) +
                                     " values, expected " + std::to_string(expected));
        }
        layers.push_back(ExrLayer{name, 3, std::move(values)});
    };
    take(commandLine.varianceLayer, "variance", result.variance);
    take(commandLine.albedoLayer, "albedo", result.albedo);
    take(commandLine.normalLayer, "normal", result.normal);
    take(secondMoment, "m2", result.secondMoment);
    return layers;
}

std::string formatRate(double perSecondValue, const char* unit) {
    char text[64];
    if (perSecondValue >= 1e6) {
        std::snprintf(text, sizeof text, "%.2f M %s/s", perSecondValue * 1e-6, unit);
    } else if (perSecondValue >= 1e3) {
        std::snprintf(text, sizeof text, "%.1f k %s/s", perSecondValue * 1e-3, unit);
    } else {
        std::snprintf(text, sizeof text, "%.0f %s/s", perSecondValue, unit);
    }
    return text;
}

// "32 training spp in 8 iterations, 1.20 s (0.30 s updating)"; with a time budget
// "... 1.23 s of a 1.20 s budget (...)".
std::string trainingSummary(const GuidingStats& guiding) {
    char budget[64] = "";
    if (guiding.trainingTimeBudgetSeconds > 0.0 || guiding.trainingEnd == TrainingEnd::TimeBudget)
        std::snprintf(budget, sizeof budget, " of a %.2f s budget",
                      guiding.trainingTimeBudgetSeconds);
    char text[192];
    std::snprintf(text, sizeof text, "%d training spp in %d iterations, %.2f s%s (%.2f s updating)",
                  guiding.trainingPasses, guiding.trainingIterations, guiding.trainingSeconds,
                  budget, guiding.updateSeconds);
    return text;
}

// A field saved after training to a time budget records the passes it ran as its spp budget:
// the renders that load it must pass that (a line saying so), "" otherwise.
std::string loadFieldHint(const RenderCommandLine& commandLine, const RenderOptions& options,
                          const GuidingStats& guiding) {
    if (commandLine.saveFieldPath.empty() ||
        !(options.guiding.trainingTimeSeconds > 0.0 || options.totalTimeSeconds > 0.0))
        return "";
    const bool share = commandLine.trainingShareGiven;
    return "render: to render with this field: --load-field " + commandLine.saveFieldPath +
           " --guide-train-spp " + std::to_string(guiding.trainingPasses) +
           " and this run's other guiding options" +
           (options.guiding.trainingTimeSeconds > 0.0 ? " (not --guide-train-time)"
            : share                                   ? " (not --guide-train-share)"
                                                      : "") +
           "\n";
}

std::string summaryLine(const RenderCommandLine& commandLine, const RenderResult& result) {
    const RenderStats& stats = result.stats;
    char time[32];
    std::snprintf(time, sizeof time, "%.2f s", stats.wallSeconds);
    std::string line = "render: " + std::to_string(result.color.width) + "x" +
                       std::to_string(result.color.height) + ", " +
                       std::to_string(stats.samplesPerPixel) + " spp, " + time + ", " +
                       formatRate(perSecond(stats.paths, stats.wallSeconds), "paths") + ", " +
                       formatRate(perSecond(stats.rays, stats.wallSeconds), "rays") +
                       (stats.backend.empty() ? std::string()
                                              : " on " + stats.backend + " (" + stats.device + ")") +
                       " -> " + commandLine.exrPath;
    if (!commandLine.pngPath.empty()) line += ", " + commandLine.pngPath;
    if (!commandLine.statsPath.empty()) line += ", " + commandLine.statsPath;
    if (stats.cancelled) line += " (interrupted)";
    if (stats.guiding.enabled) {
        const GuidingStats& guiding = stats.guiding;
        std::string trained = "field loaded from " + commandLine.loadFieldPath;
        if (commandLine.loadFieldPath.empty()) trained = trainingSummary(guiding);
        char summary[256];
        std::snprintf(summary, sizeof summary,
                      ", %zu regions (%zu fitted, %.1f lobes avg), %.1f KiB; "
                      "%.1f%% of render vertices guided",
                      guiding.regions, guiding.validRegions, guiding.averageLobeCount,
                      double(guiding.fieldBytes) / 1024.0,
                      guiding.guidableVertices > 0 ? 100.0 * double(guiding.guidedVertices) /
                                                         double(guiding.guidableVertices)
                                                   : 0.0);
        line += "\nrender: guiding: " + trained + summary;
    }
    if (stats.totalTimeBudgetSeconds > 0.0) {
        // Where the total went: set-up (the backend), training, the image's passes.
        char text[256];
        std::snprintf(text, sizeof text,
                      "\nrender: total time %.2f s of a %.2f s budget: %.2f s set-up, %.2f s "
                      "training (%d spp), %.2f s rendering (%d spp)",
                      stats.wallSeconds, stats.totalTimeBudgetSeconds, stats.setupSeconds,
                      stats.guiding.trainingSeconds, stats.guiding.trainingPasses,
                      stats.renderSeconds, stats.samplesPerPixel);
        line += text;
    }
    return line;
}

int runOrThrow(const RenderCommandLine& commandLine, const RenderCommandIo& io) {
    // Fail on an unwritable output before spending time on the render.
    checkOutputPath("--out", commandLine.exrPath, ".exr");
    if (!commandLine.pngPath.empty()) checkOutputPath("--png", commandLine.pngPath, ".png");
    if (!commandLine.statsPath.empty()) {
        checkOutputPath("--stats", commandLine.statsPath, ".json");
    }
    if (!commandLine.saveFieldPath.empty())
        checkOutputPath("--save-field", commandLine.saveFieldPath, ".pgf");
    if (!commandLine.saveTrainingSamplesPath.empty())
        checkOutputPath("--save-training-samples", commandLine.saveTrainingSamplesPath, ".pgs");

    Scene scene = loadRequestedScene(commandLine);
    if (io.messages) {
        for (const std::string& warning : scene.warnings) {
            *io.messages << "render: warning: " << warning << "\n";
        }
        io.messages->flush();
    }
    if (commandLine.filmWidth > 0) {
        scene.film.width = commandLine.filmWidth;
        scene.film.height = commandLine.filmHeight;
    }
    validateScene(scene);

    RenderOptions options = makeRenderOptions(commandLine, io.cancel);
    // A scene rendered by Mitsuba's `moment` integrator writes its second moment too.
    if (scene.settings.secondMomentLayer) options.computeSecondMoment = true;
    const bool trainOnly = commandLine.samplesPerPixel == 0;
    const bool shard = commandLine.sampleRangeEnd >= 0;
    std::string fingerprint;
    if (!commandLine.saveFieldPath.empty() || !commandLine.loadFieldPath.empty() || shard)
        fingerprint = sceneFingerprint(scene, commandLine.parameters);
    std::string fieldFingerprint = "none";
    if (!commandLine.loadFieldPath.empty()) {
        // A field trained before: only for the scene and settings it was trained with.
        // (Loaded with one thread, whatever it was trained with: a fixed field is never
        // updated, so its update threads would only idle, and with the count fixed its
        // serialisation is the field's identity for the shards.)
        std::string provenanceText;
        auto field = std::make_shared<guiding::Field>(
            guiding::loadField(commandLine.loadFieldPath, 1, &provenanceText));
        const Provenance saved = parseProvenance(provenanceText, commandLine.loadFieldPath);
        const auto passes = saved.find("training_passes");
        if (passes == saved.end()) {
            throw std::runtime_error(commandLine.loadFieldPath +
                                     " does not record the scene and settings it was trained "
                                     "for (not written by render --save-field)");
        }
        int trainingPasses = -1;
        try {
            size_t used = 0;
            trainingPasses = std::stoi(passes->second, &used);
            if (used != passes->second.size()) trainingPasses = -1;
        } catch (const std::exception&) {
        }
        if (trainingPasses < 0) {
            throw std::runtime_error(commandLine.loadFieldPath + ": training_passes '" +
                                     passes->second + "' is not a non-negative integer");
        }
        const std::string mismatch = provenanceMismatch(
            saved, fieldProvenance(scene, fingerprint, options, trainingPasses),
            commandLine.loadFieldPath);
        if (!mismatch.empty()) throw std::runtime_error(mismatch);
        if (shard) fieldFingerprint = bytesFingerprint(guiding::serializeField(*field));
        options.loadedField = std::move(field);
        options.loadedFieldTrainingPasses = trainingPasses;
    }
    if (!commandLine.saveFieldPath.empty()) {
        options.onFieldTrained = [&](const guiding::Field& field, const GuidingStats& training) {
            guiding::saveField(field, commandLine.saveFieldPath,
                               formatProvenance(trainedFieldProvenance(scene, fingerprint,
                                                                       options, training)));
        };
    }
    std::optional<guiding::TrainingSampleFileWriter> sampleWriter;
    if (!commandLine.saveTrainingSamplesPath.empty()) {
        sampleWriter.emplace(commandLine.saveTrainingSamplesPath);
        options.onTrainingBatch = [&](std::span<const guiding::TrainingSample> samples) {
            sampleWriter->addBatch(samples);
        };
    }
    ProgressBar progressBar(io.progressStream, io.progressInteractive);
    options.onProgress = [&](const RenderProgress& progress) {
        progressBar.update(progress);
        if (io.onProgress) io.onProgress(progress);
    };
    RenderResult result = renderScene(scene, options);
    progressBar.finish();
    if (sampleWriter && sampleWriter->batchCount() > 0) {
        // The iterations that completed (all of them unless the render was interrupted).
        sampleWriter->finish();
        if (io.out) {
            *io.out << "render: wrote " << sampleWriter->recordCount() << " training samples in "
                    << sampleWriter->batchCount() << " batches -> "
                    << commandLine.saveTrainingSamplesPath << std::endl;
        }
    }
    if (!result.stats.backendNotice.empty() && io.messages) {
        *io.messages << "render: notice: " << result.stats.backendNotice << std::endl;
    }

    if (trainOnly && !result.stats.cancelled) {
        if (io.out) {
            const GuidingStats& guiding = result.stats.guiding;
            *io.out << "render: trained the field: " << trainingSummary(guiding) << ", "
                    << guiding.validRegions << " fitted regions";
            if (!commandLine.saveFieldPath.empty()) *io.out << " -> " << commandLine.saveFieldPath;
            *io.out << std::endl;
            *io.out << loadFieldHint(commandLine, options, guiding);
        }
        return kExitSuccess;
    }
    if (result.stats.samplesPerPixel <= 0) {
        if (!result.stats.cancelled) throw std::runtime_error("the renderer completed no samples");
        if (io.messages) {
            *io.messages << "render: interrupted before the first pass completed; nothing written"
                         << std::endl;
        }
        return kExitInterrupted;
    }
    if (result.stats.nonFiniteSamples > 0 && io.messages) {
        *io.messages << "render: warning: " << result.stats.nonFiniteSamples
                     << " samples had a NaN or infinite radiance and were counted as black"
                     << std::endl;
    }
    if (shard) {
        // A shard of the image: the EXR also carries the exact sums and the render's identity,
        // for `merge`.
        if (result.stats.cancelled) {
            throw std::runtime_error("interrupted: a shard must render its whole sample range "
                                     "(nothing written)");
        }
        FilmShard shardFile;
        shardFile.sums = std::move(result.filmSums);
        shardFile.sampleRangeBegin = commandLine.sampleRangeBegin;
        shardFile.sampleRangeEnd = commandLine.sampleRangeEnd;
        const std::string backend = result.stats.backend == "vulkan"
                                        ? "vulkan: " + result.stats.device
                                        : result.stats.backend;
        shardFile.identity =
            shardIdentity(scene, fingerprint, options, fieldFingerprint, backend,
                          guiding::simdLevelName(guiding::activeSimdLevel()));
        writeFilmShard(commandLine.exrPath, shardFile);
    } else {
        std::vector<ExrLayer> layers =
            requestedLayers(commandLine, options.computeSecondMoment, result);
        writeExr(commandLine.exrPath, result.color, layers);
    }
    if (!commandLine.pngPath.empty()) writePngPreview(commandLine.pngPath, result.color);
    if (!commandLine.statsPath.empty()) {
        RenderStatsContext context;
        context.scenePath = scene.sourcePath;
        context.width = result.color.width;
        context.height = result.color.height;
        context.seed = commandLine.seed >= 0 ? commandLine.seed : int64_t(scene.settings.seed);
        context.maxDepth =
            commandLine.maxDepth != -2 ? commandLine.maxDepth : scene.settings.maxDepth;
        context.outputPath = commandLine.exrPath;
        writeRenderStatsJson(commandLine.statsPath, result.stats, context);
    }
    if (io.out) {
        *io.out << summaryLine(commandLine, result) << std::endl;
        if (!result.stats.cancelled)
            *io.out << loadFieldHint(commandLine, options, result.stats.guiding);
    }
    return result.stats.cancelled ? kExitInterrupted : kExitSuccess;
}

}  // namespace

void checkOutputPath(const std::string& option, const std::string& path,
                     const std::string& extension) {
    namespace fs = std::filesystem;
    fs::path file(path);
    std::string actualExtension = file.extension().string();
    for (char& c : actualExtension) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (actualExtension != extension) {
        throw std::runtime_error(option + " '" + path + "': the file name must end in " +
                                 extension);
    }
    std::error_code error;
    if (fs::is_directory(file, error)) {
        throw std::runtime_error(option + " '" + path + "' is a folder, not a file name");
    }
    fs::path folder = file.parent_path();
    if (folder.empty()) return;  // the current directory
    if (!fs::exists(folder, error)) {
        throw std::runtime_error(option + " '" + path + "': the folder '" + folder.string() +
                                 "' does not exist");
    }
    if (!fs::is_directory(folder, error)) {
        throw std::runtime_error(option + " '" + path + "': '" + folder.string() +
                                 "' is not a folder");
    }
}

int runRenderCommand(const RenderCommandLine& commandLine, const RenderCommandIo& io) {
    try {
        return runOrThrow(commandLine, io);
    } catch (const std::bad_alloc&) {
        if (io.messages) *io.messages << "render: error: out of memory" << std::endl;
    } catch (const std::exception& error) {
        if (io.messages) *io.messages << "render: error: " << error.what() << std::endl;
    }
    return kExitFailure;
}

}  // namespace pg
