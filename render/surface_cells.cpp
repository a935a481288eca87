// The surface cells kept for a sequence of views (surface_cells.h): the key and the back-face
// test of a block. The cells themselves are collected by the traversal (traversal.cpp), which
// reads them with the same code it uses for the volume's samples.
#include "render/surface_cells.h"

#include <algorithm>
#include <cmath>

namespace isoplane {

bool SurfaceCellsKey::operator==(const SurfaceCellsKey& o) const {
    // Compared bit for bit through ==: the keys come from the same options, and a NaN window
    // (the data's range) is "the same" only when both are NaN.
    auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
    return same(iso, o.iso) && table == o.table && r == o.r && same(level, o.level) && quant == o.quant &&
           same(clamp_step, o.clamp_step) && same(window_lo, o.window_lo) && same(window_hi, o.window_hi) &&
           composite == o.composite && normals == o.normals;
}

size_t SurfaceCells::bytes() const {
    return block_index.size() * sizeof(int32_t) + blocks.size() * sizeof(Block) + tuples.size() * 8 + x.size() +
           offset.size() * sizeof(float) + normal.size() * sizeof(float);
}

bool SurfaceCells::facesAway(const Block& b, const std::array<double, 3>& d) const {
    if (b.always_read) return false;
    // Rounding is monotonic, so each term bounds the cell's term of U.d from above; the margin
    // covers a compiler that evaluates U.d in another order.
    double bound = 0, scale = 0;
    for (int k = 0; k < 3; ++k) {
        bound += std::max(b.facing_lo[k] * d[k], b.facing_hi[k] * d[k]);
        scale += std::max(std::fabs(b.facing_lo[k]), std::fabs(b.facing_hi[k])) * std::fabs(d[k]);
    }
    return bound + 1e-9 * scale <= 0;
}

}  // namespace isoplane
