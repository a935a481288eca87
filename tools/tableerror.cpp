// tableerror TABLE.iptab [--write OUT.iptab] [--subdivision S] [--sample N] [--threads N] [--json]
// Per-entry error of a table against the trilinear isosurface of each entry's tuple, and of the
// best orthogonal plane to that surface (tablegen/entry_error.h; docs/table-error.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <glog/logging.h>

#include "formats/table/table_reader.h"
#include "tablegen/entry_error.h"
#include "tablegen/parallel.h"
#include "tools/cli_args.h"
#include "runtime/mapped_files.h"

using namespace isoplane;

namespace {

const char* kUsage =
    "usage: tableerror TABLE.iptab [--write OUT.iptab] [--subdivision S] [--sample N] [--threads N] [--json]\n"
    "  --write OUT     rewrite the table with the entry-errors section (may equal TABLE)\n"
    "  --subdivision S sub-cells per axis for the trilinear surface (default 16)\n"
    "  --sample N      orthogonal plane fit (Ceres) for N evenly spaced entries only (default: all)\n"
    "  --threads N     worker threads (default: all cores)\n"
    "  --json          one JSON object instead of the text summary\n"
    "Statistics run over the non-empty entries; angles over the entries where they are defined.\n";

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

void printJsonStats(const char* name, const Stats& s, bool comma) {
    std::printf("\"%s\": {\"count\": %llu, \"mean\": %.6g, \"p99\": %.6g, \"max\": %.6g}%s", name,
                (unsigned long long)s.count, s.mean, s.p99, s.max, comma ? ", " : "");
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
        // 1 − flatness (docs/table-error.md), so this is the angle no plane avoids.
        if (row[kColTrilinearArea] > 0)
            spread.push_back(std::acos(std::min(1.0, double(row[kColTrilinearVector]) / row[kColTrilinearArea])));
        if (row[kColFitRmsDistance] >= 0) {
            fit_area.push_back(std::fabs(row[kColFitAreaError]));
            fit_rms.push_back(row[kColFitRmsDistance]);
            if (row[kColFitAngle] >= 0) fit_angle.push_back(row[kColFitAngle]);
        }
    }
    void printJson() const {
        printJsonStats("area_error", statsOf(area), true);
        printJsonStats("angle_error_rad", statsOf(angle), true);
        printJsonStats("vector_area_error", statsOf(vector_area), true);
        printJsonStats("normal_spread_rad", statsOf(spread), true);
        printJsonStats("fit_area_error", statsOf(fit_area), true);
        printJsonStats("fit_angle_error_rad", statsOf(fit_angle), true);
        printJsonStats("fit_rms_distance", statsOf(fit_rms), true);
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

}  // namespace

int main(int argc, char** argv) {
    isoplane::exitOnMappedFileFault("tableerror");
    std::string path, out;
    bool json = false;
    TableErrorOptions options;
    options.threads = defaultThreadCount();
    // Ceres' line search logs a warning when it meets a flat direction (surfaces whose minimum
    // is not unique); the fit is still right, and the warnings would drown the summary.
    FLAGS_minloglevel = google::GLOG_ERROR;
    try {
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            if (a == "--help") {
                std::fputs(kUsage, stdout);
                return 0;
            } else if (a == "--json") json = true;
            else if (a == "--write") out = cli::value(argc, argv, i);
            else if (a == "--subdivision") options.subdivision = cli::parseInt(a, cli::value(argc, argv, i));
            else if (a == "--sample") {
                const int n = cli::parseInt(a, cli::value(argc, argv, i));
                if (n < 0) throw Error("option --sample: the sample size must not be negative");
                options.plane_fit_sample = uint64_t(n);
            } else if (a == "--threads") {
                options.threads = cli::parseInt(a, cli::value(argc, argv, i));
                if (options.threads < 1) throw Error("option --threads: need at least one thread");
            } else if (!a.empty() && a[0] == '-') throw Error("unknown option '" + a + "'");
            else if (path.empty()) path = a;
            else throw Error("unexpected argument '" + a + "'");
        }
        if (path.empty()) {
            std::fputs(kUsage, stderr);
            return 2;
        }
        const auto start = std::chrono::steady_clock::now();
        const OpenedTableFile f = openTableFile(path, Verify::Full);
        const std::vector<float> rows = computeTableErrors(f, options);
        const double compute_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

        const uint64_t n = f.header.entry_count;
        uint64_t holes = 0, ambiguous = 0, empty = 0, degenerate = 0;
        Group all, near_linear;
        for (uint64_t i = 0; i < n; ++i) {
            const uint8_t fl = f.sections.flags[i];
            holes += fl & kFlagHole ? 1 : 0;
            ambiguous += fl & kFlagAmbiguous ? 1 : 0;
            if (fl & kFlagEmpty) {
                ++empty;
                continue;
            }
            const float* row = &rows[i * kEntryErrorColumns];
            degenerate += row[kColTrilinearArea] == 0 ? 1 : 0;
            all.add(row);
            if (row[kColNonlinearity] <= kNearLinear) near_linear.add(row);
        }
        if (!out.empty()) writeTableWithErrors(f, rows, kEntryErrorColumns, out, 3);
        const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const TableFileHeader& h = f.header;
        if (json) {
            std::printf("{\"file\": \"%s\", \"r\": %u, \"method\": \"%s\", \"scheme\": \"%s\", \"level\": %.17g, "
                        "\"entries\": %llu, \"empty\": %llu, \"hole\": %llu, \"ambiguous\": %llu, \"zero_area_surface\": %llu, "
                        "\"subdivision\": %d, ",
                        path.c_str(), h.range, methodName(Method(h.method)), schemeName(Scheme(h.scheme)), h.level,
                        (unsigned long long)n, (unsigned long long)empty, (unsigned long long)holes,
                        (unsigned long long)ambiguous, (unsigned long long)degenerate, options.subdivision);
            all.printJson();
            std::printf("\"near_linear\": {\"max_nonlinearity\": %g, ", kNearLinear);
            near_linear.printJson();
            std::printf("\"entries\": %llu}, ", (unsigned long long)near_linear.entries);
            std::printf("\"compute_s\": %.3f, \"total_s\": %.3f, \"threads\": %d%s%s%s}\n", compute_s, total_s,
                        options.threads, out.empty() ? "" : ", \"written\": \"", out.c_str(), out.empty() ? "" : "\"");
        } else {
            std::printf("%s: r %u, %s, %s, level %g, %llu entries (empty %llu, hole %llu, ambiguous %llu)\n",
                        path.c_str(), h.range, methodName(Method(h.method)), schemeName(Scheme(h.scheme)), h.level,
                        (unsigned long long)n, (unsigned long long)empty, (unsigned long long)holes,
                        (unsigned long long)ambiguous);
            if (degenerate)
                std::printf("%llu straddling entries whose trilinear surface has zero area (it touches the level)\n",
                            (unsigned long long)degenerate);
            std::printf("%-30s %9s %9s %9s\n", "non-empty entries", "mean", "p99", "max");
            all.printText();
            std::printf("%-30s %9s %9s %9s  (%llu entries within %g of linear)\n", "near-linear entries", "mean", "p99",
                        "max", (unsigned long long)near_linear.entries, kNearLinear);
            near_linear.printText();
            std::printf("subdivision %d, %.2f s with %d threads%s%s\n", options.subdivision, total_s, options.threads,
                        out.empty() ? "" : ", written to ", out.c_str());
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "tableerror: %s\n", e.what());
        return 1;
    }
}
