// Time budgets of the render tool (issue #9): --guide-train-time (training in seconds as well
// as spp) and --total-time with --guide-train-share (one budget for training plus rendering).
// Parsing, the values and combinations that are refused (each naming the option), and tiny CPU
// renders of the built-in Cornell box through the tool's own code path: training stops with
// the iteration during which its budget ran out, the render phase gets the rest of a total
// budget, and the summary, the stats JSON and a saved field's provenance say what ran. Timing
// assertions are only the ones no machine can break (a budget was reached, an iteration began
// before it ran out), never upper bounds on the time.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "frontend/json_checker.h"
#include "frontend/render_command_runner.h"
#include "guiding/field_io.h"
#include "host/render_cli.h"
#include "host/render_command.h"
#include "host/render_fingerprint.h"

namespace pg {
namespace {

namespace fs = std::filesystem;

// The CommandLineError's message for `arguments`, "" when they parse.
std::string parseError(const std::vector<std::string>& arguments) {
    try {
        parseRenderCommandLine(arguments);
    } catch (const CommandLineError& error) {
        return error.what();
    }
    return "";
}

void expectParseError(const std::vector<std::string>& arguments,
                      const std::vector<std::string>& fragments) {
    const std::string message = parseError(arguments);
    ASSERT_FALSE(message.empty()) << "no error for arguments ending in '" << arguments.back()
                                  << "'";
    for (const std::string& fragment : fragments)
        EXPECT_NE(message.find(fragment), std::string::npos)
            << "message '" << message << "' lacks '" << fragment << "'";
}

TEST(RenderTimeBudgetCli, TrainingTimeAloneLeavesTheSppBudgetUnbounded) {
    RenderCommandLine line =
        parseRenderCommandLine({"--guiding", "on", "--guide-train-time", "2.5"});
    EXPECT_DOUBLE_EQ(line.guiding.trainingTimeSeconds, 2.5);
    EXPECT_EQ(line.guiding.trainingSamplesPerPixel, kUnboundedTrainingPasses);
    // With --guide-train-spp (before or after it, either form) the spp budget caps it.
    for (const std::vector<std::string>& arguments :
         {std::vector<std::string>{"--guiding", "on", "--guide-train-spp", "64",
                                   "--guide-train-time=0.5"},
          std::vector<std::string>{"--guiding=on", "--guide-train-time", "0.5",
                                   "--guide-train-spp=64"}}) {
        line = parseRenderCommandLine(arguments);
        EXPECT_DOUBLE_EQ(line.guiding.trainingTimeSeconds, 0.5);
        EXPECT_EQ(line.guiding.trainingSamplesPerPixel, 64);
    }
    const RenderOptions options = makeRenderOptions(line, nullptr);
    EXPECT_DOUBLE_EQ(options.guiding.trainingTimeSeconds, 0.5);
    EXPECT_EQ(options.guiding.trainingSamplesPerPixel, 64);
    EXPECT_DOUBLE_EQ(options.totalTimeSeconds, 0.0);
    // Without a time budget nothing changes.
    EXPECT_EQ(parseRenderCommandLine({"--guiding", "on"}).guiding.trainingSamplesPerPixel, 32);
    EXPECT_DOUBLE_EQ(parseRenderCommandLine({"--guiding", "on"}).guiding.trainingTimeSeconds, 0.0);
}

TEST(RenderTimeBudgetCli, TotalTimeWithAShareForTraining) {
    RenderCommandLine line = parseRenderCommandLine({"--guiding", "on", "--total-time", "60"});
    EXPECT_DOUBLE_EQ(line.totalTimeSeconds, 60.0);
    EXPECT_DOUBLE_EQ(line.guiding.trainingShareOfTotalTime, 0.3);
    EXPECT_EQ(line.guiding.trainingSamplesPerPixel, kUnboundedTrainingPasses);
    line = parseRenderCommandLine(
        {"--guiding", "on", "--total-time=90", "--guide-train-share", "0.5", "--spp", "256"});
    EXPECT_DOUBLE_EQ(line.guiding.trainingShareOfTotalTime, 0.5);
    EXPECT_EQ(line.samplesPerPixel, 256);  // caps the render passes
    const RenderOptions options = makeRenderOptions(line, nullptr);
    EXPECT_DOUBLE_EQ(options.totalTimeSeconds, 90.0);
    EXPECT_DOUBLE_EQ(options.guiding.trainingShareOfTotalTime, 0.5);
    EXPECT_DOUBLE_EQ(options.timeLimitSeconds, 0.0);
    // Without guiding the whole budget renders; with a loaded field nothing trains, so the
    // training spp stay what the field must match.
    line = parseRenderCommandLine({"--total-time", "5"});
    EXPECT_DOUBLE_EQ(line.totalTimeSeconds, 5.0);
    EXPECT_FALSE(line.guiding.enabled);
    line = parseRenderCommandLine({"--guiding", "on", "--total-time", "5", "--load-field", "f.pgf",
                                   "--guide-train-spp", "8"});
    EXPECT_EQ(line.guiding.trainingSamplesPerPixel, 8);
    line =
        parseRenderCommandLine({"--guiding", "on", "--total-time", "5", "--load-field", "f.pgf"});
    EXPECT_EQ(line.guiding.trainingSamplesPerPixel, 32);
}

TEST(RenderTimeBudgetCli, BadValuesNameTheOptionAndTheValue) {
    for (const char* value : {"-1", "0", "-0", "abc", "nan", "inf", "1s", ""}) {
        expectParseError({"--guiding", "on", "--guide-train-time", value},
                         {"--guide-train-time expects a positive number of seconds",
                          std::string("got '") + value + "'"});
        expectParseError({"--total-time", value},
                         {"--total-time expects a positive number of seconds",
                          std::string("got '") + value + "'"});
    }
    for (const char* value : {"0", "1", "-0.2", "1.5", "nan", "inf", "x", "0.3x", ""}) {
        expectParseError({"--guiding", "on", "--total-time", "9", "--guide-train-share", value},
                         {"--guide-train-share expects a fraction strictly between 0 and 1",
                          std::string("got '") + value + "'"});
    }
    expectParseError({"--guiding", "on", "--guide-train-time"},
                     {"--guide-train-time needs a value"});
    expectParseError({"--total-time"}, {"--total-time needs a value"});
}

TEST(RenderTimeBudgetCli, ContradictionsAreRefusedSayingWhatToUse) {
    expectParseError({"--total-time", "60", "--time", "10"},
                     {"--total-time and --time exclude each other"});
    expectParseError(
        {"--guiding", "on", "--total-time", "60", "--guide-train-time", "10"},
        {"--total-time and --guide-train-time exclude each other", "--guide-train-share"});
    expectParseError({"--guiding", "on", "--guide-train-share", "0.5"},
                     {"--guide-train-share has no effect without --total-time"});
    expectParseError({"--guide-train-time", "3"},
                     {"--guide-train-time has no effect without --guiding on"});
    expectParseError({"--total-time", "3", "--guide-train-share", "0.5"},
                     {"--guide-train-share has no effect without --guiding on"});
    // A loaded field is not trained again.
    expectParseError({"--guiding", "on", "--load-field", "f.pgf", "--guide-train-time", "3"},
                     {"--guide-train-time has no effect with --load-field", "--guide-train-spp"});
    expectParseError({"--guiding", "on", "--load-field", "f.pgf", "--total-time", "3",
                      "--guide-train-share", "0.5"},
                     {"--guide-train-share has no effect with --load-field"});
    // Shards render a fixed number of samples with a field trained to a fixed spp.
    expectParseError(
        {"--guiding", "on", "--load-field", "f.pgf", "--sample-range", "0:4", "--total-time", "3"},
        {"--sample-range and --total-time exclude each other"});
    expectParseError({"--sample-range", "0:4", "--total-time", "3"},
                     {"--sample-range and --total-time exclude each other"});
    expectParseError({"--guiding", "on", "--load-field", "f.pgf", "--sample-range", "0:4",
                      "--guide-train-time", "3"},
                     {"--sample-range and --guide-train-time exclude each other"});
    // Train-only takes its budget from --guide-train-time, not from a total.
    expectParseError(
        {"--guiding", "on", "--save-field", "f.pgf", "--spp", "0", "--total-time", "3"},
        {"--spp 0 trains only", "--guide-train-time"});
    EXPECT_EQ(parseError({"--guiding", "on", "--save-field", "f.pgf", "--spp", "0",
                          "--guide-train-time", "3"}),
              "");
    EXPECT_EQ(parseError({"--guiding", "on", "--guide-train-time", "3", "--time", "4"}), "");
}

TEST(RenderTimeBudgetCli, UsageDocumentsTheBudgets) {
    const std::string usage = renderUsage("render");
    for (const char* text :
         {"--total-time S", "--guide-train-time S", "--guide-train-share F", "default 0.3"})
        EXPECT_NE(usage.find(text), std::string::npos) << text;
}

class RenderTimeBudgetTest : public test::OutputFolderTest {
protected:
    RenderTimeBudgetTest() : OutputFolderTest("frontend_test_output") {}

