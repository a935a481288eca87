// SPDX-License-Identifier: BSD-3-Clause
// Cell projection table of paper section 4.3: convex hull of the projected cell, then
// Sutherland-Hodgman clipping of the hull against each footprint pixel at every marker position.
#include "render/camera/projection_table.h"

#include <algorithm>
#include <cmath>

#include "runtime/isoplane.h"

namespace isoplane {
namespace {

using Pt = std::array<double, 2>;

double cross(const Pt& o, const Pt& a, const Pt& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

// Andrew's monotone chain; counter-clockwise, no collinear points.
std::vector<Pt> convexHull(std::vector<Pt> p) {
    std::sort(p.begin(), p.end());
    std::vector<Pt> h(2 * p.size());
    size_t k = 0;
    for (size_t i = 0; i < p.size(); ++i) {
        while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 1e-12) --k;
        h[k++] = p[i];
    }
    for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
        while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 1e-12) --k;
        h[k++] = p[i];
    }
    h.resize(k - 1);
    return h;
}

double polygonArea(const std::vector<Pt>& p) {
    double a = 0;
    for (size_t i = 0; i < p.size(); ++i) {
        const Pt& q = p[i];
        const Pt& r = p[(i + 1) % p.size()];
        a += q[0] * r[1] - r[0] * q[1];
    }
    return 0.5 * a;
}

// A convex polygon of at most the hull's 6 vertices plus one per clipping line: clipping runs
// K^2 n^2 times per view, so it stays off the heap.
struct SmallPolygon {
    static constexpr int kCapacity = 16;
    Pt p[kCapacity];
    int n = 0;
};

// Keeps the part of the polygon with sign * (coordinate axis - bound) >= 0.
SmallPolygon clipHalfPlane(const SmallPolygon& in, int axis, double bound, double sign) {
    SmallPolygon out;
    for (int i = 0; i < in.n; ++i) {
        const Pt& a = in.p[i];
        const Pt& b = in.p[(i + 1) % in.n];
        double da = sign * (a[axis] - bound), db = sign * (b[axis] - bound);
        if (da >= 0) out.p[out.n++] = a;
        if ((da >= 0) != (db >= 0)) {
            double t = da / (da - db);
            out.p[out.n++] = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])};
        }
    }
    return out;
}

double clippedArea(const Pt* polygon, size_t count, double x0, double y0, double x1, double y1) {
    SmallPolygon p;
    if (count + 4 > size_t(SmallPolygon::kCapacity)) throw Error("clippedArea: polygon of more than 12 vertices");
    std::copy(polygon, polygon + count, p.p);
    p.n = int(count);
    p = clipHalfPlane(p, 0, x0, 1);
    if (p.n >= 3) p = clipHalfPlane(p, 0, x1, -1);
    if (p.n >= 3) p = clipHalfPlane(p, 1, y0, 1);
    if (p.n >= 3) p = clipHalfPlane(p, 1, y1, -1);
    if (p.n < 3) return 0.0;
    double a = 0;
    for (int i = 0; i < p.n; ++i) {
        const Pt& q = p.p[i];
        const Pt& r = p.p[(i + 1) % p.n];
        a += q[0] * r[1] - r[0] * q[1];
    }
    return std::fabs(0.5 * a);
}

// The bounding box of a polygon, to skip the pixels it cannot reach.
struct Bounds {
    double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
};

Bounds boundsOf(const std::vector<Pt>& p) {
    Bounds b;
    for (const Pt& q : p) {
        b.x0 = std::min(b.x0, q[0]), b.x1 = std::max(b.x1, q[0]);
        b.y0 = std::min(b.y0, q[1]), b.y1 = std::max(b.y1, q[1]);
    }
    return b;
}

// Whether the polygon within b lies wholly outside [x0, x1] x [y0, y1] by more than rounding:
// then clippedArea gives exactly 0 (the first half-plane it fails keeps no vertex, and an
// intersection point of an earlier clip lies within the polygon's box up to an ulp, far below
// the 1e-9 pixels asked here), so the clip need not run.
bool clearlyOutside(const Bounds& b, double x0, double y0, double x1, double y1) {
    constexpr double kSlack = 1e-9;
    return b.x1 < x0 - kSlack || b.x0 > x1 + kSlack || b.y1 < y0 - kSlack || b.y0 > y1 + kSlack;
}

}  // namespace

double clippedArea(const std::vector<Pt>& polygon, double x0, double y0, double x1, double y1) {
    return clippedArea(polygon.data(), polygon.size(), x0, y0, x1, y1);
}

