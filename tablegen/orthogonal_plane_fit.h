// SPDX-License-Identifier: BSD-3-Clause
// The best plane to a surface in the orthogonal-distance sense: the error any plane must make,
// as opposed to the paper's value fit of section 4.1.
//
// Problem: minimise E(n, d) = ∫_S (n·p − d)² dA over unit normals n and offsets d, with n in
// spherical coordinates (θ, φ). E is non-linear in (θ, φ, d); it is solved with Ceres's
// line-search minimiser (BFGS, automatic derivatives; the .cpp says why not Levenberg–Marquardt).
//
// Derivation of the small residual vector: with q = (x, y, z, 1) and x = (n, −d), E = xᵀ M x for
// the 4×4 moment matrix M = ∫ q qᵀ dA. Writing M = Rᵀ R (R = Λ^½ Vᵀ from M's eigen-decomposition)
// gives E = |R x|², so four residuals carry the whole surface, however many triangles it has,
// and a solve costs microseconds. The moments of a flat triangle are exact: ∫_T p pᵀ dA =
// (A/12)(Σ pᵢ pᵢᵀ + (Σ pᵢ)(Σ pᵢ)ᵀ). fitOrthogonalPlanePoints keeps one residual per point, the
// textbook form; the tests check that both agree with the closed form (the eigenvector of the
// smallest eigenvalue of the centred covariance).
//
// The spherical frame is rotated so that the initial normal sits on its equator (θ = π/2,
// φ = 0), far from the poles where ∂n/∂φ vanishes.
#pragma once

#include <array>
#include <vector>

namespace isoplane {

using Vec3 = std::array<double, 3>;

// ∫ q qᵀ dA with q = (x, y, z, 1), row-major; m[15] is the area (total weight).
struct SurfaceMoments {
    std::array<double, 16> m{};
    void addTriangle(const Vec3& a, const Vec3& b, const Vec3& c);  // exact for the flat triangle
    void addTriangle(const Vec3& a, const Vec3& b, const Vec3& c, double area);  // area known
    void addPoint(const Vec3& p, double weight);
    double area() const { return m[15]; }
    Vec3 centroid() const;  // (0, 0, 0) for an empty surface
};

struct OrthogonalPlane {
    Vec3 normal{{0, 0, 0}};  // unit; sign as given by orientTowards (or the solver's)
    double d = 0;            // the plane is normal·p = d
    double rms_distance = 0; // sqrt(E / area)
    bool converged = false;
    int iterations = 0;
};

// Fits the plane to moments with positive area, starting from initial_normal (need not be unit;
// when it is zero the start is the closed-form answer). The returned normal has a non-negative
// dot product with orient_towards (unchanged when that is zero). Thread-safe.
OrthogonalPlane fitOrthogonalPlane(const SurfaceMoments& moments, const Vec3& initial_normal, const Vec3& orient_towards);

// The same problem with one residual √wᵢ (n·pᵢ − d) per point; weights positive.
OrthogonalPlane fitOrthogonalPlanePoints(const std::vector<Vec3>& points, const std::vector<double>& weights,
                                         const Vec3& initial_normal, const Vec3& orient_towards);

// Closed form through Eigen (tests and the zero-start case): eigenvector of the smallest
// eigenvalue of the centred covariance.
OrthogonalPlane orthogonalPlaneClosedForm(const SurfaceMoments& moments, const Vec3& orient_towards);

}  // namespace isoplane
