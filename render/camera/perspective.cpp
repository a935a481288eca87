// SPDX-License-Identifier: BSD-3-Clause
// The perspective camera's set-up, its per-box affine maps and its visibility order
// (render/camera/perspective.h; docs/design/camera.md derives the error bound).
#include "render/camera/perspective.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "runtime/isoplane.h"

namespace isoplane {
namespace {

using Vec3 = std::array<double, 3>;

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxImageSide = 32768;
constexpr int kDefaultSide = 512;
constexpr double kDefaultNearFraction = 1e-3;

Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
bool finite3(const Vec3& a) { return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]); }

void imageSize(const ViewSpec& spec, PerspectiveCamera& cam) {
    if (spec.width == 0 && spec.height == 0) {
        cam.width = cam.height = kDefaultSide;
        return;
    }
    if (spec.width <= 0 || spec.height <= 0)
        throw Error("A perspective view needs both a width and a height of at least 1 pixel.");
    if (spec.width > kMaxImageSide || spec.height > kMaxImageSide)
        throw Error("The requested image size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                    " exceeds the limit of " + std::to_string(kMaxImageSide) + " pixels a side.");
    cam.width = spec.width;
    cam.height = spec.height;
}

}  // namespace

PerspectiveCamera makePerspectiveCamera(const ViewSpec& spec, const std::array<size_t, 3>& dims,
                                        const std::array<double, 3>& spacing) {
    if (!finite3(spec.eye) || !finite3(spec.look_at))
        throw Error("The perspective camera's eye and look-at point must be finite.");
    for (int a = 0; a < 3; ++a) {
        if (dims[size_t(a)] == 0) throw Error("The view cannot be set up for a volume with an empty axis.");
        if (!std::isfinite(spacing[size_t(a)]) || spacing[size_t(a)] <= 0)
            throw Error("The view needs finite, positive voxel spacings.");
    }
    Vec3 d{spec.look_at[0] - spec.eye[0], spec.look_at[1] - spec.eye[1], spec.look_at[2] - spec.eye[2]};
    const double len = norm(d);
    if (!(len > 0)) throw Error("The perspective camera's eye and look-at point must differ.");
    if (!(spec.fov_deg > 0 && spec.fov_deg < 170))
        throw Error("The perspective camera's field of view must lie in (0, 170) degrees, not " +
                    std::to_string(spec.fov_deg) + ".");
    PerspectiveCamera cam;
    for (double& c : d) c /= len;
    cam.eye = spec.eye;
    cam.d = d;
    Vec3 up{0, 0, 1};
    if (norm(cross(d, up)) < 1e-6) up = {0, 1, 0};
    Vec3 u = cross(d, up);
    const double ulen = norm(u);
    for (double& c : u) c /= ulen;
    cam.u = u;
    cam.v = cross(d, u);
    imageSize(spec, cam);
    cam.s = 2 * std::tan(0.5 * spec.fov_deg * kPi / 180.0) / cam.height;
    if (std::isnan(spec.near)) {
        const Vec3 far{double(dims[0] - 1) * spacing[0], double(dims[1] - 1) * spacing[1], double(dims[2] - 1) * spacing[2]};
        const double diagonal = norm(far);
        cam.near = kDefaultNearFraction * (diagonal > 0 ? diagonal : std::fmin(spacing[0], std::fmin(spacing[1], spacing[2])));
    } else {
        if (!(spec.near > 0) || !std::isfinite(spec.near))
            throw Error("The perspective camera's near distance must be a finite number greater than 0.");
        cam.near = spec.near;
    }
    return cam;
}

Camera imageAxes(const PerspectiveCamera& p) {
    Camera cam;
    cam.d = p.d, cam.u = p.u, cam.v = p.v;
    cam.width = p.width, cam.height = p.height;
    return cam;
}

ImagePoint projectPoint(const PerspectiveCamera& cam, const std::array<double, 3>& p) {
    const Vec3 r{p[0] - cam.eye[0], p[1] - cam.eye[1], p[2] - cam.eye[2]};
    ImagePoint ip;
    ip.depth = dot(r, cam.d);
    ip.x = 0.5 * cam.width + dot(r, cam.u) / (cam.s * ip.depth);
    ip.y = 0.5 * cam.height + dot(r, cam.v) / (cam.s * ip.depth);
    return ip;
}

