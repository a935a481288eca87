// SPDX-License-Identifier: BSD-3-Clause
// Every crossing of a ray with several isosurfaces at once, front to back, for the layered
// reference: the trilinear surfaces of a volume's samples in one traversal of the grid (the cells of
// grid_dda.h, min-max blocks skipped unless they straddle some level, every root of each level's
// cubic in each cell, render/reference/cubic_root.h), or the exact surfaces of a built-in volume
// (analytic_tracer.h) hit after hit. Same index space and hit record as trilinear_tracer.h.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <vector>

#include "formats/volume/volume.h"
#include "render/minmax_blocks.h"
#include "render/reference/analytic_tracer.h"
#include "render/reference/reference.h"
#include "render/reference/trilinear_tracer.h"

namespace isoplane {

struct LayerCrossing {
    int layer = 0;  // index into the levels the tracer was built with
    SurfaceHit hit;
};

// Called for each crossing in increasing t; returning false ends the ray.
using CrossingVisitor = std::function<bool(const LayerCrossing&)>;

class LayeredTracer {
public:
    // levels: one per layer, in physical units like SurfaceLayer::iso. For the analytic surfaces the
    // volume must be the matching built-in (checked by the caller). With front_only, only crossings
    // into the material of a level (values rising through it) count.
    LayeredTracer(const Volume& volume, ReferenceSurface surface, const std::vector<double>& levels, bool front_only);

    // Visits every crossing of every level in [t0, t1], front to back (a crossing on a face shared
    // by two cells is visited once). Thread-safe.
    void trace(const std::array<double, 3>& origin, const std::array<double, 3>& dir, double t0, double t1,
               const CrossingVisitor& visit, TraceCounters* counters) const;

    // Whether index-space point q (inside the volume's box) lies in the material of level `layer`:
    // the interpolant (or the exact field) strictly on the side a single surface's front faces
    // look out of, i.e. above the level in stored units.
    bool inMaterial(const std::array<double, 3>& q, int layer) const;

private:
    void traceAnalytic(const std::array<double, 3>& origin, const std::array<double, 3>& dir, double t0, double t1,
                       const CrossingVisitor& visit) const;

    const Volume& volume_;
    ReferenceSurface surface_;
    std::vector<double> levels_;  // stored units for the trilinear surface, field units otherwise
    bool front_only_;
    std::unique_ptr<MinMaxBlocks> blocks_;
    std::vector<SphereTracer> spheres_;
    std::vector<MarschnerLobbTracer> ml_;
};

}  // namespace isoplane
