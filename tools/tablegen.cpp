// SPDX-License-Identifier: BSD-3-Clause
// tablegen: writes isoplane table files (paper section 4.1; tablegen/table_set.h does the work).
// See `tablegen --help`.
#include <sys/stat.h>

#include <cctype>
#include <cmath>
#include <chrono>
#include <cstdio>

#include "common/parallel.h"
#include "formats/file_io.h"
#include "formats/volume/builtin.h"
#include "render/scene/scene_tuples.h"
#include "runtime/mapped_files.h"
#include "runtime/methods.h"
#include "tablegen/generate.h"
#include "tablegen/table_set.h"
#include "tools/cli.h"
#include "tools/cli_args.h"
#include "common/json.h"
#include "tools/output_paths.h"
#include "tablegen/standard_tables.h"

using namespace isoplane;

namespace {

constexpr int kSchemeCount = int(Scheme::Exact96) + 1;
constexpr int kQuantModeCount = int(QuantMode::Cell) + 1;

struct Options {
    TableSetRequest set;
    bool all = false;
    std::string manifest_path, scene_volume;
    RenderOptions scene;
};

void addSetOptions(cli::Parser& p, Options& o) {
    TableSetRequest& q = o.set;
    p.value("--r", "LIST", "ranges to generate, e.g. " + cli::supportedRanges() + " (default) or 2,4,8",
            [&q](const std::string& opt, const std::string& v) { q.ranges = cli::parseIntList(opt, v, kMinRange, kMaxRange); })
        .value("--method", "LIST",
               cli::nameList(kMethodCount, methodName, ",") + "\n(default: the standard set's, " +
                   standardMethodNames() + ")",
               [&q](const std::string& opt, const std::string& v) {
                   q.methods.clear();
                   for (const std::string& name : cli::split(v, ','))
                       q.methods.push_back(cli::parseName(opt, "method", name, kMethodCount, methodName));
               })
        .value("--scheme", "S", cli::nameList(kSchemeCount, schemeName) + " (default exact48)",
               [&q](const std::string& opt, const std::string& v) { q.scheme = cli::parseName(opt, "scheme", v, kSchemeCount, schemeName); })
        .value("--level", "L", "the level l' in 0..r-1 (default: the midpoint (r-1)/2 of each r)",
               [&q](const std::string& opt, const std::string& v) {
                   q.level = cli::parseBoundedNumber(opt, v, 0, kMaxRange - 1);
                   q.have_level = true;
               })
        .text("--out", "DIR", "output folder, created if missing", &q.out_dir)
        .flag("--all", "write to the folder the renderers build missing tables in when no --out\n"
              "is given: $ISOPLANE_TABLES, else ~/.local/share/isoplane/tables", &o.all)
        .integer("--threads", "N", "worker threads, 1..1024 (default: all cores)", &q.threads, 1, cli::kMaxThreads)
        .integer("--zstd-level", "N", "zstd level of every section, 1..19 (default 3)", &q.zstd_level, 1, 19)
        .action("--uncompressed", "store the sections raw", [&q] { q.zstd_level = 0; })
        .text("--manifest", "F", "also write a manifest (TSV: file, r, method, scheme, level, entries,\n"
              "bytes, sha256 of the whole file) of the files written, as tables/MANIFEST.tsv", &o.manifest_path);
}

void addSceneOptions(cli::Parser& p, Options& o) {
    RenderOptions& s = o.scene;
    p.text("--scene", "VOLUME", "a scene table: only the classes of VOLUME's surface cells at --iso, as\n"
           "isorender quantizes them (--quant, --clamp-step); one r and the methods given;\n"
           "renderers accept it in place of the full table", &o.scene_volume)
        .number("--iso", "L", "the scene's isovalue (default: the midpoint of its data range)", &s.iso, -HUGE_VAL, HUGE_VAL)
        .value("--quant", "Q", cli::nameList(kQuantModeCount, quantModeName) + " (default cell)",
               [&s](const std::string& opt, const std::string& v) { s.quant = cli::parseName(opt, "mode", v, kQuantModeCount, quantModeName); })
        .positive("--clamp-step", "S", "clamp mode: data units per quantization step, above 0 (default 1)",
                  &s.clamp_step);
}

// The checks that need several options at once; UsageError naming the option.
void checkOptions(const Options& o) {
    const TableSetRequest& q = o.set;
    for (int r : q.ranges) {
        if (q.have_level && q.level > r - 1)
            throw cli::UsageError("option --level: level " + std::to_string(q.level) + " is outside 0..r-1 for r = " +
                                  std::to_string(r));
        if (q.scheme == Scheme::Exact96 && (r % 2 != 0 || (q.have_level && q.level != midpointLevel(r))))
            throw cli::UsageError("option --scheme exact96: valid only for even r at the midpoint level (r-1)/2 (r = " +
                                  std::to_string(r) + ")");
        if (q.scheme == Scheme::Full && r > 8)
            throw cli::UsageError("option --scheme full: r = " + std::to_string(r) + " would need " +
                                  std::to_string(uint64_t(r) * r * r * r * r * r * r * r * 21 >> 20) +
                                  " MiB; use r <= 8");
    }
    if (!o.scene_volume.empty() && q.ranges.size() != 1) throw cli::UsageError("option --scene: give one r (e.g. --r 8)");
    if (!o.scene_volume.empty() && q.scheme != Scheme::Exact48 && q.scheme != Scheme::Exact96)
        throw cli::UsageError("option --scene: scene tables use the exact48 or exact96 scheme");
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The file name of a scene table: the standard name with "-scene-STEM-isoL-QUANT" before the
// extension, STEM the volume's file name up to its first dot with other characters than
// letters, digits and '-' replaced by '-'.
std::string sceneTableName(const std::string& volume_path, const SceneTuples& tuples, const RenderOptions& options,
                           int r, Method m, Scheme scheme, double level) {
    std::string stem = volume_path.substr(volume_path.find_last_of('/') + 1);
    stem = stem.substr(0, stem.find('.'));
    for (char& c : stem)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-') c = '-';
    char suffix[160];
    std::snprintf(suffix, sizeof suffix, "-scene-%s-iso%g-%s.iptab", stem.c_str(), tuples.iso, quantModeName(options.quant));
    const std::string name = standardTableName(r, m, scheme, level);
    return name.substr(0, name.size() - 6) + suffix;
}

// How many of the scene's surface cells land on hole and on ambiguous entries of `t`.
std::pair<uint64_t, uint64_t> holeAndAmbiguousCells(const SceneTuples& tuples, const GeneratedTable& t, int r) {
    const PaperIndexer paper(r);
    uint64_t hole = 0, ambiguous = 0;
    for (size_t k = 0; k < tuples.keys.size(); ++k) {
        uint8_t v[8];
        keyToTuple(tuples.keys[k], v);
        const uint64_t held = rankThroughRemap(paper, t.scene_remap.data(), v).entry;
        if (t.flags[held] & kFlagHole) hole += tuples.cells[k];
        if (t.flags[held] & kFlagAmbiguous) ambiguous += tuples.cells[k];
    }
    return {hole, ambiguous};
}

// tablegen --scene: the classes one volume's surface cells use, one file and one JSON line per
// method.
int writeSceneTables(const Options& o) {
    const TableSetRequest& q = o.set;
    const int r = q.ranges[0];
    const double level = q.have_level ? q.level : midpointLevel(r);
    const auto t0 = std::chrono::steady_clock::now();
    const Volume volume = loadVolumeOrBuiltin(o.scene_volume, VolumeLoadOptions{});
    SceneTuples tuples = sceneTuples(volume, o.scene, r, level);
    // Named and reported in the units --iso takes.
    tuples.iso = volume.physicalValue(tuples.iso);
    tuples.data_min = volume.physicalValue(tuples.data_min);
    tuples.data_max = volume.physicalValue(tuples.data_max);
    if (tuples.surface_cells == 0)
        cli::warn("tablegen", o.scene_volume + " has no surface cell at the isovalue " + json::number(tuples.iso, "%g") +
                                  " (its samples lie in " + json::number(tuples.data_min, "%g") + ".." +
                                  json::number(tuples.data_max, "%g") + "); the scene table holds no class");
    // Before any is written: no scene table may replace the volume's files (or another's).
    std::vector<cli::CommandFile> outputs;
    for (Method m : q.methods)
        outputs.push_back({q.out_dir + "/" + sceneTableName(o.scene_volume, tuples, o.scene, r, m, q.scheme, level),
                           std::string("the ") + methodName(m) + " scene table"});
    cli::refuseOutputsOverInputs(cli::volumeInputs(o.scene_volume, "--scene"), outputs);
    const SchemeEnumeration e = enumerateScheme(q.scheme, r, q.threads);
    for (size_t k = 0; k < q.methods.size(); ++k) {
        const Method m = q.methods[k];
        GeneratedTable t = generateSceneTable(e, m, level, tuples.keys, q.threads);
        const auto cells = holeAndAmbiguousCells(tuples, t, r);
        std::vector<SectionPayload> sections = tableSections(t);
        const std::string& path = outputs[k].path;
        writeTableFile(path, t.params, sections, q.zstd_level);
        struct stat st {};
        ::stat(path.c_str(), &st);
        json::Object j;
        j.add("scene", o.scene_volume).add("iso", tuples.iso, "%g").add("quant", quantModeName(o.scene.quant));
        j.add("r", r).add("method", methodName(m)).add("scheme", schemeName(q.scheme));
        j.add("surface_cells", (unsigned long long)tuples.surface_cells).add("distinct_tuples", tuples.keys.size());
        j.add("classes", (unsigned long long)t.params.entry_count).add("full_classes", (unsigned long long)e.entries);
        j.add("share_of_full_table", double(t.params.entry_count) / double(e.entries), "%.5f");
        j.add("hole_cells", (unsigned long long)cells.first).add("ambiguous_cells", (unsigned long long)cells.second);
        j.add("bytes", (long long)st.st_size).add("seconds", secondsSince(t0), "%.3f").add("file", path);
        std::puts(j.text().c_str());
    }
    return 0;
}

// The full tables of every r and method asked for, with one summary row per file (quiet: none).
int writeStandardTables(const Options& o) {
    const auto start = std::chrono::steady_clock::now();
    // The manifest must not replace a table of the set.
    std::vector<cli::CommandFile> outputs;
    for (int r : o.set.ranges)
        for (Method m : o.set.methods)
            outputs.push_back({o.set.out_dir + "/" + standardTableName(r, m, o.set.scheme, o.set.have_level ? o.set.level : midpointLevel(r)),
                               "a table of the set"});
    outputs.push_back({o.manifest_path, "--manifest"});
    cli::refuseOutputsOverInputs({}, outputs);
    cli::Progress progress("tablegen", "generating and writing tables");
    const std::vector<WrittenTable> tables = writeTableSet(o.set, progress.callback());
    progress.finish();
    uint64_t total_entries = 0, total_bytes = 0;
    if (!cli::quiet())
        std::printf("%-3s %-15s %-8s %10s %12s %8s  %s\n", "r", "method", "scheme", "entries", "bytes", "time_s", "file");
    for (const WrittenTable& t : tables) {
        if (!cli::quiet())
            std::printf("%-3d %-15s %-8s %10llu %12llu %8.3f  %s\n", t.r, methodName(t.method), schemeName(t.scheme),
                        (unsigned long long)t.entries, (unsigned long long)t.bytes, t.seconds, t.path.c_str());
        total_entries += t.entries;
        total_bytes += t.bytes;
    }
    if (!o.manifest_path.empty()) {
        const std::string text = manifestText(tables);
        writeFileAtomically(o.manifest_path, std::vector<uint8_t>(text.begin(), text.end()), "manifest");
    }
    if (!cli::quiet())
        std::printf("total: %llu entries, %llu bytes, %.3f s wall, %d threads\n", (unsigned long long)total_entries,
                    (unsigned long long)total_bytes, secondsSince(start), o.set.threads);
    return 0;
}

int run(int argc, char** argv) {
    Options o;
    o.set.ranges = cli::parseIntList("--r", cli::supportedRanges(), kMinRange, kMaxRange);
    o.set.methods = standardMethods();
    o.set.threads = defaultThreadCount();
    o.set.zstd_level = kStandardZstdLevel;
    cli::Parser p("tablegen", "tablegen --out DIR | --all [--r LIST] [--method LIST] [--scheme S] [--level L]\n"
                  "tablegen --out DIR --scene VOLUME --r R [--iso L] [--quant Q] [--clamp-step S] [--method LIST]",
                  "Writes one table file per (r, method, scheme, level), named\n"
                  "isoplane-r{R}-{method}-{scheme}-L{level}.iptab, and prints one summary row per file\n"
                  "(time_s: the time of its own tasks, fits, compression and writing, plus its share of\n"
                  "its r's enumeration; files are made side by side, so the rows add up to more than the wall time).\n"
                  "Without arguments it prints this text: give --out DIR, or --all for the renderers' folder.");
    addSetOptions(p, o);
    addSceneOptions(p, o);
    if (argc == 1) {
        std::fputs(p.help().c_str(), stderr);
        return cli::kExitUsage;
    }
    if (!p.parse(argc, argv)) return 0;
    if (o.set.out_dir.empty() && !o.all)
        throw cli::UsageError("no output folder: give --out DIR, or --all for the renderers' table folder");
    if (o.set.out_dir.empty()) {
        const std::vector<std::string> dirs = standardTableSearchPath();
        if (dirs.empty()) throw cli::UsageError("option --all: no table folder (HOME is unset): give --out DIR");
        o.set.out_dir = dirs.front();
    }
    checkOptions(o);
    makeFolders(o.set.out_dir, "option --out");
    return o.scene_volume.empty() ? writeStandardTables(o) : writeSceneTables(o);
}

}  // namespace

int main(int argc, char** argv) {
    exitOnMappedFileFault("tablegen");
    return cli::runTool("tablegen", argc, argv, run);
}
