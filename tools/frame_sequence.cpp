// SPDX-License-Identifier: BSD-3-Clause
// The sequence options on the command line and the sequence's progress (frame_sequence.h).
#include "tools/frame_sequence.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "tools/render_cli.h"

namespace isoplane {
namespace cli {

std::vector<double> parseIsovalues(const std::string& option, const std::string& text) {
    const std::vector<std::string> parts = split(text, ':');
    if (parts.size() == 1) return numbers(option, text, 1, size_t(kMaxFrames));
    if (parts.size() != 3)
        throw Error("option " + option + ": '" + text + "' is neither L, L1,L2,... nor a sweep A:B:STEP");
    const double a = parseFiniteNumber(option, parts[0]), b = parseFiniteNumber(option, parts[1]);
    const double step = parseFiniteNumber(option, parts[2]);
    if (step == 0) throw Error("option " + option + ": the sweep '" + text + "' has step 0");
    const double steps = (b - a) / step;
    if (steps < 0)
        throw Error("option " + option + ": the sweep '" + text + "' never reaches " + parts[1] + " from " + parts[0] +
                    " in steps of " + parts[2]);
    // Checked before the list is built, so that a tiny step is refused at once.
    if (!(steps < kMaxFrames))
        throw Error("option " + option + ": the sweep '" + text + "' has more than " + std::to_string(kMaxFrames) +
                    " isovalues");
    // The 1e-9 lets B count when rounding puts it a hair past the last step (0:1:0.1).
    const int count = int(std::floor(steps + 1e-9)) + 1;
    std::vector<double> out;
    for (int k = 0; k < count; ++k) out.push_back(k + 1 == count && std::fabs(steps - (count - 1)) < 1e-9 ? b : a + k * step);
    return out;
}

const std::vector<OptionDecl<SequenceOptions>>& sequenceOptionDecls() {
    using S = SequenceOptions;
    using Str = const std::string&;
    static const std::vector<OptionDecl<SequenceOptions>> decls{
        {"--iso", "L", "isovalue in physical units (NIfTI/DICOM scaling applied; default: the\n"
         "midpoint of the data range); a list\n"
         "L1,L2,... or a sweep A:B:STEP (B included) renders one image each", "",
         [](S& s, Str o, Str v) {
             s.isovalues = parseIsovalues(o, v);
             s.iso_list = v.find_first_of(",:") != std::string::npos;
         }},
        {"--turntable", "N", "N views, the azimuth turned by 360/N degrees each time from --view's\n"
         "(with --eye: the eye turned about the vertical through --look-at)", "",
         [](S& s, Str o, Str v) {
             s.turntable = parseInt(o, v);
             if (s.turntable < 1 || s.turntable > kMaxFrames)
                 throw Error("option " + o + ": the frame count must be 1.." + std::to_string(kMaxFrames));
         }},
        {"--views", "FILE", "the views of FILE, one a line: AZ,EL (as --view) or X,Y,Z (as --view-dir)", "",
         [](S& s, Str, Str v) { s.views_file = v; }},
        {"--rescan", "", "scan the volume for every frame instead of keeping each isovalue's surface\n"
         "cells for its other views (the same images; for measuring)", "",
         [](S& s, Str, Str) { s.rescan = true; }},
    };
    return decls;
}

SequenceProgress::SequenceProgress(int frames, bool quiet)
    : frames_(frames), quiet_(quiet), live_(!quiet && isatty(2)), start_(std::chrono::steady_clock::now()) {}

double SequenceProgress::wallSeconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void SequenceProgress::frameDone(int done) {
    if (!live_) return;
    const double wall = wallSeconds();
    std::fprintf(stderr, "\risorender: frame %d of %d, %.1f frames/s", done, frames_, wall > 0 ? done / wall : 0.0);
    std::fflush(stderr);
}

void SequenceProgress::finish(double render_s) {
    if (quiet_) return;
    const double wall = wallSeconds();
    std::fprintf(stderr, "%sisorender: %d frames in %.3f s: %.1f frames/s (rendering alone %.1f frames/s)\n",
                 live_ ? "\n" : "", frames_, wall, frames_ / wall, render_s > 0 ? frames_ / render_s : 0.0);
}

}  // namespace cli
}  // namespace isoplane
