// SPDX-License-Identifier: BSD-3-Clause
// One level of the reference's front-to-back grid traversal (Amanatides and Woo, "A fast voxel
// traversal algorithm for ray tracing", Eurographics 1987), shared by the single-surface and the
// layered tracers so that both walk the same cells in the same order with the same arithmetic.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace isoplane {

// One level of the traversal: cells of edge `size` numbered lo..hi per axis.
struct GridDda {
    long cell[3];
    long lo[3], hi[3];
    int step[3];
    double t_max[3], t_delta[3];

    void start(const std::array<double, 3>& o, const std::array<double, 3>& d, double t, double size, const long l[3],
               const long h[3]) {
        for (int a = 0; a < 3; ++a) {
            lo[a] = l[a];
            hi[a] = h[a];
            double p = o[a] + t * d[a];
            // The entry point lies on a boundary: rounding may put it in the neighbour, which the
            // clamp undoes (for the other axes the neighbour's segment is empty, which is harmless).
            cell[a] = std::clamp(long(std::floor(p / size)), lo[a], hi[a]);
            if (d[a] > 0) {
                step[a] = 1;
                t_max[a] = ((cell[a] + 1) * size - o[a]) / d[a];
                t_delta[a] = size / d[a];
            } else if (d[a] < 0) {
                step[a] = -1;
                t_max[a] = (cell[a] * size - o[a]) / d[a];
                t_delta[a] = -size / d[a];
            } else {
                step[a] = 0;
                t_max[a] = std::numeric_limits<double>::infinity();
                t_delta[a] = std::numeric_limits<double>::infinity();
            }
        }
    }
    double exitT() const { return std::min(t_max[0], std::min(t_max[1], t_max[2])); }
    // Steps into the next cell; false when that leaves lo..hi.
    bool advance() {
        int a = t_max[0] <= t_max[1] ? (t_max[0] <= t_max[2] ? 0 : 2) : (t_max[1] <= t_max[2] ? 1 : 2);
        cell[a] += step[a];
        t_max[a] += t_delta[a];
        return cell[a] >= lo[a] && cell[a] <= hi[a];
    }
};

}  // namespace isoplane