std::array<double, 3> rayDirection(const PerspectiveCamera& cam, double x, double y) {
    const double a = cam.s * (x - 0.5 * cam.width), b = cam.s * (y - 0.5 * cam.height);
    Vec3 dir;
    for (int k = 0; k < 3; ++k) dir[size_t(k)] = cam.d[size_t(k)] + a * cam.u[size_t(k)] + b * cam.v[size_t(k)];
    const double len = norm(dir);
    for (double& c : dir) c /= len;
    return dir;
}

namespace {

// A box's centre c, r = c - eye, its half diagonal rho (and rho^2), and r's depth z and image-plane
// components X, Y.
struct BoxCentre {
    Vec3 c, r;
    double rho2 = 0, rho = 0, z = 0, X = 0, Y = 0;
};
BoxCentre boxCentre(const PerspectiveCamera& cam, const Vec3& lo, const Vec3& hi) {
    BoxCentre b;
    for (int k = 0; k < 3; ++k) {
        b.c[size_t(k)] = 0.5 * (lo[size_t(k)] + hi[size_t(k)]);
        b.r[size_t(k)] = b.c[size_t(k)] - cam.eye[size_t(k)];
        b.rho2 += 0.25 * (hi[size_t(k)] - lo[size_t(k)]) * (hi[size_t(k)] - lo[size_t(k)]);
    }
    b.z = dot(b.r, cam.d), b.X = dot(b.r, cam.u), b.Y = dot(b.r, cam.v), b.rho = std::sqrt(b.rho2);
    return b;
}

// The least and greatest depth (p - eye).d of the box's corners p. Per axis the corner's term
// p_k d_k is chosen independently and rounded addition is monotonic, so the corner of the least
// terms gives the least depth, to the bit, as a loop over the eight corners would.
void depthRange(const PerspectiveCamera& cam, const Vec3& lo, const Vec3& hi, BoxReach& out) {
    double t_lo[3], t_hi[3];
    for (int k = 0; k < 3; ++k) {
        const double a = lo[size_t(k)] * cam.d[size_t(k)], b = hi[size_t(k)] * cam.d[size_t(k)];
        t_lo[k] = std::min(a, b), t_hi[k] = std::max(a, b);
    }
    const double eye_depth = dot(cam.eye, cam.d);
    out.min_depth = t_lo[0] + t_lo[1] + t_lo[2] - eye_depth;
    out.max_depth = t_hi[0] + t_hi[1] + t_hi[2] - eye_depth;
}

// The tangent map's error over the box (AffineView::marker_px).
double tangentBound(const PerspectiveCamera& cam, const BoxCentre& b) {
    if (!(b.z > b.rho) || !(b.z > 0)) return HUGE_VAL;
    return b.rho2 * std::sqrt(std::max(b.X * b.X, b.Y * b.Y) + b.z * b.z) / (cam.s * b.z * b.z * (b.z - b.rho));
}

// The error of a cell's linear shape about its exact marker (AffineView::error_px): the change of
// the map's gradient across the box, rho_box times the bound of the projection's second
// derivative over the box, applied to the rho_cell a cell's points lie from its centre. The error
// is also the difference of the tangent map's errors at the point and at the cell's centre, so at
// most twice the tangent map's bound, and the bound itself for a box of one cell (whose centre is
// the map's, where its error vanishes): the least of these.
double shapeBound(const PerspectiveCamera& cam, const BoxCentre& b, const std::array<double, 3>& spacing) {
    const double z_min = b.z - b.rho;
    if (!(z_min > 0)) return HUGE_VAL;
    const double rho_cell = 0.5 * std::sqrt(spacing[0] * spacing[0] + spacing[1] * spacing[1] + spacing[2] * spacing[2]);
    const double t = (std::max(std::fabs(b.X), std::fabs(b.Y)) + b.rho) / z_min;
    const double hessian = (t + std::sqrt(1 + t * t)) / (cam.s * z_min * z_min);
    const double one_cell = b.rho <= rho_cell * (1 + 1e-12) ? 1 : 2;
    return std::min(b.rho * rho_cell * hessian, one_cell * tangentBound(cam, b));
}

}  // namespace

