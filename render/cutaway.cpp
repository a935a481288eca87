// SPDX-License-Identifier: BSD-3-Clause
// The kept region of a cut-away, the fragments' cuts and the caps (render/cutaway.h).
#include "render/cutaway.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "render/composite.h"
#include "runtime/isoplane.h"

namespace isoplane {
namespace {

const char* const kAxisNames[3] = {"x", "y", "z"};

std::string number(double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", x);
    return text;
}

// Whether the half-space keeps every corner of the volume's index box [0, dims - 1].
bool keepsWholeBox(const IndexHalfSpace& h, const std::array<size_t, 3>& dims) {
    double reach = 0;
    for (int k = 0; k < 3; ++k) reach += std::max(0.0, h.m[k] * double(dims[k] - 1));
    return reach <= h.d;
}

void addCropFaces(const Cutaway& cut, const std::array<size_t, 3>& dims, std::vector<IndexHalfSpace>& out) {
    for (int a = 0; a < 3; ++a) {
        const double lo = cut.crop[a][0], hi = cut.crop[a][1], last = double(dims[a] - 1);
        if (!(std::isfinite(lo) && std::isfinite(hi) && lo >= 0 && lo < hi && hi <= last))
            throw Error(std::string("The crop range ") + number(lo) + ":" + number(hi) + " along " + kAxisNames[a] +
                        " is outside the volume's samples 0:" + number(last) + " (it needs 0 <= lo < hi <= " +
                        number(last) + ").");
        IndexHalfSpace low, high;
        low.m[a] = -1, low.d = -lo, low.normal[a] = -1;
        high.m[a] = 1, high.d = hi, high.normal[a] = 1;
        out.push_back(low);
        out.push_back(high);
    }
}

}  // namespace

KeptRegion makeKeptRegion(const Cutaway& cut, const std::array<size_t, 3>& dims,
                          const std::array<double, 3>& spacing) {
    if (cut.planes.size() > size_t(Cutaway::kMaxPlanes))
        throw Error("At most " + std::to_string(Cutaway::kMaxPlanes) + " clip planes are drawn, not " +
                    std::to_string(cut.planes.size()) + ".");
    KeptRegion region;
    region.dims = dims;
    region.spacing = spacing;
    region.cap = cut.cap;
    for (int a = 0; a < 3; ++a) {
        region.box_lo[a] = cut.has_crop ? cut.crop[a][0] : 0.0;
        region.box_hi[a] = cut.has_crop ? cut.crop[a][1] : double(dims[a] - 1);
    }
    std::vector<IndexHalfSpace> all;
    if (cut.has_crop) addCropFaces(cut, dims, all);
    for (const std::array<double, 4>& p : cut.planes) {
        const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        if (!std::isfinite(len + p[3]) || !(len > 0))
            throw Error("The clip plane " + number(p[0]) + "," + number(p[1]) + "," + number(p[2]) + "," + number(p[3]) +
                        " needs finite numbers and a normal that is not zero.");
        IndexHalfSpace h;
        for (int k = 0; k < 3; ++k) h.m[k] = p[k] * spacing[k], h.normal[k] = p[k] / len;
        h.d = p[3];
        all.push_back(h);
    }
    for (const IndexHalfSpace& h : all)
        if (!keepsWholeBox(h, dims)) region.cuts.push_back(h);
    return region;
}

void shadeCaps(KeptRegion& region, const Lighting& lighting, const std::array<double, 3>& d) {
    region.cap_colors.clear();
    for (const IndexHalfSpace& h : region.cuts) {
        const std::array<double, 3> c = shade(lighting, h.normal, d);
        uint32_t e = 0;
        for (int k = 0; k < 3; ++k) e |= uint32_t(std::lround(std::clamp(c[k], 0.0, 1.0) * 255.0)) << (8 * k);
        region.cap_colors.push_back(e);
    }
}

FragmentCut fragmentCut(const KeptRegion& region, const CoverageView& view, const float nf[3], float rho,
                        const std::array<size_t, 3>& cell, float fu, float fv) {
    FragmentCut f;
    f.ou = float(view.vertex0[0]) + fu;
    f.ov = float(view.vertex0[1]) + fv;
    double ne = 0, na = 0, nb = 0;
    for (int k = 0; k < 3; ++k) ne += nf[k] * view.e[k], na += nf[k] * view.a[k], nb += nf[k] * view.b[k];
    if (!(ne > 0)) {
        f.none = true;
        return f;
    }
    for (const IndexHalfSpace& h : region.cuts) {
        double me = 0, ma = 0, mb = 0, mc = 0;
        for (int k = 0; k < 3; ++k) {
            me += h.m[k] * view.e[k], ma += h.m[k] * view.a[k], mb += h.m[k] * view.b[k];
            mc += h.m[k] * double(cell[k]);
        }
        // m.x(s) - d with x(s) = cell + (e rho + s_u G + s_v H) / (n.e) (render/coverage.h).
        f.base[f.count] = float(mc - h.d + me * double(rho) / ne);
        f.du[f.count] = float(ma - na * me / ne);
        f.dv[f.count] = float(mb - nb * me / ne);
        ++f.count;
    }
    return f;
}

namespace {

// An affine function of the image point (x, y), pixels.
struct Affine {
    double c = 0, x = 0, y = 0;
    double at(double px, double py) const { return c + x * px + y * py; }
};

// Per sub-sample ray q(t) = q0(x, y) + t dir (index coordinates), the ray parameter at which it
// crosses each box face and each cut's plane, as affine functions of the image point (x, y): the
// orthographic rays are parallel, so no division is left per sub-sample.
struct CapRays {
    std::array<Affine, 3> q0;
    std::array<double, 3> dir{};
    std::vector<Affine> box_enter, box_leave;  // the volume box's slabs of the axes dir crosses
    std::vector<Affine> box_outside;            // axes dir runs along: outside the slab when > 0
    std::vector<Affine> cut_enter, cut_leave;   // crossings into and out of the cuts' half-spaces
    std::vector<int> enter_cut;                 // cut_enter[i] is cut enter_cut[i]'s
    std::vector<Affine> cut_outside;            // cuts parallel to the rays: outside when > 0
    int col0 = 0, col1 = -1, row0 = 0, row1 = -1;  // the pixels the kept box can project to
};

Affine scaled(const Affine& a, double f, double offset) { return {(a.c + offset) * f, a.x * f, a.y * f}; }

// The pixel rectangle (inclusive) of the projection of the volume box, or of the crop box.
void capRectangle(const KeptRegion& region, const Camera& cam, CapRays& r) {
    double u0 = HUGE_VAL, u1 = -HUGE_VAL, v0 = HUGE_VAL, v1 = -HUGE_VAL;
    for (int i = 0; i < 8; ++i) {
        std::array<double, 3> p;
        for (int k = 0; k < 3; ++k) p[k] = ((i >> k) & 1 ? region.box_hi[k] : region.box_lo[k]) * region.spacing[k];
        u0 = std::min(u0, cam.px(p)), u1 = std::max(u1, cam.px(p));
        v0 = std::min(v0, cam.py(p)), v1 = std::max(v1, cam.py(p));
    }
    r.col0 = std::max(0, int(std::floor(u0)) - 1), r.col1 = std::min(cam.width - 1, int(std::floor(u1)) + 1);
    r.row0 = std::max(0, int(std::floor(v0)) - 1), r.row1 = std::min(cam.height - 1, int(std::floor(v1)) + 1);
}

CapRays capRays(const KeptRegion& region, const Camera& cam) {
    CapRays r;
    const std::array<double, 3>& S = region.spacing;
    for (int k = 0; k < 3; ++k) {
        // World q0 = (origin_u + x ps) u + (origin_v + y ps) v, in index units.
        r.q0[k].c = (cam.origin_u * cam.u[k] + cam.origin_v * cam.v[k]) / S[k];
        r.q0[k].x = cam.pixel_size * cam.u[k] / S[k];
        r.q0[k].y = cam.pixel_size * cam.v[k] / S[k];
        r.dir[k] = cam.d[k] / S[k];
        const double top = double(region.dims[k] - 1);
        if (r.dir[k] == 0) {
            r.box_outside.push_back(scaled(r.q0[k], -1, 0));               // q0 < 0
            r.box_outside.push_back(scaled(r.q0[k], 1, -top));             // q0 > top
            continue;
        }
        // q0 + t dir = 0 at t = -q0 / dir, = top at t = (top - q0) / dir.
        const Affine at_zero = scaled(r.q0[k], -1 / r.dir[k], 0), at_top = scaled(r.q0[k], -1 / r.dir[k], -top);
        r.box_enter.push_back(r.dir[k] > 0 ? at_zero : at_top);
        r.box_leave.push_back(r.dir[k] > 0 ? at_top : at_zero);
    }
    for (size_t i = 0; i < region.cuts.size(); ++i) {
        const IndexHalfSpace& h = region.cuts[i];
        double a = 0;
        Affine value{-h.d, 0, 0};  // m.q0 - d
        for (int k = 0; k < 3; ++k) {
            a += h.m[k] * r.dir[k];
            value.c += h.m[k] * r.q0[k].c, value.x += h.m[k] * r.q0[k].x, value.y += h.m[k] * r.q0[k].y;
        }
        if (a == 0) {
            r.cut_outside.push_back(value);
            continue;
        }
        // m.(q0 + t dir) = d at t = -(m.q0 - d) / a; a < 0: the ray enters the half-space there.
        const Affine t = scaled(value, -1 / a, 0);
        if (a < 0) {
            r.cut_enter.push_back(t);
            r.enter_cut.push_back(int(i));
        } else {
            r.cut_leave.push_back(t);
        }
    }
    capRectangle(region, cam, r);
    return r;
}

// The value of the trilinear interpolant of data at index point q (clamped into the volume).
template <class T>
double trilinearAt(const T* data, const std::array<size_t, 3>& dims, const double q[3]) {
    size_t i0[3];
    double f[3];
    for (int k = 0; k < 3; ++k) {
        const double top = double(dims[k] - 1);
        const double x = std::clamp(q[k], 0.0, top);
        const size_t cell = dims[k] >= 2 ? std::min(size_t(x), dims[k] - 2) : 0;
        i0[k] = cell;
        f[k] = dims[k] >= 2 ? x - double(cell) : 0.0;
    }
    const size_t X = dims[0], XY = dims[0] * dims[1];
    const size_t sx = dims[0] >= 2 ? 1 : 0, sy = dims[1] >= 2 ? X : 0, sz = dims[2] >= 2 ? XY : 0;
    const T* p = data + i0[0] + X * i0[1] + XY * i0[2];
    auto v = [&](size_t off) { return double(p[off]); };
    const double c00 = v(0) + f[0] * (v(sx) - v(0)), c10 = v(sy) + f[0] * (v(sy + sx) - v(sy));
    const double c01 = v(sz) + f[0] * (v(sz + sx) - v(sz)), c11 = v(sz + sy) + f[0] * (v(sz + sy + sx) - v(sz + sy));
    const double c0 = c00 + f[1] * (c10 - c00), c1 = c01 + f[1] * (c11 - c01);
    return c0 + f[2] * (c1 - c0);
}

// The cut whose face the ray through image point (x, y) enters the kept region by, when that
// point lies in material; -1 otherwise.
template <class T>
int capAt(const CapRays& r, const CapSamples& s, const T* data, double x, double y) {
    for (const Affine& a : r.box_outside)
        if (a.at(x, y) > 0) return -1;
    for (const Affine& a : r.cut_outside)
        if (a.at(x, y) > 0) return -1;
    double enter = -HUGE_VAL, leave = HUGE_VAL;
    for (const Affine& a : r.box_enter) enter = std::max(enter, a.at(x, y));
    for (const Affine& a : r.box_leave) leave = std::min(leave, a.at(x, y));
    for (const Affine& a : r.cut_leave) leave = std::min(leave, a.at(x, y));
    int best = -1;
    double best_t = enter;
    for (size_t i = 0; i < r.cut_enter.size(); ++i) {
        const double t = r.cut_enter[i].at(x, y);
        if (t > best_t) best_t = t, best = r.enter_cut[i];
    }
    if (best < 0 || best_t > leave) return -1;
    const double q[3] = {r.q0[0].at(x, y) + best_t * r.dir[0], r.q0[1].at(x, y) + best_t * r.dir[1],
                         r.q0[2].at(x, y) + best_t * r.dir[2]};
    return trilinearAt(data, s.dims, q) > s.iso ? best : -1;
}

// Pixel p's sub-samples of each cut's face composited, one colour after the other.
uint64_t coverPixel(const KeptRegion& region, const CapTarget& target, size_t p, int col, int row,
                    const uint32_t* masks, std::vector<PixelEvent>* events) {
    uint32_t had = 0;
    for (size_t k = 0; k < region.cuts.size(); ++k) {
        const uint32_t added = masks[k];
        if (!added) continue;
        const uint32_t now = had | added;
        target.coverage[p] = uint16_t(now);
        const uint32_t color = region.cap_colors[k];
        compositeCoverageShare(target.rgba + 4 * p, unpackColor(color), added, now == kCoverageFull);
        if (events) events->push_back({uint32_t(p), color, added});
        if (now == kCoverageFull && target.finished) target.finished[size_t(row) * target.finished_stride + size_t(col)] = 1;
        had = now;
    }
    return had != 0;
}

template <class T>
uint64_t drawCapsOf(const KeptRegion& region, const CapRays& rays, const CapSamples& s, int row0, int row1,
                    const CapTarget& target, std::vector<PixelEvent>* events) {
    const T* data = static_cast<const T*>(s.data);
    uint64_t changed = 0;
    uint32_t masks[Cutaway::kMaxPlanes + 6];
    for (int row = std::max(row0, rays.row0); row < std::min(row1, rays.row1 + 1); ++row)
        for (int col = rays.col0; col <= rays.col1; ++col) {
            bool any = false;
            std::fill(masks, masks + region.cuts.size(), 0u);
            for (int j = 0; j < 4; ++j)
                for (int i = 0; i < 4; ++i) {
                    const int k = capAt(rays, s, data, col + (2 * i + 1) * 0.125, row + (2 * j + 1) * 0.125);
                    if (k < 0) continue;
                    masks[k] |= 1u << (4 * j + i);
                    any = true;
                }
            if (any) changed += coverPixel(region, target, size_t(row) * size_t(target.width) + size_t(col), col, row,
                                           masks, events);
        }
    return changed;
}

}  // namespace

uint64_t drawCaps(const KeptRegion& region, const Camera& cam, const CapSamples& samples, int row0, int row1, const CapTarget& target,
                  std::vector<PixelEvent>* events) {
    if (!region.cap || region.cuts.empty() || row0 >= row1) return 0;
    const CapRays rays = capRays(region, cam);
    return visitScalar(samples.type, [&](auto tag) {
        using T = typename decltype(tag)::type;
        return drawCapsOf<T>(region, rays, samples, row0, row1, target, events);
    });
}

}  // namespace isoplane
