// SPDX-License-Identifier: BSD-3-Clause
// Two-level front-to-back grid traversal (Amanatides and Woo 1987) with exact per-cell roots
// (Parker et al. 1998; Marmitt et al. 2004). The sample type is a template parameter so that the
// original values are read as stored, without a converted copy of the volume.
#include "render/reference/trilinear_tracer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/reference/cubic_root.h"
#include "render/reference/ray_cells.h"
#include "render/reference/trilinear_cell.h"
#include "runtime/isoplane.h"

namespace isoplane {
namespace {

using Vec3 = std::array<double, 3>;
constexpr double kInf = std::numeric_limits<double>::infinity();

template <class T>
bool traceTyped(const Volume& vol, const MinMaxBlocks& blocks, double level, bool front_only, const Vec3& o,
                const Vec3& d, double t0, double t1, SurfaceHit* hit, TraceCounters* counters) {
    const auto straddles = [&](size_t bi) { return blocks.straddles(bi, level); };
    const auto firstHit = [&](const long cell[3], const double v[8], double tc, double tc_exit) {
        double vmin = kInf, vmax = -kInf;
        for (int i = 0; i < 8; ++i) {
            vmin = std::min(vmin, v[i]);
            vmax = std::max(vmax, v[i]);
        }
        if (!(vmin <= level && level < vmax)) return true;
        ++counters->cells_solved;
        Vec3 a, b;
        const double len = tc_exit - tc;
        for (int k = 0; k < 3; ++k) {
            a[k] = o[k] + tc * d[k] - double(cell[k]);
            b[k] = d[k] * len;
        }
        double c[4], s;
        cubicAlongRay(v, a, b, level, c);
        if (!firstCubicRoot(c, 0.0, 1.0, &s, front_only)) return true;
        Vec3 p;
        for (int k = 0; k < 3; ++k) p[k] = std::clamp(a[k] + s * b[k], 0.0, 1.0);
        hit->t = tc + s * len;
        hit->gradient = trilinearGradient(v, p);
        for (int k = 0; k < 3; ++k) hit->cell[size_t(k)] = size_t(cell[k]);
        hit->local = p;
        return false;  // the first hit ends the walk
    };
    return !walkRayCells<T>(vol, blocks, o, d, t0, t1, straddles, firstHit, counters);
}

}  // namespace

bool clipToVolumeBox(const std::array<size_t, 3>& dims, const Vec3& o, const Vec3& d, double* t0, double* t1) {
    double lo = -kInf, hi = kInf;
    for (int a = 0; a < 3; ++a) {
        const double top = double(dims[a]) - 1;
        if (d[a] == 0) {
            if (o[a] < 0 || o[a] > top) return false;
            continue;
        }
        double ta = (0 - o[a]) / d[a], tb = (top - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        lo = std::max(lo, ta);
        hi = std::min(hi, tb);
    }
    *t0 = lo;
    *t1 = hi;
    return lo <= hi;
}

TrilinearTracer::TrilinearTracer(const Volume& volume, const MinMaxBlocks& blocks, double level, bool front_only)
    : volume_(volume), blocks_(blocks), level_(level), front_only_(front_only) {
    for (int a = 0; a < 3; ++a) {
        if (volume.dims[a] < 2 || blocks.cells[a] != volume.dims[a] - 1) {
            throw Error("The reference ray caster needs at least 2 samples on every axis of '" + volume.source +
                        "', and min-max blocks built from it.");
        }
    }
}

bool TrilinearTracer::trace(const Vec3& o, const Vec3& d, double t0, double t1, SurfaceHit* hit,
                            TraceCounters* counters) const {
    return visitScalar(volume_.type, [&](auto tag) {
        return traceTyped<typename decltype(tag)::type>(volume_, blocks_, level_, front_only_, o, d, t0, t1, hit,
                                                         counters);
    });
}

}  // namespace isoplane
