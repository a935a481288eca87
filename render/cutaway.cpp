// SPDX-License-Identifier: BSD-3-Clause
// The kept region of a cut-away, the fragments' cuts and the caps (render/cutaway.h).
#include "render/cutaway.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <type_traits>

#include "common/simd.h"
#include "render/cutaway_tiles.h"
#include "runtime/isoplane.h"

namespace isoplane {
using namespace cutaway_tiles;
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

namespace {

// The one index axis half-space h's normal runs along, else -1.
int alongAxis(const IndexHalfSpace& h) {
    int axis = -1;
    for (int k = 0; k < 3; ++k) {
        if (h.m[k] == 0) continue;
        if (axis >= 0) return -1;
        axis = k;
    }
    return axis;
}

// boxSide's test of one half-space on the box [lo, hi]: 1 beyond it, -1 within it, 0 across.
int halfSpaceSide(const IndexHalfSpace& h, const double lo[3], const double hi[3]) {
    double centre = 0, reach = 0;
    for (int k = 0; k < 3; ++k) {
        centre += h.m[k] * 0.5 * (lo[k] + hi[k]);
        reach += std::fabs(h.m[k]) * 0.5 * (hi[k] - lo[k]);
    }
    if (centre - reach > h.d) return 1;
    return centre + reach <= h.d ? -1 : 0;
}

}  // namespace

BlockCellSides blockCellSides(const KeptRegion& region, const size_t first[3], const int count[3]) {
    BlockCellSides sides;
    for (const IndexHalfSpace& h : region.cuts) {
        const int a = alongAxis(h);
        if (a < 0) {
            sides.oblique = true;
            continue;
        }
        // The cell layer's box; along the other axes any extent gives the same verdict.
        double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
        for (int i = 0; i < count[a]; ++i) {
            lo[a] = double(first[a] + size_t(i)) - kCoverageDilation;
            hi[a] = double(first[a] + size_t(i)) + 1 + kCoverageDilation;
            const int side = halfSpaceSide(h, lo, hi);
            sides.outside[a] |= uint32_t(side > 0) << i;
            sides.cut[a] |= uint32_t(side == 0) << i;
        }
    }
    return sides;
}

BoxSide obliqueCellSide(const KeptRegion& region, const size_t cell[3]) {
    const int one[3] = {1, 1, 1};
    return obliqueRangeSide(region, cell, one);
}

bool axisRangeOutside(const KeptRegion& region, int a, size_t first, int count) {
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    lo[a] = double(first) - kCoverageDilation;
    hi[a] = double(first) + double(count) + kCoverageDilation;
    for (const IndexHalfSpace& h : region.cuts)
        if (alongAxis(h) == a && halfSpaceSide(h, lo, hi) > 0) return true;
    return false;
}

BoxSide obliqueRangeSide(const KeptRegion& region, const size_t first[3], const int count[3]) {
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k)
        lo[k] = double(first[k]) - kCoverageDilation, hi[k] = double(first[k]) + double(count[k]) + kCoverageDilation;
    bool inside = true;
    for (const IndexHalfSpace& h : region.cuts) {
        if (alongAxis(h) >= 0) continue;
        const int side = halfSpaceSide(h, lo, hi);
        if (side > 0) return BoxSide::Outside;
        inside &= side < 0;
    }
    return inside ? BoxSide::Inside : BoxSide::Cut;
}

uint32_t FragmentCut::mask(int row, int col) const {
    if (none) return 0;
    const uint32_t shown = exposed ? exposed[row * exposed_stride + col] : 0xFFFFu;
    if (count == 0 || shown == 0) return shown;
    // Four sub-samples of a row in one vector, each lane the same float operations as one
    // sub-sample's own test: (col - ou) + (2 i + 1) / 8, then (base + du su) + dv sv <= 0.
    using simd::f32x4;
    const f32x4 su = f32x4::splat(float(col) - ou) + f32x4(0.125f, 0.375f, 0.625f, 0.875f);
    const f32x4 zero = f32x4::zero();
    uint32_t m = 0;
    for (int j = 0; j < 4; ++j) {
        const f32x4 sv = f32x4::splat(float(row) - ov + float(2 * j + 1) * 0.125f);
        f32x4 keep = greaterEqual(zero, f32x4::splat(base[0]) + f32x4::splat(du[0]) * su + f32x4::splat(dv[0]) * sv);
        for (int k = 1; k < count; ++k)
            keep = keep & greaterEqual(zero, f32x4::splat(base[k]) + f32x4::splat(du[k]) * su + f32x4::splat(dv[k]) * sv);
        m |= uint32_t(signMask(keep)) << (4 * j);
    }
    return shown & m;
}

