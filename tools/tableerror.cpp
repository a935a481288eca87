// SPDX-License-Identifier: BSD-3-Clause
// tableerror TABLE.iptab [--write OUT.iptab] [--subdivision S] [--samples N] [--threads N] [--json]
// Per-entry error of a table against the trilinear isosurface of each entry's tuple, and of the
// best orthogonal plane to that surface (tablegen/entry_error.h; docs/design/table-error.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <glog/logging.h>

#include "runtime/table_reader.h"
#include "tablegen/entry_error.h"
#include "common/parallel.h"
#include "tools/cli.h"
#include "common/json.h"
#include "runtime/mapped_files.h"

using namespace isoplane;

namespace {

struct Stats {
    uint64_t count = 0;
    double mean = 0, p99 = 0, max = 0;
};

Stats statsOf(std::vector<double> x) {
    Stats s;
    s.count = x.size();
    if (x.empty()) return s;
    double sum = 0;
    for (double v : x) sum += v;
    s.mean = sum / double(x.size());
    const size_t k = size_t(std::max<double>(0.0, std::ceil(0.99 * double(x.size())) - 1));
    std::nth_element(x.begin(), x.begin() + k, x.end());
    s.p99 = x[k];
    s.max = *std::max_element(x.begin(), x.end());
    return s;
}

void addJsonStats(json::Object& o, const char* name, const Stats& s) {
    o.addJson(name, json::Object()
                        .add("count", (unsigned long long)s.count)
                        .add("mean", s.mean, "%.6g")
                        .add("p99", s.p99, "%.6g")
                        .add("max", s.max, "%.6g")
                        .text());
}

void printTextStats(const char* name, const Stats& s, double scale, const char* unit) {
    std::printf("%-30s %9.5f %9.5f %9.5f %s  (n = %llu)\n", name, s.mean * scale, s.p99 * scale, s.max * scale, unit,
                (unsigned long long)s.count);
}

// Entries whose 8 values lie within this sum of squared residuals of a linear function: about
// what rounding a linear function to integers leaves (8 × 1/12), the cells of smooth data.
constexpr double kNearLinear = 1.0;

struct Group {
    uint64_t entries = 0;
    std::vector<double> area, angle, vector_area, spread, fit_area, fit_angle, fit_rms;

