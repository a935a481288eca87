// tableaudit FILE | tableaudit lookup FILE: audit a table against the slow reference path, or
// answer look-ups read from standard input.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>

#include "runtime/mapped_files.h"
#include "tablegen/audit.h"
#include "tools/cli.h"
#include "tools/json.h"

using namespace isoplane;

namespace {

int runLookup(const std::string& path) {
    const Table table = Table::open(path);
    if (!table.info().cache_message.empty()) cli::warn("tableaudit", table.info().cache_message);
    const int r = table.range();
    std::string line;
    int line_number = 0, bad = 0;
    while (std::getline(std::cin, line)) {
        ++line_number;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::istringstream in(line);
        long values[8];
        int count = 0;
        long extra;
        while (count < 8 && in >> values[count]) ++count;
        const bool trailing = bool(in >> extra);
        uint8_t v[8];
        bool ok = count == 8 && !trailing && (in.eof() || in.fail());
        for (int i = 0; ok && i < 8; ++i) {
            ok = values[i] >= 0 && values[i] < r;
            v[i] = uint8_t(values[i]);
        }
        if (!ok) {
            std::fprintf(stderr, "tableaudit: standard input line %d: expected 8 integers in 0..%d\n", line_number, r - 1);
            ++bad;
            continue;
        }
        const LookupResult got = table.lookupFull(v);
        std::printf("%.9g %.9g %.9g %.9g %s\n", got.plane.area, got.plane.normal[0], got.plane.normal[1],
                    got.plane.normal[2], flagNames(got.flags).c_str());
    }
    return bad ? cli::kExitFailure : 0;
}

void printJson(const std::string& path, const TableInfo& info, const AuditReport& a, double seconds) {
    json::Object o;
    o.add("file", path)
        .add("r", info.r)
        .add("method", methodName(info.method))
        .add("scheme", schemeName(info.scheme))
        .add("checksums", "ok")
        .add("entries_checked", (unsigned long long)a.entries_checked)
        .add("tuples_checked", (unsigned long long)a.tuples_checked)
        .add("max_area_error", a.max_area_error, "%.3g")
        .add("max_angle_error_rad", a.max_angle_error, "%.3g")
        .add("max_lookup_area_error", a.max_lookup_area_error, "%.3g")
        .add("max_lookup_angle_error_rad", a.max_lookup_angle_error, "%.3g")
        .add("flag_mismatches", (unsigned long long)a.flag_mismatches)
        .add("class_mismatches", (unsigned long long)a.class_mismatches)
        .add("empty", (unsigned long long)a.empty)
        .add("ambiguous", (unsigned long long)a.ambiguous)
        .add("hole", (unsigned long long)a.hole)
        .add("seconds", seconds, "%.3f")
        .add("passed", a.passed());
    std::puts(o.text().c_str());
}

void printText(const std::string& path, const TableInfo& info, const AuditOptions& options, const AuditReport& a,
               double seconds) {
    std::printf("%s: r = %d, %s, %s, %llu entries\n", path.c_str(), info.r, methodName(info.method),
                schemeName(info.scheme), (unsigned long long)info.entries);
    std::printf("  checksums              ok\n");
    std::printf("  entries checked        %llu%s\n", (unsigned long long)a.entries_checked,
                info.r <= options.exhaustive_max_r ? " (all)" : " (random sample)");
    std::printf("  max area error         %.3g\n  max normal angle error %.3g rad\n", a.max_area_error,
                a.max_angle_error);
    std::printf("  random tuples          %llu: max area error %.3g, max angle error %.3g rad\n",
                (unsigned long long)a.tuples_checked, a.max_lookup_area_error, a.max_lookup_angle_error);
    std::printf("  flag mismatches        %llu\n  class mismatches       %llu\n", (unsigned long long)a.flag_mismatches,
                (unsigned long long)a.class_mismatches);
    std::printf("  stored flags           empty %llu, ambiguous %llu, hole %llu\n", (unsigned long long)a.empty,
                (unsigned long long)a.ambiguous, (unsigned long long)a.hole);
    std::printf("  %s (%.2f s)\n", a.passed() ? "PASSED" : "FAILED", seconds);
}

int run(int argc, char** argv) {
    std::string path;
    if (argc >= 2 && !std::strcmp(argv[1], "lookup")) {
        cli::Parser p("tableaudit", "tableaudit lookup FILE",
                      "Reads lines of 8 integers from standard input and prints 'area nx ny nz flags' for each.");
        p.positional("FILE", &path);
        return p.parse(argc, argv, 2) ? runLookup(path) : 0;
    }
    AuditOptions options;
    bool json = false;
    cli::Parser p("tableaudit",
                  "tableaudit FILE [--samples N] [--exhaustive-max-r R] [--seed S] [--threads N] [--json]\n"
                  "tableaudit lookup FILE   (reads lines of 8 integers, prints 'area nx ny nz flags')",
                  "Verifies every checksum, recomputes every entry (r <= 6) or N random entries with an\n"
                  "independent slow path, checks N random tuples through the look-up, and exits 1 on any failure.");
    p.positional("FILE", &path)
        .count("--samples|--sample", "N", "random entries and random tuples to check, 1..1e12 (default 1e6)",
               &options.samples, 1, uint64_t(1e12))
        .integer("--exhaustive-max-r", "R", "check every entry for r up to R, 0..10 (default 6)",
                 &options.exhaustive_max_r, 0, kMaxRange)
        .count("--seed", "S", "seed of the random choices (default 1)", &options.seed, 0, uint64_t(1) << 53)
        .integer("--threads", "N", "worker threads, 1..1024 (default: all cores)", &options.threads, 1,
                 cli::kMaxThreads)
        .flag("--json", "one JSON object instead of the text", &json);
    if (!p.parse(argc, argv)) return 0;

    const auto t0 = std::chrono::steady_clock::now();
    const Table table = Table::open(path, Verify::Full);  // every checksum
    if (!table.info().cache_message.empty()) cli::warn("tableaudit", table.info().cache_message);
    cli::Progress progress("tableaudit", "auditing " + path.substr(path.find_last_of('/') + 1));
    options.progress = progress.callback();
    const AuditReport a = auditTable(table, options);
    progress.finish();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (json) printJson(path, table.info(), a, s);
    else printText(path, table.info(), options, a, s);
    if (!a.passed()) {
        std::fprintf(stderr, "tableaudit: %s: %s\n", path.c_str(), a.first_failure.c_str());
        return cli::kExitFailure;
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    exitOnMappedFileFault("tableaudit");
    return cli::runTool("tableaudit", argc, argv, run);
}
