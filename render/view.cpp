// Orthographic camera set-up (paper section 3: one pixel per voxel spacing by default). The
// contract, including the image-axis convention the reference ray caster relies on, is in view.h.
#include "render/view.h"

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

}  // namespace

Camera makeCamera(const ViewSpec& spec, const std::array<size_t, 3>& dims,
                  const std::array<double, 3>& spacing) {
    if (!std::isfinite(spec.scale) || spec.scale <= 0)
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

    double umin = HUGE_VAL, umax = -HUGE_VAL, vmin = HUGE_VAL, vmax = -HUGE_VAL;
    for (int i = 0; i < 8; ++i) {
        Vec3 p{((i >> 2) & 1) * double(dims[0] - 1) * spacing[0],
               ((i >> 1) & 1) * double(dims[1] - 1) * spacing[1], (i & 1) * double(dims[2] - 1) * spacing[2]};
        double pu = dot(p, cam.u), pv = dot(p, cam.v);
        umin = std::fmin(umin, pu);
        umax = std::fmax(umax, pu);
        vmin = std::fmin(vmin, pv);
        vmax = std::fmax(vmax, pv);
    }
    double min_spacing = std::fmin(spacing[0], std::fmin(spacing[1], spacing[2]));
    cam.pixel_size = min_spacing / spec.scale;
    cam.width = pixelCount(umax - umin, cam.pixel_size, "wide");
    cam.height = pixelCount(vmax - vmin, cam.pixel_size, "high");
    cam.origin_u = umin - 0.5 * (cam.width * cam.pixel_size - (umax - umin));
    cam.origin_v = vmin - 0.5 * (cam.height * cam.pixel_size - (vmax - vmin));
    return cam;
}

}  // namespace isoplane
