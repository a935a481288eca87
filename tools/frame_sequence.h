// SPDX-License-Identifier: BSD-3-Clause
// The images one isorender process renders warm, one after the other: several views (a turntable
// or a list of views) times several isovalues (a list or a sweep), each written to a file named
// by a pattern with the frame number, with progress on a terminal and frames/s at the end.
// One process pays volume load, table open and the cold first image once for the whole sequence.
#pragma once

#include <chrono>
#include <functional>
#include <future>
#include <string>
#include <vector>

#include "render/view.h"
#include "runtime/isoplane.h"

namespace isoplane {
namespace cli {

// The sequence options as given on the command line. Every parse function throws
// isoplane::Error naming the option (or the file and line) on bad input.
struct SequenceOptions {
    int turntable = 0;               // --turntable N: N azimuths 360/N degrees apart, 0: off
    std::string views_file;          // --views FILE, read by expandFrames
    std::vector<double> isovalues;   // --iso: one value, a list or a sweep; empty: the default
    bool iso_list = false;           // --iso gave a list or a sweep (even of one value)
    bool quiet = false;              // --quiet: no progress line and no summary on stderr
    // --rescan: scan the volume for every frame instead of keeping each isovalue's surface cells
    // for its views (RenderOptions::keep_surface_cells); the same images, for measuring.
    bool rescan = false;

    // Consumes argv[i] (advancing i past its value) when it is --iso, --turntable, --views,
    // --quiet or --rescan, and returns false for any other argument.
    bool parse(int argc, char** argv, int& i);
    // Whether the output names are patterns: any sequence option, whatever its frame count.
    bool isSequence() const { return turntable > 0 || !views_file.empty() || iso_list; }
};

// --iso's value: "L" (one isovalue), "L1,L2,..." (a list) or "A:B:STEP" (A, A+STEP, ... up to B
// inclusive, ascending or descending; B itself is included when it lies within 1e-9 steps of the
// grid). Every value finite; at most kMaxFrames values.
std::vector<double> parseIsovalues(const std::string& option, const std::string& text);

// A views file: one view per line, "AZ,EL" (azimuth and elevation in degrees, as --view) or
// "X,Y,Z" (a view direction, as --view-dir); blank lines and lines starting with # are skipped.
// Each view takes its scale from base. Throws naming the file and line; an empty file is an error.
std::vector<ViewSpec> readViewsFile(const std::string& path, const ViewSpec& base);

// Throws unless pattern holds exactly one integer conversion, %d or %0Nd (N up to 2 digits),
// and no other % but %%, so that every frame gets its own name and snprintf reads one int.
void checkFramePattern(const std::string& pattern, const std::string& option);

// The file name of frame number `frame` of a checked pattern.
std::string frameFileName(const std::string& pattern, int frame);

constexpr int kMaxFrames = 100000;

struct Frame {
    int number = 0;                  // 0..count-1, the number in the file name
    int view_index = 0, iso_index = 0;
    ViewSpec view;
    double iso = 0;
};

// The frames in order: isovalue by isovalue (so that the renderer's per-isovalue state, the
// straddling blocks and the quantization table, is built once per isovalue), each through every
// view. base_view is --view / --view-dir (a turntable starts at its azimuth; the views of a file
// take its scale); without --iso the frames' iso is NaN (the renderer's default). Throws on
// conflicting options (--turntable with --views or with --view-dir), on a bad views file and on
// more than kMaxFrames frames. One frame of base_view without sequence options.
std::vector<Frame> expandFrames(const SequenceOptions& options, const ViewSpec& base_view);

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

// Writes a frame's files on a thread of its own while the next frame renders, so that a sequence
// pays about max(render, write) per frame instead of their sum where a core is free (PNG encoding
// is single-threaded). One write at a time: start() waits for the previous one first.
class FrameWriter {
public:
    ~FrameWriter();
    void start(std::function<void()> write);
    // Waits for the write in flight and returns its seconds (0 when none was started); rethrows
    // its exception.
    double wait();

private:
    std::future<double> pending_;
};

}  // namespace cli
}  // namespace isoplane
