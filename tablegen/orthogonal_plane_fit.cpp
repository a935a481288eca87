// SPDX-License-Identifier: BSD-3-Clause
// Orthogonal-distance plane fit with Ceres (derivation in tablegen/orthogonal_plane_fit.h).
#include "tablegen/orthogonal_plane_fit.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace isoplane {
namespace {

// Orthonormal frame (e0 = the initial normal, e1, e2) in which n(θ, φ) = sinθ cosφ e0 +
// sinθ sinφ e1 + cosθ e2, so that (π/2, 0) is the start.
struct Frame {
    double e[3][3];
};

Frame frameAround(const Vec3& n0) {
    Frame f;
    const double len = std::sqrt(n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2]);
    const Eigen::Vector3d a(n0[0] / len, n0[1] / len, n0[2] / len);
    // The axis least aligned with a gives a well-conditioned cross product.
    Eigen::Vector3d helper = Eigen::Vector3d::Zero();
    int k = 0;
    for (int i = 1; i < 3; ++i)
        if (std::fabs(a[i]) < std::fabs(a[k])) k = i;
    helper[k] = 1;
    const Eigen::Vector3d b = a.cross(helper).normalized(), c = a.cross(b);
    for (int i = 0; i < 3; ++i) f.e[0][i] = a[i], f.e[1][i] = b[i], f.e[2][i] = c[i];
    return f;
}

template <class T>
void normalOf(const Frame& f, const T* angles, T n[3]) {
    using std::cos;
    using std::sin;
    const T st = sin(angles[0]), ct = cos(angles[0]), sp = sin(angles[1]), cp = cos(angles[1]);
    for (int i = 0; i < 3; ++i) n[i] = st * cp * f.e[0][i] + st * sp * f.e[1][i] + ct * f.e[2][i];
}

struct MomentResidual {
    double r[4][4];
    Frame frame;
    template <class T>
    bool operator()(const T* angles, const T* d, T* residual) const {
        T n[3];
        normalOf(frame, angles, n);
        const T x[4] = {n[0], n[1], n[2], -d[0]};
        for (int i = 0; i < 4; ++i) residual[i] = r[i][0] * x[0] + r[i][1] * x[1] + r[i][2] * x[2] + r[i][3] * x[3];
        return true;
    }
};

struct PointResidual {
    double p[3], sqrt_w;
    Frame frame;
    template <class T>
    bool operator()(const T* angles, const T* d, T* residual) const {
        T n[3];
        normalOf(frame, angles, n);
        residual[0] = sqrt_w * (n[0] * p[0] + n[1] * p[1] + n[2] * p[2] - d[0]);
        return true;
    }
};

// ∫ q qᵀ dA with q = (p − c, 1), c the centroid: centring decouples d from n, which keeps the
// Jacobian well conditioned for cells far from the origin.
Eigen::Matrix4d centredMomentMatrix(const SurfaceMoments& s) {
    const double w = s.area();
    const Vec3 c = s.centroid();
    Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m(i, j) = s.m[4 * i + j] - w * c[i] * c[j];
    m(3, 3) = w;
    return m;
}

ceres::Solver::Options solverOptions() {
    ceres::Solver::Options o;
    // E is a large-residual problem: at the minimum the residual is the surface's own
    // curvature, and Gauss-Newton (LM's model) drops the term of the Hessian that it carries, so
    // LM converges only linearly, at the rate λ_min/λ_k of the covariance's eigenvalues (slow
    // when the surface is round). BFGS builds the full Hessian and converges superlinearly.
    o.minimizer_type = ceres::LINE_SEARCH;
    o.line_search_direction_type = ceres::BFGS;
    o.logging_type = ceres::SILENT;
    o.minimizer_progress_to_stdout = false;
    o.max_num_iterations = 100;
    // Enough for float32 rows; tighter tolerances only cost iterations on the flat valleys of
    // surfaces whose covariance has two equal small eigenvalues (the minimum is not unique).
    o.function_tolerance = 1e-12;
    o.gradient_tolerance = 1e-12;
    o.parameter_tolerance = 1e-10;
    o.num_threads = 1;
    return o;
}

void orient(OrthogonalPlane& p, const Vec3& towards) {
    const double dot = p.normal[0] * towards[0] + p.normal[1] * towards[1] + p.normal[2] * towards[2];
    if (dot < 0) {
        for (double& c : p.normal) c = -c;
        p.d = -p.d;
    }
}

bool isZero(const Vec3& v) { return v[0] == 0 && v[1] == 0 && v[2] == 0; }

// Solves with the residual blocks already added; angles/d hold the start.
// d is the offset in coordinates centred on `centre`.
OrthogonalPlane solve(ceres::Problem& problem, const Frame& frame, double angles[2], double d[1], double area,
                      const Vec3& centre, const Vec3& towards) {
    ceres::Solver::Summary summary;
    ceres::Solve(solverOptions(), &problem, &summary);
    OrthogonalPlane out;
    normalOf(frame, angles, out.normal.data());
    out.d = d[0] + out.normal[0] * centre[0] + out.normal[1] * centre[1] + out.normal[2] * centre[2];
    out.converged = summary.termination_type == ceres::CONVERGENCE;
    out.iterations = int(summary.iterations.size());
    // Ceres' cost is ½ Σ residual².
    out.rms_distance = area > 0 ? std::sqrt(std::max(0.0, 2 * summary.final_cost / area)) : 0;
    orient(out, towards);
    return out;
}

}  // namespace

