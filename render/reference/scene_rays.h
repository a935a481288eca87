// SPDX-License-Identifier: BSD-3-Clause
// The reference's rays for a scene: through an image point of the orthographic camera
// (render/camera/camera.h's makeCamera) or of the perspective camera the ViewSpec describes, each
// clipped to the kept region of render/scene_options.h's Cutaway. The kept region (volume box,
// crop box, clip planes, and for a perspective camera the near plane) is convex, so a ray keeps
// one interval [t0, t1], entered through one face.
#pragma once

#include <array>
#include <vector>

#include "render/camera/camera.h"
#include "render/camera/perspective.h"
#include "render/scene_options.h"

namespace isoplane {

// Index space as trilinear_tracer.h's: q(t) = origin + t dir. Orthographic: t is the world
// distance along d from the image plane; perspective: t is the depth (p - eye).d, since the
// world direction's component along d is 1.
struct SceneRay {
    std::array<double, 3> origin{}, dir{};
    std::array<double, 3> view{};  // unit world direction eye -> scene: shading and back faces
    double t0 = 0, t1 = 0;         // the kept interval
    int entry_cut = -1;            // the cut face the ray enters the kept region by, or -1 (none)
};

class SceneRays {
public:
    // Throws isoplane::Error for a view makeCamera refuses, a perspective view with eye == look_at,
    // a field of view outside (0, 170) degrees or a near plane that is not positive, a crop box
    // outside 0..dims-1 or empty, more than Cutaway::kMaxPlanes planes or a zero plane normal.
    SceneRays(const ViewSpec& view, const std::array<size_t, 3>& dims, const std::array<double, 3>& spacing,
              const Cutaway& cut);

    int width() const { return width_; }
    int height() const { return height_; }

    // The ray through image point (x, y) (pixels; pixel (i, j) covers [i, i+1) x [j, j+1)); false
    // when its kept interval is empty.
    bool ray(double x, double y, SceneRay* r) const;

    // The unit world normal of cut face `cut` (SceneRay::entry_cut), pointing out of the kept region.
    const std::array<double, 3>& cutNormal(int cut) const { return cuts_[size_t(cut)].outward; }

private:
    // Kept: a.q <= b in index space.
    struct HalfSpace {
        std::array<double, 3> a;
        double b;
        std::array<double, 3> outward;
    };
    void addCuts(const Cutaway& cut, const std::array<size_t, 3>& dims, const std::array<double, 3>& spacing);
    void setPerspective(const ViewSpec& view, const std::array<size_t, 3>& dims, const std::array<double, 3>& spacing);

    bool perspective_ = false;
    Camera cam_;                     // the orthographic camera, or d, u, v of the perspective one
    PerspectiveCamera lens_camera_;  // perspective: the camera itself (lens s, near plane)
    std::array<double, 3> eye_{};    // perspective: the eye in index space
    int width_ = 0, height_ = 0;
    std::array<size_t, 3> dims_{};
    std::array<double, 3> spacing_{};
    std::vector<HalfSpace> cuts_;
};

}  // namespace isoplane
