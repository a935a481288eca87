// SPDX-License-Identifier: BSD-3-Clause
// Internal to formats/volume: turning a header's placement of the samples (NIfTI sform/qform,
// NRRD space directions, DICOM positions) into Volume's frame, and its value scaling into a
// positive value_scale (SPEC.md, "Orientation" and "Value scaling").
#pragma once

#include "formats/volume/volume.h"

#include <array>
#include <string>

namespace isoplane {
namespace volume_detail {

// axes[w][a]: world component w of one step along the file's index axis a (a = i, j, k).
using AxisMatrix = std::array<std::array<double, 3>, 3>;

struct Placement {
    AxisMatrix axes{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    std::array<double, 3> origin{0, 0, 0};  // world position of the file's sample (0, 0, 0)
    std::string source = "none";            // VolumeOrientation::source
    std::string frame;                      // VolumeOrientation::frame
};

// A step that differs from a world axis by more than this share of its length is oblique.
constexpr double kObliqueTolerance = 1e-4;

// Checks that every file axis runs along one world axis (within kObliqueTolerance) and that they
// run along different ones, then sets v->spacing (the steps' lengths), v->orientation, and, unless
// the file's axes already are the world's in order and sense, permutes and flips the samples
// into a heap copy so that Volume's axis w increases along world axis w. Throws Error naming
// v->source and `field` for an oblique, degenerate or non-finite placement.
void placeVolume(Volume* v, const Placement& placement, const std::string& field);

// Sets value_scale / value_offset from a slope and intercept (slope != 0, both finite). A negative
// slope reflects the samples into a copy (integers v -> ~v, floats v -> -v, exact and in the same
// type), so that value_scale > 0 and "inside" keeps meaning larger physical values.
void applyValueScaling(Volume* v, double slope, double intercept);

// "RAS", "LPS", ...: the anatomical letters of the directions the file's axes increase along, in
// a RAS frame; or "+x-y+z" when `anatomical` is false.
std::string axisDirections(const AxisMatrix& axes, bool anatomical);

}  // namespace volume_detail
}  // namespace isoplane
