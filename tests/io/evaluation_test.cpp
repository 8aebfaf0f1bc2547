// The evaluation program (tools/pg_evaluate.cpp, tools/evaluation_records.h): its results file
// (CSV round trip with quoting, an interrupted last line dropped, a malformed line refused with
// its line number), the summaries and the Pareto front, and the program end to end on one tiny
// configuration: rows written, a second run skips them and reads the reference from the cache,
// a run cut off mid-line is redone.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "io_test_files.h"
#include "tools/evaluation_records.h"

namespace pg::tools {
namespace {

RunRecord sampleRecord(const std::string& configuration, int seed, double relMse) {
    RunRecord r;
    r.scene = "scenes/a, \"quoted\".xml";
    r.fingerprint = "0123456789abcdef";
    r.width = 32;
    r.height = 24;
    r.configuration = configuration;
    r.mode = "time";
    r.budget = 2.5;
    r.seed = seed;
    r.trainingSpp = 12;
    r.renderSpp = 40;
    r.trainingSeconds = 0.75;
    r.renderSeconds = 1.75;
    r.totalSeconds = 2.5;
    r.averagePathLength = 3.25;
    r.averageLobes = 7.5;
    r.regions = 9;
    r.fieldBytes = 4096;
    r.sampleBytes = 8192;
    r.relMse = relMse;
    r.referenceNoise = 0.001;
    return r;
}

class EvaluationRecordsTest : public io_test::TempDirTest {};

TEST_F(EvaluationRecordsTest, ResultsFileRoundTripsWithQuotedFields) {
    const RunRecord a = sampleRecord("guided (defaults)", 0, 0.125);
    const RunRecord b = sampleRecord("split, \"odd\" name", 1, 0.25);
    const std::string file = writeFile("results.csv", std::string(runRecordHeader()) + "\n" +
                                                          runRecordLine(a) + "\n" +
                                                          runRecordLine(b) + "\n");
    bool dropped = true;
    const std::vector<RunRecord> records = readRunRecords(file, &dropped);
    EXPECT_FALSE(dropped);
    ASSERT_EQ(records.size(), 2u);
    EXPECT_EQ(records[0].scene, a.scene);
    EXPECT_EQ(records[1].configuration, b.configuration);
    EXPECT_EQ(records[0].key(), a.key());
    EXPECT_EQ(records[1].key(), b.key());
    EXPECT_NE(records[0].key(), records[1].key());
    EXPECT_DOUBLE_EQ(records[1].relMse, 0.25);
    EXPECT_DOUBLE_EQ(records[0].sampleBytes, 8192);
    EXPECT_TRUE(readRunRecords(path("missing.csv")).empty());
}

TEST_F(EvaluationRecordsTest, InterruptedLastLineIsDroppedAndMalformedLinesAreRefused) {
    const std::string good = runRecordLine(sampleRecord("unguided", 0, 0.5));
    std::string cut = runRecordLine(sampleRecord("unguided", 1, 0.5));
    cut.resize(cut.size() / 2);
    bool dropped = false;
    const std::string interrupted = writeFile(
        "interrupted.csv", std::string(runRecordHeader()) + "\n" + good + "\n" + cut);
    EXPECT_EQ(readRunRecords(interrupted, &dropped).size(), 1u);
    EXPECT_TRUE(dropped);

    const std::string broken = writeFile(
        "broken.csv", std::string(runRecordHeader()) + "\n" + cut + "\n" + good + "\n");
    try {
        readRunRecords(broken);
        FAIL() << "a malformed line in the middle was accepted";
    } catch (const std::runtime_error& error) {
        EXPECT_NE(std::string(error.what()).find("broken.csv:2:"), std::string::npos)
            << error.what();
    }
    const std::string foreign = writeFile("foreign.csv", "a,b,c\n1,2,3\n");
    EXPECT_THROW(readRunRecords(foreign), std::runtime_error);
}

TEST(EvaluationSummaries, MeansAndStandardErrorsOverSeeds) {
    const std::vector<RunRecord> records = {sampleRecord("x", 0, 1.0), sampleRecord("x", 1, 3.0),
                                            sampleRecord("y", 0, 2.0)};
    const std::vector<RunSummary> summaries = summarizeRuns(records);
    ASSERT_EQ(summaries.size(), 2u);
    EXPECT_EQ(summaries[0].configuration, "x");
    EXPECT_EQ(summaries[0].seeds, 2);
    EXPECT_DOUBLE_EQ(summaries[0].relMse, 2.0);
    // Sample standard deviation sqrt(2), over sqrt(2) seeds: 1.
    EXPECT_DOUBLE_EQ(summaries[0].relMseStandardError, 1.0);
    EXPECT_EQ(summaries[1].seeds, 1);
    EXPECT_DOUBLE_EQ(summaries[1].relMseStandardError, 0.0);
    // Efficiency 1 / (relMSE * time): x averages relMSE 2.0 at 2.5 s.
    EXPECT_DOUBLE_EQ(efficiency(summaries[0]), 1.0 / (2.0 * 2.5));
}

TEST(EvaluationSummaries, ParetoFrontKeepsTheUndominatedPointsInTimeOrder) {
    //                 0    1    2    3    4    5
    const std::vector<double> time = {1.0, 2.0, 2.0, 3.0, 0.5, 4.0};
    const std::vector<double> error = {0.5, 0.4, 0.6, 0.45, 0.9, 0.1};
    // 2 is beaten by 1 (same time, lower error), 3 by 1 (faster and lower).
    EXPECT_EQ(paretoFront(time, error), (std::vector<size_t>{4, 0, 1, 5}));
    EXPECT_TRUE(paretoFront({}, {}).empty());
}

TEST(EvaluationSummaries, TradePlotIsAnSvgWithEveryConfiguration) {
    std::vector<RunSummary> runs(3);
    runs[0].configuration = "unguided";
    runs[1].configuration = "guided <defaults>";
    runs[2].configuration = "guided <defaults>";
    const double times[] = {1.0, 1.0, 4.0}, errors[] = {0.5, 0.2, 0.05};
    for (int i = 0; i < 3; ++i) {
        runs[i].totalSeconds = times[i];
        runs[i].relMse = errors[i];
    }
    const std::string svg = tradeSvg("scene & test", runs);
    EXPECT_EQ(svg.rfind("<svg", 0), 0u);
    EXPECT_NE(svg.find("</svg>"), std::string::npos);
    EXPECT_NE(svg.find("guided &lt;defaults&gt;"), std::string::npos);
    EXPECT_NE(svg.find("scene &amp; test"), std::string::npos);
    EXPECT_NE(svg.find("Pareto front"), std::string::npos);
}

// The program end to end, at a size CI affords (16x16, 2 render spp, 0.1 s budgets).
class EvaluationProgramTest : public io_test::TempDirTest {
protected:
    int run(const std::string& arguments, std::string* output) {
        const std::string tool = std::string(PG_BINARY_DIR) + "/pg_evaluate";
        const std::string log = path("evaluate.log");
        const int status =
            std::system((tool + " --out " + path("out") + " " + arguments + " > " + log + " 2>&1").c_str());
        std::ifstream file(log);
        *output = std::string(std::istreambuf_iterator<char>(file), {});
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
};

TEST_F(EvaluationProgramTest, RunsResumesAndCachesItsReference) {
    const std::string arguments =
        "--width 16 --spp 2 --time 0.1 --ref-spp 8 --seeds 1 --threads 1 "
        "--configs 'unguided,guided (defaults)' builtin";
    std::string output;
    ASSERT_EQ(run(arguments, &output), 0) << output;
    EXPECT_NE(output.find("4 runs to do, 0 already"), std::string::npos) << output;
    EXPECT_NE(output.find("reference of builtin rendered"), std::string::npos) << output;
    const std::string results = path("out/results.csv");
    std::vector<RunRecord> records = readRunRecords(results);
    ASSERT_EQ(records.size(), 4u);
    for (const RunRecord& r : records) {
        EXPECT_EQ(r.width, 16);
        EXPECT_TRUE(std::isfinite(r.relMse) && r.relMse > 0.0) << r.configuration;
        EXPECT_GT(r.referenceNoise, 0.0);
        if (r.configuration == "unguided") {
            EXPECT_EQ(r.trainingSpp, 0);
        } else {
            EXPECT_GT(r.trainingSpp, 0);
            EXPECT_GT(r.sampleBytes, 0.0);
            EXPECT_GT(r.fieldBytes, 0.0);
        }
        if (r.mode == "spp") {
            EXPECT_EQ(r.renderSpp, 2);
        }
    }
    std::ifstream report(path("out/results.md"));
    const std::string markdown(std::istreambuf_iterator<char>(report), {});
    EXPECT_NE(markdown.find("| guided (defaults) | "), std::string::npos) << markdown;
    EXPECT_NE(markdown.find("equal time: 0.1 s"), std::string::npos) << markdown;
    EXPECT_NE(markdown.find("Pareto front"), std::string::npos) << markdown;  // equal spp
    EXPECT_NE(markdown.find("Lowest relMSE at this time: "), std::string::npos) << markdown;
    EXPECT_NE(markdown.find("(1 seed)"), std::string::npos) << markdown;
    EXPECT_TRUE(std::filesystem::exists(path("out/trade-builtin.svg")));

    // Everything is done: nothing runs again, the reference comes from the cache.
    ASSERT_EQ(run(arguments, &output), 0) << output;
    EXPECT_NE(output.find("0 runs to do, 4 already"), std::string::npos) << output;

    // A run cut off while writing its row: that row is dropped and rendered again; a new seed
    // adds its runs and reads the reference from the cache.
    {
        std::ifstream in(results);
        std::string text(std::istreambuf_iterator<char>(in), {});
        in.close();
        text.resize(text.size() - 10);
        std::ofstream out(results, std::ios::trunc);
        out << text;
    }
    ASSERT_EQ(run(arguments + " --seeds 2", &output), 0) << output;
    EXPECT_NE(output.find("incomplete"), std::string::npos) << output;
    EXPECT_NE(output.find("5 runs to do, 3 already"), std::string::npos) << output;
    EXPECT_NE(output.find("reference of builtin read from the cache"), std::string::npos)
        << output;
    EXPECT_EQ(readRunRecords(results).size(), 8u);
}

TEST_F(EvaluationProgramTest, GuidedReferenceIsCachedUnderItsOwnName) {
    std::string output;
    ASSERT_EQ(run("--width 16 --modes spp --spp 2 --ref-spp 8 --ref-guided --seeds 1 "
                  "--threads 1 --configs unguided builtin",
                  &output),
              0)
        << output;
    bool guidedReference = false;
    for (const auto& entry : std::filesystem::directory_iterator(path("out/references")))
        guidedReference = guidedReference ||
                          entry.path().filename().string().find("-8spp-guided.exr") !=
                              std::string::npos;
    EXPECT_TRUE(guidedReference) << output;
    ASSERT_EQ(readRunRecords(path("out/results.csv")).size(), 1u);
}

TEST_F(EvaluationProgramTest, RefusesUnknownNamesAndBadBudgets) {
    std::string output;
    EXPECT_EQ(run("--configs 'no such thing' builtin", &output), 1);
    EXPECT_NE(output.find("'no such thing' is not in the set 'knobs'"), std::string::npos)
        << output;
    EXPECT_EQ(run("--set nonsense builtin", &output), 1);
    EXPECT_NE(output.find("unknown set 'nonsense'"), std::string::npos) << output;
    EXPECT_EQ(run("--spp 2.5 builtin", &output), 1);
    EXPECT_NE(output.find("--spp expects an integer"), std::string::npos) << output;
    EXPECT_EQ(run("--time -1 builtin", &output), 1);
    EXPECT_EQ(run("--modes fast builtin", &output), 1);
    EXPECT_NE(output.find("unknown mode 'fast'"), std::string::npos) << output;
    EXPECT_EQ(run("missing-scene.xml", &output), 1);
    EXPECT_NE(output.find("missing-scene.xml"), std::string::npos) << output;
}

}  // namespace
}  // namespace pg::tools
