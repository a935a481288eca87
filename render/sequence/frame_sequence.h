// SPDX-License-Identifier: BSD-3-Clause
// The images one renderer draws warm, one after the other: several views (a turntable or a list
// of views) times several isovalues, each written to a file named by a pattern with the frame
// number. One process pays volume load, table open and the cold first image once for the whole
// sequence. The tools parse the options into a FrameSequence (tools/frame_sequence.h).
#pragma once

#include <functional>
#include <future>
#include <string>
#include <vector>

#include "render/camera/camera.h"
#include "runtime/isoplane.h"

namespace isoplane {

constexpr int kMaxFrames = 100000;

// What a sequence is made of, as the options gave it. Every function below throws
// isoplane::Error naming the option (or the file and line) on bad input.
struct FrameSequence {
    int turntable = 0;               // --turntable N: N azimuths 360/N degrees apart, 0: off
    std::string views_file;          // --views FILE, read by expandFrames
    std::vector<double> isovalues;   // --iso: one value, a list or a sweep; empty: the default
    bool iso_list = false;           // --iso gave a list or a sweep (even of one value)

    // Whether the output names are patterns: any sequence option, whatever its frame count.
    bool isSequence() const { return turntable > 0 || !views_file.empty() || iso_list; }
};

// A views file: one view per line, "AZ,EL" (azimuth and elevation in degrees, as --view) or
// "X,Y,Z" (a view direction, as --view-dir); blank lines and lines starting with # are skipped.
// Each view takes its scale from base. Throws naming the file and line; an empty file is an error.
std::vector<ViewSpec> readViewsFile(const std::string& path, const ViewSpec& base);

// Throws unless pattern holds exactly one integer conversion, %d or %0Nd (N up to 2 digits),
// and no other % but %%, so that every frame gets its own name and snprintf reads one int.
void checkFramePattern(const std::string& pattern, const std::string& option);

// The file name of frame number `frame` of a checked pattern.
std::string frameFileName(const std::string& pattern, int frame);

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
std::vector<Frame> expandFrames(const FrameSequence& options, const ViewSpec& base_view);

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

}  // namespace isoplane
