// isorender's options that choose the table and the renderer's settings (--iso, --r, --method,
// --level, --quant, --composite, --normals, --paper, --refine, --clamp-step, --window, --no-skip,
// --no-occlusion, --tables, --table), spelled, defaulted and checked alike by every program that
// renders with the isoplane renderer; the view, lights, output and statistics options are in
// render_cli.h.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "render/renderer.h"
#include "runtime/isoplane.h"
#include "tools/cli.h"
#include "tools/render_cli.h"
#include "tools/table_locator.h"

namespace isoplane {
namespace cli {

constexpr const char* kRenderArgsUsage =
    "  --iso L              isovalue in data units (default: midpoint of the data range)\n"
    "  --r R                quantization range 2..10 (default 8)\n"
    "  --method M           edge-crossings (default) | all-voxels | sans-clamped | vector-area\n"
    "  --level L            the table level l' (default (r-1)/2)\n"
    "  --quant Q            cell (default; section 5.1) | clamp | scale\n"
    "  --composite C        coverage (default) | add (the paper's 'add', section 4.4)\n"
    "  --normals N          central (default) | gradient | table\n"
    "  --paper              the paper's renderer: --composite add --normals table\n"
    "  --refine E           draw cells whose entry's vector-area error exceeds E as 8 sub-cells\n"
    "  --clamp-step S       clamp mode: data units per quantization step (default 1)\n"
    "  --window LO,HI       scale mode: data window mapped onto 0..r-1 (default: data min,max)\n"
    "  --no-skip            visit every block (no empty-space skipping, no occlusion culling)\n"
    "  --no-occlusion       skip empty blocks but draw every surface cell (for measuring)\n"
    "  --tables DIR         table folder (default $ISOPLANE_TABLES or <repo>/tables/generated);\n"
    "                       a missing standard table is built there\n"
    "  --table FILE         use this table file (full or scene table)\n";

struct RenderArgs {
    RenderOptions render;        // iso, quant, composite, normals, refine, clamp, window, skipping
    int r = 8;
    bool have_r = false;
    Method method = Method::EdgeCrossings;
    double level = NAN;          // NaN: (r - 1) / 2
    std::string table_file;      // empty: the standard table in table_dir
    std::string table_dir = defaultTableDir();

    // Consumes argv[i] (advancing i past its value) when it is one of these options, and returns
    // false for any other argument. Throws Error naming the option on a bad value.
    bool parse(int argc, char** argv, int& i) {
        const std::string arg = argv[i];
        RenderOptions& opt = render;
        if (arg == "--iso") {
            opt.iso = numbers(arg, value(argc, argv, i), 1, 1)[0];
        } else if (arg == "--r") {
            r = parseInt(arg, value(argc, argv, i));
            if (r < kMinRange || r > kMaxRange) throw Error("option --r: the range must be 2..10");
            have_r = true;
        } else if (arg == "--method") {
            method = parseName(arg, "method", value(argc, argv, i), kMethodCount, methodName);
        } else if (arg == "--level") {
            level = numbers(arg, value(argc, argv, i), 1, 1)[0];
        } else if (arg == "--quant") {
            const std::string name = value(argc, argv, i);
            if (!parseQuantMode(name.c_str(), &opt.quant))
                throw Error("option --quant: unknown mode '" + name + "' (cell, clamp, scale)");
        } else if (arg == "--composite") {
            const std::string name = value(argc, argv, i);
            if (!parseCompositeMode(name, &opt.composite))
                throw Error("option --composite: unknown operator '" + name + "' (coverage, add)");
        } else if (arg == "--normals") {
            const std::string name = value(argc, argv, i);
            if (!parseNormalSource(name, &opt.normals))
                throw Error("option --normals: unknown source '" + name + "' (gradient, central, table)");
        } else if (arg == "--refine") {
            opt.refine = numbers(arg, value(argc, argv, i), 1, 1)[0];
            if (!(opt.refine >= 0) || !std::isfinite(opt.refine))
                throw Error("option --refine: the bound must be a finite number >= 0");
        } else if (arg == "--paper") {
            opt.composite = CompositeMode::Add;
            opt.normals = NormalSource::Table;
        } else if (arg == "--clamp-step") {
            opt.clamp_step = numbers(arg, value(argc, argv, i), 1, 1)[0];
        } else if (arg == "--window") {
            const std::vector<double> w = numbers(arg, value(argc, argv, i), 2, 2);
            opt.window_lo = w[0], opt.window_hi = w[1];
        } else if (arg == "--no-skip") {
            opt.skip = false;
        } else if (arg == "--no-occlusion") {
            opt.occlusion = false;
        } else if (arg == "--tables") {
            table_dir = value(argc, argv, i);
        } else if (arg == "--table") {
            table_file = value(argc, argv, i);
        } else {
            return false;
        }
        return true;
    }

    double tableLevel() const { return std::isnan(level) ? midpointLevel(r) : level; }
};

}  // namespace cli
}  // namespace isoplane
