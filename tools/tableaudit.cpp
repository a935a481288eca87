// tableaudit FILE | tableaudit lookup FILE: audit a table against the slow reference path, or
// answer look-ups read from standard input (issue 2, item 7).
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>

#include "tablegen/audit.h"
#include "tools/cli_args.h"
#include "runtime/mapped_files.h"

using namespace isoplane;

namespace {

const char* kUsage =
    "usage: tableaudit FILE [--samples N] [--exhaustive-max-r R] [--seed S] [--threads N] [--json]\n"
    "       tableaudit lookup FILE   (reads lines of 8 integers, prints 'area nx ny nz flags')\n"
    "Verifies every checksum, recomputes every entry (r <= 6) or N random entries (default 10^6)\n"
    "with an independent slow path, checks N random tuples through the look-up, and exits non-zero\n"
    "on any failure.\n";

int runLookup(const std::string& path) {
    const Table table = Table::open(path);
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
    return bad ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
    isoplane::exitOnMappedFileFault("tableaudit");
    try {
        if (argc >= 2 && !std::strcmp(argv[1], "lookup")) {
            if (argc != 3) throw Error("usage: tableaudit lookup FILE");
            return runLookup(argv[2]);
        }
        std::string path;
        AuditOptions options;
        bool json = false;
        for (int i = 1; i < argc; ++i) {
            const std::string arg = argv[i];
            if (arg == "--help" || arg == "-h") {
                std::fputs(kUsage, stdout);
                return 0;
            } else if (arg == "--samples") {
                options.samples = uint64_t(cli::parseNumber(arg, cli::value(argc, argv, i)));
            } else if (arg == "--exhaustive-max-r") {
                options.exhaustive_max_r = cli::parseInt(arg, cli::value(argc, argv, i));
            } else if (arg == "--seed") {
                options.seed = uint64_t(cli::parseInt(arg, cli::value(argc, argv, i)));
            } else if (arg == "--threads") {
                options.threads = cli::parseInt(arg, cli::value(argc, argv, i));
            } else if (arg == "--json") {
                json = true;
            } else if (path.empty() && arg[0] != '-') {
                path = arg;
            } else {
                throw Error("unknown argument '" + arg + "' (see --help)");
            }
        }
        if (path.empty()) throw Error("no table file given (see --help)");
        const auto t0 = std::chrono::steady_clock::now();
        const Table table = Table::open(path, Verify::Full);  // every checksum
        const AuditReport a = auditTable(table, options);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const TableInfo& info = table.info();
        if (json) {
            std::printf("{\"file\": \"%s\", \"r\": %d, \"method\": \"%s\", \"scheme\": \"%s\", \"checksums\": \"ok\", "
                        "\"entries_checked\": %llu, \"tuples_checked\": %llu, \"max_area_error\": %.3g, "
                        "\"max_angle_error_rad\": %.3g, \"max_lookup_area_error\": %.3g, \"max_lookup_angle_error_rad\": %.3g, "
                        "\"flag_mismatches\": %llu, \"class_mismatches\": %llu, \"empty\": %llu, \"ambiguous\": %llu, "
                        "\"hole\": %llu, \"seconds\": %.3f, \"passed\": %s}\n",
                        path.c_str(), info.r, methodName(info.method), schemeName(info.scheme),
                        (unsigned long long)a.entries_checked, (unsigned long long)a.tuples_checked, a.max_area_error,
                        a.max_angle_error, a.max_lookup_area_error, a.max_lookup_angle_error,
                        (unsigned long long)a.flag_mismatches, (unsigned long long)a.class_mismatches,
                        (unsigned long long)a.empty, (unsigned long long)a.ambiguous, (unsigned long long)a.hole, s,
                        a.passed() ? "true" : "false");
        } else {
            std::printf("%s: r = %d, %s, %s, %llu entries\n", path.c_str(), info.r, methodName(info.method),
                        schemeName(info.scheme), (unsigned long long)info.entries);
            std::printf("  checksums              ok\n");
            std::printf("  entries checked        %llu%s\n", (unsigned long long)a.entries_checked,
                        info.r <= options.exhaustive_max_r ? " (all)" : " (random sample)");
            std::printf("  max area error         %.3g\n  max normal angle error %.3g rad\n", a.max_area_error,
                        a.max_angle_error);
            std::printf("  random tuples          %llu: max area error %.3g, max angle error %.3g rad\n",
                        (unsigned long long)a.tuples_checked, a.max_lookup_area_error, a.max_lookup_angle_error);
            std::printf("  flag mismatches        %llu\n  class mismatches       %llu\n",
                        (unsigned long long)a.flag_mismatches, (unsigned long long)a.class_mismatches);
            std::printf("  stored flags           empty %llu, ambiguous %llu, hole %llu\n", (unsigned long long)a.empty,
                        (unsigned long long)a.ambiguous, (unsigned long long)a.hole);
            std::printf("  %s (%.2f s)\n", a.passed() ? "PASSED" : "FAILED", s);
        }
        if (!a.passed()) {
            std::fprintf(stderr, "tableaudit: %s: %s\n", path.c_str(), a.first_failure.c_str());
            return 1;
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "tableaudit: %s\n", e.what());
        return 1;
    }
}
