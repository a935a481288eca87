// SPDX-License-Identifier: BSD-3-Clause
// The options of every program that renders with the isoplane renderer (isorender,
// isorender-mpi, isoview) and of the Python module's render(), declared once (cli::OptionDecl)
// so that they are spelled, defaulted, checked and described alike: the table (--r, --method,
// --level, --tables, --table) and the renderer's settings (--quant, --composite, --normals,
// --paper, --refine, --clamp-step, --window, --no-skip, --no-occlusion, --audit-occlusion);
// render_cli.h declares the view, light, raw-layout, output, thread and statistics options.
// --iso is each program's own: a list or sweep in isorender, one value in isorender-mpi.
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "render/ops/operators.h"
#include "render/renderer.h"
#include "runtime/isoplane.h"
#include "tools/cli.h"
#include "tools/render_cli.h"
#include "tablegen/standard_tables.h"

namespace isoplane {
namespace cli {

constexpr int kQuantModeCount = int(QuantMode::Cell) + 1;
constexpr int kCompositeModeCount = kCompositeOperatorCount;  // the operator list (render/ops/operators.h)
constexpr int kNormalSourceCount = int(NormalSource::Central) + 1;

// The table a render uses.
struct TableChoice {
    int r = 8;
    bool have_r = false;         // --r given: the table opened must be made for it
    Method method = Method::EdgeCrossings;
    double level = NAN;          // NaN: midpointLevel(r)
    std::string file;            // --table; empty: the standard table in dir
    std::string dir;             // --tables; empty: the search order of standard_tables.h

