// SPDX-License-Identifier: BSD-3-Clause
// tableaudit FILE... | tableaudit --manifest MANIFEST.tsv DIR | tableaudit lookup FILE: audit
// tables against the slow reference path, or answer look-ups read from standard input.
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>

#include "formats/file_io.h"
#include "runtime/mapped_files.h"
#include "runtime/regular_file.h"
#include "runtime/sha256.h"
#include "tablegen/audit.h"
#include "tablegen/manifest.h"
#include "tools/cli.h"
#include "common/json.h"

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

// Why an audit of one file failed: the first tier that refused it (docs/guide/tools.md).
//   open      the file cannot be opened or read, or is not a regular file
//   manifest  (--manifest) its size, SHA-256 or parameters disagree with its row
//   structure header and section directory (Verify::Structure)
//   checksum  every section's checksums and contents (Verify::Full)
//   entries   the stored values, the entries and look-ups against the reference path
struct FileAudit {
    std::string path;
    std::string tier, message;  // both empty when the file passed
    bool have_table = false, checksums_ok = false;
    TableInfo info;
    AuditReport report;
    double seconds = 0;
    bool passed() const { return tier.empty(); }
};

std::string failureJson(const AuditFailure& x) {
    json::Object o;
    o.add("check", x.check).add("entry", (unsigned long long)x.entry);
    if (!x.tuple.empty()) o.add("tuple", x.tuple);
    o.add("field", x.field);
    if (x.value_text.empty()) o.add("value", x.value, "%.9g");
    else o.add("value", x.value_text);
    if (x.expected_text.empty()) o.add("expected", x.expected, "%.9g");
    else o.add("expected", x.expected_text);
    o.add("error", x.error, "%.3g").add("tolerance", x.tolerance, "%.3g").add("message", x.message);
    return o.text();
}

void addReportJson(json::Object& o, const AuditReport& a) {
    o.add("entries_checked", (unsigned long long)a.entries_checked)
        .add("tuples_checked", (unsigned long long)a.tuples_checked)
        .add("max_area_error", a.max_area_error, "%.3g")
        .add("max_angle_error_rad", a.max_angle_error, "%.3g")
        .add("max_lookup_area_error", a.max_lookup_area_error, "%.3g")
        .add("max_lookup_angle_error_rad", a.max_lookup_angle_error, "%.3g")
        .add("flag_mismatches", (unsigned long long)a.flag_mismatches)
        .add("class_mismatches", (unsigned long long)a.class_mismatches)
        .add("nonfinite_entries", (unsigned long long)a.nonfinite_entries)
        .add("empty", (unsigned long long)a.empty)
        .add("ambiguous", (unsigned long long)a.ambiguous)
        .add("hole", (unsigned long long)a.hole);
}

// One JSON object per file, the same keys whether it passed or not (those of tiers not reached
// are left out): scripts read "passed", "tier", "message" and "failures".
std::string fileJson(const FileAudit& f) {
    json::Object o;
    o.add("file", f.path);
    if (f.have_table)
        o.add("r", f.info.r)
            .add("method", methodName(f.info.method))
            .add("scheme", schemeName(f.info.scheme))
            .add("entries", (unsigned long long)f.info.entries);
    o.add("checksums", f.checksums_ok ? "ok" : f.tier == "checksum" ? "failed" : "not checked");
    if (f.passed() || f.tier == "entries") addReportJson(o, f.report);
    std::vector<std::string> failures;
    for (const AuditFailure& x : f.report.failures) failures.push_back(failureJson(x));
    o.add("seconds", f.seconds, "%.3f").add("passed", f.passed());
    if (f.passed()) o.addJson("tier", "null").addJson("message", "null");
    else o.add("tier", f.tier).add("message", f.message);
    o.addJson("failures", json::array(failures));
    return o.text();
}

