// SPDX-License-Identifier: BSD-3-Clause
// Block visit order and band split (render/schedule.h); the visibility-order argument is in
// render/camera/camera.h.
#include "render/schedule.h"

#include <algorithm>
#include <cmath>

namespace isoplane {

StraddlingBlocks findStraddling(const MinMaxBlocks& mb, double iso) {
    StraddlingBlocks out;
    out.iso = iso;
    const size_t nbx = mb.blocks[0], rows = mb.blocks[1] * mb.blocks[2];
    out.row_start.reserve(rows + 1);
    out.row_start.push_back(0);
    // A row's blocks are tested without a branch per block (whether a block straddles follows no
    // pattern a branch predictor learns), into a row buffer appended at once.
    std::vector<uint32_t> row_bx(nbx);
    for (size_t row = 0; row < rows; ++row) {
        if (mb.rowMayStraddle(row, iso)) {
            const double* lo = mb.min.data() + nbx * row;
            const double* hi = mb.max.data() + nbx * row;
            size_t n = 0;
            for (size_t bx = 0; bx < nbx; ++bx) {
                row_bx[n] = uint32_t(bx);
                n += size_t(lo[bx] <= iso) & size_t(iso < hi[bx]);
            }
            out.bx.insert(out.bx.end(), row_bx.begin(), row_bx.begin() + std::ptrdiff_t(n));
        }
        out.row_start.push_back(uint32_t(out.bx.size()));
    }
    return out;
}

StraddlingBlocks findStraddlingAny(const MinMaxBlocks& mb, const std::vector<double>& isos) {
    StraddlingBlocks out;
    out.iso = isos.empty() ? 0.0 : isos[0];
    const size_t nbx = mb.blocks[0], rows = mb.blocks[1] * mb.blocks[2];
    out.row_start.reserve(rows + 1);
    out.row_start.push_back(0);
    for (size_t row = 0; row < rows; ++row) {
        for (size_t bx = 0; bx < nbx; ++bx)
            if (std::any_of(isos.begin(), isos.end(), [&](double iso) { return mb.straddles(bx + nbx * row, iso); }))
                out.bx.push_back(uint32_t(bx));
        out.row_start.push_back(uint32_t(out.bx.size()));
    }
    return out;
}

std::vector<uint32_t> straddledLayers(const MinMaxBlocks& mb, const std::vector<BlockVisit>& visits,
                                      const std::vector<double>& isos) {
    std::vector<uint32_t> out(visits.size(), 0);
    for (size_t k = 0; k < visits.size(); ++k) {
        const BlockVisit& v = visits[k];
        const size_t i = v.bx + mb.blocks[0] * (v.by + mb.blocks[1] * size_t(v.bz));
        for (size_t L = 0; L < isos.size() && L < 32; ++L) out[k] |= uint32_t(mb.straddles(i, isos[L])) << L;
    }
    return out;
}

std::vector<BlockVisit> orderBlocks(const MinMaxBlocks& mb, const CellProjection& P, const GridOrder& order,
                                    const StraddlingBlocks* straddling, const std::array<size_t, 3>& first_cell) {
    std::vector<BlockVisit> out;
    const size_t nb[3] = {mb.blocks[0], mb.blocks[1], mb.blocks[2]};
    const size_t ncell[3] = {mb.cells[0], mb.cells[1], mb.cells[2]};
    if (ncell[0] == 0 || ncell[1] == 0 || ncell[2] == 0) return out;
    out.reserve(straddling ? straddling->bx.size() : mb.count());
    auto visit = [&](size_t bx, size_t by, size_t bz) {
        const size_t b[3] = {bx, by, bz};
        std::array<size_t, 3> first, last;
        for (int a = 0; a < 3; ++a) {
            first[a] = first_cell[a] + b[a] * kBlockCells;
            last[a] = first_cell[a] + std::min(b[a] * kBlockCells + kBlockCells, ncell[a]) - 1;
        }
        const PixelRect rect = cellRangeFootprint(P, first, last);
        BlockVisit v;
        v.bx = uint32_t(bx), v.by = uint32_t(by), v.bz = uint32_t(bz);
        v.col0 = rect.col0, v.col1 = rect.col1, v.row0 = rect.row0, v.row1 = rect.row1;
        out.push_back(v);
    };
    for (size_t kz = 0; kz < nb[2]; ++kz) {
        const size_t bz = order.at(2, kz, nb[2]);
        for (size_t ky = 0; ky < nb[1]; ++ky) {
            const size_t by = order.at(1, ky, nb[1]);
            if (!straddling) {
                for (size_t kx = 0; kx < nb[0]; ++kx) visit(order.at(0, kx, nb[0]), by, bz);
                continue;
            }
            // The row's straddling blocks, ascending in bx: forwards or backwards.
            const size_t row = by + nb[1] * bz;
            const uint32_t s = straddling->row_start[row], e = straddling->row_start[row + 1];
            if (order.ascending[0])
                for (uint32_t i = s; i < e; ++i) visit(straddling->bx[i], by, bz);
            else
                for (uint32_t i = e; i-- > s;) visit(straddling->bx[i], by, bz);
        }
    }
    return out;
}

std::vector<int> splitBands(const std::vector<BlockVisit>& visits, int height, int max_bands) {
    max_bands = std::max(1, std::min(max_bands, height));
    if (max_bands == 1) return {0, height};
    // Difference array of the rectangles' row coverage.
    std::vector<double> work(size_t(height) + 1, 0.0);
    for (const BlockVisit& v : visits) {
        const int r0 = std::clamp(v.row0, 0, height - 1), r1 = std::clamp(v.row1, 0, height - 1);
        work[r0] += 1;
        work[r1 + 1] -= 1;
    }
    double total = 0, running = 0;
    for (int row = 0; row < height; ++row) {
        running += work[row];
        work[row] = running + 1e-3;  // a little work per row keeps empty images splittable
        total += work[row];
    }
    std::vector<int> bounds{0};
    double acc = 0;
    for (int row = 0; row < height; ++row) {
        acc += work[row];
        const int next = int(bounds.size());
        if (next < max_bands && acc >= total * next / max_bands && row + 1 < height) bounds.push_back(row + 1);
    }
    bounds.push_back(height);
    return bounds;
}

}  // namespace isoplane
