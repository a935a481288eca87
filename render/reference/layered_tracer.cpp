// SPDX-License-Identifier: BSD-3-Clause
// One grid traversal for all levels: a cell's crossings of every level are gathered, ordered along
// the ray and visited before the next cell, so the front-to-back order holds across layers. The
// analytic surfaces have too few hits per ray for that to matter: each level's hits are collected
// by restarting its tracer past the previous hit, then merged.
#include "render/reference/layered_tracer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "formats/volume/builtin.h"
#include "render/reference/cubic_root.h"
#include "render/reference/ray_cells.h"
#include "render/reference/trilinear_cell.h"
#include "runtime/isoplane.h"

namespace isoplane {
namespace {

using Vec3 = std::array<double, 3>;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The crossings of one cell's segment [tc, tc + len] with every level in its vertex range, ordered.
void cellCrossings(const double v[8], const long cell[3], const Vec3& o, const Vec3& d, double tc, double len,
                   const std::vector<double>& levels, bool front_only, std::vector<LayerCrossing>* out,
                   TraceCounters* counters) {
    double vmin = kInf, vmax = -kInf;
    for (int i = 0; i < 8; ++i) vmin = std::min(vmin, v[i]), vmax = std::max(vmax, v[i]);
    out->clear();
    Vec3 a, b;
    for (int k = 0; k < 3; ++k) {
        a[k] = o[k] + tc * d[k] - double(cell[k]);
        b[k] = d[k] * len;
    }
    for (size_t li = 0; li < levels.size(); ++li) {
        const double level = levels[li];
        if (!(vmin <= level && level < vmax)) continue;
        ++counters->cells_solved;
        double c[4], roots[3];
        cubicAlongRay(v, a, b, level, c);
        const int n = allCubicRoots(c, 0.0, 1.0, roots, front_only);
        for (int r = 0; r < n; ++r) {
            LayerCrossing x;
            x.layer = int(li);
            Vec3 p;
            for (int k = 0; k < 3; ++k) p[k] = std::clamp(a[k] + roots[r] * b[k], 0.0, 1.0);
            x.hit.t = tc + roots[r] * len;
            x.hit.gradient = trilinearGradient(v, p);
            for (int k = 0; k < 3; ++k) x.hit.cell[size_t(k)] = size_t(cell[k]);
            x.hit.local = p;
            out->push_back(x);
        }
    }
    std::stable_sort(out->begin(), out->end(),
                     [](const LayerCrossing& l, const LayerCrossing& r) { return l.hit.t < r.hit.t; });
}

bool straddlesAny(const MinMaxBlocks& blocks, size_t bi, const std::vector<double>& levels) {
    for (double level : levels)
        if (blocks.straddles(bi, level)) return true;
    return false;
}

// Every crossing along the ray through the blocks straddling any layer (ray_cells.h, the walk of
// the single-surface tracer). false: the visitor ended the ray.
template <class T>
bool traceLayersTyped(const Volume& vol, const MinMaxBlocks& blocks, const std::vector<double>& levels,
                      bool front_only, const Vec3& o, const Vec3& d, double t0, double t1,
                      const CrossingVisitor& visit, TraceCounters* counters) {
    std::vector<LayerCrossing> found;
    std::vector<double> last_t(levels.size(), -kInf);  // a root on a shared face shows in both cells
    const auto straddles = [&](size_t bi) { return straddlesAny(blocks, bi, levels); };
    const auto crossings = [&](const long cell[3], const double v[8], double tc, double tc_exit) {
        cellCrossings(v, cell, o, d, tc, tc_exit - tc, levels, front_only, &found, counters);
        for (const LayerCrossing& x : found) {
            if (x.hit.t <= last_t[size_t(x.layer)]) continue;
            last_t[size_t(x.layer)] = x.hit.t;
            if (!visit(x)) return false;
        }
        return true;
    };
    return walkRayCells<T>(vol, blocks, o, d, t0, t1, straddles, crossings, counters);
}

template <class T>
double trilinearAt(const Volume& vol, const Vec3& q) {
    const T* data = vol.as<T>();
    long cell[3];
    Vec3 local;
    for (int a = 0; a < 3; ++a) {
        const long top = long(vol.dims[size_t(a)]) - 2;
        cell[a] = std::clamp(long(std::floor(q[size_t(a)])), 0L, top);
        local[size_t(a)] = std::clamp(q[size_t(a)] - double(cell[a]), 0.0, 1.0);
    }
    const size_t sy = vol.dims[0], sz = vol.dims[0] * vol.dims[1];
    const size_t base = size_t(cell[0]) + size_t(cell[1]) * sy + size_t(cell[2]) * sz;
    double v[8];
    for (int i = 0; i < 8; ++i) v[i] = double(data[base + ((i >> 2) & 1) + ((i >> 1) & 1) * sy + (i & 1) * sz]);
    return trilinearValue(v, local);
}

}  // namespace

LayeredTracer::LayeredTracer(const Volume& volume, ReferenceSurface surface, const std::vector<double>& levels,
                             bool front_only)
    : volume_(volume), surface_(surface), front_only_(front_only) {
    const size_t n = volume.dims[0];
    for (double level : levels) {
        if (surface == ReferenceSurface::Trilinear) levels_.push_back(volume.storedValue(level));
        else levels_.push_back(level);
        if (surface == ReferenceSurface::AnalyticSphere) spheres_.emplace_back(n, level, front_only);
        if (surface == ReferenceSurface::AnalyticMarschnerLobb) ml_.emplace_back(n, level, front_only);
    }
    if (surface == ReferenceSurface::Trilinear) blocks_ = std::make_unique<MinMaxBlocks>(buildMinMaxBlocks(volume));
}

void LayeredTracer::trace(const Vec3& o, const Vec3& d, double t0, double t1, const CrossingVisitor& visit,
                          TraceCounters* counters) const {
    if (surface_ != ReferenceSurface::Trilinear) return traceAnalytic(o, d, t0, t1, visit);
    visitScalar(volume_.type, [&](auto tag) {
        return traceLayersTyped<typename decltype(tag)::type>(volume_, *blocks_, levels_, front_only_, o, d, t0, t1,
                                                              visit, counters);
    });
}

void LayeredTracer::traceAnalytic(const Vec3& o, const Vec3& d, double t0, double t1,
                                  const CrossingVisitor& visit) const {
    // Past a hit the sphere's closed form finds the next root exactly; Marschner-Lobb's stepping
    // resolves roots 1/64 voxel apart at best, so its restart skips that far.
    const double ml_skip = 1.0 / 64 / std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    std::vector<LayerCrossing> all;
    for (size_t li = 0; li < levels_.size(); ++li) {
        double t = t0;
        LayerCrossing x;
        x.layer = int(li);
        while (t <= t1) {
            const bool hit = surface_ == ReferenceSurface::AnalyticSphere ? spheres_[li].trace(o, d, t, t1, &x.hit)
                                                                          : ml_[li].trace(o, d, t, t1, &x.hit);
            if (!hit) break;
            all.push_back(x);
            t = surface_ == ReferenceSurface::AnalyticSphere ? std::nextafter(x.hit.t, kInf) : x.hit.t + ml_skip;
        }
    }
    std::stable_sort(all.begin(), all.end(),
                     [](const LayerCrossing& l, const LayerCrossing& r) { return l.hit.t < r.hit.t; });
    for (const LayerCrossing& x : all)
        if (!visit(x)) return;
}

bool LayeredTracer::inMaterial(const Vec3& q, int layer) const {
    const double level = levels_[size_t(layer)];
    if (surface_ == ReferenceSurface::AnalyticSphere) return sphereField(q, volume_.dims[0]) > level;
    if (surface_ == ReferenceSurface::AnalyticMarschnerLobb) {
        const double s = 2.0 / (double(volume_.dims[0]) - 1);
        return marschnerLobb(-1 + s * q[0], -1 + s * q[1], -1 + s * q[2]) > level;
    }
    const double f = visitScalar(volume_.type, [&](auto tag) { return trilinearAt<typename decltype(tag)::type>(volume_, q); });
    return f > level;
}

}  // namespace isoplane
