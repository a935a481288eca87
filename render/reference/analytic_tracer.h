// SPDX-License-Identifier: BSD-3-Clause
// Exact surfaces of the built-in volumes (formats/volume/builtin.h), for an analytic reference that
// owes nothing to sampling: the sphere by the closed-form ray-sphere intersection, Marschner-Lobb by
// root finding on the function itself. Same index space and hit record as trilinear_tracer.h.
#pragma once

#include <array>
#include <cstddef>

#include "render/reference/trilinear_tracer.h"

namespace isoplane {

// The level set sphereField = level of the n^3 built-in sphere: centre (n-1)/2 per axis, radius
// sphereRadius(n) + (127.5 - level) * 8 / 255 (the field falls by 255/8 per voxel outward).
// Throws Error when that radius is not positive.
class SphereTracer {
public:
    // front_only: only the entry into the (bright) ball counts, not the exit.
    SphereTracer(size_t n, double level, bool front_only = false);
    double radius() const { return radius_; }
    // First intersection in [t0, t1]; the gradient is sphereGradient at the hit (per index unit).
    bool trace(const std::array<double, 3>& origin, const std::array<double, 3>& dir, double t0, double t1,
               SurfaceHit* hit) const;

private:
    size_t n_;
    double centre_, radius_;
    bool front_only_;
};

// The level set marschnerLobb = level of the n^3 built-in volume, whose sample i sits at the
// function coordinate -1 + 2 i / (n - 1). Along the ray the function is stepped with a Lipschitz
// bound L of |grad f| (the step is max(|g| / L, h) for g = f - level, which cannot pass a zero
// while |g| / L is the larger) and h = 1/64 voxel otherwise; a sign change is refined by bisection.
// Only the slab of z in which the level is reachable is searched. A pair of roots closer than h
// (a ray all but touching the surface) can be missed; nothing else can.
class MarschnerLobbTracer {
public:
    // front_only: only a crossing from below the level to above it counts.
    MarschnerLobbTracer(size_t n, double level, bool front_only = false);
    bool trace(const std::array<double, 3>& origin, const std::array<double, 3>& dir, double t0, double t1,
               SurfaceHit* hit) const;

private:
    size_t n_;
    double level_;
    double scale_;              // function units per index unit: 2 / (n - 1)
    double lipschitz_;          // bound of |grad f| in function units
    double z_lo_, z_hi_;        // function-coordinate z range where f can equal the level
    bool reachable_;
    bool front_only_;
};

}  // namespace isoplane
