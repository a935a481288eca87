// SPDX-License-Identifier: BSD-3-Clause
// What the reference's pixel loops share: the per-worker counts behind ReferenceStats and the
// shading normal of a hit, so that a single surface and a layered scene shade a hit alike.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "render/reference/trilinear_tracer.h"

namespace isoplane {

struct ThreadTally {
    uint64_t rays = 0, hits = 0, back_hits = 0;
    TraceCounters counters;
};

// The unit outward normal -grad / |grad| in world units (df/dworld = (df/dq) / spacing); false at
// a critical point, where it has no direction.
inline bool outwardNormal(const std::array<double, 3>& spacing, const std::array<double, 3>& gradient,
                          std::array<double, 3>* n) {
    double len2 = 0;
    for (int a = 0; a < 3; ++a) {
        (*n)[size_t(a)] = -gradient[size_t(a)] / spacing[size_t(a)];
        len2 += (*n)[size_t(a)] * (*n)[size_t(a)];
    }
    if (!(len2 > 0)) return false;
    const double len = std::sqrt(len2);
    for (double& c : *n) c /= len;
    return true;
}

}  // namespace isoplane
