// SPDX-License-Identifier: BSD-3-Clause
// The brute-force check the perspective order tests measure against: where a ray from the eye
// enters an axis-aligned box (slabs), independent of the camera code under test.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

namespace isoplane_test {

// Entry parameter of the ray eye + t dir (t >= 0) into box [lo, hi], or -1 when it misses.
inline double rayEntry(const std::array<double, 3>& eye, const std::array<double, 3>& dir,
                       const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
    double t0 = 0, t1 = HUGE_VAL;
    for (size_t a = 0; a < 3; ++a) {
        if (dir[a] == 0) {
            if (eye[a] < lo[a] || eye[a] > hi[a]) return -1;
            continue;
        }
        double ta = (lo[a] - eye[a]) / dir[a], tb = (hi[a] - eye[a]) / dir[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta), t1 = std::min(t1, tb);
    }
    return t0 < t1 ? t0 : -1;
}

}  // namespace isoplane_test