BoxReach boxReach(const PerspectiveCamera& cam, const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                  const std::array<double, 3>& spacing) {
    BoxReach reach;
    depthRange(cam, lo, hi, reach);
    reach.error_px = shapeBound(cam, boxCentre(cam, lo, hi), spacing);
    return reach;
}

// With r = c - eye, z = r.d, X = r.u: column = W/2 + X / (s z), whose gradient is
// (u - (X / z) d) / (s z), likewise for rows with v. For p = c + delta the tangent map's error is
// exactly delta.d (X delta.d - z delta.u) / (s z^2 (z + delta.d)), at most
// rho^2 sqrt(X^2 + z^2) / (s z^2 (z - rho)) for |delta| <= rho < z (Cauchy-Schwarz).
AffineView blockAffine(const PerspectiveCamera& cam, const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                       const std::array<double, 3>& spacing) {
    return blockAffine(cam, lo, hi, boxReach(cam, lo, hi, spacing));
}

AffineView blockAffine(const PerspectiveCamera& cam, const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                       const BoxReach& reach) {
    AffineView view;
    const BoxCentre b = boxCentre(cam, lo, hi);
    view.min_depth = reach.min_depth, view.max_depth = reach.max_depth;
    const double len = norm(b.r);
    if (len > 0)
        for (int k = 0; k < 3; ++k) view.dir[size_t(k)] = b.r[size_t(k)] / len;
    view.error_px = reach.error_px, view.marker_px = tangentBound(cam, b);
    if (!(view.marker_px < HUGE_VAL) || !(view.error_px < HUGE_VAL)) return view;
    const Vec3* axis[2] = {&cam.u, &cam.v};
    const double off[2] = {b.X, b.Y};
    for (int row = 0; row < 2; ++row) {
        double at_c = 0.5 * (row == 0 ? cam.width : cam.height) + off[row] / (cam.s * b.z);
        for (int k = 0; k < 3; ++k) {
            view.J[size_t(row)][size_t(k)] = ((*axis[row])[size_t(k)] - off[row] / b.z * cam.d[size_t(k)]) / (cam.s * b.z);
            at_c -= view.J[size_t(row)][size_t(k)] * b.c[size_t(k)];
        }
        view.at_origin[size_t(row)] = at_c;
    }
    return view;
}

ExactMarkers exactMarkers(const PerspectiveCamera& cam, const std::array<double, 3>& spacing, const AffineView& view,
                          const CellProjection& projection) {
    ExactMarkers m;
    Vec3 r0;
    for (int k = 0; k < 3; ++k) r0[size_t(k)] = 0.5 * spacing[size_t(k)] - cam.eye[size_t(k)];
    m.origin = {dot(r0, cam.u), dot(r0, cam.v), cam.s * dot(r0, cam.d)};
    for (int a = 0; a < 3; ++a)
        m.step[size_t(a)] = {cam.u[size_t(a)] * spacing[size_t(a)], cam.v[size_t(a)] * spacing[size_t(a)],
                             cam.s * cam.d[size_t(a)] * spacing[size_t(a)]};
    const double centre[2] = {0.5 * cam.width, 0.5 * cam.height};
    for (int c = 0; c < 2; ++c) {
        double half_cell = 0;
        for (int a = 0; a < 3; ++a) half_cell += 0.5 * projection.step[size_t(a)][size_t(c)];
        m.offset[size_t(c)] = centre[c] + projection.marker0[size_t(c)] - view.at_origin[size_t(c)] - half_cell;
    }
    return m;
}

