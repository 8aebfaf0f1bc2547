// The records of the evaluation program (pg_evaluate): one row per finished render (scene,
// configuration, budget, seed), kept in a CSV file that an interrupted run reads back to skip
// what it finished; the summaries drawn from them (per-configuration means, speed-ups, the
// Pareto front of error against time) and the SVG plot of that trade. Header-only (tools/*.cpp
// are one executable each; tests/io/evaluation_records_test.cpp tests it).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace pg::tools {

// What one render measured. The key (scene fingerprint, size, configuration, mode, budget,
// seed) identifies a run; the rest are its results.
struct RunRecord {
    // --- key
    std::string scene;          // the scene's path as given (or "builtin")
    std::string fingerprint;    // sceneFingerprint: a changed scene file is a different scene
    int width = 0, height = 0;
    std::string configuration;  // guiding_configurations.h name
    std::string mode;           // "spp" (budget = render spp) or "time" (budget = seconds)
    double budget = 0.0;
    int seed = 0;
    // --- results
    int trainingSpp = 0, renderSpp = 0;
    double trainingSeconds = 0.0, renderSeconds = 0.0, totalSeconds = 0.0;
    double averagePathLength = 0.0, averageLobes = 0.0;
    double regions = 0.0;
    double fieldBytes = 0.0, sampleBytes = 0.0;
    double relMse = 0.0;
    double referenceNoise = 0.0;  // the reference's own relMSE, estimated (see pg_evaluate)

    std::string key() const {
        std::ostringstream text;
        text.precision(17);
        text << fingerprint << '|' << width << 'x' << height << '|' << configuration << '|'
             << mode << '|' << budget << '|' << seed;
        return text.str();
    }
};

inline const char* runRecordHeader() {
    return "scene,fingerprint,width,height,configuration,mode,budget,seed,training_spp,"
           "render_spp,training_s,render_s,total_s,avg_path_length,avg_lobes,regions,"
           "field_bytes,sample_bytes,relmse,reference_noise";
}

// A CSV field: quoted when it holds a comma, a quote or a line break (quotes doubled).
inline std::string csvField(const std::string& text) {
    if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
    std::string quoted = "\"";
    for (char c : text) {
        if (c == '"') quoted += '"';
        quoted += c;
    }
    return quoted + "\"";
}

inline std::string formatNumber(double value) {
    char text[64];
    std::snprintf(text, sizeof text, "%.9g", value);
    return text;
}

inline std::string runRecordLine(const RunRecord& r) {
    std::ostringstream line;
    line << csvField(r.scene) << ',' << csvField(r.fingerprint) << ',' << r.width << ','
         << r.height << ',' << csvField(r.configuration) << ',' << csvField(r.mode) << ','
         << formatNumber(r.budget) << ',' << r.seed << ',' << r.trainingSpp << ','
         << r.renderSpp << ',' << formatNumber(r.trainingSeconds) << ','
         << formatNumber(r.renderSeconds) << ',' << formatNumber(r.totalSeconds) << ','
         << formatNumber(r.averagePathLength) << ',' << formatNumber(r.averageLobes) << ','
         << formatNumber(r.regions) << ',' << formatNumber(r.fieldBytes) << ','
         << formatNumber(r.sampleBytes) << ',' << formatNumber(r.relMse) << ','
         << formatNumber(r.referenceNoise);
    return line.str();
}

// Splits one CSV line (RFC 4180 quoting, no line breaks inside fields).
inline std::vector<std::string> splitCsvLine(const std::string& line) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
                fields.back() += '"';
                ++i;
            } else if (c == '"') {
                quoted = false;
            } else {
                fields.back() += c;
            }
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            fields.emplace_back();
        } else if (c != '\r') {
            fields.back() += c;
        }
    }
    return fields;
}

