// Render progress on stderr. On a terminal: one line redrawn in place ("[#####.....]  50%
// 32/64 spp  1.2 s  ETA 1.2 s"; "training 8/32 spp" while a guiding field is trained; against
// a time budget "1.2 s / 2.4 s"). Otherwise (a pipe, a log file, CI): a plain line at each
// quarter of the work once the render has run for a second, so logs stay short. The formatting is
// pure and tested; only ProgressBar touches the stream.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

#include "host/render_options.h"

namespace pg {

// Non-terminal progress lines start only after this much render time.
constexpr double kPlainLinesAfterSeconds = 1.0;

// Fraction of the render done, in [0, 1]: the larger of passes / target passes and elapsed /
// time limit (whichever limit is set; a render with both stops at the first). 0 when neither
// limit is known.
double progressFraction(const RenderProgress& progress);

// Seconds left, extrapolated from the time spent so far: elapsed * (1 - f) / f. Negative when
// unknown (nothing done yet).
double estimateRemainingSeconds(const RenderProgress& progress);

// "12.3 s", "4 min 05 s", "1 h 02 min": short human durations for the progress line.
std::string formatDuration(double seconds);

// The terminal line: a bar of `barWidth` cells, percentage, passes, elapsed time (and the time
// limit, when there is one: "1.2 s / 3.0 s"), ETA.
std::string formatProgressBar(const RenderProgress& progress, int barWidth);

// The plain (non-terminal) line: "render: 16/64 spp (25%), 1.2 s elapsed, ETA 3.6 s"; with a
// time limit "render: training 12 spp (40%), 1.2 s of 3.0 s elapsed, ETA 1.8 s".
std::string formatProgressLine(const RenderProgress& progress);

class ProgressBar {
public:
    // `stream`: where to draw (stderr in the tool). `interactive`: redraw one line in place
    // (true when the stream is a terminal, see isTerminal()).
    ProgressBar(std::FILE* stream, bool interactive);
    ~ProgressBar();

    // Called after every completed pass; redraws at most ~10 times a second on a terminal and
    // otherwise prints a plain line when a new quarter of the work is reached (only once
    // kPlainLinesAfterSeconds have elapsed).
    void update(const RenderProgress& progress);

    // Ends the bar (draws the last state and a newline on a terminal). Idempotent.
    void finish();

    // True when `stream` is an interactive terminal (isatty).
    static bool isTerminal(std::FILE* stream);

private:
    std::FILE* stream_;
    bool interactive_;
    bool drewSomething_ = false;
    bool finished_ = false;
    int lastQuarterPrinted_ = 0;
    RenderProgress last_;
    std::chrono::steady_clock::time_point lastDraw_{};
};

}  // namespace pg