void SurfaceMoments::addTriangle(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 u{{b[0] - a[0], b[1] - a[1], b[2] - a[2]}}, v{{c[0] - a[0], c[1] - a[1], c[2] - a[2]}};
    const Vec3 x{{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]}};
    addTriangle(a, b, c, 0.5 * std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]));
}

void SurfaceMoments::addTriangle(const Vec3& a, const Vec3& b, const Vec3& c, double area) {
    if (area == 0) return;
    const double qa[4] = {a[0], a[1], a[2], 1}, qb[4] = {b[0], b[1], b[2], 1}, qc[4] = {c[0], c[1], c[2], 1};
    const double sum[4] = {qa[0] + qb[0] + qc[0], qa[1] + qb[1] + qc[1], qa[2] + qb[2] + qc[2], 3};
    const double w = area / 12;
    // Symmetric: the upper triangle, mirrored (the products commute, so both halves are equal).
    for (int i = 0; i < 4; ++i)
        for (int j = i; j < 4; ++j) {
            const double add = w * (qa[i] * qa[j] + qb[i] * qb[j] + qc[i] * qc[j] + sum[i] * sum[j]);
            m[4 * i + j] += add;
            if (j != i) m[4 * j + i] += add;
        }
}

void SurfaceMoments::addPoint(const Vec3& p, double weight) {
    const double q[4] = {p[0], p[1], p[2], 1};
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) m[4 * i + j] += weight * q[i] * q[j];
}

Vec3 SurfaceMoments::centroid() const {
    if (area() <= 0) return {{0, 0, 0}};
    return {{m[3] / area(), m[7] / area(), m[11] / area()}};
}

OrthogonalPlane orthogonalPlaneClosedForm(const SurfaceMoments& s, const Vec3& towards) {
    OrthogonalPlane out;
    const double w = s.area();
    if (w <= 0) return out;
    const Vec3 c = s.centroid();
    Eigen::Matrix3d cov;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) cov(i, j) = s.m[4 * i + j] / w - c[i] * c[j];
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d n = eig.eigenvectors().col(0);
    out.normal = {{n[0], n[1], n[2]}};
    out.d = n[0] * c[0] + n[1] * c[1] + n[2] * c[2];
    out.rms_distance = std::sqrt(std::max(0.0, eig.eigenvalues()[0]));
    out.converged = true;
    orient(out, towards);
    return out;
}

OrthogonalPlane fitOrthogonalPlane(const SurfaceMoments& s, const Vec3& initial_normal, const Vec3& towards) {
    if (s.area() <= 0) return OrthogonalPlane{};
    const Vec3 start = isZero(initial_normal) ? orthogonalPlaneClosedForm(s, towards).normal : initial_normal;
    double r[4][4];
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(centredMomentMatrix(s));
    for (int i = 0; i < 4; ++i) {
        const double scale = std::sqrt(std::max(0.0, eig.eigenvalues()[i]));
        for (int j = 0; j < 4; ++j) r[i][j] = scale * eig.eigenvectors()(j, i);
    }
    const Vec3 c = s.centroid();
    // The stationary points of E on the sphere are the covariance's eigenvectors, and a start
    // exactly on a saddle or the maximum (symmetric entries put the mean normal there) has zero
    // gradient: any descent method would stop at once. Starting also from the two directions orthogonal to
    // the initial normal, one start is the minimum or descends towards it.
    const Frame triad = frameAround(start);
    OrthogonalPlane best;
    int iterations = 0;
    for (int k = 0; k < 3; ++k) {
        const Frame frame = frameAround({{triad.e[k][0], triad.e[k][1], triad.e[k][2]}});
        MomentResidual* functor = new MomentResidual;
        std::copy(&r[0][0], &r[0][0] + 16, &functor->r[0][0]);
        functor->frame = frame;
        double angles[2] = {M_PI / 2, 0};
        double d[1] = {0};
        ceres::Problem problem;
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<MomentResidual, 4, 2, 1>(functor), nullptr, angles, d);
        const OrthogonalPlane p = solve(problem, frame, angles, d, s.area(), c, towards);
        iterations += p.iterations;
        if (k == 0 || p.rms_distance < best.rms_distance) best = p;
    }
    best.iterations = iterations;
    return best;
}

OrthogonalPlane fitOrthogonalPlanePoints(const std::vector<Vec3>& points, const std::vector<double>& weights,
                                         const Vec3& initial_normal, const Vec3& towards) {
    SurfaceMoments s;
    for (size_t i = 0; i < points.size(); ++i) s.addPoint(points[i], weights[i]);
    if (s.area() <= 0) return OrthogonalPlane{};
    const Vec3 start = isZero(initial_normal) ? orthogonalPlaneClosedForm(s, towards).normal : initial_normal;
    const Frame frame = frameAround(start);
    const Vec3 c = s.centroid();
    double angles[2] = {M_PI / 2, 0};
    double d[1] = {0};
    ceres::Problem problem;
    for (size_t i = 0; i < points.size(); ++i) {
        PointResidual* functor = new PointResidual{
            {points[i][0] - c[0], points[i][1] - c[1], points[i][2] - c[2]}, std::sqrt(weights[i]), frame};
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PointResidual, 1, 2, 1>(functor), nullptr, angles, d);
    }
    return solve(problem, frame, angles, d, s.area(), c, towards);
}

}  // namespace isoplane