CellProjection affineCellProjection(const AffineView& view, const std::array<double, 3>& spacing, double margin) {
    CellProjection cp;
    cp.n = kMarkerSteps;
    for (int a = 0; a < 3; ++a)
        cp.step[size_t(a)] = {view.J[0][size_t(a)] * spacing[size_t(a)], view.J[1][size_t(a)] * spacing[size_t(a)]};
    // The extremes of the cell's eight corners x step[0] + y step[1] + z step[2], x, y, z in
    // {0, 1}: per axis the lesser (greater) of 0 and the step, summed in the same order, which by
    // the monotonicity of rounded addition is the least (greatest) corner's value.
    double lo[2][3], hi[2][3];
    for (int c = 0; c < 2; ++c)
        for (int a = 0; a < 3; ++a) {
            const double step = cp.step[size_t(a)][size_t(c)];
            lo[c][a] = std::min(0.0, step), hi[c][a] = std::max(0.0, step);
        }
    const double umin = lo[0][0] + lo[0][1] + lo[0][2], umax = hi[0][0] + hi[0][1] + hi[0][2];
    const double vmin = lo[1][0] + lo[1][1] + lo[1][2], vmax = hi[1][0] + hi[1][1] + hi[1][2];
    cp.vertex0 = {margin - umin, margin - vmin};
    cp.marker0 = {view.at_origin[0] + umin - margin, view.at_origin[1] + vmin - margin};
    const double extent = std::max(umax - umin, vmax - vmin) + 2 * margin;
    const double last_offset = (cp.n - 0.5) / cp.n;
    const double K = std::ceil(extent + last_offset - 1e-9);
    cp.K = K <= 16 ? int(K) : 0;
    return cp;
}

double affineFootprintMargin(const AffineView& view, const std::array<double, 3>& spacing, double dilation) {
    double extent_u = 0, extent_v = 0;
    for (int k = 0; k < 3; ++k) {
        extent_u += std::fabs(view.J[0][size_t(k)] * spacing[size_t(k)]);
        extent_v += std::fabs(view.J[1][size_t(k)] * spacing[size_t(k)]);
    }
    return dilation * std::max(extent_u, extent_v);
}

std::array<std::array<double, 3>, 2> affinePixelAxes(const AffineView& view) {
    const Vec3 &jx = view.J[0], &jy = view.J[1];
    const double g00 = dot(jx, jx), g01 = dot(jx, jy), g11 = dot(jy, jy);
    const double det = g00 * g11 - g01 * g01;
    const double i00 = g11 / det, i01 = -g01 / det, i11 = g00 / det;
    std::array<std::array<double, 3>, 2> axes;
    for (int k = 0; k < 3; ++k) {
        axes[0][size_t(k)] = jx[size_t(k)] * i00 + jy[size_t(k)] * i01;
        axes[1][size_t(k)] = jx[size_t(k)] * i01 + jy[size_t(k)] * i11;
    }
    return axes;
}

BoxMap boxMap(const PerspectiveCamera& cam, const std::array<double, 3>& spacing, const std::array<size_t, 3>& first,
              const std::array<size_t, 3>& count, double dilation, const BoxReach* reach) {
    Vec3 lo, hi;
    for (int a = 0; a < 3; ++a) {
        lo[size_t(a)] = double(first[size_t(a)]) * spacing[size_t(a)];
        hi[size_t(a)] = double(first[size_t(a)] + count[size_t(a)]) * spacing[size_t(a)];
    }
    BoxMap m;
    m.affine = reach ? blockAffine(cam, lo, hi, *reach) : blockAffine(cam, lo, hi, spacing);
    if (!(m.affine.error_px < HUGE_VAL) || !(m.affine.marker_px < HUGE_VAL)) {
        m.projection.K = 0;
        return m;
    }
    double cell_px = 0;  // the longest cell edge's length in pixels
    for (int a = 0; a < 3; ++a)
        cell_px = std::max(cell_px, std::sqrt(m.affine.J[0][size_t(a)] * m.affine.J[0][size_t(a)] +
                                              m.affine.J[1][size_t(a)] * m.affine.J[1][size_t(a)]) * spacing[size_t(a)]);
    m.dilation = dilation + std::fmin(0.25, 2 * m.affine.error_px / cell_px);
    m.projection = affineCellProjection(m.affine, spacing, affineFootprintMargin(m.affine, spacing, m.dilation));
    m.markers = exactMarkers(cam, spacing, m.affine, m.projection);
    return m;
}

SplitOrder splitOrder(const PerspectiveCamera& cam, const std::array<double, 3>& spacing,
                      const std::array<size_t, 3>& first_cell, size_t box_cells) {
    SplitOrder order;
    for (int a = 0; a < 3; ++a) {
        const double box = std::floor((cam.eye[size_t(a)] / spacing[size_t(a)] - double(first_cell[size_t(a)])) /
                                      double(box_cells));
        order.split[size_t(a)] = box <= 0 ? 0 : box >= 1e15 ? size_t(1e15) : size_t(box);
    }
    return order;
}

}  // namespace isoplane
