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

bool SequenceOptions::parse(int argc, char** argv, int& i) {
    const std::string arg = argv[i];
    if (arg == "--iso") {
        const std::string text = value(argc, argv, i);
        isovalues = parseIsovalues(arg, text);
        iso_list = text.find_first_of(",:") != std::string::npos;
    } else if (arg == "--turntable") {
        turntable = parseInt(arg, value(argc, argv, i));
        if (turntable < 1 || turntable > kMaxFrames)
            throw Error("option --turntable: the frame count must be 1.." + std::to_string(kMaxFrames));
    } else if (arg == "--views") {
        views_file = value(argc, argv, i);
    } else if (arg == "--quiet") {
        quiet = true;
    } else if (arg == "--rescan") {
        rescan = true;
    } else {
        return false;
    }
    return true;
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
