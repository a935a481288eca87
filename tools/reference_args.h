// SPDX-License-Identifier: BSD-3-Clause
// isoref's own options (--iso, --rays, --analytic, --front-only, --normals), declared once
// (cli::OptionDecl) for isoref and the Python module's reference(), so that both check a value
// with the same code and refuse it with the same words. The view, light, output and thread
// options are render_cli.h's, shared with isorender.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "render/reference/reference.h"
#include "tools/cli.h"

namespace isoplane {
namespace cli {

// What isoref's own options set; analytic picks the exact surface of a built-in volume, which
// the caller resolves once it knows the input.
struct ReferenceChoice {
    ReferenceOptions opt;
    bool analytic = false;
};

inline const std::vector<OptionDecl<ReferenceChoice>>& referenceOptionDecls() {
    using R = ReferenceChoice;
    using Str = const std::string&;
    static const std::vector<OptionDecl<R>> decls{
        {"--iso", "L", "isovalue (required unless --surface gives the layers)", "",
         [](R& r, Str o, Str v) { r.opt.iso = parseBoundedNumber(o, v, -HUGE_VAL, HUGE_VAL); }},
        {"--rays", "K", "K x K rays per pixel, 1..64 (default 4)", "rays",
         [](R& r, Str o, Str v) { r.opt.rays = parseInteger(o, v, 1, 64); }},
        {"--analytic", "", "for a built-in volume: its exact surface instead of the trilinear one", "analytic",
         [](R& r, Str, Str) { r.analytic = true; }},
        {"--front-only", "", "only surfaces the ray enters the material through (isorender's front\n"
         "faces); by default the first surface counts, lit two-sided", "front_only",
         [](R& r, Str, Str) { r.opt.front_only = true; }},
        {"--normals", "trilinear|central", "shading normal of the trilinear surface: the cell's own interpolant's\n"
         "gradient (default), or central differences at the cell's 8 corners interpolated\n"
         "trilinearly at the hit (VTK's and volume renderers' smooth normals); no effect\n"
         "with --analytic, whose surfaces use their exact normals", "normals",
         [](R& r, Str o, Str v) {
             if (v == "trilinear") r.opt.normals = ReferenceNormals::Trilinear;
             else if (v == "central") r.opt.normals = ReferenceNormals::CentralDifference;
             else throw UsageError("option " + o + ": '" + v + "' is neither 'trilinear' nor 'central'");
         }},
    };
    return decls;
}

}  // namespace cli
}  // namespace isoplane
