// SPDX-License-Identifier: BSD-3-Clause
// Orthographic camera set-up (paper section 3: one pixel per voxel spacing by default). The
// contract, including the image-axis convention the reference ray caster relies on, is in camera.h.
#include "render/camera/camera.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "runtime/isoplane.h"

namespace isoplane {
namespace {

using Vec3 = std::array<double, 3>;

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxImageSide = 32768;

Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

// ceil() that forgives the rounding error of an extent which is an exact multiple of the pixel
// size in exact arithmetic (a 256-voxel axis seen face-on must give 255 pixels, not 256).
int pixelCount(double extent, double pixel_size, const char* axis) {
    double n = std::ceil(extent / pixel_size - 1e-9);
    if (!(n <= double(kMaxImageSide))) {
        char msg[160];
        std::snprintf(msg, sizeof msg, "The view gives an image %.0f pixels %s, more than the limit of %d.",
                      n, axis, kMaxImageSide);
        throw Error(msg);
    }
    return n < 1 ? 1 : int(n);
}

// The image-plane range [umin, umax] x [vmin, vmax] a view frames: the projection of the box of
// the 8 corner samples, or of the box's bounding sphere.
struct Extent {
    double umin = HUGE_VAL, umax = -HUGE_VAL, vmin = HUGE_VAL, vmax = -HUGE_VAL;
};

Extent framedExtent(const Camera& cam, ViewSpec::Framing framing, const std::array<size_t, 3>& dims,
                    const std::array<double, 3>& spacing) {
    Extent e;
    const Vec3 far{double(dims[0] - 1) * spacing[0], double(dims[1] - 1) * spacing[1], double(dims[2] - 1) * spacing[2]};
    if (framing == ViewSpec::Framing::Sphere) {
        const Vec3 centre{0.5 * far[0], 0.5 * far[1], 0.5 * far[2]};
        const double radius = 0.5 * norm(far), cu = dot(centre, cam.u), cv = dot(centre, cam.v);
        e.umin = cu - radius, e.umax = cu + radius, e.vmin = cv - radius, e.vmax = cv + radius;
        return e;
    }
    for (int i = 0; i < 8; ++i) {
        Vec3 p{((i >> 2) & 1) * far[0], ((i >> 1) & 1) * far[1], (i & 1) * far[2]};
        double pu = dot(p, cam.u), pv = dot(p, cam.v);
        e.umin = std::fmin(e.umin, pu);
        e.umax = std::fmax(e.umax, pu);
        e.vmin = std::fmin(e.vmin, pv);
        e.vmax = std::fmax(e.vmax, pv);
    }
    return e;
}

}  // namespace

Camera makeCamera(const ViewSpec& spec, const std::array<size_t, 3>& dims,
                  const std::array<double, 3>& spacing) {
    if (spec.perspective) throw Error("This camera is orthographic: a perspective view cannot be set up.");
    const bool sized = spec.width > 0 || spec.height > 0;
    if (sized && (spec.width <= 0 || spec.height <= 0))
        throw Error("A requested image size needs both a width and a height of at least 1 pixel.");
    if (!sized && (!std::isfinite(spec.scale) || spec.scale <= 0))
        throw Error("The view's image scale must be a finite number greater than 0.");
    for (int a = 0; a < 3; ++a) {
        if (dims[a] == 0) throw Error("The view cannot be set up for a volume with an empty axis.");
        if (!std::isfinite(spacing[a]) || spacing[a] <= 0)
            throw Error("The view needs finite, positive voxel spacings.");
    }
    Vec3 d;
    if (spec.use_direction) {
        d = spec.direction;
        double len = norm(d);
        if (!std::isfinite(len)) throw Error("The view direction must be finite.");
        if (len == 0) throw Error("The view direction must not be the zero vector.");
        for (double& c : d) c /= len;
    } else {
        if (!std::isfinite(spec.azimuth_deg) || !std::isfinite(spec.elevation_deg))
            throw Error("The view's azimuth and elevation must be finite numbers.");
        double a = spec.azimuth_deg * kPi / 180.0, e = spec.elevation_deg * kPi / 180.0;
        d = {-std::cos(e) * std::cos(a), -std::cos(e) * std::sin(a), -std::sin(e)};
    }

    Camera cam;
    cam.d = d;
    Vec3 up{0, 0, 1};
    if (norm(cross(d, up)) < 1e-6) up = {0, 1, 0};
    Vec3 u = cross(d, up);
    double ulen = norm(u);
    for (double& c : u) c /= ulen;
    cam.u = u;
    cam.v = cross(d, u);

    const Extent e = framedExtent(cam, spec.framing, dims, spacing);
    if (spec.width > 0 && spec.height > 0) {
        if (spec.width > kMaxImageSide || spec.height > kMaxImageSide)
            throw Error("The requested image size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                        " exceeds the limit of " + std::to_string(kMaxImageSide) + " pixels a side.");
        // The least pixel size whose width x height pixels hold the extent; a flat extent (one
        // sample thick) is held by any size, so it does not decide.
        cam.pixel_size = std::fmax((e.umax - e.umin) / spec.width, (e.vmax - e.vmin) / spec.height);
        if (!(cam.pixel_size > 0)) cam.pixel_size = std::fmin(spacing[0], std::fmin(spacing[1], spacing[2]));
        cam.width = spec.width;
        cam.height = spec.height;
    } else {
        double min_spacing = std::fmin(spacing[0], std::fmin(spacing[1], spacing[2]));
        cam.pixel_size = min_spacing / spec.scale;
        cam.width = pixelCount(e.umax - e.umin, cam.pixel_size, "wide");
        cam.height = pixelCount(e.vmax - e.vmin, cam.pixel_size, "high");
    }
    cam.origin_u = e.umin - 0.5 * (cam.width * cam.pixel_size - (e.umax - e.umin));
    cam.origin_v = e.vmin - 0.5 * (cam.height * cam.pixel_size - (e.vmax - e.vmin));
    return cam;
}

}  // namespace isoplane