void printText(const FileAudit& f, const AuditOptions& options) {
    if (!f.have_table || (!f.passed() && f.tier != "entries")) return;  // the message goes to stderr
    const TableInfo& info = f.info;
    const AuditReport& a = f.report;
    std::printf("%s: r = %d, %s, %s, %llu entries\n", f.path.c_str(), info.r, methodName(info.method),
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
    std::printf("  non-finite entries     %llu\n", (unsigned long long)a.nonfinite_entries);
    std::printf("  stored flags           empty %llu, ambiguous %llu, hole %llu\n", (unsigned long long)a.empty,
                (unsigned long long)a.ambiguous, (unsigned long long)a.hole);
    for (const AuditFailure& x : a.failures) std::printf("  failure                %s\n", x.message.c_str());
    std::printf("  %s (%.2f s)\n", a.passed() ? "PASSED" : "FAILED", f.seconds);
}

// The open tier: a file that exists and opens for reading as every reader opens it, a regular file
// (runtime/regular_file.h: a FIFO or a folder is refused without waiting).
bool checkOpens(FileAudit& f) {
    struct stat st;
    const std::string problem = ::stat(f.path.c_str(), &st) != 0
                                    ? std::string("cannot open the table file: ") + std::strerror(errno)
                                    : regularFileProblem(f.path);
    if (!problem.empty()) f.message = f.path + ": " + problem, f.tier = "open";
    return problem.empty();
}

// The manifest tier before the file is parsed: its size and SHA-256.
bool checkManifestBytes(FileAudit& f, const ManifestRow& row) {
    struct stat st;
    ::stat(f.path.c_str(), &st);
    if (uint64_t(st.st_size) != row.bytes) {
        f.message = f.path + ": has " + std::to_string(st.st_size) + " bytes, the manifest says " + std::to_string(row.bytes);
    } else {
        std::string digest;
        try {
            digest = sha256File(f.path);
        } catch (const std::exception& e) {
            f.tier = "open";
            f.message = e.what();
            return false;
        }
        if (digest != row.sha256) f.message = f.path + ": has SHA-256 " + digest + ", the manifest says " + row.sha256;
    }
    if (!f.message.empty()) f.tier = "manifest";
    return f.message.empty();
}

// The manifest tier once the header is read: the parameters of its row.
bool checkManifestParameters(FileAudit& f, const ManifestRow& row) {
    const TableInfo& i = f.info;
    std::string what;
    if (i.r != row.r) what = "r = " + std::to_string(i.r) + ", the manifest says " + std::to_string(row.r);
    else if (i.method != row.method) what = std::string("method ") + methodName(i.method) + ", the manifest says " + methodName(row.method);
    else if (i.scheme != row.scheme) what = std::string("scheme ") + schemeName(i.scheme) + ", the manifest says " + schemeName(row.scheme);
    else if (i.level != row.level) what = "level " + json::shortestNumber(i.level) + ", the manifest says " + json::shortestNumber(row.level);
    else if (i.entries != row.entries) what = std::to_string(i.entries) + " entries, the manifest says " + std::to_string(row.entries);
    if (what.empty()) return true;
    f.tier = "manifest";
    f.message = f.path + ": has " + what;
    return false;
}

// Runs the tiers in order and stops at the first that fails; never throws for the file's sake.
FileAudit auditFile(const std::string& path, AuditOptions options, const ManifestRow* row) {
    FileAudit f;
    f.path = path;
    const auto t0 = std::chrono::steady_clock::now();
    auto tier = [&](const char* name, const std::function<void()>& step) {
        if (!f.passed()) return;
        try {
            step();
        } catch (const std::exception& e) {
            f.tier = name;
            f.message = e.what();
        }
    };
    if (checkOpens(f) && (!row || checkManifestBytes(f, *row))) {
        tier("structure", [&] {
            f.info = Table::open(path, Verify::Structure, Load::Map, Cache::Off).info();
            f.have_table = true;
        });
        std::unique_ptr<Table> table;
        tier("checksum", [&] {
            table.reset(new Table(Table::open(path, Verify::Full, Load::Map, Cache::Off)));
            f.checksums_ok = true;
        });
        if (f.passed() && row) checkManifestParameters(f, *row);
        tier("entries", [&] {
            cli::Progress progress("tableaudit", "auditing " + path.substr(path.find_last_of('/') + 1));
            options.progress = progress.callback();
            f.report = auditTable(*table, options);
            progress.finish();
            if (!f.report.passed()) {
                f.tier = "entries";
                f.message = path + ": " + f.report.first_failure;
            }
        });
    }
    f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return f;
}

// Prints one file's result (JSON or text, the failure's message on stderr); true when it passed.
bool report(const FileAudit& f, const AuditOptions& options, bool json) {
    if (json) std::puts(fileJson(f).c_str());
    else printText(f, options);
    std::fflush(stdout);
    if (!f.passed()) std::fprintf(stderr, "tableaudit: %s\n", f.message.c_str());
    return f.passed();
}

// --manifest: every row's file in dir, then one summary object (JSON) or line.
bool auditManifest(const std::string& manifest_path, const std::string& dir, const AuditOptions& options, bool json) {
    std::vector<ManifestRow> rows;
    try {
        const std::vector<uint8_t> bytes = readWholeFile(manifest_path, "manifest");
        rows = parseManifest(std::string(bytes.begin(), bytes.end()), manifest_path);
        if (rows.empty()) throw Error(manifest_path + ": lists no table file");
    } catch (const std::exception& e) {
        // Scripts get their one object for the set even when there is no set to check.
        if (json) {
            json::Object o;
            o.add("manifest", manifest_path).add("folder", dir).add("passed", false).add("tier", "manifest").add("message", e.what());
            std::puts(o.text().c_str());
        }
        throw;
    }
    std::vector<std::string> failed;
    for (const ManifestRow& row : rows)
        if (!report(auditFile(dir + "/" + row.file, options, &row), options, json)) failed.push_back(row.file);
    if (json) {
        std::vector<std::string> names;
        for (const std::string& name : failed) names.push_back(json::quote(name));
        json::Object o;
        o.add("manifest", manifest_path)
            .add("folder", dir)
            .add("files", (unsigned long long)rows.size())
            .add("failed", (unsigned long long)failed.size())
            .addJson("failed_files", json::array(names))
            .add("passed", failed.empty());
        std::puts(o.text().c_str());
    } else {
        std::printf("%s: %zu files, %zu failed%s\n", manifest_path.c_str(), rows.size(), failed.size(),
                    failed.empty() ? ", PASSED" : ", FAILED");
    }
    return failed.empty();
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
    std::string manifest;
    std::vector<std::string> more;
    cli::Parser p("tableaudit",
                  "tableaudit FILE... [--samples N] [--exhaustive-max-r R] [--seed S] [--threads N] [--json]\n"
                  "tableaudit --manifest MANIFEST.tsv DIR [options]\n"
                  "tableaudit lookup FILE   (reads lines of 8 integers, prints 'area nx ny nz flags')",
                  "Verifies every checksum, checks every stored value is finite, recomputes every entry (r <= 6)\n"
                  "or N random entries with an independent slow path, checks N random tuples through the look-up,\n"
                  "and exits 1 when any file fails. --manifest checks every file a manifest lists in DIR: its\n"
                  "size, SHA-256 and parameters, then the audit.");
    p.positional("FILE", &path)
        .rest(&more)
        .count("--samples|--sample", "N", "random entries and random tuples to check, 1..1e12 (default 1e6)",
               &options.samples, 1, uint64_t(1e12))
        .integer("--exhaustive-max-r", "R", "check every entry for r up to R, 0..10 (default 6)",
                 &options.exhaustive_max_r, 0, kMaxRange)
        .count("--seed", "S", "seed of the random choices (default 1)", &options.seed, 0, uint64_t(1) << 53)
        .integer("--threads", "N", "worker threads, 1..1024 (default: all cores)", &options.threads, 1,
                 cli::kMaxThreads)
        .text("--manifest", "MANIFEST.tsv", "check the files this manifest lists in the folder DIR", &manifest)
        .flag("--json", "one JSON object per file (and, with --manifest, a last one for the set)", &json);
    if (!p.parse(argc, argv)) return 0;
    if (!manifest.empty()) {
        if (more.size() != 0) throw cli::UsageError("--manifest takes one folder DIR, got " + std::to_string(more.size() + 1) + " arguments");
        return auditManifest(manifest, path, options, json) ? 0 : cli::kExitFailure;
    }
    more.insert(more.begin(), path);
    bool passed = true;
    for (const std::string& file : more) passed &= report(auditFile(file, options, nullptr), options, json);
    return passed ? 0 : cli::kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
    exitOnMappedFileFault("tableaudit");
    return cli::runTool("tableaudit", argc, argv, run);
}