// Reads the records of a results file; a missing file is no records. Throws
// std::runtime_error naming the file and line for a malformed line. A run killed while writing
// leaves at most a last line without its line break: that one is dropped (*droppedLastLine).
inline std::vector<RunRecord> readRunRecords(const std::string& path,
                                             bool* droppedLastLine = nullptr) {
    if (droppedLastLine) *droppedLastLine = false;
    std::vector<RunRecord> records;
    std::ifstream file(path, std::ios::binary);
    if (!file) return records;
    const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    const bool endsWithNewline = text.empty() || text.back() == '\n';
    std::vector<std::string> lines;
    std::istringstream stream(text);
    for (std::string line; std::getline(stream, line);) lines.push_back(line);
    if (lines.empty()) return records;
    if (lines.front() != runRecordHeader())
        throw std::runtime_error(path + ":1: not a pg_evaluate results file (header differs)");
    for (size_t n = 1; n < lines.size(); ++n) {
        if (lines[n].empty()) continue;
        // Every record is written with its line break: a last line without one was cut off
        // (its numbers may still parse, shortened), so it is not trusted.
        if (n + 1 == lines.size() && !endsWithNewline) {
            if (droppedLastLine) *droppedLastLine = true;
            break;
        }
        const std::vector<std::string> f = splitCsvLine(lines[n]);
        try {
            if (f.size() != 20) throw std::invalid_argument("expected 20 fields");
            RunRecord r;
            r.scene = f[0];
            r.fingerprint = f[1];
            r.width = std::stoi(f[2]);
            r.height = std::stoi(f[3]);
            r.configuration = f[4];
            r.mode = f[5];
            r.budget = std::stod(f[6]);
            r.seed = std::stoi(f[7]);
            r.trainingSpp = std::stoi(f[8]);
            r.renderSpp = std::stoi(f[9]);
            r.trainingSeconds = std::stod(f[10]);
            r.renderSeconds = std::stod(f[11]);
            r.totalSeconds = std::stod(f[12]);
            r.averagePathLength = std::stod(f[13]);
            r.averageLobes = std::stod(f[14]);
            r.regions = std::stod(f[15]);
            r.fieldBytes = std::stod(f[16]);
            r.sampleBytes = std::stod(f[17]);
            r.relMse = std::stod(f[18]);
            r.referenceNoise = std::stod(f[19]);
            records.push_back(r);
        } catch (const std::exception& error) {
            throw std::runtime_error(path + ":" + std::to_string(n + 1) + ": malformed record (" +
                                     error.what() + "): " + lines[n]);
        }
    }
    return records;
}

// Means over the seeds of one (scene, size, configuration, mode, budget).
struct RunSummary {
    std::string scene, fingerprint, configuration, mode;
    int width = 0, height = 0;
    double budget = 0.0;
    int seeds = 0;
    double trainingSpp = 0, renderSpp = 0, trainingSeconds = 0, renderSeconds = 0,
           totalSeconds = 0, averagePathLength = 0, averageLobes = 0, regions = 0,
           fieldBytes = 0, sampleBytes = 0, relMse = 0, referenceNoise = 0;
    double relMseStandardError = 0;  // of the mean over seeds (0 with one seed)
};

inline std::vector<RunSummary> summarizeRuns(const std::vector<RunRecord>& records) {
    std::vector<RunSummary> summaries;
    std::map<std::string, size_t> index;
    std::vector<std::vector<double>> errors;
    for (const RunRecord& r : records) {
        RunRecord keyOnly = r;
        keyOnly.seed = 0;
        const std::string key = keyOnly.key();
        auto [slot, inserted] = index.try_emplace(key, summaries.size());
        if (inserted) {
            RunSummary s;
            s.scene = r.scene;
            s.fingerprint = r.fingerprint;
            s.configuration = r.configuration;
            s.mode = r.mode;
            s.width = r.width;
            s.height = r.height;
            s.budget = r.budget;
            summaries.push_back(s);
            errors.emplace_back();
        }
        RunSummary& s = summaries[slot->second];
        ++s.seeds;
        s.trainingSpp += r.trainingSpp;
        s.renderSpp += r.renderSpp;
        s.trainingSeconds += r.trainingSeconds;
        s.renderSeconds += r.renderSeconds;
        s.totalSeconds += r.totalSeconds;
        s.averagePathLength += r.averagePathLength;
        s.averageLobes += r.averageLobes;
        s.regions += r.regions;
        s.fieldBytes += r.fieldBytes;
        s.sampleBytes += r.sampleBytes;
        s.relMse += r.relMse;
        s.referenceNoise = std::max(s.referenceNoise, r.referenceNoise);
        errors[slot->second].push_back(r.relMse);
    }
    for (size_t i = 0; i < summaries.size(); ++i) {
        RunSummary& s = summaries[i];
        const double n = s.seeds;
        for (double* value : {&s.trainingSpp, &s.renderSpp, &s.trainingSeconds, &s.renderSeconds,
                              &s.totalSeconds, &s.averagePathLength, &s.averageLobes,
                              &s.regions, &s.fieldBytes, &s.sampleBytes, &s.relMse})
            *value /= n;
        if (s.seeds > 1) {
            double squares = 0.0;
            for (double e : errors[i]) squares += (e - s.relMse) * (e - s.relMse);
            s.relMseStandardError = std::sqrt(squares / (n - 1.0) / n);
        }
    }
    return summaries;
}