namespace {

// Where g(su, sv) = base + du su + dv sv lies over the sub-samples of a K x K footprint whose
// first pixel's corner is at (-ou, -ov), as FragmentCut::mask evaluates it: -1 at most 0 at
// every one, 1 above 0 at every one, 0 across. The bounds are widened by far more than the
// float evaluation's rounding (a few units in the last place of its terms' magnitudes).
int footprintSide(float base, float du, float dv, float ou, float ov, int K) {
    const double su0 = 0.125 - double(ou), su1 = double(K) - 0.125 - double(ou);
    const double sv0 = 0.125 - double(ov), sv1 = double(K) - 0.125 - double(ov);
    const double mid = double(base) + double(du) * 0.5 * (su0 + su1) + double(dv) * 0.5 * (sv0 + sv1);
    const double spread = 0.5 * (std::fabs(double(du)) * (su1 - su0) + std::fabs(double(dv)) * (sv1 - sv0));
    const double magnitude = std::fabs(double(base)) + std::fabs(double(du)) * std::max(std::fabs(su0), std::fabs(su1)) +
                             std::fabs(double(dv)) * std::max(std::fabs(sv0), std::fabs(sv1));
    const double slack = 1e-5 * magnitude + 1e-30;
    if (mid + spread < -slack) return -1;
    if (mid - spread > slack) return 1;
    return 0;
}

}  // namespace

FragmentCut fragmentCut(const KeptRegion& region, const CoverageView& view, const float nf[3], float rho,
                        const std::array<size_t, 3>& cell, float fu, float fv, int K) {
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
        double me = 0, ma = 0, mb = 0, mc = 0, reach = 0;
        for (int k = 0; k < 3; ++k) {
            me += h.m[k] * view.e[k], ma += h.m[k] * view.a[k], mb += h.m[k] * view.b[k];
            mc += h.m[k] * double(cell[k]);
            reach += std::max(h.m[k] * -kCoverageDilation, h.m[k] * (1 + kCoverageDilation));
        }
        // A half-space holding the whole dilated cell holds at every sub-sample the fragment
        // covers (its rays meet the plane inside that cell): left out.
        if (mc + reach <= h.d) continue;
        // m.x(s) - d with x(s) = cell + (e rho + s_u G + s_v H) / (n.e) (render/coverage.h).
        const float base = float(mc - h.d + me * double(rho) / ne);
        const float du = float(ma - na * me / ne), dv = float(mb - nb * me / ne);
        const int side = footprintSide(base, du, dv, f.ou, f.ov, K);
        if (side < 0) continue;
        if (side > 0) {
            f.none = true;
            f.count = 0;
            return f;
        }
        f.base[f.count] = base, f.du[f.count] = du, f.dv[f.count] = dv;
        ++f.count;
    }
    return f;
}

