// The JSON stats file: well-formed, the expected keys and values, escaping, non-finite values.
#include "host/render_stats_json.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "frontend/json_checker.h"

namespace pg {
namespace {

RenderStats sampleStats() {
    RenderStats stats;
    stats.wallSeconds = 2.0;
    stats.samplesPerPixel = 64;
    stats.paths = 4194304;
    stats.rays = 30000000;
    stats.averagePathLength = 3.25;
    stats.threads = 2;
    stats.cancelled = false;
    stats.nonFiniteSamples = 3;
    stats.backend = "vulkan";
    stats.device = "llvmpipe";
    stats.setupSeconds = 0.25;
    stats.renderSeconds = 1.75;
    return stats;
}

RenderStatsContext sampleContext() {
    RenderStatsContext context;
    context.scenePath = "scenes/a \"quoted\" \\ name\n.xml";
    context.width = 256;
    context.height = 128;
    context.seed = 42;
    context.maxDepth = -1;
    context.outputPath = "out/x.exr";
    return context;
}

TEST(RenderStatsJson, IsWellFormedWithEveryField) {
    std::string json = renderStatsToJson(sampleStats(), sampleContext());
    auto members = test::JsonChecker::parseObject(json);
    using Kind = test::JsonMember::Kind;
    EXPECT_EQ(members.at("scene").kind, Kind::String);
    EXPECT_EQ(members.at("scene").text, "scenes/a \"quoted\" \\ name\n.xml");
    EXPECT_EQ(members.at("output").text, "out/x.exr");
    EXPECT_EQ(members.at("width").text, "256");
    EXPECT_EQ(members.at("height").text, "128");
    EXPECT_EQ(members.at("spp").text, "64");
    EXPECT_EQ(members.at("seed").text, "42");
    EXPECT_EQ(members.at("max_depth").text, "-1");
    EXPECT_EQ(members.at("threads").text, "2");
    EXPECT_EQ(members.at("backend").text, "vulkan");
    EXPECT_EQ(members.at("device").text, "llvmpipe");
    EXPECT_EQ(members.at("paths").text, "4194304");
    EXPECT_EQ(members.at("rays").text, "30000000");
    EXPECT_DOUBLE_EQ(std::stod(members.at("wall_seconds").text), 2.0);
    EXPECT_DOUBLE_EQ(std::stod(members.at("paths_per_second").text), 4194304.0 / 2.0);
    EXPECT_DOUBLE_EQ(std::stod(members.at("rays_per_second").text), 15000000.0);
    EXPECT_DOUBLE_EQ(std::stod(members.at("average_path_length").text), 3.25);
    EXPECT_EQ(members.at("cancelled").kind, Kind::Boolean);
    EXPECT_EQ(members.at("cancelled").text, "false");
    EXPECT_EQ(members.at("non_finite_samples").text, "3");
    EXPECT_EQ(members.at("guiding").text, "false");
    // No time budget asked for: null; the phases' times are numbers.
    EXPECT_EQ(members.at("render_time_budget_seconds").kind, Kind::Null);
    EXPECT_EQ(members.at("total_time_budget_seconds").kind, Kind::Null);
    EXPECT_DOUBLE_EQ(std::stod(members.at("setup_seconds").text), 0.25);
    EXPECT_DOUBLE_EQ(std::stod(members.at("render_seconds").text), 1.75);
    EXPECT_EQ(members.size(), 23u);
    EXPECT_EQ(json.back(), '\n');
}

TEST(RenderStatsJson, GuidedRenderAddsTheGuidingFields) {
    RenderStats stats = sampleStats();
    stats.guiding.enabled = true;
    stats.guiding.trainingPasses = 32;
    stats.guiding.trainingIterations = 8;
    stats.guiding.trainingSeconds = 1.5;
    stats.guiding.trainingPassesBudget = 32;
    stats.guiding.trainingEnd = TrainingEnd::SppBudget;
    stats.guiding.updateSeconds = 0.25;
    stats.guiding.trainingSamples = 123456;
    stats.guiding.rejectedSamples = 7;
    stats.guiding.droppedTrainingSamples = 5;
    stats.guiding.uploadSeconds = 0.125;
    stats.guiding.regions = 29;
    stats.guiding.validRegions = 28;
    stats.guiding.averageLobeCount = 6.5;
    stats.guiding.fieldBytes = 4096;
    stats.guiding.peakSampleBytes = 8192;
    stats.guiding.bsdfSelectionProbability = 0.25f;
    stats.guiding.guidableVertices = 1000;
    stats.guiding.guidedVertices = 750;
    auto members = test::JsonChecker::parseObject(renderStatsToJson(stats, sampleContext()));
    EXPECT_EQ(members.at("guiding").text, "true");
    EXPECT_EQ(members.at("guiding_training_spp").text, "32");
    EXPECT_EQ(members.at("guiding_training_iterations").text, "8");
    EXPECT_DOUBLE_EQ(std::stod(members.at("guiding_training_seconds").text), 1.5);
    EXPECT_DOUBLE_EQ(std::stod(members.at("guiding_update_seconds").text), 0.25);
    EXPECT_EQ(members.at("guiding_training_samples").text, "123456");
    EXPECT_EQ(members.at("guiding_rejected_samples").text, "7");
    EXPECT_EQ(members.at("guiding_dropped_samples").text, "5");
    EXPECT_DOUBLE_EQ(std::stod(members.at("guiding_upload_seconds").text), 0.125);
    EXPECT_EQ(members.at("guiding_regions").text, "29");
    EXPECT_EQ(members.at("guiding_fitted_regions").text, "28");
    EXPECT_DOUBLE_EQ(std::stod(members.at("guiding_average_lobes").text), 6.5);
    EXPECT_EQ(members.at("guiding_field_bytes").text, "4096");
    EXPECT_EQ(members.at("guiding_peak_sample_bytes").text, "8192");
    EXPECT_DOUBLE_EQ(std::stod(members.at("guiding_bsdf_selection_probability").text), 0.25);
    EXPECT_EQ(members.at("guiding_guidable_vertices").text, "1000");
    EXPECT_EQ(members.at("guiding_guided_vertices").text, "750");
    EXPECT_EQ(members.at("guiding_training_spp_budget").text, "32");
    EXPECT_EQ(members.at("guiding_training_time_budget_seconds").kind,
              test::JsonMember::Kind::Null);
    EXPECT_EQ(members.at("guiding_training_end").text, "spp");
    EXPECT_EQ(members.size(), 23u + 19u);
}

// Time budgets (render --guide-train-time, --total-time): what was asked and what ended
// training; an unbounded spp budget is null.
TEST(RenderStatsJson, TimeBudgetsAndWhatEndedTraining) {
    RenderStats stats = sampleStats();
    stats.totalTimeBudgetSeconds = 60.0;
    stats.renderTimeBudgetSeconds = 41.5;
    stats.guiding.enabled = true;
    stats.guiding.trainingPasses = 96;
    stats.guiding.trainingIterations = 24;
    stats.guiding.trainingPassesBudget = kUnboundedTrainingPasses;
    stats.guiding.trainingTimeBudgetSeconds = 18.0;
    stats.guiding.trainingEnd = TrainingEnd::TimeBudget;
    auto members = test::JsonChecker::parseObject(renderStatsToJson(stats, sampleContext()));
    EXPECT_DOUBLE_EQ(std::stod(members.at("total_time_budget_seconds").text), 60.0);
    EXPECT_DOUBLE_EQ(std::stod(members.at("render_time_budget_seconds").text), 41.5);
    EXPECT_EQ(members.at("guiding_training_spp").text, "96");
    EXPECT_EQ(members.at("guiding_training_iterations").text, "24");
    EXPECT_EQ(members.at("guiding_training_spp_budget").kind, test::JsonMember::Kind::Null);
    EXPECT_DOUBLE_EQ(std::stod(members.at("guiding_training_time_budget_seconds").text), 18.0);
    EXPECT_EQ(members.at("guiding_training_end").text, "time");
    // A render with a loaded field trained nothing.
    stats.guiding.trainingEnd = TrainingEnd::NotRun;
    stats.guiding.trainingTimeBudgetSeconds = 0.0;
    members = test::JsonChecker::parseObject(renderStatsToJson(stats, sampleContext()));
    EXPECT_EQ(members.at("guiding_training_end").text, "none");
    EXPECT_EQ(members.at("guiding_training_spp_budget").kind, test::JsonMember::Kind::Null);
}

TEST(RenderStatsJson, NonFiniteAndZeroTimeStayValid) {
    RenderStats stats = sampleStats();
    stats.wallSeconds = 0.0;
    stats.averagePathLength = std::numeric_limits<double>::quiet_NaN();
    stats.cancelled = true;
    RenderStatsContext context = sampleContext();
    context.scenePath = std::string("ctl\x01\x1f", 5);
    auto members = test::JsonChecker::parseObject(renderStatsToJson(stats, context));
    EXPECT_EQ(members.at("average_path_length").kind, test::JsonMember::Kind::Null);
    EXPECT_EQ(members.at("paths_per_second").text, "0");
    EXPECT_EQ(members.at("cancelled").text, "true");
    EXPECT_EQ(members.at("scene").text, std::string("ctl\x01\x1f", 5));
}

TEST(RenderStatsJson, NumbersRoundTrip) {
    RenderStats stats = sampleStats();
    stats.wallSeconds = 0.1 + 0.2;  // not representable in short decimal
    auto members = test::JsonChecker::parseObject(renderStatsToJson(stats, sampleContext()));
    EXPECT_EQ(std::stod(members.at("wall_seconds").text), 0.1 + 0.2);
}

TEST(RenderStatsJson, CheckerRejectsMalformedText) {
    // The checker the other tests rely on must itself reject broken JSON.
    for (const char* bad : {"", "{", "{\"a\":}", "{\"a\":1,}", "{\"a\":01}", "{\"a\":1} x",
                            "{'a':1}", "{\"a\":\"\x01\"}", "{\"a\":1,\"a\":2}", "{\"a\":[1,]}",
                            "{\"a\":tru}", "{\"a\":1.}", "{\"a\":NaN}"}) {
        EXPECT_THROW(test::JsonChecker::parseObject(bad), std::runtime_error) << bad;
    }
    EXPECT_NO_THROW(test::JsonChecker::parseObject("{\"a\":[1,{\"b\":null}],\"c\":-0.5e+3}"));
}

TEST(RenderStatsJson, WritesTheFileAndReportsUnwritablePaths) {
    std::filesystem::path path = std::filesystem::path(PG_BINARY_DIR) / "frontend_stats_test.json";
    writeRenderStatsJson(path.string(), sampleStats(), sampleContext());
    std::ifstream file(path);
    std::stringstream text;
    text << file.rdbuf();
    EXPECT_EQ(text.str(), renderStatsToJson(sampleStats(), sampleContext()));
    std::filesystem::remove(path);
    try {
        writeRenderStatsJson("/nonexistent-folder/stats.json", sampleStats(), sampleContext());
        FAIL() << "no error for an unwritable path";
    } catch (const std::runtime_error& error) {
        EXPECT_NE(std::string(error.what()).find("/nonexistent-folder/stats.json"),
                  std::string::npos);
    }
}

TEST(RenderStatsJson, PerSecond) {
    EXPECT_DOUBLE_EQ(perSecond(10, 2.0), 5.0);
    EXPECT_DOUBLE_EQ(perSecond(10, 0.0), 0.0);
    EXPECT_DOUBLE_EQ(perSecond(10, -1.0), 0.0);
}

}  // namespace
}  // namespace pg
