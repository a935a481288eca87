// SPDX-License-Identifier: BSD-3-Clause
// The options of every program that renders with the isoplane renderer (isorender, isorender-mpi),
// declared once on the shared parser (tools/cli.h) so that they are spelled, defaulted, checked
// and described alike: the table (--r, --method, --level, --tables, --table), the renderer's
// settings (--quant, --composite, --normals, --paper, --refine, --clamp-step, --window,
// --no-skip, --no-occlusion, --audit-occlusion) and the --help rows of render_cli.h's view,
// light, raw-layout, output, thread and statistics options. --iso is each program's own: a list
// or sweep in isorender, one value in isorender-mpi.
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "render/renderer.h"
#include "runtime/isoplane.h"
#include "tools/cli.h"
#include "tools/render_cli.h"
#include "tablegen/standard_tables.h"

namespace isoplane {
namespace cli {

constexpr int kQuantModeCount = int(QuantMode::Cell) + 1;
constexpr int kCompositeModeCount = int(CompositeMode::Coverage) + 1;
constexpr int kNormalSourceCount = int(NormalSource::Central) + 1;

// The --help rows of SharedRenderOptions (render_cli.h), which parses them as a Parser::group.
constexpr const char* kSharedRenderRows =
    "  --view AZ,EL          azimuth and elevation of the eye in degrees (default 30,20)\n"
    "  --view-dir X,Y,Z      view direction from the eye into the scene, instead of --view\n"
    "  --scale S             pixels per minimum voxel spacing (default 1)\n"
    "  --size WxH            the image's size in pixels, the volume fitted into it (instead of --scale)\n"
    "  --frame box|sphere    frame the volume's box (default for one view) or its bounding sphere\n"
    "                        (default for several views: every frame the same size)\n"
    "  --light X,Y,Z[,R,G,B] directional light towards (X,Y,Z) with colour; repeatable;\n"
    "                        replaces the default headlight (--headlight adds it back)\n"
    "  --headlight           add a white light from the eye\n"
    "  --color R,G,B         surface colour in 0..1 (default 0.90,0.86,0.78)\n"
    "  --threads N           render threads, 1..256 (default: all cores)\n"
    "  --raw-dims X,Y,Z --raw-type T [--raw-spacing SX,SY,SZ] [--raw-big-endian]\n"
    "  [--raw-header-bytes N] layout of a headerless raw INPUT (--raw-header N also works)\n"
    "  -o, --output FILE     PNG to write (RGBA; opaque with --background)\n"
    "  --png16               16-bit PNG\n"
    "  --background R,G,B    composite over this colour (0..1) and write an opaque PNG\n"
    "  --raw-out FILE        also write the float RGBA image (formats/image/SPEC.md)\n"
    "  --stats               print render statistics as JSON on stdout (one object per image)\n";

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

inline void addTableOptions(Parser& p, TableChoice& c) {
    p.value("--r", "R", "quantization range " + supportedRanges() + " (default 8)",
            [&c](const std::string& o, const std::string& v) {
                c.r = checkRange(o, parseInteger(o, v, -1000000000, 1000000000));
                c.have_r = true;
            })
        .value("--method", "M", nameList(kMethodCount, methodName) + " (default edge-crossings)",
               [&c](const std::string& o, const std::string& v) {
                   c.method = parseName(o, "method", v, kMethodCount, methodName);
               })
        .number("--level", "L", "the table level l' (default (r-1)/2)", &c.level, 0, kMaxRange - 1)
        .text("--tables", "DIR", "table folder (default $ISOPLANE_TABLES, else the user's\n"
              "~/.local/share/isoplane/tables, then the installed\n"
              "share/isoplane/tables); a missing standard table is built\n"
              "there (in the user's folder when none is given)", &c.dir)
        .text("--table", "FILE", "use this table file (full or scene table)", &c.file);
}

inline void addRenderOptions(Parser& p, RenderOptions& opt) {
    p.value("--quant", "Q", nameList(kQuantModeCount, quantModeName) + " (default cell; section 5.1)",
            [&opt](const std::string& o, const std::string& v) {
                opt.quant = parseName(o, "mode", v, kQuantModeCount, quantModeName);
            })
        .value("--composite", "C", nameList(kCompositeModeCount, compositeModeName) +
               ": the paper's 'add' over the cell's\nprojection (section 4.4), or coverage (default: 4x4 sub-sample "
               "masks of each\nfragment's polygon, united)",
               [&opt](const std::string& o, const std::string& v) {
                   opt.composite = parseName(o, "operator", v, kCompositeModeCount, compositeModeName);
               })
        .value("--normals", "N", nameList(kNormalSourceCount, normalSourceName) +
               ": the isoplane table's normal, the cell's\nown trilinear gradient, or central (default: central "
               "differences of the real\nsamples at the cell's corners, interpolated at the fragment: VTK's smooth normals)",
               [&opt](const std::string& o, const std::string& v) {
                   opt.normals = parseName(o, "source", v, kNormalSourceCount, normalSourceName);
               })
        .action("--paper", "the paper's renderer: --composite add --normals table", [&opt] {
            opt.composite = CompositeMode::Add;
            opt.normals = NormalSource::Table;
        })
        .number("--refine", "E", "draw cells whose table entry's vector-area error exceeds E as 8 sub-cells\n"
                "(paper section 7; needs a table with entry errors: tableerror --write)", &opt.refine, 0, HUGE_VAL)
        .positive("--clamp-step", "S", "clamp mode: physical units per quantization step, above 0 (default 1)",
                  &opt.clamp_step)
        .value("--window", "LO,HI", "scale mode: physical window mapped onto 0..r-1 (default: data min,max)",
               [&opt](const std::string& o, const std::string& v) {
                   const std::vector<double> w = numbers(o, v, 2, 2);
                   opt.window_lo = w[0], opt.window_hi = w[1];
               })
        .action("--no-skip", "visit every block (no empty-space skipping, no occlusion culling)",
                [&opt] { opt.skip = false; })
        .action("--no-occlusion", "skip empty blocks but draw every surface cell (for measuring)",
                [&opt] { opt.occlusion = false; })
        .flag("--audit-occlusion", "count in --stats the drawn cells that change a pixel (cells_changing;\n"
              "one thread)", &opt.audit_occlusion);
}

}  // namespace cli
}  // namespace isoplane
