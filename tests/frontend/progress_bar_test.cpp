// Progress fraction, ETA and the two progress formats (terminal bar and plain lines).
#include "host/progress_bar.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace pg {
namespace {

RenderProgress progressOf(int done, int total, double elapsed, double timeLimit = 0.0) {
    RenderProgress progress;
    progress.passesDone = done;
    progress.passesTotal = total;
    progress.elapsedSeconds = elapsed;
    progress.timeLimitSeconds = timeLimit;
    return progress;
}

TEST(ProgressBar, FractionUsesWhicheverLimitIsCloser) {
    EXPECT_DOUBLE_EQ(progressFraction(progressOf(16, 64, 1.0)), 0.25);
    EXPECT_DOUBLE_EQ(progressFraction(progressOf(3, 0, 2.0, 8.0)), 0.25);
    EXPECT_DOUBLE_EQ(progressFraction(progressOf(48, 64, 2.0, 8.0)), 0.75);
    EXPECT_DOUBLE_EQ(progressFraction(progressOf(8, 64, 6.0, 8.0)), 0.75);
    EXPECT_DOUBLE_EQ(progressFraction(progressOf(5, 0, 9.0, 8.0)), 1.0);  // clamped
    EXPECT_DOUBLE_EQ(progressFraction(progressOf(5, 0, 1.0)), 0.0);       // no limit known
}

TEST(ProgressBar, EtaExtrapolatesLinearly) {
    EXPECT_DOUBLE_EQ(estimateRemainingSeconds(progressOf(16, 64, 2.0)), 6.0);
    EXPECT_DOUBLE_EQ(estimateRemainingSeconds(progressOf(64, 64, 5.0)), 0.0);
    EXPECT_LT(estimateRemainingSeconds(progressOf(0, 64, 0.0)), 0.0);  // unknown
}

TEST(ProgressBar, Durations) {
    EXPECT_EQ(formatDuration(0.04), "0.0 s");
    EXPECT_EQ(formatDuration(12.34), "12.3 s");
    EXPECT_EQ(formatDuration(245.0), "4 min 05 s");
    EXPECT_EQ(formatDuration(3720.0), "1 h 02 min");
    EXPECT_EQ(formatDuration(-1.0), "?");
}

TEST(ProgressBar, TerminalBar) {
    std::string bar = formatProgressBar(progressOf(32, 64, 1.5), 10);
    EXPECT_EQ(bar, "[#####.....]  50%  32/64 spp  1.5 s  ETA 1.5 s");
    EXPECT_EQ(formatProgressBar(progressOf(0, 64, 0.0), 4), "[....]   0%  0/64 spp  0.0 s  ETA ?");
    EXPECT_EQ(formatProgressBar(progressOf(64, 64, 3.0), 4),
              "[####] 100%  64/64 spp  3.0 s  ETA 0.0 s");
}

TEST(ProgressBar, PlainLine) {
    EXPECT_EQ(formatProgressLine(progressOf(16, 64, 1.2)),
              "render: 16/64 spp (25%), 1.2 s elapsed, ETA 3.6 s");
    EXPECT_EQ(formatProgressLine(progressOf(7, 0, 5.0, 10.0)),
              "render: 7 spp (50%), 5.0 s of 10.0 s elapsed, ETA 5.0 s");
}

// Training to a time budget (render --guide-train-time): elapsed against the budget, and the
// ETA from the time, also when the spp budget is unbounded (passesTotal 0) or far away.
TEST(ProgressBar, TrainingAgainstATimeBudget) {
    RenderProgress progress = progressOf(12, 0, 1.5, 3.0);
    progress.training = true;
    EXPECT_EQ(formatProgressLine(progress),
              "render: training 12 spp (50%), 1.5 s of 3.0 s elapsed, ETA 1.5 s");
    EXPECT_EQ(formatProgressBar(progress, 10),
              "[#####.....]  50%  training 12 spp  1.5 s / 3.0 s  ETA 1.5 s");
    progress.passesTotal = 100000;  // an spp cap the time runs out long before
    EXPECT_EQ(formatProgressBar(progress, 10),
              "[#####.....]  50%  training 12/100000 spp  1.5 s / 3.0 s  ETA 1.5 s");
}

// A non-terminal stream gets one plain line per quarter reached (25, 50, 75%), no control
// characters, once the render has run for a second; a terminal gets redraws with \r and a
// final newline.
TEST(ProgressBar, WritesQuarterLinesToANonTerminal) {
    std::FILE* file = std::tmpfile();
    ASSERT_NE(file, nullptr);
    EXPECT_FALSE(ProgressBar::isTerminal(file));
    {
        ProgressBar bar(file, false);
        for (int pass = 1; pass <= 64; ++pass) bar.update(progressOf(pass, 64, 0.1 * pass));
        bar.finish();
    }
    std::rewind(file);
    std::string text;
    char buffer[256];
    while (std::fgets(buffer, sizeof buffer, file)) text += buffer;
    std::fclose(file);
    EXPECT_EQ(text,
              "render: 16/64 spp (25%), 1.6 s elapsed, ETA 4.8 s\n"
              "render: 32/64 spp (50%), 3.2 s elapsed, ETA 3.2 s\n"
              "render: 48/64 spp (75%), 4.8 s elapsed, ETA 1.6 s\n");
}

TEST(ProgressBar, ShortRendersPrintNoPlainLines) {
    std::FILE* file = std::tmpfile();
    ASSERT_NE(file, nullptr);
    {
        ProgressBar bar(file, false);
        for (int pass = 1; pass <= 8; ++pass) bar.update(progressOf(pass, 8, 0.01 * pass));
    }
    EXPECT_EQ(std::ftell(file), 0L);
    std::fclose(file);
}

TEST(ProgressBar, RedrawsInPlaceOnATerminal) {
    std::FILE* file = std::tmpfile();
    ASSERT_NE(file, nullptr);
    {
        ProgressBar bar(file, true);
        bar.update(progressOf(1, 2, 0.5));
        bar.update(progressOf(2, 2, 1.0));  // completion is always drawn
    }                                       // the destructor finishes the line
    std::rewind(file);
    std::string text;
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, file)) text += buffer;
    std::fclose(file);
    EXPECT_EQ(text.front(), '\r');
    EXPECT_EQ(text.back(), '\n');
    EXPECT_NE(text.find("2/2 spp"), std::string::npos);
    EXPECT_NE(text.find("\033[K"), std::string::npos);
}

}  // namespace
}  // namespace pg
