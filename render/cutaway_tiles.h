// SPDX-License-Identifier: BSD-3-Clause
// The pixel tiles the entry faces' exposure (render/cutaway.cpp) and the caps
// (render/cutaway_caps.cpp) are decided by: a tile wholly in or out of a face, or in or out of
// material, is decided once; one across an edge is decided again by quadrants, down to pixels.
// Internal to the renderer.
#pragma once

#include <algorithm>
#include <cmath>

#include "render/cutaway.h"

namespace isoplane {
namespace cutaway_tiles {

// A rectangle of pixels [c0, c1] x [r0, r1] (inclusive) drawn together: its faces and material
// are decided once where they are the same over all of it.
constexpr int kTilePixels = 8;
struct Tile {
    int c0, c1, r0, r1;
    // The least and largest value of g over the tile's sub-samples (offsets 1/8 to 7/8 of each
    // pixel), widened by a rounding slack.
    void range(const ImageAffine& g, double* lo, double* hi) const {
        const double mid = g.at(0.5 * (c0 + c1 + 1), 0.5 * (r0 + r1 + 1));
        const double spread = 0.5 * (std::fabs(g.x) * (c1 - c0 + 0.75) + std::fabs(g.y) * (r1 - r0 + 0.75));
        const double slack = 1e-9 * (std::fabs(mid) + spread) + 1e-12;
        *lo = mid - spread - slack, *hi = mid + spread + slack;
    }
};

// Where the tile lies against face f: 0 wholly outside it, 1 wholly inside, -1 across its edge.
inline int tileFaceSide(const EntryFace& f, const Tile& t) {
    bool full = true;
    for (const ImageAffine& g : f.bounds) {
        double lo, hi;
        t.range(g, &lo, &hi);
        if (hi < 0) return 0;
        full &= lo > 0;
    }
    return full ? 1 : -1;
}

// The tiles of rows [row0, row1) within the kept box's rectangle, each given with the side of
// every face (faces sides[i] for face i), those outside every face skipped.
template <class F>
void forTiles(const KeptRegion& region, int row0, int row1, F&& f) {
    int sides[Cutaway::kMaxPlanes + 6];
    for (int r0 = std::max(row0, region.row0); r0 < std::min(row1, region.row1 + 1); r0 += kTilePixels)
        for (int c0 = region.col0; c0 <= region.col1; c0 += kTilePixels) {
            const Tile t{c0, std::min(c0 + kTilePixels - 1, region.col1), r0,
                         std::min({r0 + kTilePixels, row1, region.row1 + 1}) - 1};
            bool any = false;
            for (size_t i = 0; i < region.faces.size(); ++i) {
                sides[i] = tileFaceSide(region.faces[i], t);
                any |= sides[i] != 0;
            }
            if (any) f(t, static_cast<const int*>(sides));
        }
}

// f(q) for each of the up to four quadrants q of tile t (halves of its columns and rows).
template <class F>
void forQuadrants(const Tile& t, F&& f) {
    const int cm = t.c0 + (t.c1 - t.c0 + 1) / 2, rm = t.r0 + (t.r1 - t.r0 + 1) / 2;
    const int cols[2][2] = {{t.c0, cm - 1}, {cm, t.c1}}, rows[2][2] = {{t.r0, rm - 1}, {rm, t.r1}};
    for (const auto& r : rows)
        for (const auto& c : cols)
            if (c[0] <= c[1] && r[0] <= r[1]) f(Tile{c[0], c[1], r[0], r[1]});
}

inline bool onePixel(const Tile& t) { return t.c0 == t.c1 && t.r0 == t.r1; }

constexpr int kMaxFaces = Cutaway::kMaxPlanes + 6;

}  // namespace cutaway_tiles
}  // namespace isoplane