namespace {

ImageAffine scaled(const ImageAffine& a, double f, double offset) { return {(a.c + offset) * f, a.x * f, a.y * f}; }
ImageAffine minus(const ImageAffine& a, const ImageAffine& b) { return {a.c - b.c, a.x - b.x, a.y - b.y}; }

// Per sub-sample ray q(t) = q0(x, y) + t dir (index coordinates), the ray parameter at which it
// crosses each box face and each cut's plane, as affine functions of the image point (x, y): the
// orthographic rays are parallel, so no division is left per sub-sample.
struct Crossings {
    std::array<ImageAffine, 3> q0;
    std::array<double, 3> dir{};
    std::vector<ImageAffine> box_enter, leave;  // entering the volume box's slabs; leaving a slab or a cut
    std::vector<ImageAffine> outside;           // slabs and cuts parallel to the rays: outside when > 0
    std::vector<ImageAffine> cut_enter;         // entering the cuts' half-spaces
    std::vector<int> enter_cut;                 // cut_enter[i] is cut enter_cut[i]'s
};

// The pixel rectangle (inclusive) of the projection of the volume box, or of the crop box.
void keptRectangle(KeptRegion& region, const Camera& cam) {
    double u0 = HUGE_VAL, u1 = -HUGE_VAL, v0 = HUGE_VAL, v1 = -HUGE_VAL;
    for (int i = 0; i < 8; ++i) {
        std::array<double, 3> p;
        for (int k = 0; k < 3; ++k) p[k] = ((i >> k) & 1 ? region.box_hi[k] : region.box_lo[k]) * region.spacing[k];
        u0 = std::min(u0, cam.px(p)), u1 = std::max(u1, cam.px(p));
        v0 = std::min(v0, cam.py(p)), v1 = std::max(v1, cam.py(p));
    }
    region.col0 = std::max(0, int(std::floor(u0)) - 1), region.col1 = std::min(cam.width - 1, int(std::floor(u1)) + 1);
    region.row0 = std::max(0, int(std::floor(v0)) - 1), region.row1 = std::min(cam.height - 1, int(std::floor(v1)) + 1);
}

void boxCrossings(const KeptRegion& region, const Camera& cam, Crossings& r) {
    const std::array<double, 3>& S = region.spacing;
    for (int k = 0; k < 3; ++k) {
        // World q0 = (origin_u + x ps) u + (origin_v + y ps) v, in index units.
        r.q0[k].c = (cam.origin_u * cam.u[k] + cam.origin_v * cam.v[k]) / S[k];
        r.q0[k].x = cam.pixel_size * cam.u[k] / S[k];
        r.q0[k].y = cam.pixel_size * cam.v[k] / S[k];
        r.dir[k] = cam.d[k] / S[k];
        const double top = double(region.dims[k] - 1);
        if (r.dir[k] == 0) {
            r.outside.push_back(scaled(r.q0[k], -1, 0));    // q0 < 0
            r.outside.push_back(scaled(r.q0[k], 1, -top));  // q0 > top
            continue;
        }
        // q0 + t dir = 0 at t = -q0 / dir, = top at t = (top - q0) / dir.
        const ImageAffine at_zero = scaled(r.q0[k], -1 / r.dir[k], 0), at_top = scaled(r.q0[k], -1 / r.dir[k], -top);
        r.box_enter.push_back(r.dir[k] > 0 ? at_zero : at_top);
        r.leave.push_back(r.dir[k] > 0 ? at_top : at_zero);
    }
}

Crossings crossings(const KeptRegion& region, const Camera& cam) {
    Crossings r;
    boxCrossings(region, cam, r);
    for (size_t i = 0; i < region.cuts.size(); ++i) {
        const IndexHalfSpace& h = region.cuts[i];
        double a = 0;
        ImageAffine value{-h.d, 0, 0};  // m.q0 - d
        for (int k = 0; k < 3; ++k) {
            a += h.m[k] * r.dir[k];
            value.c += h.m[k] * r.q0[k].c, value.x += h.m[k] * r.q0[k].x, value.y += h.m[k] * r.q0[k].y;
        }
        if (a == 0) {
            r.outside.push_back(value);
            continue;
        }
        // m.(q0 + t dir) = d at t = -(m.q0 - d) / a; a < 0: the ray enters the half-space there.
        const ImageAffine t = scaled(value, -1 / a, 0);
        if (a < 0) {
            r.cut_enter.push_back(t);
            r.enter_cut.push_back(int(i));
        } else {
            r.leave.push_back(t);
        }
    }
    return r;
}

// The face of cut_enter[i]: its entry parameter is the largest (beyond every box slab's, beyond
// the earlier cuts' and not below the later ones', so that each ray has one face) and not beyond
// any exit, and the ray is inside the slabs and cuts it runs along.
EntryFace entryFace(const Crossings& r, size_t i) {
    EntryFace f;
    f.cut = r.enter_cut[i];
    const ImageAffine& t = r.cut_enter[i];
    auto bound = [&](const ImageAffine& g, bool strict) {
        f.bounds.push_back(g);
        f.strict.push_back(strict);
    };
    for (const ImageAffine& b : r.box_enter) bound(minus(t, b), true);
    for (size_t j = 0; j < r.cut_enter.size(); ++j)
        if (j != i) bound(minus(t, r.cut_enter[j]), j < i);
    for (const ImageAffine& l : r.leave) bound(minus(l, t), false);
    for (const ImageAffine& o : r.outside) bound(scaled(o, -1, 0), false);
    for (int k = 0; k < 3; ++k)
        f.entry[k] = {r.q0[k].c + t.c * r.dir[k], r.q0[k].x + t.x * r.dir[k], r.q0[k].y + t.y * r.dir[k]};
    return f;
}

bool holds(const EntryFace& f, size_t b, double x, double y) {
    const double g = f.bounds[b].at(x, y);
    return f.strict[b] ? g > 0 : g >= 0;
}


// exposeRows of tile t, whose sides against the faces are sides: a tile wholly in a face is
// exposed everywhere, one across a face's edge is decided again by quadrants, down to the pixels
// the edge crosses, so the work follows the edges' length, not the tiles' area.
void exposeTile(const KeptRegion& region, const Tile& t, const int* sides, int width, uint16_t* exposed) {
    const size_t faces = region.faces.size();
    bool full = false, across = false;
    for (size_t i = 0; i < faces; ++i) full |= sides[i] > 0, across |= sides[i] < 0;
    if (full || !across) {
        if (full)
            for (int row = t.r0; row <= t.r1; ++row)
                std::fill(exposed + size_t(row) * size_t(width) + size_t(t.c0),
                          exposed + size_t(row) * size_t(width) + size_t(t.c1) + 1, uint16_t(0xFFFFu));
        return;
    }
    if (onePixel(t)) {
        uint32_t m = 0;
        for (size_t i = 0; i < faces; ++i)
            if (sides[i] < 0) m |= faceMask(region.faces[i], t.c0, t.r0);
        exposed[size_t(t.r0) * size_t(width) + size_t(t.c0)] = uint16_t(m);
        return;
    }
    forQuadrants(t, [&](const Tile& q) {
        int child[kMaxFaces];
        for (size_t i = 0; i < faces; ++i) child[i] = sides[i] < 0 ? tileFaceSide(region.faces[i], q) : sides[i];
        exposeTile(region, q, child, width, exposed);
    });
}

}  // namespace

