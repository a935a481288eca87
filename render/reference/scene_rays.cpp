// SPDX-License-Identifier: BSD-3-Clause
// Ray set-up and slab clipping (Kay and Kajiya, "Ray tracing complex scenes", SIGGRAPH 1986: a
// convex region as an intersection of half-spaces, entered at the largest entering parameter).
#include "render/reference/scene_rays.h"

#include <cmath>
#include <string>

#include "render/camera/perspective.h"
#include "render/reference/trilinear_tracer.h"
#include "runtime/isoplane.h"

namespace isoplane {
namespace {

using Vec3 = std::array<double, 3>;

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

}  // namespace

SceneRays::SceneRays(const ViewSpec& view, const std::array<size_t, 3>& dims, const Vec3& spacing, const Cutaway& cut)
    : dims_(dims), spacing_(spacing) {
    if (view.perspective) {
        setPerspective(view, dims, spacing);
    } else {
        cam_ = makeCamera(view, dims, spacing);
        width_ = cam_.width;
        height_ = cam_.height;
    }
    addCuts(cut, dims, spacing);
}

// The renderer's perspective camera (render/camera/perspective.h), so that both draw the same
// rays: its axes, lens, image size, near plane and refusals.
void SceneRays::setPerspective(const ViewSpec& view, const std::array<size_t, 3>& dims, const Vec3& spacing) {
    lens_camera_ = makePerspectiveCamera(view, dims, spacing);
    perspective_ = true;
    cam_ = imageAxes(lens_camera_);
    width_ = lens_camera_.width;
    height_ = lens_camera_.height;
    for (int a = 0; a < 3; ++a) eye_[size_t(a)] = view.eye[size_t(a)] / spacing[size_t(a)];
}

void SceneRays::addCuts(const Cutaway& cut, const std::array<size_t, 3>& dims, const Vec3& spacing) {
    if (cut.planes.size() > size_t(Cutaway::kMaxPlanes))
        throw Error("At most " + std::to_string(Cutaway::kMaxPlanes) + " clip planes, not " +
                    std::to_string(cut.planes.size()) + ".");
    for (const std::array<double, 4>& p : cut.planes) {
        const Vec3 n{p[0], p[1], p[2]};
        const double len = norm(n);
        if (!(len > 0) || !std::isfinite(len) || !std::isfinite(p[3]))
            throw Error("A clip plane needs a finite, nonzero normal and a finite offset.");
        // n.(S q) <= D in world units is (n S).q <= D in index units.
        cuts_.push_back({{n[0] * spacing[0], n[1] * spacing[1], n[2] * spacing[2]}, p[3], {n[0] / len, n[1] / len, n[2] / len}});
    }
    if (!cut.has_crop) return;
    static const char* const kAxis[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
        const double lo = cut.crop[size_t(a)][0], hi = cut.crop[size_t(a)][1], top = double(dims[size_t(a)]) - 1;
        if (!(lo >= 0 && lo < hi && hi <= top))
            throw Error("The crop box's " + std::string(kAxis[a]) + " range " + std::to_string(lo) + ":" +
                        std::to_string(hi) + " does not lie in the volume's 0:" + std::to_string(top) + " with LO < HI.");
        Vec3 e{0, 0, 0};
        e[size_t(a)] = 1;
        cuts_.push_back({{-e[0], -e[1], -e[2]}, -lo, {-e[0], -e[1], -e[2]}});
        cuts_.push_back({e, hi, e});
    }
}

bool SceneRays::ray(double x, double y, SceneRay* r) const {
    Vec3 world_dir;
    if (perspective_) {
        // Not normalized: its component along d is 1, so t is the depth.
        const double s = lens_camera_.s, du = s * (x - 0.5 * width_), dv = s * (y - 0.5 * height_);
        for (int a = 0; a < 3; ++a) world_dir[size_t(a)] = cam_.d[size_t(a)] + du * cam_.u[size_t(a)] + dv * cam_.v[size_t(a)];
        r->view = rayDirection(lens_camera_, x, y);
        r->origin = eye_;
    } else {
        // The orthographic reference's own expressions, so that its rays are the same doubles.
        const double pu = cam_.origin_u + x * cam_.pixel_size, pv = cam_.origin_v + y * cam_.pixel_size;
        for (int a = 0; a < 3; ++a) r->origin[size_t(a)] = (pu * cam_.u[size_t(a)] + pv * cam_.v[size_t(a)]) / spacing_[size_t(a)];
        world_dir = cam_.d;
        r->view = cam_.d;
    }
    for (int a = 0; a < 3; ++a) r->dir[size_t(a)] = world_dir[size_t(a)] / spacing_[size_t(a)];
    if (!clipToVolumeBox(dims_, r->origin, r->dir, &r->t0, &r->t1)) return false;
    if (perspective_) r->t0 = std::fmax(r->t0, lens_camera_.near);
    r->entry_cut = -1;
    for (size_t i = 0; i < cuts_.size(); ++i) {
        const HalfSpace& h = cuts_[i];
        const double ao = dot(h.a, r->origin), ad = dot(h.a, r->dir);
        if (ad == 0) {
            if (ao > h.b) return false;
            continue;
        }
        const double t = (h.b - ao) / ad;
        if (ad > 0) {
            r->t1 = std::fmin(r->t1, t);
        } else if (t > r->t0) {  // a tie keeps the earlier face: a cut on the box's face cuts nothing
            r->t0 = t;
            r->entry_cut = int(i);
        }
    }
    return r->t0 <= r->t1;
}

}  // namespace isoplane
