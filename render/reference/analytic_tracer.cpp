// SPDX-License-Identifier: BSD-3-Clause
// Analytic reference surfaces. Sphere: |o + t d - c|^2 = R^2, solved in the cancellation-free form.
// Marschner-Lobb (Marschner and Lobb, "An evaluation of reconstruction filters for volume
// rendering", Vis 1994): with rho in [-1, 1] the function equals the level only where
// sin(pi z / 2) = 1 + alpha (1 + rho) - 2 (1 + alpha) level, which bounds z; and
// |grad f| <= sqrt((alpha pi^2 f_M)^2 + (pi / 2)^2) / (2 (1 + alpha)), since |d rho / dr| <= pi^2 f_M
// and |d sin(pi z / 2) / dz| <= pi / 2, which bounds how fast f can change along the ray.
#include "render/reference/analytic_tracer.h"

#include <algorithm>
#include <cmath>

#include "formats/volume/builtin.h"
#include "runtime/isoplane.h"

namespace isoplane {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

SphereTracer::SphereTracer(size_t n, double level, bool front_only) : n_(n), front_only_(front_only) {
    centre_ = 0.5 * (double(n) - 1);
    radius_ = sphereRadius(n) + (kSphereLevel - level) * 8.0 / 255.0;
    if (!(radius_ > 0)) throw Error("The analytic sphere has no surface at level " + std::to_string(level) + ".");
}

bool SphereTracer::trace(const std::array<double, 3>& o, const std::array<double, 3>& d, double t0, double t1,
                         SurfaceHit* hit) const {
    double a = 0, b = 0, c = -radius_ * radius_;
    for (int k = 0; k < 3; ++k) {
        double oc = o[k] - centre_;
        a += d[k] * d[k];
        b += oc * d[k];
        c += oc * oc;
    }
    double disc = b * b - a * c;
    if (disc < 0) return false;
    double q = -(b + std::copysign(std::sqrt(disc), b));
    double r1 = q / a, r2 = q != 0 ? c / q : r1;
    double first = std::min(r1, r2), second = std::max(r1, r2);
    // Starting inside the ball, the exit is the first hit (seen from inside).
    double t = first >= t0 ? first : front_only_ ? -HUGE_VAL : second;
    if (t < t0 || t > t1) return false;
    hit->t = t;
    std::array<double, 3> p{o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
    hit->gradient = sphereGradient(p, n_);
    return true;
}

MarschnerLobbTracer::MarschnerLobbTracer(size_t n, double level, bool front_only)
    : n_(n), level_(level), front_only_(front_only) {
    if (n < 2) throw Error("The analytic Marschner-Lobb surface needs n >= 2.");
    scale_ = 2.0 / (double(n) - 1);
    const double alpha = kMarschnerLobbAlpha, fm = kMarschnerLobbFM;
    lipschitz_ = 1.01 * std::hypot(alpha * kPi * kPi * fm, kPi / 2) / (2 * (1 + alpha));
    // sin(pi z / 2) must lie in [lo, hi] for f to reach the level.
    double lo = 1 - 2 * (1 + alpha) * level, hi = 1 + 2 * alpha - 2 * (1 + alpha) * level;
    reachable_ = hi >= -1 && lo <= 1;
    lo = std::clamp(lo, -1.0, 1.0);
    hi = std::clamp(hi, -1.0, 1.0);
    z_lo_ = std::asin(lo) * 2 / kPi;
    z_hi_ = std::asin(hi) * 2 / kPi;
}

bool MarschnerLobbTracer::trace(const std::array<double, 3>& o, const std::array<double, 3>& d, double t0,
                                double t1, SurfaceHit* hit) const {
    if (!reachable_) return false;
    // The z slab in index units, widened by a hair for rounding.
    const double qz_lo = (z_lo_ + 1) / scale_ - 1e-9, qz_hi = (z_hi_ + 1) / scale_ + 1e-9;
    if (d[2] != 0) {
        double ta = (qz_lo - o[2]) / d[2], tb = (qz_hi - o[2]) / d[2];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    } else if (o[2] < qz_lo || o[2] > qz_hi) {
        return false;
    }
    if (t0 > t1) return false;
    const double speed = scale_ * std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);  // function units per t
    const double min_step = 1.0 / 64 / std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);  // 1/64 voxel in t
    auto g = [&](double t) {
        return marschnerLobb(-1 + scale_ * (o[0] + t * d[0]), -1 + scale_ * (o[1] + t * d[1]),
                             -1 + scale_ * (o[2] + t * d[2])) - level_;
    };
    double t = t0, gt = g(t);
    double t_root = -1;
    while (t_root < 0) {
        if (gt == 0) {
            t_root = t;
            break;
        }
        if (t >= t1) return false;
        double step = std::max(std::fabs(gt) / (lipschitz_ * speed), min_step);
        double tn = std::min(t + step, t1), gn = g(tn);
        const bool crossing = gn == 0 || (gn < 0) != (gt < 0);
        if (crossing && (!front_only_ || gt < 0)) {
            double lo = t, hi = tn, glo = gt;
            if (gn == 0) {
                t_root = tn;
                break;
            }
            for (int i = 0; i < 100; ++i) {
                double mid = 0.5 * (lo + hi);
                if (mid <= lo || mid >= hi) break;
                double gm = g(mid);
                if ((gm < 0) == (glo < 0)) {
                    lo = mid;
                    glo = gm;
                } else {
                    hi = mid;
                }
            }
            t_root = 0.5 * (lo + hi);
            break;
        }
        t = tn;
        gt = gn;
    }
    hit->t = t_root;
    std::array<double, 3> gf = marschnerLobbGradient(-1 + scale_ * (o[0] + t_root * d[0]),
                                                     -1 + scale_ * (o[1] + t_root * d[1]),
                                                     -1 + scale_ * (o[2] + t_root * d[2]));
    for (int k = 0; k < 3; ++k) hit->gradient[k] = gf[k] * scale_;  // per index unit
    return true;
}

}  // namespace isoplane