    double tableLevel() const { return std::isnan(level) ? midpointLevel(r) : level; }
    // The folder of the standard table: dir, or the first folder of the search path holding it.
    std::string tableDir() const { return standardTableDir(dir, r, method, Scheme::Exact48, tableLevel()); }
    // --table's file, or the standard table's path in tableDir().
    std::string path() const {
        return file.empty() ? standardTablePath(tableDir(), r, method, Scheme::Exact48, tableLevel()) : file;
    }
    // Without --table: generates the standard table with `threads` threads when its file does not
    // exist, telling on_build its path first (standard_tables.h). Error when it cannot be built.
    void ensureBuilt(int threads, const std::function<void(const std::string& path)>& on_build) const {
        if (file.empty()) ensureStandardTable(tableDir(), r, method, Scheme::Exact48, tableLevel(), threads, on_build);
    }
    // path() opened with its header and directory checked; uncompressed sections are used in
    // place, so that only the pages a scene touches are read (tableaudit verifies every
    // checksum). Error when the file cannot be opened, or --r was given and the table's r differs.
    // A refused or replaced cache entry is a warning of `tool`'s.
    Table open(const std::string& tool = "isorender") const {
        const std::string name = path();
        Table table = Table::open(name, Verify::Structure);
        if (!table.info().cache_message.empty()) warn(tool, table.info().cache_message);
        if (have_r && table.info().r != r)
            throw Error("option --r: " + std::to_string(r) + " differs from the table " + name + ", made for r = " +
                        std::to_string(table.info().r) + " (leave out --r to use the table's)");
        return table;
    }
};

// --method's names and help, one named function so that a registry of table methods can give them.
inline std::string methodNames(const char* separator = " | ") { return nameList(kMethodCount, methodName, separator); }

// The table options (--r, --method, --level, --tables, --table), declared once for the programs
// and the Python module.
inline const std::vector<OptionDecl<TableChoice>>& tableOptionDecls() {
    using Str = const std::string&;
    static const std::vector<OptionDecl<TableChoice>> decls{
        {"--r", "R", "quantization range " + supportedRanges() + " (default 8)", "r",
         [](TableChoice& c, Str o, Str v) {
             c.r = checkRange(o, parseInteger(o, v, -1000000000, 1000000000));
             c.have_r = true;
         }},
        {"--method", "M", methodNames() + " (default edge-crossings)", "method",
         [](TableChoice& c, Str o, Str v) { c.method = parseName(o, "method", v, kMethodCount, methodName); }},
        {"--level", "L", "the table level l' (default (r-1)/2)", "level",
         [](TableChoice& c, Str o, Str v) { c.level = parseBoundedNumber(o, v, 0, kMaxRange - 1); }},
        {"--tables", "DIR", "table folder (default $ISOPLANE_TABLES, else the user's\n"
         "~/.local/share/isoplane/tables, then the installed\n"
         "share/isoplane/tables); a missing standard table is built\n"
         "there (in the user's folder when none is given)", "tables",
         [](TableChoice& c, Str, Str v) { c.dir = v; }},
        {"--table", "FILE", "use this table file (full or scene table)", "table",
         [](TableChoice& c, Str, Str v) { c.file = v; }},
    };
    return decls;
}

// The renderer's settings, declared once for the programs and the Python module.
inline const std::vector<OptionDecl<RenderOptions>>& rendererOptionDecls() {
    using Str = const std::string&;
    static const std::vector<OptionDecl<RenderOptions>> decls{
        {"--quant", "Q", nameList(kQuantModeCount, quantModeName) + " (default cell; section 5.1)", "quant",
         [](RenderOptions& opt, Str o, Str v) { opt.quant = parseName(o, "mode", v, kQuantModeCount, quantModeName); }},
        {"--composite", "C", nameList(kCompositeModeCount, compositeModeName) +
         ": the paper's 'add' over the cell's\nprojection (section 4.4), or coverage (default: 4x4 sub-sample "
         "masks of each\nfragment's polygon, united),\nor over (translucent --surface layers, per sub-sample)", "composite",
         [](RenderOptions& opt, Str o, Str v) {
             opt.composite = parseName(o, "operator", v, kCompositeModeCount, compositeModeName);
         }},
        {"--normals", "N", nameList(kNormalSourceCount, normalSourceName) +
         ": the isoplane table's normal, the cell's\nown trilinear gradient, or central (default: central "
         "differences of the real\nsamples at the cell's corners, interpolated at the fragment: VTK's smooth normals)",
         "normals",
         [](RenderOptions& opt, Str o, Str v) {
             opt.normals = parseName(o, "source", v, kNormalSourceCount, normalSourceName);
         }},
        {"--paper", "", "the paper's renderer: --composite add --normals table", "paper",
         [](RenderOptions& opt, Str, Str) {
             opt.composite = CompositeMode::Add;
             opt.normals = NormalSource::Table;
         }},
        {"--refine", "E", "draw cells whose table entry's vector-area error exceeds E as 8 sub-cells\n"
         "(paper section 7; needs a table with entry errors: tableerror --write)", "refine",
         [](RenderOptions& opt, Str o, Str v) { opt.refine = parseBoundedNumber(o, v, 0, HUGE_VAL); }},
        {"--clamp-step", "S", "clamp mode: physical units per quantization step, above 0 (default 1)", "clamp_step",
         [](RenderOptions& opt, Str o, Str v) { opt.clamp_step = parsePositiveNumber(o, v); }},
        {"--window", "LO,HI", "scale mode: physical window mapped onto 0..r-1 (default: data min,max)", "window",
         [](RenderOptions& opt, Str o, Str v) {
             const std::vector<double> w = numbers(o, v, 2, 2);
             opt.window_lo = w[0], opt.window_hi = w[1];
         }},
        {"--no-skip", "", "visit every block (no empty-space skipping, no occlusion culling)", "skip",
         [](RenderOptions& opt, Str, Str) { opt.skip = false; }, true},
        {"--no-occlusion", "", "skip empty blocks but draw every surface cell (for measuring)", "occlusion",
         [](RenderOptions& opt, Str, Str) { opt.occlusion = false; }, true},
        {"--audit-occlusion", "", "count in --stats the drawn cells that change a pixel (cells_changing;\n"
         "one thread)", "", [](RenderOptions& opt, Str, Str) { opt.audit_occlusion = true; }},
    };
    return decls;
}

inline void addTableOptions(Parser& p, TableChoice& c) { declare(p, tableOptionDecls(), c); }
inline void addRenderOptions(Parser& p, RenderOptions& opt) { declare(p, rendererOptionDecls(), opt); }

}  // namespace cli
}  // namespace isoplane