// Work-normalised efficiency 1 / (relMSE * time): a speed-up of A over B is
// efficiency(A) / efficiency(B) (the factor by which B would need more time for A's error,
// for estimators whose error falls as 1/time).
inline double efficiency(const RunSummary& s) {
    const double work = s.relMse * s.totalSeconds;
    return work > 0.0 ? 1.0 / work : 0.0;
}

// Indices of the points (time, error) that no other point beats in both (lower or equal time
// and error, one of them strictly lower): the Pareto front, ordered by time.
inline std::vector<size_t> paretoFront(const std::vector<double>& time,
                                       const std::vector<double>& error) {
    std::vector<size_t> order(time.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return time[a] != time[b] ? time[a] < time[b] : error[a] < error[b];
    });
    std::vector<size_t> front;
    double best = INFINITY;
    for (size_t i : order) {
        if (!(error[i] < best)) continue;  // dominated by a faster (or as fast) point
        front.push_back(i);
        best = error[i];
    }
    return front;
}

// The trade as an SVG image: relMSE against total time, log-log, one polyline per
// configuration (its budgets in time order), the Pareto front's points ringed and listed.
inline std::string tradeSvg(const std::string& title, const std::vector<RunSummary>& runs) {
    std::vector<double> time, error;
    for (const RunSummary& s : runs) {
        time.push_back(s.totalSeconds);
        error.push_back(s.relMse);
    }
    const double width = 900, height = 600, left = 80, right = 260, top = 50, bottom = 60;
    double tMin = INFINITY, tMax = 0, eMin = INFINITY, eMax = 0;
    for (size_t i = 0; i < runs.size(); ++i) {
        if (!(time[i] > 0 && error[i] > 0)) continue;
        tMin = std::min(tMin, time[i]);
        tMax = std::max(tMax, time[i]);
        eMin = std::min(eMin, error[i]);
        eMax = std::max(eMax, error[i]);
    }
    if (!(tMax > 0)) tMin = 1, tMax = 10, eMin = 0.01, eMax = 1;
    // Whole decades around the data.
    const double t0 = std::floor(std::log10(tMin)), t1 = std::max(t0 + 1, std::ceil(std::log10(tMax)));
    const double e0 = std::floor(std::log10(eMin)), e1 = std::max(e0 + 1, std::ceil(std::log10(eMax)));
    auto x = [&](double t) {
        return left + (std::log10(t) - t0) / (t1 - t0) * (width - left - right);
    };
    auto y = [&](double e) {
        return height - bottom - (std::log10(e) - e0) / (e1 - e0) * (height - top - bottom);
    };
    static const char* const kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                           "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                                           "#bcbd22", "#17becf"};
    auto escape = [](const std::string& text) {
        std::string out;
        for (char c : text) {
            if (c == '<') out += "&lt;";
            else if (c == '>') out += "&gt;";
            else if (c == '&') out += "&amp;";
            else out += c;
        }
        return out;
    };
    std::ostringstream svg;
    svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\""
        << height << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
        << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        << "<text x=\"" << left << "\" y=\"28\" font-size=\"16\">" << escape(title)
        << "</text>\n";
    // Axes with decade ticks.
    for (double d = t0; d <= t1 + 1e-9; d += 1) {
        const double px = x(std::pow(10.0, d));
        svg << "<line x1=\"" << px << "\" y1=\"" << top << "\" x2=\"" << px << "\" y2=\""
            << height - bottom << "\" stroke=\"#ddd\"/>\n<text x=\"" << px << "\" y=\""
            << height - bottom + 18 << "\" text-anchor=\"middle\">1e" << int(d) << "</text>\n";
    }
    for (double d = e0; d <= e1 + 1e-9; d += 1) {
        const double py = y(std::pow(10.0, d));
        svg << "<line x1=\"" << left << "\" y1=\"" << py << "\" x2=\"" << width - right
            << "\" y2=\"" << py << "\" stroke=\"#ddd\"/>\n<text x=\"" << left - 8 << "\" y=\""
            << py + 4 << "\" text-anchor=\"end\">1e" << int(d) << "</text>\n";
    }
    svg << "<text x=\"" << (left + width - right) / 2 << "\" y=\"" << height - 15
        << "\" text-anchor=\"middle\">total time (s, training included)</text>\n"
        << "<text x=\"20\" y=\"" << (top + height - bottom) / 2
        << "\" transform=\"rotate(-90 20 " << (top + height - bottom) / 2
        << ")\" text-anchor=\"middle\">relMSE</text>\n";
    // One polyline per configuration.
    std::vector<std::string> names;
    for (const RunSummary& s : runs)
        if (std::find(names.begin(), names.end(), s.configuration) == names.end())
            names.push_back(s.configuration);
    for (size_t c = 0; c < names.size(); ++c) {
        std::vector<size_t> points;
        for (size_t i = 0; i < runs.size(); ++i)
            if (runs[i].configuration == names[c] && time[i] > 0 && error[i] > 0)
                points.push_back(i);
        std::sort(points.begin(), points.end(), [&](size_t a, size_t b) { return time[a] < time[b]; });
        const char* colour = kColours[c % 10];
        svg << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\" points=\"";
        for (size_t i : points) svg << x(time[i]) << ',' << y(error[i]) << ' ';
        svg << "\"/>\n";
        for (size_t i : points)
            svg << "<circle cx=\"" << x(time[i]) << "\" cy=\"" << y(error[i])
                << "\" r=\"3.5\" fill=\"" << colour << "\"/>\n";
        const double ly = top + 18.0 * double(c);
        svg << "<line x1=\"" << width - right + 15 << "\" y1=\"" << ly << "\" x2=\""
            << width - right + 35 << "\" y2=\"" << ly << "\" stroke=\"" << colour
            << "\" stroke-width=\"2\"/><text x=\"" << width - right + 40 << "\" y=\"" << ly + 4
            << "\">" << escape(names[c]) << "</text>\n";
    }
    // The Pareto front: ringed, joined by a dashed line.
    const std::vector<size_t> front = paretoFront(time, error);
    svg << "<polyline fill=\"none\" stroke=\"black\" stroke-dasharray=\"5,4\" points=\"";
    for (size_t i : front)
        if (time[i] > 0 && error[i] > 0) svg << x(time[i]) << ',' << y(error[i]) << ' ';
    svg << "\"/>\n";
    for (size_t i : front)
        if (time[i] > 0 && error[i] > 0)
            svg << "<circle cx=\"" << x(time[i]) << "\" cy=\"" << y(error[i])
                << "\" r=\"7\" fill=\"none\" stroke=\"black\" stroke-width=\"1.5\"/>\n";
    const double legendEnd = top + 18.0 * double(names.size()) + 20;
    svg << "<text x=\"" << width - right + 15 << "\" y=\"" << legendEnd
        << "\">ringed, dashed: Pareto front</text>\n</svg>\n";
    return svg.str();
}

}  // namespace pg::tools
