// SPDX-License-Identifier: BSD-3-Clause
// First intersection of a ray with the trilinear isosurface of a volume's original samples: a 3-D
// DDA (Amanatides and Woo, "A fast voxel traversal algorithm for ray tracing", Eurographics 1987)
// over the min-max blocks of render/minmax_blocks.h, and inside every block that can hold the
// surface a second DDA over its cells, front to back; in each cell whose vertex range holds the
// level, the exact cubic of the ray (render/reference/trilinear_cell.h) is solved for its first
// root (render/reference/cubic_root.h). The first cell with a root ends the ray.
#pragma once

#include <array>
#include <cstdint>

#include "formats/volume/volume.h"
#include "render/minmax_blocks.h"

namespace isoplane {

// Index space: voxel (x, y, z) at point (x, y, z). A ray is q(t) = origin + t * dir.
struct SurfaceHit {
    double t = 0;                          // ray parameter of the hit
    std::array<double, 3> gradient{0, 0, 0};  // df/dq of the interpolant at the hit (per index unit)
    // The cell hit (its lowest corner) and the hit in its local coordinates [0, 1]^3, for normals
    // computed from more than the cell's own samples; set by the trilinear tracer only.
    std::array<size_t, 3> cell{0, 0, 0};
    std::array<double, 3> local{0, 0, 0};
};

struct TraceCounters {
    uint64_t blocks_visited = 0;  // blocks the ray entered
    uint64_t cells_solved = 0;    // cells whose cubic was examined
};

// Clips the ray to the volume's box [0, dims - 1]; false when it misses. dir must be nonzero.
bool clipToVolumeBox(const std::array<size_t, 3>& dims, const std::array<double, 3>& origin,
                     const std::array<double, 3>& dir, double* t0, double* t1);

class TrilinearTracer {
public:
    // volume and blocks (built from this volume) must outlive the tracer. Cells and blocks take
    // part when min <= level < max over their vertices (a vertex equal to the level is "below",
    // as in runtime/isoplane.h), so the surface found is the one isorender's cells describe.
    // With front_only, only a crossing into values above the level counts (the ray entering a bright
    // object: isorender's front faces), and the ray goes on past the others.
    TrilinearTracer(const Volume& volume, const MinMaxBlocks& blocks, double level, bool front_only = false);

    // The first hit in [t0, t1] (normally from clipToVolumeBox); thread-safe.
    bool trace(const std::array<double, 3>& origin, const std::array<double, 3>& dir, double t0, double t1,
               SurfaceHit* hit, TraceCounters* counters) const;

private:
    const Volume& volume_;
    const MinMaxBlocks& blocks_;
    double level_;
    bool front_only_;
};

}  // namespace isoplane