void planEntryFaces(KeptRegion& region, const Camera& cam) {
    region.faces.clear();
    keptRectangle(region, cam);
    const Crossings r = crossings(region, cam);
    for (size_t i = 0; i < r.cut_enter.size(); ++i) region.faces.push_back(entryFace(r, i));
}

uint32_t faceMask(const EntryFace& f, int col, int row) {
    // Each bound is affine: its least and largest values over the pixel's sub-samples (offsets
    // 1/8 to 7/8) are at the centre less and plus 3/8 of its slopes. Only a pixel the face's
    // edge crosses tests its sub-samples one by one.
    const double cx = col + 0.5, cy = row + 0.5;
    bool full = true;
    for (size_t b = 0; b < f.bounds.size(); ++b) {
        const ImageAffine& g = f.bounds[b];
        const double mid = g.at(cx, cy), spread = 0.375 * (std::fabs(g.x) + std::fabs(g.y));
        const double slack = 1e-9 * (std::fabs(mid) + spread) + 1e-12;
        if (mid + spread < -slack) return 0;
        full &= mid - spread > slack;
    }
    if (full) return 0xFFFFu;
    uint32_t m = 0;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
            const double x = col + (2 * i + 1) * 0.125, y = row + (2 * j + 1) * 0.125;
            bool in = true;
            for (size_t b = 0; b < f.bounds.size() && in; ++b) in = holds(f, b, x, y);
            m |= uint32_t(in) << (4 * j + i);
        }
    return m;
}

void exposeRows(const KeptRegion& region, int row0, int row1, int width, uint16_t* exposed) {
    if (row0 >= row1) return;
    uint16_t* const rows = exposed + size_t(row0) * size_t(width);
    std::fill(rows, rows + size_t(row1 - row0) * size_t(width), uint16_t(0));
    forTiles(region, row0, row1, [&](const Tile& t, const int* sides) { exposeTile(region, t, sides, width, exposed); });
}

}  // namespace isoplane