CellProjection buildCellProjection(const Camera& cam, const std::array<double, 3>& spacing, int n, double margin,
                                   bool polygons) {
    CellProjection cp;
    cp.n = n;
    for (int a = 0; a < 3; ++a) {
        cp.step[a] = {cam.u[a] * spacing[a] / cam.pixel_size, cam.v[a] * spacing[a] / cam.pixel_size};
    }
    std::vector<Pt> corners;
    double umin = HUGE_VAL, vmin = HUGE_VAL, umax = -HUGE_VAL, vmax = -HUGE_VAL;
    for (int i = 0; i < 8; ++i) {
        int x = (i >> 2) & 1, y = (i >> 1) & 1, z = i & 1;
        Pt p{x * cp.step[0][0] + y * cp.step[1][0] + z * cp.step[2][0],
             x * cp.step[0][1] + y * cp.step[1][1] + z * cp.step[2][1]};
        corners.push_back(p);
        umin = std::min(umin, p[0]);
        vmin = std::min(vmin, p[1]);
        umax = std::max(umax, p[0]);
        vmax = std::max(vmax, p[1]);
    }
    for (Pt& p : corners) p = {p[0] - umin + margin, p[1] - vmin + margin};
    cp.vertex0 = {margin - umin, margin - vmin};
    cp.hull = convexHull(corners);
    cp.hull_area = polygonArea(cp.hull);
    // Vertex 0 of the cell at the world origin sits at image position (-origin / pixel_size).
    cp.marker0 = {-cam.origin_u / cam.pixel_size + umin - margin, -cam.origin_v / cam.pixel_size + vmin - margin};

    const double extent = std::max(umax - umin, vmax - vmin) + 2 * margin;
    const double last_offset = (n - 0.5) / n;
    cp.K = int(std::ceil(extent + last_offset - 1e-9));
    if (cp.K > 16) throw Error("The image scale makes one cell cover more than 16 x 16 pixels; use a smaller --scale.");
    if (polygons && cp.K > 4) return cp;
    // Four floats of padding: the traversal reads a footprint row of 3 as 4 floats.
    cp.fraction.assign(size_t(n) * n * cp.K * cp.K + 4, 0.0f);
    std::vector<Pt> moved(cp.hull.size());
    for (int sy = 0; sy < n; ++sy)
        for (int sx = 0; sx < n; ++sx) {
            const double ox = (sx + 0.5) / n, oy = (sy + 0.5) / n;
            for (size_t i = 0; i < cp.hull.size(); ++i) moved[i] = {cp.hull[i][0] + ox, cp.hull[i][1] + oy};
            const Bounds box = boundsOf(moved);
            float* f = &cp.fraction[size_t(sy * n + sx) * cp.K * cp.K];
            // The hull covers about a third of its K x K footprint: the other pixels keep the
            // 0 the table was filled with, which is what their clip would give.
            for (int row = 0; row < cp.K; ++row)
                for (int col = 0; col < cp.K; ++col)
                    if (!clearlyOutside(box, col, row, col + 1, row + 1))
                        f[row * cp.K + col] = float(clippedArea(moved.data(), moved.size(), col, row, col + 1, row + 1) / cp.hull_area);
        }
    if (cp.K <= 4) {
        cp.cover.assign(size_t(n) * n * cp.K, 0);
        for (size_t m = 0; m < size_t(n) * n; ++m)
            for (int row = 0; row < cp.K; ++row)
                for (int col = 0; col < cp.K; ++col)
                    if (cp.fraction[(m * cp.K + row) * cp.K + col] > 0) cp.cover[m * cp.K + row] |= 1u << (8 * col);
        if (margin > 0) {
            // Any pixel the hull comes within margin of, for any marker position in the bin.
            const double reach = margin + 0.5 / n + 1e-6;
            for (int sy = 0; sy < n; ++sy)
                for (int sx = 0; sx < n; ++sx) {
                    const double ox = (sx + 0.5) / n, oy = (sy + 0.5) / n;
                    for (size_t i = 0; i < cp.hull.size(); ++i) moved[i] = {cp.hull[i][0] + ox, cp.hull[i][1] + oy};
                    const Bounds box = boundsOf(moved);
                    const size_t m = size_t(sy * n + sx);
                    for (int row = 0; row < cp.K; ++row)
                        for (int col = 0; col < cp.K; ++col) {
                            const uint32_t bit = 1u << (8 * col);
                            // A bit the fraction set already, or a pixel beyond reach, needs no clip.
                            if ((cp.cover[m * cp.K + row] & bit) ||
                                clearlyOutside(box, col - reach, row - reach, col + 1 + reach, row + 1 + reach))
                                continue;
                            if (clippedArea(moved.data(), moved.size(), col - reach, row - reach, col + 1 + reach, row + 1 + reach) > 0)
                                cp.cover[m * cp.K + row] |= bit;
                        }
                }
        }
    }
    return cp;
}

}  // namespace isoplane
