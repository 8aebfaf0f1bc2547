#include "host/progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pg {

double progressFraction(const RenderProgress& progress) {
    double fraction = 0.0;
    if (progress.passesTotal > 0) {
        fraction = std::max(fraction, double(progress.passesDone) / double(progress.passesTotal));
    }
    if (progress.timeLimitSeconds > 0.0) {
        fraction = std::max(fraction, progress.elapsedSeconds / progress.timeLimitSeconds);
    }
    return std::clamp(fraction, 0.0, 1.0);
}

double estimateRemainingSeconds(const RenderProgress& progress) {
    double fraction = progressFraction(progress);
    if (fraction <= 0.0 || !(progress.elapsedSeconds >= 0.0)) return -1.0;
    return progress.elapsedSeconds * (1.0 - fraction) / fraction;
}

std::string formatDuration(double seconds) {
    if (!std::isfinite(seconds) || seconds < 0.0) return "?";
    char text[64];
    if (seconds < 60.0) {
        std::snprintf(text, sizeof text, "%.1f s", seconds);
    } else if (seconds < 3600.0) {
        long whole = std::lround(seconds);
        std::snprintf(text, sizeof text, "%ld min %02ld s", whole / 60, whole % 60);
    } else {
        long minutes = std::lround(seconds / 60.0);
        std::snprintf(text, sizeof text, "%ld h %02ld min", minutes / 60, minutes % 60);
    }
    return text;
}

namespace {

std::string formatPasses(const RenderProgress& progress) {
    const std::string phase = progress.training ? "training " : "";
    if (progress.passesTotal > 0) {
        return phase + std::to_string(progress.passesDone) + "/" +
               std::to_string(progress.passesTotal) + " spp";
    }
    return phase + std::to_string(progress.passesDone) + " spp";
}

// "1.2 s", or against a time limit "1.2 s / 3.0 s" (`separator` " / " or " of ").
std::string formatElapsed(const RenderProgress& progress, const char* separator) {
    std::string text = formatDuration(progress.elapsedSeconds);
    if (progress.timeLimitSeconds > 0.0)
        text += separator + formatDuration(progress.timeLimitSeconds);
    return text;
}

}  // namespace

std::string formatProgressBar(const RenderProgress& progress, int barWidth) {
    barWidth = std::max(barWidth, 1);
    double fraction = progressFraction(progress);
    int filled = std::clamp(int(std::floor(fraction * barWidth)), 0, barWidth);
    std::string line;
    line.reserve(size_t(barWidth) + 64);
    line.push_back('[');
    line.append(size_t(filled), '#');
    line.append(size_t(barWidth - filled), '.');
    line.append("] ");
    char percent[16];
    std::snprintf(percent, sizeof percent, "%3d%%", int(std::floor(fraction * 100.0)));
    line += percent;
    line += "  " + formatPasses(progress);
    line += "  " + formatElapsed(progress, " / ");
    double remaining = estimateRemainingSeconds(progress);
    line += "  ETA " + formatDuration(remaining);
    return line;
}

std::string formatProgressLine(const RenderProgress& progress) {
    double fraction = progressFraction(progress);
    std::string line = "render: " + formatPasses(progress) + " (" +
                       std::to_string(int(std::floor(fraction * 100.0))) + "%), " +
                       formatElapsed(progress, " of ") + " elapsed";
    double remaining = estimateRemainingSeconds(progress);
    if (remaining >= 0.0 && fraction < 1.0) line += ", ETA " + formatDuration(remaining);
    return line;
}

ProgressBar::ProgressBar(std::FILE* stream, bool interactive)
    : stream_(stream), interactive_(interactive) {}

ProgressBar::~ProgressBar() { finish(); }

bool ProgressBar::isTerminal(std::FILE* stream) {
    return stream != nullptr && isatty(fileno(stream)) == 1;
}

void ProgressBar::update(const RenderProgress& progress) {
    if (finished_ || stream_ == nullptr) return;
    // Training (guiding) and rendering are two phases, each counted from 0 to 100%.
    if (progress.training != last_.training) lastQuarterPrinted_ = 0;
    last_ = progress;
    if (interactive_) {
        auto now = std::chrono::steady_clock::now();
        bool complete = progressFraction(progress) >= 1.0;
        if (drewSomething_ && !complete && now - lastDraw_ < std::chrono::milliseconds(100)) {
            return;
        }
        lastDraw_ = now;
        // \r returns to the line start; \033[K clears what a longer previous line left.
        std::fprintf(stream_, "\r%s\033[K", formatProgressBar(progress, 30).c_str());
        std::fflush(stream_);
        drewSomething_ = true;
        return;
    }
    // Plain lines only for renders long enough that someone may be waiting on them.
    if (progress.elapsedSeconds < kPlainLinesAfterSeconds) return;
    int quarter = int(std::floor(progressFraction(progress) * 4.0));
    if (quarter > lastQuarterPrinted_ && quarter < 4) {
        lastQuarterPrinted_ = quarter;
        std::fprintf(stream_, "%s\n", formatProgressLine(progress).c_str());
        std::fflush(stream_);
    }
}

void ProgressBar::finish() {
    if (finished_ || stream_ == nullptr) return;
    finished_ = true;
    if (interactive_ && drewSomething_) {
        std::fprintf(stream_, "\r%s\033[K\n", formatProgressBar(last_, 30).c_str());
        std::fflush(stream_);
    }
}

}  // namespace pg