    // The built-in Cornell box, tiny, guided, on the CPU path.
    std::vector<std::string> guided(const std::string& exr) const {
        return {"--res", "16x16",     "--threads", "2",         "--max-depth", "4",     "--seed",
                "5",     "--backend", "cpu",       "--guiding", "on",          "--out", file(exr)};
    }
    static std::vector<std::string> plus(std::vector<std::string> a,
                                         const std::vector<std::string>& b) {
        a.insert(a.end(), b.begin(), b.end());
        return a;
    }
    std::map<std::string, test::JsonMember> readStats(const std::string& name) const {
        std::ifstream stream(file(name));
        std::stringstream text;
        text << stream.rdbuf();
        return test::JsonChecker::parseObject(text.str());
    }
    static double number(const std::map<std::string, test::JsonMember>& stats,
                         const std::string& key) {
        return std::stod(stats.at(key).text);
    }

};

TEST_F(RenderTimeBudgetTest, TrainingStopsWithTheIterationDuringWhichItsTimeRanOut) {
    // An spp budget far beyond what 0.3 s can train: the time ends training.
    constexpr double kBudget = 0.3;
    std::vector<double> iterationEnds;  // training seconds at the end of each iteration
    const test::CommandOutcome outcome = test::runRenderArguments(
        plus(guided("timed.exr"),
             {"--guide-train-time", "0.3", "--guide-iteration-spp", "1", "--guide-train-spp",
              "100000", "--spp", "2", "--stats", file("timed.json")}),
        [&](RenderCommandIo& io) {
            io.onProgress = [&](const RenderProgress& progress) {
                if (!progress.training) return;
                EXPECT_EQ(progress.passesTotal, 100000);
                EXPECT_DOUBLE_EQ(progress.timeLimitSeconds, kBudget);
                iterationEnds.push_back(progress.elapsedSeconds);  // 1 spp: one per iteration
            };
        });
    ASSERT_EQ(outcome.status, kExitSuccess) << outcome.messages;
    const auto stats = readStats("timed.json");
    const int iterations = std::stoi(stats.at("guiding_training_iterations").text);
    EXPECT_GE(iterations, 1);
    EXPECT_LT(iterations, 100000);
    EXPECT_EQ(std::stoi(stats.at("guiding_training_spp").text), iterations);  // 1 spp each
    EXPECT_GE(number(stats, "guiding_training_seconds"), kBudget);
    EXPECT_DOUBLE_EQ(number(stats, "guiding_training_time_budget_seconds"), kBudget);
    EXPECT_EQ(stats.at("guiding_training_spp_budget").text, "100000");
    EXPECT_EQ(stats.at("guiding_training_end").text, "time");
    EXPECT_EQ(stats.at("spp").text, "2");
    EXPECT_EQ(stats.at("render_time_budget_seconds").kind, test::JsonMember::Kind::Null);
    // Every iteration but the last began (and ended) before the budget ran out.
    ASSERT_EQ(iterationEnds.size(), size_t(iterations));
    for (size_t i = 0; i + 1 < iterationEnds.size(); ++i) EXPECT_LT(iterationEnds[i], kBudget);
    const std::string summary = outcome.out;
    EXPECT_NE(summary.find("guiding: " + std::to_string(iterations) + " training spp in " +
                           std::to_string(iterations) + " iterations, "),
              std::string::npos)
        << summary;
    EXPECT_NE(summary.find(" s of a 0.30 s budget"), std::string::npos) << summary;
}

TEST_F(RenderTimeBudgetTest, TheExponentialSchemeTrainsToATimeBudgetToo) {
    // Its refits come at doubling sample counts, whenever the time stops it.
    const test::CommandOutcome outcome = test::runRenderArguments(
        plus(guided("exponential.exr"),
             {"--guide-train-time", "0.2", "--guide-scheme", "exponential", "--guide-iteration-spp",
              "1", "--spp", "1", "--stats", file("exponential.json")}));
    ASSERT_EQ(outcome.status, kExitSuccess) << outcome.messages;
    const auto stats = readStats("exponential.json");
    EXPECT_GE(std::stoi(stats.at("guiding_training_iterations").text), 1);
    EXPECT_GE(number(stats, "guiding_training_seconds"), 0.2);
    EXPECT_EQ(stats.at("guiding_training_end").text, "time");
    EXPECT_GE(std::stoi(stats.at("guiding_fitted_regions").text), 1);
}

TEST_F(RenderTimeBudgetTest, ATimeTrainedFieldIsTheFieldOfItsSppAndRecordsBoth) {
    // Train to a time budget only (no spp budget), save; the provenance records the passes it
    // ran as its spp budget, and training with that spp budget gives the same field bit for bit.
    const test::CommandOutcome timed = test::runRenderArguments(
        plus(guided("none.exr"), {"--guide-train-time", "0.2", "--guide-iteration-spp", "2",
                                  "--spp", "0", "--save-field", file("timed.pgf")}));
    ASSERT_EQ(timed.status, kExitSuccess) << timed.messages;
    std::string provenanceText;
    const std::vector<uint8_t> timedField =
        guiding::serializeField(guiding::loadField(file("timed.pgf"), 1, &provenanceText));
    const Provenance provenance = parseProvenance(provenanceText, "timed.pgf");
    const int passes = std::stoi(provenance.at("training_passes"));
    const int iterations = std::stoi(provenance.at("training_iterations"));
    EXPECT_GE(iterations, 1);
    EXPECT_EQ(passes, 2 * iterations);
    EXPECT_EQ(provenance.at("setting.guide_train_spp"), std::to_string(passes));
    EXPECT_EQ(provenance.at("training_time_budget"), "0.2");
    // The tool says how to render with it.
    EXPECT_NE(timed.out.find("--load-field " + file("timed.pgf") + " --guide-train-spp " +
                             std::to_string(passes)),
              std::string::npos)
        << timed.out;

    const std::string spp = std::to_string(passes);
    const test::CommandOutcome counted = test::runRenderArguments(
        plus(guided("none.exr"), {"--guide-train-spp", spp, "--guide-iteration-spp", "2", "--spp",
                                  "0", "--save-field", file("counted.pgf")}));
    ASSERT_EQ(counted.status, kExitSuccess) << counted.messages;
    std::string countedProvenance;
    EXPECT_EQ(timedField, guiding::serializeField(
                              guiding::loadField(file("counted.pgf"), 1, &countedProvenance)));
    EXPECT_EQ(countedProvenance.find("training_time_budget"), std::string::npos);

    // A render loading it passes that spp budget (any other is refused, naming it).
    const test::CommandOutcome loaded = test::runRenderArguments(
        plus(guided("loaded.exr"), {"--guide-iteration-spp", "2", "--guide-train-spp", spp,
                                    "--load-field", file("timed.pgf"), "--spp", "1"}));
    EXPECT_EQ(loaded.status, kExitSuccess) << loaded.messages;
    const test::CommandOutcome refused = test::runRenderArguments(
        plus(guided("refused.exr"),
             {"--guide-iteration-spp", "2", "--load-field", file("timed.pgf"), "--spp", "1"}));
    EXPECT_EQ(refused.status, kExitFailure);
    EXPECT_NE(refused.messages.find("guide_train_spp " + spp + " (this render: 32)"),
              std::string::npos)
        << refused.messages;
}

TEST_F(RenderTimeBudgetTest, ATotalTimeBudgetGivesTheRenderWhatTrainingLeft) {
    constexpr double kTotal = 0.6;
    const test::CommandOutcome outcome = test::runRenderArguments(
        plus(guided("total.exr"),
             {"--total-time", "0.6", "--guide-iteration-spp", "1", "--stats", file("total.json")}));
    ASSERT_EQ(outcome.status, kExitSuccess) << outcome.messages;
    const auto stats = readStats("total.json");
    const double training = number(stats, "guiding_training_seconds");
    const double trainingBudget = number(stats, "guiding_training_time_budget_seconds");
    const double renderBudget = number(stats, "render_time_budget_seconds");
    EXPECT_DOUBLE_EQ(number(stats, "total_time_budget_seconds"), kTotal);
    // Training: 0.3 of what was left of the total when it began, at least one iteration.
    EXPECT_GT(trainingBudget, 0.0);
    EXPECT_LE(trainingBudget, 0.3 * kTotal);
    EXPECT_GE(training, trainingBudget);
    EXPECT_GE(std::stoi(stats.at("guiding_training_iterations").text), 1);
    EXPECT_EQ(stats.at("guiding_training_spp_budget").kind, test::JsonMember::Kind::Null);
    EXPECT_EQ(stats.at("guiding_training_end").text, "time");
    // Rendering: the rest of the total, until the total is reached.
    EXPECT_LE(renderBudget,
              std::max(0.0, kTotal - number(stats, "setup_seconds") - training) + 1e-9);
    EXPECT_GE(number(stats, "render_seconds"), renderBudget);
    EXPECT_GE(number(stats, "wall_seconds"), kTotal);
    EXPECT_GE(std::stoi(stats.at("spp").text), 1);
    EXPECT_NE(outcome.out.find("render: total time "), std::string::npos) << outcome.out;
    EXPECT_NE(outcome.out.find(" of a 0.60 s budget: "), std::string::npos) << outcome.out;

    // --spp caps the render passes (here long before the time is up, on any machine that
    // renders 16x16 pixels twice in the budget; asserted only as an upper bound).
    const test::CommandOutcome capped = test::runRenderArguments(
        plus(guided("capped.exr"), {"--total-time", "0.3", "--spp", "2", "--guide-iteration-spp",
                                    "1", "--stats", file("capped.json")}));
    ASSERT_EQ(capped.status, kExitSuccess) << capped.messages;
    const int spp = std::stoi(readStats("capped.json").at("spp").text);
    EXPECT_GE(spp, 1);
    EXPECT_LE(spp, 2);
}

TEST_F(RenderTimeBudgetTest, WithoutGuidingTheWholeTotalRenders) {
    const test::CommandOutcome outcome = test::runRenderArguments(
        {"--res", "16x16", "--threads", "2", "--max-depth", "4", "--backend", "cpu", "--total-time",
         "0.2", "--out", file("plain.exr"), "--stats", file("plain.json")});
    ASSERT_EQ(outcome.status, kExitSuccess) << outcome.messages;
    const auto stats = readStats("plain.json");
    EXPECT_EQ(stats.at("guiding").text, "false");
    EXPECT_GE(number(stats, "wall_seconds"), 0.2);
    EXPECT_LE(number(stats, "render_time_budget_seconds"), 0.2);
    EXPECT_GE(number(stats, "render_seconds"), number(stats, "render_time_budget_seconds"));
}

}  // namespace
}  // namespace pg
