// SPDX-License-Identifier: BSD-3-Clause
// The sequence options of isorender and isoview on the command line (--iso lists and sweeps,
// --turntable, --views, --rescan), declared once as cli::OptionDecl rows, and the progress a
// sequence prints; the sequence itself is render/sequence/frame_sequence.h.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "render/sequence/frame_sequence.h"
#include "tools/cli.h"

namespace isoplane {
namespace cli {

using isoplane::checkFramePattern;
using isoplane::expandFrames;
using isoplane::Frame;
using isoplane::FrameWriter;
using isoplane::frameFileName;
using isoplane::kMaxFrames;
using isoplane::readViewsFile;

// The sequence options as given on the command line.
struct SequenceOptions : FrameSequence {
    bool quiet = false;              // the parser's --quiet: no progress line and no summary on stderr
    // --rescan: scan the volume for every frame instead of keeping each isovalue's surface cells
    // for its views (RenderOptions::keep_surface_cells); the same images, for measuring.
    bool rescan = false;
};

// --iso, --turntable, --views and --rescan, in the order of isorender's --help. Each apply throws
// isoplane::Error naming the option on a bad value. None has a Python keyword: the Python module
// renders one image per call (its iso is one number).
const std::vector<OptionDecl<SequenceOptions>>& sequenceOptionDecls();

inline void addSequenceOptions(Parser& p, SequenceOptions& s) { declare(p, sequenceOptionDecls(), s); }

// --iso's value: "L" (one isovalue), "L1,L2,..." (a list) or "A:B:STEP" (A, A+STEP, ... up to B
// inclusive, ascending or descending; B itself is included when it lies within 1e-9 steps of the
// grid). Every value finite; at most kMaxFrames values.
std::vector<double> parseIsovalues(const std::string& option, const std::string& text);

// Progress on stderr: a line rewritten in place after every frame when stderr is a terminal (and
// not quiet), then one summary line with frames/s (unless quiet).
class SequenceProgress {
public:
    SequenceProgress(int frames, bool quiet);
    void frameDone(int done);
    // Prints the summary; render_s is the sum of the frames' render times.
    void finish(double render_s);
    double wallSeconds() const;

private:
    int frames_;
    bool quiet_, live_;
    std::chrono::steady_clock::time_point start_;
};

}  // namespace cli
}  // namespace isoplane