    void add(const float* row) {
        ++entries;
        area.push_back(std::fabs(row[kColAreaError]));
        if (row[kColAngleError] >= 0) angle.push_back(row[kColAngleError]);
        vector_area.push_back(row[kColVectorAreaError]);
        // arccos of the flatness: any plane's normal n has mean (1 − n·n_S) over S of at least
        // 1 − flatness (docs/design/table-error.md), so this is the angle no plane avoids.
        if (row[kColTrilinearArea] > 0)
            spread.push_back(std::acos(std::min(1.0, double(row[kColTrilinearVector]) / row[kColTrilinearArea])));
        if (row[kColFitRmsDistance] >= 0) {
            fit_area.push_back(std::fabs(row[kColFitAreaError]));
            fit_rms.push_back(row[kColFitRmsDistance]);
            if (row[kColFitAngle] >= 0) fit_angle.push_back(row[kColFitAngle]);
        }
    }
    void addJson(json::Object& o) const {
        addJsonStats(o, "area_error", statsOf(area));
        addJsonStats(o, "angle_error_rad", statsOf(angle));
        addJsonStats(o, "vector_area_error", statsOf(vector_area));
        addJsonStats(o, "normal_spread_rad", statsOf(spread));
        addJsonStats(o, "fit_area_error", statsOf(fit_area));
        addJsonStats(o, "fit_angle_error_rad", statsOf(fit_angle));
        addJsonStats(o, "fit_rms_distance", statsOf(fit_rms));
    }
    void printText() const {
        printTextStats("value fit |area error|", statsOf(area), 1, "");
        printTextStats("value fit normal angle", statsOf(angle), 180 / M_PI, "deg");
        printTextStats("value fit |vector area error|", statsOf(vector_area), 1, "");
        printTextStats("surface normal spread", statsOf(spread), 180 / M_PI, "deg");
        printTextStats("orthogonal fit |area error|", statsOf(fit_area), 1, "");
        printTextStats("orthogonal fit normal angle", statsOf(fit_angle), 180 / M_PI, "deg");
        printTextStats("orthogonal fit rms distance", statsOf(fit_rms), 1, "");
    }
};

// The counts over a table's entries and its two groups of error rows.
struct Summary {
    uint64_t empty = 0, holes = 0, ambiguous = 0, degenerate = 0;
    Group all, near_linear;
};

Summary summarize(const OpenedTableFile& f, const std::vector<float>& rows) {
    Summary s;
    for (uint64_t i = 0; i < f.header.entry_count; ++i) {
        const uint8_t fl = f.sections.flags[i];
        s.holes += fl & kFlagHole ? 1 : 0;
        s.ambiguous += fl & kFlagAmbiguous ? 1 : 0;
        if (fl & kFlagEmpty) {
            ++s.empty;
            continue;
        }
        const float* row = &rows[i * kEntryErrorColumns];
        s.degenerate += row[kColTrilinearArea] == 0 ? 1 : 0;
        s.all.add(row);
        if (row[kColNonlinearity] <= kNearLinear) s.near_linear.add(row);
    }
    return s;
}

struct Run {
    std::string path, out;
    TableErrorOptions options;
    double compute_s = 0, total_s = 0;
};

void printJson(const Run& run, const TableFileHeader& h, const Summary& s) {
    json::Object o;
    o.add("file", run.path)
        .add("r", h.range)
        .add("method", methodName(Method(h.method)))
        .add("scheme", schemeName(Scheme(h.scheme)))
        .add("level", h.level)
        .add("entries", (unsigned long long)h.entry_count)
        .add("empty", (unsigned long long)s.empty)
        .add("hole", (unsigned long long)s.holes)
        .add("ambiguous", (unsigned long long)s.ambiguous)
        .add("zero_area_surface", (unsigned long long)s.degenerate)
        .add("subdivision", run.options.subdivision);
    s.all.addJson(o);
    json::Object near;
    near.add("max_nonlinearity", kNearLinear, "%g");
    s.near_linear.addJson(near);
    near.add("entries", (unsigned long long)s.near_linear.entries);
    o.addJson("near_linear", near.text())
        .add("compute_s", run.compute_s, "%.3f")
        .add("total_s", run.total_s, "%.3f")
        .add("threads", run.options.threads);
    if (!run.out.empty()) o.add("written", run.out);
    std::puts(o.text().c_str());
}

void printText(const Run& run, const TableFileHeader& h, const Summary& s) {
    std::printf("%s: r %u, %s, %s, level %g, %llu entries (empty %llu, hole %llu, ambiguous %llu)\n", run.path.c_str(),
                h.range, methodName(Method(h.method)), schemeName(Scheme(h.scheme)), h.level,
                (unsigned long long)h.entry_count, (unsigned long long)s.empty, (unsigned long long)s.holes,
                (unsigned long long)s.ambiguous);
    if (s.degenerate)
        std::printf("%llu straddling entries whose trilinear surface has zero area (it touches the level)\n",
                    (unsigned long long)s.degenerate);
    std::printf("%-30s %9s %9s %9s\n", "non-empty entries", "mean", "p99", "max");
    s.all.printText();
    std::printf("%-30s %9s %9s %9s  (%llu entries within %g of linear)\n", "near-linear entries", "mean", "p99", "max",
                (unsigned long long)s.near_linear.entries, kNearLinear);
    s.near_linear.printText();
    std::printf("subdivision %d, %.2f s with %d threads%s%s\n", run.options.subdivision, run.total_s,
                run.options.threads, run.out.empty() ? "" : ", written to ", run.out.c_str());
}

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int run(int argc, char** argv) {
    Run run;
    bool json = false;
    run.options.threads = defaultThreadCount();
    cli::Parser p("tableerror",
                  "tableerror TABLE.iptab [--write OUT.iptab] [--subdivision S] [--samples N] [--threads N] [--json]",
                  "Per-entry error of a table against the trilinear isosurface of each entry's tuple, and of\n"
                  "the best orthogonal plane to that surface (docs/design/table-error.md).");
    p.positional("TABLE.iptab", &run.path)
        .text("--write", "OUT", "rewrite the table with the entry-errors section (may equal TABLE)", &run.out)
        .integer("--subdivision", "S", "sub-cells per axis for the trilinear surface, 1..1024 (default 16)",
                 &run.options.subdivision, 1, 1024)
        .count("--samples|--sample", "N", "orthogonal plane fit (Ceres) for N evenly spaced entries only\n(default: all)",
               &run.options.plane_fit_sample, 0, uint64_t(1) << 53)
        .integer("--threads", "N", "worker threads, 1..1024 (default: all cores)", &run.options.threads, 1,
                 cli::kMaxThreads)
        .flag("--json", "one JSON object instead of the text summary", &json)
        .epilog("Statistics run over the non-empty entries; angles over the entries where they are defined.");
    if (!p.parse(argc, argv)) return 0;
    // Ceres' line search logs a warning when it meets a flat direction (surfaces whose minimum
    // is not unique); the fit is still right, and the warnings would drown the summary.
    FLAGS_minloglevel = google::GLOG_ERROR;
    const auto start = std::chrono::steady_clock::now();
    const OpenedTableFile f = openTableFile(run.path, Verify::Full);
    cli::Progress progress("tableerror", "measuring " + run.path.substr(run.path.find_last_of('/') + 1));
    run.options.progress = progress.callback();
    const std::vector<float> rows = computeTableErrors(f, run.options);
    progress.finish();
    run.compute_s = secondsSince(start);
    const Summary s = summarize(f, rows);
    if (!run.out.empty()) writeTableWithErrors(f, rows, kEntryErrorColumns, run.out, 3);
    run.total_s = secondsSince(start);
    if (json) printJson(run, f.header, s);
    else printText(run, f.header, s);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    exitOnMappedFileFault("tableerror");
    return cli::runTool("tableerror", argc, argv, run);
}
