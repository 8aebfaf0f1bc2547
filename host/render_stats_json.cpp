#include "host/render_stats_json.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace pg {
namespace {

std::string jsonString(const std::string& text) {
    std::string out = "\"";
    for (unsigned char c : text) {
        switch (c) {
            case '"':
                out += "\\\"";
                break;
            case '\\':
                out += "\\\\";
                break;
            case '\b':
                out += "\\b";
                break;
            case '\f':
                out += "\\f";
                break;
            case '\n':
                out += "\\n";
                break;
            case '\r':
                out += "\\r";
                break;
            case '\t':
                out += "\\t";
                break;
            default:
                if (c < 0x20) {
                    char escape[8];
                    std::snprintf(escape, sizeof escape, "\\u%04x", unsigned(c));
                    out += escape;
                } else {
                    out += char(c);  // UTF-8 passes through unchanged
                }
        }
    }
    return out + "\"";
}

// Shortest decimal text that reads back as the same double; null for NaN/Inf (JSON has none).
std::string jsonNumber(double value) {
    if (!std::isfinite(value)) return "null";
    char text[64];
    auto [end, error] = std::to_chars(text, text + sizeof text, value);
    if (error != std::errc()) return "null";
    return std::string(text, end);
}

// A time budget: its seconds when `given`, else null.
std::string budgetNumber(double seconds, bool given) {
    return given ? jsonNumber(seconds) : std::string("null");
}

class ObjectWriter {
public:
    void field(const char* key, const std::string& rawValue) {
        text_ += first_ ? "\n  " : ",\n  ";
        first_ = false;
        text_ += jsonString(key) + ": " + rawValue;
    }
    std::string finish() { return text_ + "\n}\n"; }

private:
    std::string text_ = "{";
    bool first_ = true;
};

}  // namespace

double perSecond(uint64_t count, double wallSeconds) {
    if (!(wallSeconds > 0.0)) return 0.0;
    return double(count) / wallSeconds;
}

std::string renderStatsToJson(const RenderStats& stats, const RenderStatsContext& context) {
    ObjectWriter object;
    object.field("scene", jsonString(context.scenePath));
    object.field("output", jsonString(context.outputPath));
    object.field("width", std::to_string(context.width));
    object.field("height", std::to_string(context.height));
    object.field("spp", std::to_string(stats.samplesPerPixel));
    object.field("seed", std::to_string(context.seed));
    object.field("max_depth", std::to_string(context.maxDepth));
    object.field("backend", jsonString(stats.backend));
    object.field("device", jsonString(stats.device));
    object.field("threads", std::to_string(stats.threads));
    object.field("wall_seconds", jsonNumber(stats.wallSeconds));
    object.field("setup_seconds", jsonNumber(stats.setupSeconds));
    object.field("render_seconds", jsonNumber(stats.renderSeconds));
    // Time budgets asked for (null: none): the render passes' limit (--time, or what
    // --total-time left them) and the total.
    object.field("render_time_budget_seconds",
                 budgetNumber(stats.renderTimeBudgetSeconds,
                              stats.renderTimeBudgetSeconds > 0.0 ||
                                  stats.totalTimeBudgetSeconds > 0.0));
    object.field("total_time_budget_seconds",
                 budgetNumber(stats.totalTimeBudgetSeconds, stats.totalTimeBudgetSeconds > 0.0));
    object.field("paths", std::to_string(stats.paths));
    object.field("rays", std::to_string(stats.rays));
    object.field("paths_per_second", jsonNumber(perSecond(stats.paths, stats.wallSeconds)));
    object.field("rays_per_second", jsonNumber(perSecond(stats.rays, stats.wallSeconds)));
    object.field("average_path_length", jsonNumber(stats.averagePathLength));
    object.field("non_finite_samples", std::to_string(stats.nonFiniteSamples));
    object.field("cancelled", stats.cancelled ? "true" : "false");
    const GuidingStats& guiding = stats.guiding;
    object.field("guiding", guiding.enabled ? "true" : "false");
    if (guiding.enabled) {
        object.field("guiding_training_spp", std::to_string(guiding.trainingPasses));
        object.field("guiding_training_iterations", std::to_string(guiding.trainingIterations));
        object.field("guiding_training_seconds", jsonNumber(guiding.trainingSeconds));
        object.field("guiding_training_spp_budget",
                     guiding.trainingPassesBudget == kUnboundedTrainingPasses ||
                             guiding.trainingEnd == TrainingEnd::NotRun
                         ? std::string("null")
                         : std::to_string(guiding.trainingPassesBudget));
        object.field("guiding_training_time_budget_seconds",
                     budgetNumber(guiding.trainingTimeBudgetSeconds,
                                  guiding.trainingTimeBudgetSeconds > 0.0 ||
                                      guiding.trainingEnd == TrainingEnd::TimeBudget));
        object.field("guiding_training_end", jsonString(trainingEndName(guiding.trainingEnd)));
        object.field("guiding_update_seconds", jsonNumber(guiding.updateSeconds));
        object.field("guiding_upload_seconds", jsonNumber(guiding.uploadSeconds));
        object.field("guiding_training_samples", std::to_string(guiding.trainingSamples));
        object.field("guiding_rejected_samples", std::to_string(guiding.rejectedSamples));
        object.field("guiding_dropped_samples", std::to_string(guiding.droppedTrainingSamples));
        object.field("guiding_regions", std::to_string(guiding.regions));
        object.field("guiding_fitted_regions", std::to_string(guiding.validRegions));
        object.field("guiding_average_lobes", jsonNumber(guiding.averageLobeCount));
        object.field("guiding_field_bytes", std::to_string(guiding.fieldBytes));
        object.field("guiding_peak_sample_bytes", std::to_string(guiding.peakSampleBytes));
        object.field("guiding_bsdf_selection_probability",
                     jsonNumber(guiding.bsdfSelectionProbability));
        object.field("guiding_guidable_vertices", std::to_string(guiding.guidableVertices));
        object.field("guiding_guided_vertices", std::to_string(guiding.guidedVertices));
    }
    return object.finish();
}

void writeRenderStatsJson(const std::string& path, const RenderStats& stats,
                          const RenderStatsContext& context) {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    if (!file) {
        throw std::runtime_error("cannot write stats file '" + path + "': " + std::strerror(errno));
    }
    file << renderStatsToJson(stats, context);
    file.close();
    if (!file) throw std::runtime_error("error while writing stats file '" + path + "'");
}

}  // namespace pg
